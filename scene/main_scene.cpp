// The main scene's passes: shadow maps per light, then the lit scene. Each pass
// builds its shaders' uniforms from the scene's state and issues plain draws.
#include "scene/main_scene.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include <glm/gtc/matrix_transform.hpp>

#include "raster/fixed_point.hpp"
#include "scene/errors.hpp"
#include "scene/floor.hpp"
#include "scene/floor_textures.hpp"
#include "scene/image_io.hpp"
#include "scene/lighting.hpp"
#include "stages/depth_shader.hpp"
#include "stages/normal_shadow_shader.hpp"

namespace ts {

glm::mat4 fitToUnitBox(const glm::vec3& lo, const glm::vec3& hi) {
    const glm::vec3 extent = hi - lo;
    const float longest = std::max({extent.x, extent.y, extent.z});
    if (!(longest > 0.0f) || !std::isfinite(longest)) return glm::mat4(1.0f);
    const float s = 2.0f / longest;
    return glm::scale(glm::mat4(1.0f), glm::vec3(s)) * glm::translate(glm::mat4(1.0f), -(lo + hi) * 0.5f);
}

MainScene::MainScene(const MainSceneOptions& options) : floor(makeFloor()), lights(mainSceneLights()) {
    if (options.shadowMapSize < 1 || options.shadowMapSize > kMaxTargetSize)
        throw InputError("shadow map size " + std::to_string(options.shadowMapSize) + " outside 1.." +
                         std::to_string(kMaxTargetSize));
    shadowMapSize = options.shadowMapSize;
    if (options.model.empty()) {
        model = loadObj(std::filesystem::path(TILESHADE_ASSET_DIR) / "bunny.obj");
    } else {
        model = loadObj(options.model);
        modelWorld = fitToUnitBox(model.boundsMin, model.boundsMax);
    }
    // Procedural maps only when one of them is still needed (they take a few ms).
    if (options.floorDiffuse.empty() || options.floorNormal.empty()) {
        FloorTextures t = makeFloorTextures(FloorParams{});
        floorDiffuse = std::move(t.diffuse);
        floorNormal = std::move(t.normalMap);
    }
    if (!options.floorDiffuse.empty()) floorDiffuse = loadImageRgba8(options.floorDiffuse);
    if (!options.floorNormal.empty()) floorNormal = loadImageRgba8(options.floorNormal);
}

void MainScene::prepareShadowMaps() {
    checkLights(lights);
    if (!std::isfinite(shadowBias)) throw InputError("shadow bias is not finite");
    shadowMaps.resize(size_t(lights.count));
    for (int i = 0; i < lights.count; ++i) {
        ShadowMap& m = shadowMaps[size_t(i)];
        const Light& l = lights.lights[size_t(i)];
        const int size = l.castsShadow ? shadowMapSize : 0;
        if (m.colour.width() != size) {
            // Cleared as renderShadowMap clears them (nothing in the way), so the map
            // keeps ShadowMap's promise even before its first pass.
            m.colour.resize(size, size);
            m.colour.clear({1.0f, 1.0f, 1.0f, 1.0f});
            m.depth.resize(size, size);
            // The floor covers most of the map's tiles alone: kept as its plane there, the
            // lit pass computes those depths instead of reading them (raster/depth_planes.hpp).
            m.depth.keepWholeTilePlanes(true);
            m.tinted = {};
            m.alphaHoldsDepth = false;
        }
        // Written only when it changes: the frame's shadow passes, which may run at
        // once, call this after the frame already has, and then only read.
        const glm::mat4 viewProjection = lightViewProjection(l, shadowProjection);
        if (m.viewProjection != viewProjection) m.viewProjection = viewProjection;
    }
}

DrawStats MainScene::renderShadowMap(Pipeline& pipeline, int light, ShadePath path) {
    prepareShadowMaps();
    ShadowMap& m = shadowMaps[size_t(light)];
    if (m.colour.width() == 0) return {};
    // Opaque casters write colour only where they write depth, and colour = (1, 1, 1,
    // depth) (depth_shader.hpp): draw depth alone; the rgb is already white but where
    // the last pass's transparent casters tinted it, and the alpha waits for
    // resolveAlpha. With pixel history on, the colour is drawn too, so the trace sees
    // the shader's writes.
    const bool withColour = pipeline.trace() != nullptr;
    const PipelineState state = depthPassState(path);
    const Targets targets{withColour ? &m.colour : nullptr, &m.depth};
    Targets cleared = targets;  // nothing in the way: white, farthest
    cleared.clearDepth = 1.0f;
    if (withColour) cleared.clearColor = Rgba{1.0f, 1.0f, 1.0f, 1.0f};
    DepthShaderVS vs;
    vs.worldViewProjection = m.viewProjection;
    DrawStats stats = pipeline.draw(cleared, state, floor.vertices, floor.indices, vs, DepthShaderPS{});
    vs.worldViewProjection = m.viewProjection * modelWorld;
    stats += pipeline.draw(targets, state, model.vertices, model.indices, vs, DepthShaderPS{});
    // Last, when the depth-only draws have not touched the colour: the pixels restored
    // are those the transparent casters that follow usually tint again, and they are
    // then still in the cache (B5, 1 thread: the tint draw's share of the frame 9.2% -> 8.5%).
    if (!withColour) restoreUntinted(m.colour, m.tinted);
    m.tinted = {};  // either way the rgb is white everywhere
    m.alphaHoldsDepth = withColour;
    return stats;
}

void ShadowMap::resolveAlpha() {
    if (alphaHoldsDepth) return;
    depth.resolvePlanes();
    depthShaderAlphaFromDepth(depth, colour);
    alphaHoldsDepth = true;
}

void MainScene::resolveShadowAlpha() {
    for (ShadowMap& m : shadowMaps) m.resolveAlpha();
}

DrawStats MainScene::renderShadowMaps(Pipeline& pipeline, ShadePath path) {
    prepareShadowMaps();
    // The maps share no buffer: drawn at once (scene/pass_lanes.hpp).
    std::array<DrawStats, LightSet::kMaxLights> perMap{};
    shadowLanes_.run(pipeline, size_t(lights.count),
                     [&](size_t i, Pipeline& p) { perMap[i] = renderShadowMap(p, int(i), path); });
    DrawStats stats;
    for (const DrawStats& s : perMap) stats += s;
    return stats;
}

std::array<ShadowBinding, LightSet::kMaxLights> MainScene::shadowBindings() const {
    std::array<ShadowBinding, LightSet::kMaxLights> b{};
    for (size_t i = 0; i < shadowMaps.size() && i < b.size(); ++i)
        if (shadowMaps[i].colour.width() > 0) b[i] = shadowMaps[i].binding();
    return b;
}

DrawStats MainScene::renderLitScene(Pipeline& pipeline, ColorTarget& color, DepthTarget& depth, ShadePath path) {
    if (shadowFilter != ShadowFilter::Point) resolveShadowAlpha();  // PCF compares the colour map's alpha
    const glm::mat4 viewProjection = camera.projection(float(color.width()) / float(color.height())) * camera.view();
    PipelineState state;
    state.path = path;
    state.raster.frontCounterClockwise = true;
    const Targets targets{&color, &depth};
    const auto shadows = shadowBindings();

    NormalShadowShaderVS floorVS;
    floorVS.viewProjection = viewProjection;
    NormalShadowShaderPS floorPS;
    floorPS.lights = lights;
    floorPS.shadows = shadows;
    floorPS.bias = shadowBias;
    floorPS.eye = camera.eye;
    floorPS.diffuseMap = floorDiffuse;
    floorPS.normalMap = floorNormal;
    floorPS.sampler = floorSampler;
    floorPS.shadowFilter = shadowFilter;
    floorPS.arithmetic = arithmetic;
    const Targets cleared{&color, &depth, Rgba{0.0f, 0.0f, 0.0f, 1.0f}, 1.0f};

    ShadowShaderVS modelVS;
    modelVS.world = modelWorld;
    modelVS.viewProjection = viewProjection;
    modelVS.normalMatrix = glm::transpose(glm::inverse(glm::mat3(modelWorld)));
    ShadowShaderPS modelPS;
    modelPS.lights = lights;
    modelPS.shadows = shadows;
    modelPS.bias = shadowBias;
    modelPS.eye = camera.eye;
    modelPS.colour = modelColour;
    modelPS.shadowFilter = shadowFilter;
    modelPS.arithmetic = arithmetic;

    // The model first, when that leaves the seed's picture: the floor's pixels behind
    // it then fail the depth test instead of being shaded and overwritten (65,000 of
    // the default frame's; the floor shader, with its two texture samples and two
    // shadow lookups, is the frame's costliest). B4's lit pass at 1 thread, alternated
    // medians: 19.2 -> 17.0 ms.
    if (modelFirstKeepsThePicture(state, pipeline.trace() != nullptr)) {
        DrawStats stats = pipeline.draw(cleared, state, model.vertices, model.indices, modelVS, modelPS);
        PipelineState floorState = state;
        floorState.depth.func = DepthFunc::LessEqual;
        stats += pipeline.draw(targets, floorState, floor.vertices, floor.indices, floorVS, floorPS);
        return stats;
    }
    DrawStats stats = pipeline.draw(cleared, state, floor.vertices, floor.indices, floorVS, floorPS);
    stats += pipeline.draw(targets, state, model.vertices, model.indices, modelVS, modelPS);
    return stats;
}

// Drawn first against the model's less-than, the floor wins where the two are at equal
// depth; drawn second it must pass less-or-equal against the model's depth, and also
// against the clear depth 1 where the model drew nothing, which less-than would have
// rejected. So the floor may go second when none of its fragments reaches depth 1: in
// a perspective projection a fragment's depth grows with its distance from the eye,
// which over the floor is largest at a vertex, so no fragment is deeper than the
// depth at the farthest vertex's distance; 0.99 leaves far more than float rounding
// below 1. Kept in order: the scalar path (the reference the tests compare against),
// pixel history (which reads as the seed draws), and a viewport depth range other
// than [0, 1].
bool MainScene::modelFirstKeepsThePicture(const PipelineState& state, bool traced) const {
    if (state.path != ShadePath::Simd || traced) return false;
    if (state.viewport.minDepth != 0.0f || state.viewport.maxDepth != 1.0f) return false;
    const double n = camera.nearZ, f = camera.farZ;
    if (!(n > 0.0 && f > n && std::isfinite(f))) return false;
    const glm::mat4 view = camera.view();
    double farthest = 0.0;
    for (const MeshVertex& v : floor.vertices)
        farthest = std::max(farthest, -double((view * glm::vec4(v.position, 1.0f)).z));
    const double depth = f / (f - n) * (1.0 - n / std::max(farthest, n));
    return depth <= 0.99;
}

DrawStats MainScene::render(Pipeline& pipeline, ColorTarget& color, DepthTarget& depth, ShadePath path) {
    DrawStats stats = renderShadowMaps(pipeline, path);
    stats += renderLitScene(pipeline, color, depth, path);
    return stats;
}

}  // namespace ts
