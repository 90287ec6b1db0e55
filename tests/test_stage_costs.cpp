// "Model only what a scene requires": a pass pays for the stages and varyings it uses
// and for nothing else. Two checks, both independent of how the counters are kept:
//   - every interpolated varying of every (record, pixel shader) pair the frame draws
//     with is read by that pixel shader: poisoning it with NaN changes the output
//     (IEEE: NaN reaches every result it flows into), so no pass interpolates a float
//     nobody reads;
//   - the frame's per-pass counters (DrawStats, `tileshade info --passes`) show the
//     hull, domain and geometry stages only in the passes that have them, and the
//     varyings per pixel each pass's shaders declare.
#include <catch2/catch.hpp>

#include <cstring>
#include <limits>
#include <map>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "app/cli.hpp"
#include "raster/varyings.hpp"
#include "scene/frame.hpp"
#include "scene/lighting.hpp"
#include "stages/light_shader.hpp"
#include "stages/normal_shadow_shader.hpp"
#include "stages/shadow_shader.hpp"
#include "stages/show_normal_shader.hpp"
#include "stages/tess_colour_shader.hpp"
#include "stages/tess_normal_shader.hpp"
#include "stages/texture_shader.hpp"

using namespace ts;

namespace {

// Indices (0-based, after svPosition) of the interpolated floats of Record that ps
// never reads over `trials` random inputs: a float is read when setting it to NaN
// changes some output bit.
template <class Record, class PS> std::vector<int> unreadVaryings(const PS& ps, int trials = 64) {
    using Traits = VaryingTraits<Record>;
    constexpr int K = Traits::kFloats;
    std::mt19937 rng(11);
    std::uniform_real_distribution<float> unit(-1.0f, 1.0f), depth(0.05f, 0.95f), pixel(0.0f, 64.0f);
    std::vector<bool> read(size_t(K), false);
    auto shade = [&](const float* values) {
        const Vec4<float> c = ps(Traits::template fromArray<float>(values));
        return std::vector<float>{c.x, c.y, c.z, c.w};
    };
    for (int t = 0; t < trials; ++t) {
        float values[K];
        values[0] = pixel(rng);
        values[1] = pixel(rng);
        values[2] = depth(rng);
        values[3] = 1.0f;
        for (int m = 4; m < K; ++m) values[m] = unit(rng);
        const std::vector<float> clean = shade(values);
        for (int m = 4; m < K; ++m) {
            float poisoned[K];
            std::memcpy(poisoned, values, sizeof values);
            poisoned[m] = std::numeric_limits<float>::quiet_NaN();
            const std::vector<float> out = shade(poisoned);
            if (std::memcmp(out.data(), clean.data(), sizeof(float) * 4) != 0) read[size_t(m)] = true;
        }
    }
    std::vector<int> unread;
    for (int m = 4; m < K; ++m)
        if (!read[size_t(m)]) unread.push_back(m - 4);
    return unread;
}

// A texture of smooth random colours (no two texels alike), for shaders that sample.
ColorTarget noiseTexture(unsigned seed) {
    ColorTarget t(16, 16);
    std::mt19937 rng(seed);
    std::uniform_real_distribution<float> c(0.05f, 0.95f);
    for (int y = 0; y < 16; ++y)
        for (int x = 0; x < 16; ++x) t.at(x, y) = {c(rng), c(rng), c(rng), c(rng)};
    return t;
}

// The sphere's colour shader fed the full record (what the colour passes did before
// MagicSpherePositionDS): the probe must find the normal unread.
struct ColourOfFullRecord {
    template <class L> Vec4<L> operator()(const MagicSphereVaryings<L>& in) const {
        return TessColourPS{}(MagicSpherePositionVaryings<L>{in.svPosition});
    }
};

}  // namespace

TEST_CASE("every varying the frame interpolates is read by its pixel shader", "[stages][costs]") {
    const ColorTarget diffuse = noiseTexture(1), normals = noiseTexture(2), shadowMap = noiseTexture(3);
    // A shadow map holding depths around 0.5 seen through the identity: positions in
    // [-1, 1]^2 land inside it, some lit and some shadowed.
    std::array<ShadowBinding, LightSet::kMaxLights> shadows{};
    const LightSet lights = mainSceneLights();
    for (int i = 0; i < lights.count; ++i) shadows[size_t(i)].map = Texture2D::viewOf(shadowMap);

    ShadowShaderPS model;
    model.lights = lights;
    model.shadows = shadows;
    model.eye = {0.0f, 1.0f, 3.0f};
    CHECK(unreadVaryings<ShadowVaryings<float>>(model).empty());

    NormalShadowShaderPS floor;
    floor.lights = lights;
    floor.shadows = shadows;
    floor.eye = {0.0f, 1.0f, 3.0f};
    floor.diffuseMap = Texture2D::viewOf(diffuse);
    floor.normalMap = Texture2D::viewOf(normals);
    CHECK(unreadVaryings<NormalShadowVaryings<float>>(floor).empty());

    CHECK(unreadVaryings<MagicSphereVaryings<float>>(TessNormalPS{}).empty());
    CHECK(unreadVaryings<ShowNormalVaryings<float>>(ShowNormalPS{}).empty());
    TextureShaderPS texture;
    texture.texture = Texture2D::viewOf(diffuse);
    CHECK(unreadVaryings<TextureVaryings<float>>(texture).empty());
    LightShaderPS bonus;
    bonus.lightCount = 1;
    bonus.lights[0].position = {1.0f, 2.0f, 3.0f};
    bonus.lights[0].colour = {1.0f, 1.0f, 1.0f};
    CHECK(unreadVaryings<LightVaryings<float>>(bonus).empty());
    // The colour passes of the sphere read only svPosition, and are handed only that.
    CHECK(VaryingTraits<MagicSpherePositionVaryings<float>>::kInterpolated == 0);
}

