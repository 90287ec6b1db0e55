// Tests for shadow maps with light transmission ("[shadow]"): a square occluder's
// shadow against its analytic projection (within the map's texel footprint), the tint
// multiplying the lit colour bit-exactly while the map keeps the depth behind it (and a
// dense tint partly behind an occluder drawn alike on the SIMD and scalar paths), no
// acne on an unoccluded plane at grazing angles with the scene's bias, and the main
// scene's passes bit-identical between the scalar and SIMD paths and thread counts;
// the cheaper lookup (depth view + tint rectangle, ShadowBinding) giving the colour
// map's bits, and the maps keeping the promise it relies on.
#include <catch2/catch.hpp>

#include <cmath>
#include <cstring>
#include <memory>
#include <numbers>
#include <vector>

#include <glm/glm.hpp>
#include <glm/gtc/matrix_transform.hpp>

#include "raster/pipeline.hpp"
#include "scene/main_scene.hpp"
#include "scene/shapes.hpp"
#include "stages/depth_shader.hpp"
#include "stages/lights.hpp"
#include "stages/shadow_shader.hpp"
#include "tests/test_support.hpp"

using namespace ts;

namespace {

constexpr double kPi = std::numbers::pi;

// One point light with its shadow map, as MainScene builds them, for hand-made scenes.
struct ShadowRig {
    Light light;
    ShadowMap map;

    ShadowRig(const glm::vec3& position, int size = 2048) {
        light.position = position;
        light.direction = -position;  // aimed at the origin
        light.castsShadow = true;
        map.colour.resize(size, size);
        map.depth.resize(size, size);
        map.viewProjection = lightViewProjection(light);
        clear();
    }
    void clear() {
        map.colour.clear({1.0f, 1.0f, 1.0f, 1.0f});
        map.depth.clear(1.0f);
        map.tinted = {};
    }
    void drawOpaque(Pipeline& p, const Mesh& m, ShadePath path = ShadePath::Simd) {
        DepthShaderVS vs;
        vs.worldViewProjection = map.viewProjection;
        p.draw(Targets{&map.colour, &map.depth}, depthPassState(path), m.vertices, m.indices, vs, DepthShaderPS{});
    }
    void drawTransparent(Pipeline& p, const Mesh& m, const glm::vec3& tint, ShadePath path = ShadePath::Simd) {
        DepthShaderVS vs;
        vs.worldViewProjection = map.viewProjection;
        const DrawStats st = p.draw(Targets{&map.colour, &map.depth}, transmissionState(path), m.vertices,
                                    m.indices, vs, TransmissionPS{tint});
        map.tinted = map.tinted.united(st.written);
    }
};

// The top-down orthographic view of the receivers: pixel (i, j) of an n x n image sees
// world x = ((i + 0.5) / n * 2 - 1) * half, z = ((j + 0.5) / n * 2 - 1) * half.
constexpr int kView = 256;
constexpr float kHalf = 2.0f;
glm::dvec2 pixelWorldXZ(int i, int j) {
    return {((i + 0.5) / kView * 2.0 - 1.0) * kHalf, ((j + 0.5) / kView * 2.0 - 1.0) * kHalf};
}

// The receiver lit by the rig's light alone: ambient 0, white albedo and light, so a
// pixel is 0 where shadowed and N.L * tint where lit.
// With `colourOnly`, the shader reads the colour map alone (the lookup before depth views).
ColorTarget renderReceiver(Pipeline& p, const Mesh& receiver, const ShadowRig& rig, ShadePath path = ShadePath::Simd,
                           bool colourOnly = false) {
    ColorTarget color(kView, kView);
    DepthTarget depth(kView, kView);
    color.clear({-1.0f, -1.0f, -1.0f, -1.0f});
    ShadowShaderVS vs;
    vs.viewProjection = glm::orthoRH_ZO(-kHalf, kHalf, -kHalf, kHalf, 0.1f, 10.0f) *
                        glm::lookAtRH(glm::vec3(0.0f, 5.0f, 0.0f), glm::vec3(0.0f), glm::vec3(0.0f, 0.0f, -1.0f));
    ShadowShaderPS ps;
    ps.lights.add(rig.light);
    ps.shadows[0] = colourOnly ? ShadowBinding{rig.map.view(), rig.map.viewProjection, {}, {}} : rig.map.binding();
    ps.eye = {0.0f, 5.0f, 0.0f};
    PipelineState state;
    state.path = path;
    state.raster.frontCounterClockwise = true;
    p.draw(Targets{&color, &depth}, state, receiver.vertices, receiver.indices, vs, ps);
    return color;
}

// Signed distance from q to a convex polygon's boundary in the xz plane (positive
// inside), corners in order.
double signedDistance(const std::vector<glm::dvec2>& poly, const glm::dvec2& q) {
    double inside = INFINITY;
    double area2 = 0.0;
    for (size_t k = 0; k < poly.size(); ++k) {
        const glm::dvec2 a = poly[k], b = poly[(k + 1) % poly.size()];
        area2 += a.x * b.y - b.x * a.y;
    }
    for (size_t k = 0; k < poly.size(); ++k) {
        const glm::dvec2 a = poly[k], b = poly[(k + 1) % poly.size()];
        const glm::dvec2 e = b - a;
        const double cross = e.x * (q.y - a.y) - e.y * (q.x - a.x);
        inside = std::min(inside, (area2 > 0 ? cross : -cross) / glm::length(e));
    }
    return inside;
}

// Corners of a horizontal square occluder projected from a point light onto y = 0,
// in double: P = L + t (c - L) with t = L.y / (L.y - c.y).
std::vector<glm::dvec2> projectSquare(const glm::dvec3& light, double half, double height) {
    std::vector<glm::dvec2> out;
    const double xs[4] = {-half, -half, half, half}, zs[4] = {-half, half, half, -half};
    for (int k = 0; k < 4; ++k) {
        const glm::dvec3 c(xs[k], height, zs[k]);
        const double t = light.y / (light.y - c.y);
        const glm::dvec3 p = light + (c - light) * t;
        out.push_back({p.x, p.z});
    }
    return out;
}

// The side of one shadow-map texel, seen on the receiver at q: the texel subtends
// 2 tan(30 deg) / size radians (at most, at the map's centre), at distance r, stretched
// by 1 / cos(incidence) on the plane. An over-estimate everywhere else in the map.
double texelFootprint(const glm::dvec3& light, const glm::dvec2& q, int size) {
    const glm::dvec3 p(q.x, 0.0, q.y);
    const double r = glm::length(light - p);
    const double cosIncidence = light.y / r;
    return 2.0 * std::tan(kPi / 6.0) / size * r / cosIncidence;
}

}  // namespace

