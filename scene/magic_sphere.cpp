// The magic sphere's patches, passes and scene (see magic_sphere.hpp).
#include "scene/magic_sphere.hpp"

#include "stages/tess_colour_shader.hpp"
#include "stages/tess_normal_shader.hpp"

namespace ts {

namespace {

std::vector<glm::vec3> buildCube() {
    std::vector<glm::vec3> points;
    for (int axis = 0; axis < 3; ++axis)
        for (float sign : {1.0f, -1.0f}) {
            // du along the next axis, dv along the one after, flipped on the negative
            // face: e(a+1) x e(a+2) = e(a) for cyclic axes, so du x dv = sign * e(a),
            // outward on both faces of the axis.
            glm::vec3 normal(0.0f), du(0.0f), dv(0.0f);
            normal[axis] = sign;
            du[(axis + 1) % 3] = 1.0f;
            dv[(axis + 2) % 3] = sign;
            for (float v : {-1.0f, 1.0f})
                for (float u : {-1.0f, 1.0f}) points.push_back(normal + du * u + dv * v);
        }
    return points;
}

// Partitioning is a compile-time attribute of a hull shader; pick the instantiation.
template <class Body> DrawStats withHull(Partitioning mode, float tessFactor, Body&& body) {
    switch (mode) {
        case Partitioning::Integer: return body(MagicSphereHullT<Partitioning::Integer>{tessFactor});
        case Partitioning::Pow2: return body(MagicSphereHullT<Partitioning::Pow2>{tessFactor});
        case Partitioning::FractionalOdd: return body(MagicSphereHullT<Partitioning::FractionalOdd>{tessFactor});
        case Partitioning::FractionalEven: return body(MagicSphereHullT<Partitioning::FractionalEven>{tessFactor});
    }
    return body(MagicSphereHull{tessFactor});
}

template <class DS, class PS>
DrawStats drawSphere(const MagicSphere& sphere, Pipeline& pipeline, const Targets& targets,
                     const PipelineState& state, float tessFactor, TessStats* tessStats, const DS& ds, const PS& ps) {
    return withHull(sphere.partitioning, tessFactor, [&](const auto& hs) {
        return drawPatches(pipeline, targets, state, MagicSphere::cubePatches(), MagicSphere::kControlPointsPerPatch,
                           MagicSphereVS{}, hs, ds, ps, tessStats);
    });
}

}  // namespace

const std::vector<glm::vec3>& MagicSphere::cubePatches() {
    static const std::vector<glm::vec3> cube = buildCube();
    return cube;
}

MagicSphereDS MagicSphere::domainStage(const glm::mat4& viewProjection) const {
    return MagicSphereDS{viewProjection, centre, radius};
}

DrawStats MagicSphere::drawColour(Pipeline& pipeline, const Targets& targets, const PipelineState& state,
                                  const glm::mat4& viewProjection, float tessFactor, TessStats* tessStats) const {
    return drawSphere(*this, pipeline, targets, state, tessFactor, tessStats,
                      MagicSpherePositionDS{domainStage(viewProjection)}, TessColourPS{tint});
}

DrawStats MagicSphere::drawNormals(Pipeline& pipeline, const Targets& targets, const PipelineState& state,
                                   const glm::mat4& viewProjection, float tessFactor, TessStats* tessStats) const {
    return drawSphere(*this, pipeline, targets, state, tessFactor, tessStats, domainStage(viewProjection),
                      TessNormalPS{});
}

PipelineState magicSphereState(ShadePath path) {
    PipelineState state;
    state.path = path;
    state.raster.cull = CullMode::Back;
    state.raster.frontCounterClockwise = true;  // the cube's faces wind CCW outside
    return state;
}

MagicSphereScene MagicSphereScene::b2() {
    MagicSphereScene scene;
    scene.sphere.centre = glm::vec3(0.0f);
    scene.sphere.radius = 1.0f;
    return scene;
}

glm::mat4 MagicSphereScene::viewProjection(const ColorTarget& color) const {
    return camera.projection(float(color.width()) / float(color.height())) * camera.view();
}

DrawStats MagicSphereScene::render(Pipeline& pipeline, ColorTarget& color, DepthTarget& depth, float tessFactor,
                                   SphereView view, ShadePath path, TessStats* tessStats) const {
    // Cleared by the draw, tile by tile (raster/clears.hpp); B2 at 2 threads against
    // ColorTarget::clear's one thread: F=16 1.94 -> 1.26 ms, F=64 3.9 -> 3.2 ms.
    const Targets targets{&color, &depth, Rgba{0.0f, 0.0f, 0.0f, 1.0f}, 1.0f, storeDepth};
    const PipelineState state = magicSphereState(path);
    const glm::mat4 vp = viewProjection(color);
    return view == SphereView::Colour ? sphere.drawColour(pipeline, targets, state, vp, tessFactor, tessStats)
                                      : sphere.drawNormals(pipeline, targets, state, vp, tessFactor, tessStats);
}

DrawStats renderSphereScene(Pipeline& pipeline, ColorTarget& color, DepthTarget& depth, float tessFactor,
                            SphereView view, ShadePath path) {
    return MagicSphereScene::b5().render(pipeline, color, depth, tessFactor, view, path);
}

}  // namespace ts
