// The magic sphere (seed: "starts its life as a cube, morphing into a sphere as the
// tessellation factor is increased"): its cube of patches and its two passes, tess
// colour and tess normal, into given targets; the sphere scene of
// `tileshade render --scene sphere --tess F`; SCENES.md B2's benchmark setup.
// Contract: the passes draw, they do not clear; render() clears and draws one view.
#pragma once

#include <vector>

#include <glm/glm.hpp>

#include "raster/pipeline.hpp"
#include "raster/tess_pipeline.hpp"
#include "scene/camera.hpp"
#include "stages/magic_sphere_stages.hpp"

namespace ts {

struct MagicSphere {
    // SCENES.md B5 values; B2 uses centre 0, radius 1.
    glm::vec3 centre{1.6f, 0.0f, 0.6f};
    float radius = 0.6f;
    glm::vec3 tint{0.4f, 0.7f, 1.0f};
    Partitioning partitioning = Partitioning::Integer;

    // SCENES.md B2: 6 quad patches of 4 control points each, the faces of the cube
    // with corners at +-1, each face wound so that du x dv points outward.
    static const std::vector<glm::vec3>& cubePatches();
    static constexpr int kControlPointsPerPatch = 4;

    MagicSphereDS domainStage(const glm::mat4& viewProjection) const;

    // The two passes, into whatever targets and state the caller binds (the shadow
    // passes bind an RGB write mask). The factor goes to every edge and inside factor
    // of every face; <= 0 or NaN culls all six faces (nothing drawn).
    DrawStats drawColour(Pipeline& pipeline, const Targets& targets, const PipelineState& state,
                         const glm::mat4& viewProjection, float tessFactor, TessStats* tessStats = nullptr) const;
    DrawStats drawNormals(Pipeline& pipeline, const Targets& targets, const PipelineState& state,
                          const glm::mat4& viewProjection, float tessFactor, TessStats* tessStats = nullptr) const;
};

// The state the sphere passes are drawn with: our meshes' counter-clockwise fronts,
// back faces culled, depth LESS with writes, opaque.
PipelineState magicSphereState(ShadePath path = ShadePath::Simd);

enum class SphereView { Colour, Normals };

struct MagicSphereScene {
    Camera camera;  // SCENES.md's camera
    MagicSphere sphere;
    // Nothing of the frame reads render()'s depth, so by default it stays in the
    // tiles (Targets::storeDepth); Keep writes it to the depth target, for a caller
    // that checks it (the tests do).
    DepthStore storeDepth = DepthStore::Discard;

    // SCENES.md B5's sphere (the default) and B2's (centre 0, radius 1).
    static MagicSphereScene b5() { return {}; }
    static MagicSphereScene b2();

    // Clears colour to (0, 0, 0, 1) (alpha = depth of the far plane: "no sphere
    // here") and depth to 1, then draws one view; the targets' size sets the aspect.
    // `depth` holds the depth afterwards only when storeDepth is Keep.
    DrawStats render(Pipeline& pipeline, ColorTarget& color, DepthTarget& depth, float tessFactor, SphereView view,
                     ShadePath path = ShadePath::Simd, TessStats* tessStats = nullptr) const;
    glm::mat4 viewProjection(const ColorTarget& color) const;
};

// What `tileshade render --scene sphere --tess F` calls: B5's sphere, one view.
DrawStats renderSphereScene(Pipeline& pipeline, ColorTarget& color, DepthTarget& depth, float tessFactor,
                            SphereView view, ShadePath path = ShadePath::Simd);

}  // namespace ts