TEST_CASE("a square occluder's shadow matches its analytic projection within the texel footprint", "[shadow]") {
    const glm::vec3 lightPos = GENERATE(glm::vec3(0.7f, 4.0f, 0.4f), glm::vec3(-1.5f, 3.0f, 2.0f));
    const int mapSize = GENERATE(2048, 512);
    Pipeline pipeline;
    ShadowRig rig(lightPos, mapSize);
    const Mesh receiver = makePlane(2.0f, 0.0f);
    const Mesh occluder = makePlane(0.5f, 1.0f);  // x, z in [-0.5, 0.5] at y = 1
    rig.drawOpaque(pipeline, receiver);
    rig.drawOpaque(pipeline, occluder);
    const ColorTarget img = renderReceiver(pipeline, receiver, rig);

    const std::vector<glm::dvec2> shadow = projectSquare(glm::dvec3(lightPos), 0.5, 1.0);
    int inside = 0, outside = 0, band = 0, wrongInside = 0, wrongOutside = 0;
    for (int j = 0; j < kView; ++j)
        for (int i = 0; i < kView; ++i) {
            const glm::dvec2 q = pixelWorldXZ(i, j);
            const double d = signedDistance(shadow, q);
            // A texel is covered when its centre is inside the occluder's image, and the
            // lookup reads the texel containing q: the two differ by at most one texel
            // diagonal, sqrt(2) sides. The bias does not move a floating occluder's edge.
            const double margin = std::sqrt(2.0) * texelFootprint(glm::dvec3(lightPos), q, mapSize);
            const float v = img.at(i, j).r;
            if (d > margin) {
                ++inside;
                wrongInside += v != 0.0f;
            } else if (d < -margin) {
                ++outside;
                wrongOutside += !(v > 0.0f);
            } else {
                ++band;
            }
        }
    INFO("light (" << lightPos.x << ", " << lightPos.y << ", " << lightPos.z << "), map " << mapSize << ": " << inside
                   << " inside, " << outside << " outside, " << band << " within the margin");
    CHECK(wrongInside == 0);
    CHECK(wrongOutside == 0);
    CHECK(inside > 3000);  // the shadow is ~0.44 of the 4x4 view's area... at least
    CHECK(outside > 30000);
    CHECK(band < (mapSize == 2048 ? 600 : 1800));  // the margin is a thin ring, not a loophole
}