TEST_CASE("the probe finds a varying a pixel shader ignores", "[stages][costs]") {
    // The sphere's full record under its colour shader: the normal (3 floats) unread.
    CHECK(unreadVaryings<MagicSphereVaryings<float>>(ColourOfFullRecord{}) == std::vector<int>{0, 1, 2});
}

TEST_CASE("each pass of the frame runs only the stages it has", "[stages][costs][frame]") {
    MainFrame frame;
    Pipeline pipeline;
    FrameSettings s;
    s.width = 160;
    s.height = 90;
    s.showNormals = true;
    s.keepFinalImage = true;  // so that the view's own pass runs too
    const std::vector<PassTiming> passes = frame.render(pipeline, s);
    std::map<std::string, DrawStats> byName;
    for (const PassTiming& p : passes) byName[p.name] = p.stats;
    REQUIRE(byName.count("normals overlay") == 1);

    const uint64_t cubeFaces = MagicSphere::cubePatches().size() / MagicSphere::kControlPointsPerPatch;
    const uint64_t modelTriangles = frame.scene.model.indices.size() / 3;
    // The passes that draw the sphere tessellate it: one hull invocation a cube face.
    for (const std::string name : {"shadow map 1", "shadow map 2", "magic sphere diffuse colours", "magic sphere normals"}) {
        INFO(name);
        CHECK(byName[name].hullPatches == cubeFaces);
        CHECK(byName[name].domainPoints > 0);
    }
    for (const auto& [name, st] : byName) {
        INFO(name);
        const bool hasSphere = name.rfind("shadow map", 0) == 0 || name.rfind("magic sphere", 0) == 0;
        if (!hasSphere) CHECK((st.hullPatches == 0 && st.domainPoints == 0));
        // Only the overlay has a geometry stage: one invocation per model triangle.
        CHECK(st.geometryInvocations == (name == "normals overlay" ? modelTriangles : 0));
        // A pass of several draws reports its widest record: the lit scene's floor (14
        // floats) and model (6).
        CHECK(st.varyingsInterpolated <= st.pixelsShaded * st.varyingsPerPixel);
        CHECK((st.varyingsInterpolated > 0) == (st.varyingsPerPixel > 0 && st.pixelsShaded > 0));
    }
    // Varyings per pixel, as each pass's records declare them: the depth passes and the
    // sphere's colour need none, the full-screen passes (the one-buffer view among them,
    // TextureLoadPS) compute uv from svPosition.
    const std::map<std::string, uint64_t> varyings = {
        {"shadow map 1", 0},   {"shadow map 2", 0}, {"scene with light and shadow", 14}, {"normals overlay", 3},
        {"magic sphere diffuse colours", 0}, {"magic sphere normals", 3}, {"blend", 0}, {"blur", 0},
        {"depth of field", 0}, {"view: final scene", 0}};
    for (const auto& [name, count] : varyings) {
        INFO(name);
        REQUIRE(byName.count(name) == 1);
        CHECK(byName[name].varyingsPerPixel == count);
    }
}

TEST_CASE("tileshade info --passes lists the counters per pass", "[stages][costs][cli]") {
    std::ostringstream out, err;
    REQUIRE(app::run({"info", "--passes", "--size", "96x54"}, out, err) == 0);
    const std::string text = out.str();
    CHECK(text.find("normals overlay") != std::string::npos);
    CHECK(text.find("varyings") != std::string::npos);
    // Each pass's wave: the two shadow maps share the first, the lit pass is in the second.
    auto waveOf = [&](const std::string& pass) {
        const size_t at = text.find(pass);
        REQUIRE(at != std::string::npos);
        return std::stoi(text.substr(at + 34, 5));
    };
    CHECK(waveOf("shadow map 1") == 0);
    CHECK(waveOf("shadow map 2") == 0);
    CHECK(waveOf("scene with light and shadow") == 1);
    CHECK(waveOf("blend") == 3);
    std::ostringstream out2, err2;
    CHECK(app::run({"info", "--passes", "--size", "0x0"}, out2, err2) == 2);
}
