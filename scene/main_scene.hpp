// The main scene (SCENES.md B4): the normal-mapped floor and the tinted model lit by
// two shadow-casting lights. Exposes its passes one by one for the frame graph:
// renderShadowMaps (per light: floor + model, depth shader, into that light's RGBA32F
// map + D32F) then renderLitScene (floor with the normal shadow shader, model with the
// shadow shader; rgb lit, a = view depth; the model first where that leaves the same
// picture). Transparent casters (the magic sphere) are drawn into shadowMaps[i]
// between the two with transmissionState() and the map's matrix.
#pragma once

#include <array>
#include <filesystem>
#include <vector>

#include <glm/glm.hpp>

#include "raster/pipeline.hpp"
#include "raster/target.hpp"
#include "raster/texture.hpp"
#include "scene/camera.hpp"
#include "scene/mesh.hpp"
#include "scene/pass_lanes.hpp"
#include "stages/lights.hpp"
#include "stages/shadow_shader.hpp"

namespace ts {

// What a user may replace. Empty paths keep the defaults: assets/bunny.obj and the
// procedural textures of scene/floor_textures.hpp. A bad file throws InputError naming it.
struct MainSceneOptions {
    std::filesystem::path model;
    std::filesystem::path floorDiffuse;
    std::filesystem::path floorNormal;  // tangent-space, scene/floor_textures.hpp's convention
    int shadowMapSize = 2048;           // SCENES.md B4; 1..kMaxTargetSize
};

// One light's shadow map: colour rgb = tint (white = untinted), a = light-space depth.
// Kept true between passes, so that binding() may hand the shader the cheaper lookup
// (ShadowBinding): colour.rgb is (1, 1, 1) outside `tinted`, and colour.a has the bits
// of depth at every texel when `alphaHoldsDepth`. renderShadowMap leaves `tinted`
// empty; a pass that draws a transparent caster into the map widens it by the draw's
// DrawStats::written (scene/frame.cpp). The depth-only pass leaves the alpha stale:
// writing 64 MiB a map every frame cost 5% of the frame, and only the PCF filters, the
// buffer dumps and tests read it. resolveAlpha() writes it from the depth.
struct ShadowMap {
    ColorTarget colour;
    DepthTarget depth;
    glm::mat4 viewProjection{1.0f};
    ScreenRect tinted;
    bool alphaHoldsDepth = false;
    Texture2D view() const { return Texture2D::viewOf(colour); }
    ShadowBinding binding() const {
        return {view(), viewProjection, Texture2D::viewOfMemory(depth), tinted, &depth.planes()};
    }
    void resolveAlpha();
};

class MainScene {
public:
    explicit MainScene(const MainSceneOptions& options = {});

    Mesh floor;
    Mesh model;
    glm::mat4 modelWorld{1.0f};           // the user model's fit; identity for the bunny
    glm::vec3 modelColour{0.85f, 0.72f, 0.55f};  // the model's tint
    Texture2D floorDiffuse, floorNormal;
    Sampler floorSampler = Sampler::make(Filter::Bilinear, AddressMode::Wrap);
    Camera camera;
    LightSet lights;
    ShadowProjection shadowProjection;
    float shadowBias = kShadowBias;
    int shadowMapSize = 2048;
    // Speed-for-accuracy knobs of the lit pass (defaults: the seed's exact shading).
    ShadowFilter shadowFilter = ShadowFilter::Point;
    Arithmetic arithmetic = Arithmetic::Exact;
    // Index = light index; a light that casts no shadow keeps empty targets here.
    std::vector<ShadowMap> shadowMaps;

    // Sizes the maps and sets their matrices from the lights (cheap when unchanged).
    // The render functions call it; call it yourself after editing lights by hand.
    void prepareShadowMaps();

    // Shadow pass for one light: clear to (1, 1, 1, 1) / depth 1, then floor and model
    // with the depth shader. A light that casts no shadow draws nothing. Drawn as
    // depth only, the colour's rgb kept white and its alpha left to resolveAlpha: the
    // same bits (see depthShaderAlphaFromDepth); without pixel shading,
    // DrawStats::pixelsShaded is 0 unless a pixel trace is bound (then the colour is
    // drawn as well, alpha included).
    DrawStats renderShadowMap(Pipeline& pipeline, int light, ShadePath path = ShadePath::Simd);
    // Every light's, at once (the second and later through pipelines of the scene's
    // own, with `pipeline`'s knobs); one after another as PassLanes::inOrder says.
    DrawStats renderShadowMaps(Pipeline& pipeline, ShadePath path = ShadePath::Simd);

    // Scene pass from the camera into the given targets (cleared here: colour to
    // (0, 0, 0, 1), depth to 1); the targets' size sets the aspect. Reads shadowMaps
    // (their alpha too, resolved first, when shadowFilter is a PCF mode).
    DrawStats renderLitScene(Pipeline& pipeline, ColorTarget& color, DepthTarget& depth,
                             ShadePath path = ShadePath::Simd);

    // All passes of B4: renderShadowMaps, then renderLitScene.
    DrawStats render(Pipeline& pipeline, ColorTarget& color, DepthTarget& depth, ShadePath path = ShadePath::Simd);

    // Every shadow map's alpha written from its depth (ShadowMap::resolveAlpha).
    void resolveShadowAlpha();

    // The shadow maps as the shadow shaders bind them (empty for non-casters).
    std::array<ShadowBinding, LightSet::kMaxLights> shadowBindings() const;

private:
    bool modelFirstKeepsThePicture(const PipelineState& state, bool traced) const;

    PassLanes shadowLanes_;
};

// Uniform scale and translation that fit bounds into [-1, 1]^3, centred on the origin
// (the bunny's place): the longest side becomes 2. Identity for a degenerate box.
glm::mat4 fitToUnitBox(const glm::vec3& boundsMin, const glm::vec3& boundsMax);

}  // namespace ts