// The light and the transparent caster's tint of the transmission tests.
const glm::vec3 kTransmissionLight(0.3f, 4.0f, 0.2f);
const glm::vec3 kTransmissionTint(0.25f, 0.6f, 0.9f);

TEST_CASE("light transmission: the tint multiplies exactly and the depth behind is kept", "[shadow]") {
    Pipeline pipeline;
    const glm::vec3 lightPos = kTransmissionLight, tint = kTransmissionTint;
    const Mesh receiver = makePlane(2.0f, 0.0f);
    const Mesh quad = makePlane(0.4f, 1.5f);

    ShadowRig plain(lightPos);
    plain.drawOpaque(pipeline, receiver);
    const ColorTarget untinted = renderReceiver(pipeline, receiver, plain);

    ShadowRig tinted(lightPos);
    tinted.drawOpaque(pipeline, receiver);
    tinted.drawTransparent(pipeline, quad, tint);
    const ColorTarget withTint = renderReceiver(pipeline, receiver, tinted);

    SECTION("the map: alpha (depth) untouched everywhere, rgb = tint under the quad, white elsewhere") {
        size_t tintTexels = 0;
        bool alphaKept = true, rgbOk = true;
        for (int y = 0; y < plain.map.colour.height(); ++y)
            for (int x = 0; x < plain.map.colour.width(); ++x) {
                const Rgba a = plain.map.colour.at(x, y), b = tinted.map.colour.at(x, y);
                alphaKept = alphaKept && std::memcmp(&a.a, &b.a, sizeof(float)) == 0;
                const bool isTint = b.r == tint.x && b.g == tint.y && b.b == tint.z;
                const bool isWhite = b.r == 1.0f && b.g == 1.0f && b.b == 1.0f;
                tintTexels += isTint;
                rgbOk = rgbOk && (isTint || isWhite);
            }
        CHECK(alphaKept);
        CHECK(rgbOk);
        CHECK(tintTexels > 10000);
        CHECK(test::sameBits(plain.map.depth, tinted.map.depth));  // no depth write either
    }
    SECTION("the scene: tinted pixel == untinted pixel * tint, bit for bit; others unchanged") {
        const std::vector<glm::dvec2> region = projectSquare(glm::dvec3(lightPos), 0.4, 1.5);
        size_t tintedPixels = 0;
        bool exact = true, insideTinted = true;
        for (int j = 0; j < kView; ++j)
            for (int i = 0; i < kView; ++i) {
                const Rgba u = untinted.at(i, j), t = withTint.at(i, j);
                const bool same = std::memcmp(&u, &t, sizeof(Rgba)) == 0;
                const bool product = t.r == u.r * tint.x && t.g == u.g * tint.y && t.b == u.b * tint.z && t.a == u.a;
                exact = exact && (same || product);
                tintedPixels += !same;
                const glm::dvec2 q = pixelWorldXZ(i, j);
                if (signedDistance(region, q) > std::sqrt(2.0) * texelFootprint(glm::dvec3(lightPos), q, 2048))
                    insideTinted = insideTinted && product && !same;
            }
        CHECK(exact);
        CHECK(insideTinted);
        CHECK(tintedPixels > 1000);
    }
    SECTION("a tint behind the receiver (farther from the light) is not written") {
        ShadowRig behind(lightPos);
        behind.drawOpaque(pipeline, receiver);
        behind.drawTransparent(pipeline, makePlane(0.4f, -0.5f), tint);
        CHECK(test::sameBits(plain.map.colour, behind.map.colour));
    }
}

// A dense transparent caster (triangles of 10 to 20 texels, the small-triangle walks)
// partly hidden behind an opaque one: the tint may be written only where the opaque
// depth lets it through, so here the depth test decides texels, which the sphere
// over the floor alone never makes it do (every tint fragment is in front).
TEST_CASE("light transmission: a dense caster's tint behind an occluder, SIMD and scalar bit-identical", "[shadow]") {
    Pipeline pipeline;
    const glm::vec3 lightPos = kTransmissionLight, tint = kTransmissionTint;
    const Mesh receiver = makePlane(2.0f, 0.0f);
    const Mesh occluder = makePlane(0.3f, 2.0f);
    const Mesh caster = makeUvSphere(glm::vec3(0.1f, 1.0f, 0.0f), 0.5f, 96, 48);
    auto tintedTexels = [&](const ShadowRig& rig) {
        size_t n = 0;
        for (int y = 0; y < rig.map.colour.height(); ++y)
            for (int x = 0; x < rig.map.colour.width(); ++x) {
                const Rgba c = rig.map.colour.at(x, y);
                n += c.r == tint.x && c.g == tint.y && c.b == tint.z;
            }
        return n;
    };
    auto render = [&](ShadePath path, bool occluded) {
        auto rig = std::make_unique<ShadowRig>(lightPos);
        rig->drawOpaque(pipeline, receiver, path);
        if (occluded) rig->drawOpaque(pipeline, occluder, path);
        rig->drawTransparent(pipeline, caster, tint, path);
        return rig;
    };
    const auto simd = render(ShadePath::Simd, true), scalar = render(ShadePath::Scalar, true);
    CHECK(test::sameBits(simd->map.colour, scalar->map.colour));
    CHECK(test::sameBits(simd->map.depth, scalar->map.depth));
    const size_t tinted = tintedTexels(*simd), unoccluded = tintedTexels(*render(ShadePath::Simd, false));
    CHECK(tinted > 50000);
    CHECK(unoccluded > tinted + 20000);  // the occluder hides a good part of the tint
}

TEST_CASE("no shadow acne on an unoccluded plane at grazing angles with bias 0.002", "[shadow]") {
    // Light 6 units from the origin at the given elevation above the plane; the bias
    // derivation in stages/shadow_shader.hpp puts acne below ~0.7 degrees.
    const double elevation = GENERATE(45.0, 20.0, 10.0, 5.0, 2.0);
    const double azimuth = 30.0 * kPi / 180.0, e = elevation * kPi / 180.0;
    const glm::vec3 lightPos(float(6.0 * std::cos(e) * std::cos(azimuth)), float(6.0 * std::sin(e)),
                             float(6.0 * std::cos(e) * std::sin(azimuth)));
    Pipeline pipeline;
    ShadowRig rig(lightPos);
    const Mesh receiver = makePlane(2.0f, 0.0f);
    rig.drawOpaque(pipeline, receiver);
    const ColorTarget img = renderReceiver(pipeline, receiver, rig);
    int shadowed = 0, inFrustum = 0;
    const glm::dmat4 m(rig.map.viewProjection);
    for (int j = 0; j < kView; ++j)
        for (int i = 0; i < kView; ++i) {
            shadowed += !(img.at(i, j).r > 0.0f);
            const glm::dvec2 q = pixelWorldXZ(i, j);
            const glm::dvec4 c = m * glm::dvec4(q.x, 0.0, q.y, 1.0);
            inFrustum += c.w > 0 && std::fabs(c.x) <= c.w && std::fabs(c.y) <= c.w && c.z >= 0 && c.z <= c.w;
        }
    INFO("elevation " << elevation << " deg: " << shadowed << " shadowed pixels, " << inFrustum << " in the map");
    CHECK(shadowed == 0);
    CHECK(inFrustum > kView * kView / 2);  // the map really covers the plane: the test bites
}

TEST_CASE("depth shader: rgb = 1, alpha = the depth the depth target stores", "[shadow]") {
    Pipeline pipeline;
    ShadowRig rig({3.0f, 4.0f, 2.0f}, 256);
    MainSceneOptions options;
    options.shadowMapSize = 64;
    const MainScene scene(options);
    rig.drawOpaque(pipeline, scene.floor);
    rig.drawOpaque(pipeline, scene.model);
    size_t covered = 0;
    bool ok = true;
    for (int y = 0; y < 256; ++y)
        for (int x = 0; x < 256; ++x) {
            const Rgba c = rig.map.colour.at(x, y);
            const float z = rig.map.depth.at(x, y);
            ok = ok && c.r == 1.0f && c.g == 1.0f && c.b == 1.0f && std::memcmp(&c.a, &z, sizeof(float)) == 0;
            covered += z < 1.0f;
        }
    CHECK(ok);
    CHECK(covered > 10000);
}

TEST_CASE("main scene: scalar and SIMD, 1 and 2 threads, bit-identical in every pass", "[shadow][main]") {
    MainScene scene;
    Pipeline pipeline;
    ColorTarget simd(320, 180), scalar(320, 180);
    DepthTarget ds(320, 180), dsc(320, 180);
    test::withThreads(2, [&] {
        scene.render(pipeline, simd, ds, ShadePath::Simd);
        scene.resolveShadowAlpha();
    });
    const std::vector<ShadowMap> simdMaps = scene.shadowMaps;
    test::withThreads(1, [&] {
        scene.render(pipeline, scalar, dsc, ShadePath::Scalar);
        scene.resolveShadowAlpha();
    });
    REQUIRE(scene.shadowMaps.size() == 2);
    for (size_t i = 0; i < 2; ++i) {
        INFO("shadow map " << i << ": " << test::firstDifference(simdMaps[i].colour, scene.shadowMaps[i].colour));
        CHECK(test::sameBits(simdMaps[i].colour, scene.shadowMaps[i].colour));
        CHECK(test::sameBits(simdMaps[i].depth, scene.shadowMaps[i].depth));
    }
    INFO("scene: " << test::firstDifference(simd, scalar));
    CHECK(test::sameBits(simd, scalar));
    CHECK(test::sameBits(ds, dsc));

    // The shadows are really there: without maps bound, some floor pixels get brighter
    // and none gets darker; alpha is the view depth either way.
    MainScene unshadowed;
    ColorTarget open(320, 180);
    DepthTarget dopen(320, 180);
    unshadowed.renderLitScene(pipeline, open, dopen);
    size_t brighter = 0;
    bool neverDarker = true, alphaIsDepth = true;
    for (int y = 0; y < 180; ++y)
        for (int x = 0; x < 320; ++x) {
            const Rgba a = simd.at(x, y), b = open.at(x, y);
            brighter += b.r > a.r;
            neverDarker = neverDarker && b.r >= a.r && b.g >= a.g && b.b >= a.b;
            alphaIsDepth = alphaIsDepth && a.a == ds.at(x, y);
        }
    CHECK(brighter > 500);
    CHECK(neverDarker);
    CHECK(alphaIsDepth);
}

namespace {

struct LitPass {
    ColorTarget color{320, 180};
    DepthTarget depth{320, 180};
    DrawStats stats;
};

// Shadow maps, then the lit pass on `path` (the scalar path keeps the seed's order).
LitPass renderLit(MainScene& scene, ShadePath path) {
    LitPass r;
    Pipeline pipeline;
    test::withThreads(2, [&] {
        scene.renderShadowMaps(pipeline, path);
        r.stats = scene.renderLitScene(pipeline, r.color, r.depth, path);
    });
    return r;
}

}  // namespace

// The lit pass draws the model before the floor when no floor fragment can reach the
// clear depth (MainScene::renderLitScene): the floor is then tested less-or-equal, so
// that it still wins a tie, as it did drawn first against the model's less-than.
TEST_CASE("lit pass: the model drawn before the floor keeps the seed's picture, ties included", "[shadow][main]") {
    SECTION("the bunny's floor pixels are no longer shaded, and the picture is the seed's") {
        MainScene scene;
        const LitPass simd = renderLit(scene, ShadePath::Simd), scalar = renderLit(scene, ShadePath::Scalar);
        INFO(test::firstDifference(simd.color, scalar.color));
        CHECK(test::sameBits(simd.color, scalar.color));
        CHECK(test::sameBits(simd.depth, scalar.depth));
        CHECK(simd.stats.pixelsShaded < scalar.stats.pixelsShaded);
    }
    SECTION("a model of the floor's own triangles ties at every pixel it covers, and the floor wins") {
        MainScene scene;
        scene.model = scene.floor;  // through the same matrices: the same depth bits
        scene.modelWorld = glm::mat4(1.0f);
        MainScene floorOnly;
        floorOnly.model = Mesh{};
        const LitPass simd = renderLit(scene, ShadePath::Simd), scalar = renderLit(scene, ShadePath::Scalar);
        const LitPass alone = renderLit(floorOnly, ShadePath::Scalar);
        INFO(test::firstDifference(simd.color, scalar.color));
        CHECK(test::sameBits(simd.color, scalar.color));
        CHECK(test::sameBits(simd.color, alone.color));  // the model never shows
        CHECK(test::sameBits(simd.depth, alone.depth));
    }
    SECTION("a far plane the floor reaches keeps the seed's order") {
        MainScene scene;
        scene.camera.farZ = 5.0f;
        const LitPass simd = renderLit(scene, ShadePath::Simd), scalar = renderLit(scene, ShadePath::Scalar);
        CHECK(test::sameBits(simd.color, scalar.color));
        CHECK(simd.stats.pixelsShaded == scalar.stats.pixelsShaded);
    }
}

TEST_CASE("shadow maps: the depth-only pass and its colour from depth equal the depth shader's colour writes",
          "[shadow][depthonly]") {
    MainSceneOptions options;
    options.shadowMapSize = 512;
    static MainScene scene(options);
    const ShadePath path = GENERATE(ShadePath::Simd, ShadePath::Scalar);
    Pipeline pipeline;
    scene.prepareShadowMaps();
    for (int light = 0; light < int(scene.shadowMaps.size()); ++light) {
        CAPTURE(light, int(path));
        ShadowMap& m = scene.shadowMaps[size_t(light)];
        if (m.colour.width() == 0) continue;
        // The way every pass drew it before: colour and depth through DepthShaderPS.
        ColorTarget colour(m.colour.width(), m.colour.height());
        DepthTarget depth(m.depth.width(), m.depth.height());
        colour.clear({1.0f, 1.0f, 1.0f, 1.0f});
        depth.clear(1.0f);
        DepthShaderVS vs;
        vs.worldViewProjection = m.viewProjection;
        const Targets both{&colour, &depth};
        pipeline.draw(both, depthPassState(path), scene.floor.vertices, scene.floor.indices, vs, DepthShaderPS{});
        vs.worldViewProjection = m.viewProjection * scene.modelWorld;
        pipeline.draw(both, depthPassState(path), scene.model.vertices, scene.model.indices, vs, DepthShaderPS{});

        // Stale alpha must not show through (rgb is white between passes: ShadowMap).
        for (int y = 0; y < m.colour.height(); ++y)
            for (int x = 0; x < m.colour.width(); ++x) m.colour.at(x, y).a = 7.0f;
        scene.renderShadowMap(pipeline, light, path);
        CHECK_FALSE(m.alphaHoldsDepth);
        m.resolveAlpha();
        INFO(test::firstDifference(colour, m.colour));
        CHECK(test::sameBits(colour, m.colour));
        CHECK(test::sameBits(depth, m.depth));
        // Something was drawn, and the map is not all clear.
        size_t written = 0;
        for (float d : depth.values()) written += d < 1.0f;
        CHECK(written > 1000);
    }
}

TEST_CASE("the lookup through the depth view and tint rectangle gives the colour map's image", "[shadow][depthview]") {
    Pipeline pipeline;
    const glm::vec3 lightPos(0.3f, 4.0f, 0.2f);
    const Mesh receiver = makePlane(2.0f, 0.0f);
    ShadowRig rig(lightPos);
    rig.drawOpaque(pipeline, receiver);
    rig.drawOpaque(pipeline, makePlane(0.3f, 0.8f));
    const bool tinted = GENERATE(false, true);
    if (tinted) rig.drawTransparent(pipeline, makePlane(0.4f, 1.5f), {0.25f, 0.6f, 0.9f});
    CHECK(rig.map.tinted.empty() == !tinted);
    for (ShadePath path : {ShadePath::Simd, ShadePath::Scalar}) {
        CAPTURE(tinted, int(path));
        const ColorTarget reference = renderReceiver(pipeline, receiver, rig, path, true);
        const ColorTarget fast = renderReceiver(pipeline, receiver, rig, path);
        INFO(test::firstDifference(reference, fast));
        CHECK(test::sameBits(reference, fast));
    }
}

namespace {

// ShadowMap's promise, texel by texel: rgb is white outside `tinted`; alpha has the
// depth's bits once resolved (resolveAlpha, called here). Returns how many texels
// inside `tinted` are not white.
size_t checkShadowMapPromise(ShadowMap& m) {
    m.resolveAlpha();
    size_t tintedTexels = 0;
    bool alphaIsDepth = true, whiteOutside = true;
    for (int y = 0; y < m.colour.height(); ++y)
        for (int x = 0; x < m.colour.width(); ++x) {
            const Rgba c = m.colour.at(x, y);
            const float d = m.depth.at(x, y);
            alphaIsDepth = alphaIsDepth && std::memcmp(&c.a, &d, sizeof(float)) == 0;
            const bool white = c.r == 1.0f && c.g == 1.0f && c.b == 1.0f;
            if (m.tinted.contains(x, y)) tintedTexels += !white;
            else whiteOutside = whiteOutside && white;
        }
    CHECK(alphaIsDepth);
    CHECK(whiteOutside);
    return tintedTexels;
}

}  // namespace

TEST_CASE("shadow maps keep the promise the depth-view lookup relies on", "[shadow][depthview]") {
    MainSceneOptions options;
    options.shadowMapSize = 512;
    MainScene scene(options);
    Pipeline pipeline;
    SECTION("freshly sized, before any pass") {
        scene.prepareShadowMaps();
        for (ShadowMap& m : scene.shadowMaps) CHECK(checkShadowMapPromise(m) == 0);
    }
    SECTION("after the depth-only pass and after the traced pass that draws colour") {
        const bool traced = GENERATE(false, true);
        PixelTrace trace;
        trace.x = 100;
        trace.y = 100;
        if (traced) pipeline.setTrace(&trace);
        scene.renderShadowMaps(pipeline);
        for (ShadowMap& m : scene.shadowMaps) {
            CHECK(m.tinted.empty());
            CHECK(m.alphaHoldsDepth == traced);  // the traced pass draws the colour, alpha included
            CHECK(checkShadowMapPromise(m) == 0);
        }
    }
    SECTION("with a transparent caster drawn over it, its DrawStats bound widening the rectangle") {
        scene.renderShadowMaps(pipeline);
        for (ShadowMap& m : scene.shadowMaps) {
            DepthShaderVS vs;
            vs.worldViewProjection = m.viewProjection;
            const Mesh pane = makePlane(0.6f, 1.2f);
            const DrawStats st = pipeline.draw(Targets{&m.colour, &m.depth}, transmissionState(), pane.vertices,
                                               pane.indices, vs, TransmissionPS{{0.5f, 0.75f, 0.25f}});
            m.tinted = m.tinted.united(st.written);
            CHECK(checkShadowMapPromise(m) > 100);
        }
        // The next pass makes the tinted texels white again and empties the rectangle,
        // whether its alpha was resolved in between or not.
        if (GENERATE(false, true)) scene.resolveShadowAlpha();
        scene.renderShadowMaps(pipeline);
        for (ShadowMap& m : scene.shadowMaps) {
            CHECK(m.tinted.empty());
            CHECK(checkShadowMapPromise(m) == 0);
        }
    }
}
