// Tests for the lighting terms, normal mapping, tangent frames and the scenes' user
// inputs ("[lighting]"). Terms are checked against double-precision analytic values
// with the ULP bound written beside each; the normal-mapped floor against the analytic
// N.L for lights along +-x, +-z and -y (the seed's bug); FloatV against float bit for bit.
#include <catch2/catch.hpp>

#include <unistd.h>

#include <bit>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <string>
#include <vector>

#include <glm/glm.hpp>
#include <glm/gtc/matrix_transform.hpp>

#include "raster/lanes.hpp"
#include "raster/pipeline.hpp"
#include "scene/bonus_scene.hpp"
#include "scene/errors.hpp"
#include "scene/floor.hpp"
#include "scene/main_scene.hpp"
#include "scene/shapes.hpp"
#include "scene/tangents.hpp"
#include "stages/lights.hpp"
#include "stages/normal_shadow_shader.hpp"
#include "stages/shadow_shader.hpp"
#include "stages/texture_shader.hpp"
#include "tests/test_support.hpp"

using namespace ts;
namespace fs = std::filesystem;

namespace {

constexpr double kPi = std::numbers::pi;

// |got - exact| in units of the float spacing at `exact` (ulp(1) = 2^-23 for [1, 2)).
double ulpsFrom(float got, double exact) {
    const float e = float(std::fabs(exact));
    const double ulp = double(std::nextafter(e, INFINITY)) - double(e);
    return std::fabs(double(got) - exact) / (ulp > 0.0 ? ulp : double(std::numeric_limits<float>::denorm_min()));
}

Vec3<float> v3(const glm::dvec3& v) { return {float(v.x), float(v.y), float(v.z)}; }
template <class T> Vec3<FloatV> lanes(const Vec3<T>& v) { return {FloatV(v.x), FloatV(v.y), FloatV(v.z)}; }

fs::path tempPath(const std::string& name) {
    return fs::temp_directory_path() / ("tileshade_lighting_" + std::to_string(::getpid()) + "_" + name);
}

}  // namespace

// ---- terms -------------------------------------------------------------------------

TEST_CASE("Lambert equals cos of the angle", "[lighting]") {
    const double degrees = GENERATE(0.0, 15.0, 30.0, 45.0, 60.0, 89.0, 90.0, 120.0, 180.0);
    const double a = degrees * kPi / 180.0;
    SECTION("normal along +y: the dot is exact, so the only error is rounding cos to float") {
        const Vec3<float> n{0.0f, 1.0f, 0.0f};
        const Vec3<float> l{float(std::sin(a)), float(std::cos(a)), 0.0f};
        const float got = lambert(n, l);
        CHECK(got == saturate(float(std::cos(a))));
        CHECK(ulpsFrom(got, std::max(0.0, std::cos(a))) <= 0.5);  // correctly rounded cos
        CHECK(lambert(lanes(n), lanes(l))[3] == got);
    }
    SECTION("a general normal: within 4 ulps of 1 (3 products, 2 sums, inputs rounded)") {
        const glm::dvec3 n = glm::normalize(glm::dvec3(1.0, 2.0, 3.0));
        const glm::dvec3 p = glm::normalize(glm::cross(n, glm::dvec3(0.0, 0.0, 1.0)));
        const glm::dvec3 l = n * std::cos(a) + p * std::sin(a);
        const float got = lambert(v3(n), v3(l));
        CHECK(std::fabs(double(got) - std::max(0.0, std::cos(a))) <= 4.0 * 0x1p-24);
        CHECK(lambert(lanes(v3(n)), lanes(v3(l)))[5] == got);
    }
}

TEST_CASE("Blinn-Phong equals cos^p of the half angle", "[lighting]") {
    const float power = GENERATE(1.0f, 8.0f, 32.0f, 128.0f);
    SECTION("mirror direction: H = N exactly, the highlight is exactly 1") {
        const double a = 50.0 * kPi / 180.0;
        const Vec3<float> n{0.0f, 1.0f, 0.0f};
        const float s = float(std::sin(a)), c = float(std::cos(a));
        CHECK(blinnPhong(n, Vec3<float>{s, c, 0.0f}, Vec3<float>{-s, c, 0.0f}, power) == 1.0f);
    }
    SECTION("eye along N, light at 2a: cos(a)^p within 4p + 2 ulps (pow scales the base's error by p)") {
        const double half = GENERATE(5.0, 20.0, 30.0, 44.0) * kPi / 180.0;
        const Vec3<float> n{0.0f, 1.0f, 0.0f}, v{0.0f, 1.0f, 0.0f};
        const Vec3<float> l{float(std::sin(2.0 * half)), float(std::cos(2.0 * half)), 0.0f};
        const float got = blinnPhong(n, l, v, power);
        const double exact = std::pow(std::cos(half), double(power));
        CHECK(ulpsFrom(got, exact) <= 4.0 * double(power) + 2.0);
        CHECK(blinnPhong(lanes(n), lanes(l), lanes(v), power)[0] == got);
    }
    SECTION("no highlight from behind the surface, even when H leans towards N") {
        const Vec3<float> n{0.0f, 1.0f, 0.0f}, v{0.0f, 1.0f, 0.0f};
        const Vec3<float> l = normalize(Vec3<float>{0.0f, -0.05f, 1.0f});
        CHECK(dot(n, normalize(l + v)) > 0.5f);
        CHECK(blinnPhong(n, l, v, power) == 0.0f);
    }
}

TEST_CASE("attenuation at known distances, and the range cut-off", "[lighting]") {
    Light l;
    l.attenuationConstant = 1.0f;
    l.attenuationLinear = 0.5f;
    l.attenuationQuadratic = 0.25f;
    // Every product and sum below is exact in float, so only the division rounds.
    CHECK(attenuation(0.0f, l) == 1.0f);
    CHECK(attenuation(2.0f, l) == 1.0f / 3.0f);  // 1 + 1 + 1
    CHECK(attenuation(4.0f, l) == 1.0f / 7.0f);  // 1 + 2 + 4
    CHECK(attenuation(FloatV(4.0f), l)[7] == 1.0f / 7.0f);

    // A point light at (3, 4, 0) and a fragment at the origin: distance exactly 5.
    l.position = {3.0f, 4.0f, 0.0f};
    l.diffuse = glm::vec3(1.0f);
    const Vec3<float> p{0.0f, 0.0f, 0.0f}, n{0.6f, 0.8f, 0.0f}, eye{0.0f, 1.0f, 0.0f}, white{1.0f, 1.0f, 1.0f};
    const float expected = lambert(n, normalize(Vec3<float>{3.0f, 4.0f, 0.0f})) * (1.0f / (1.0f + 2.5f + 6.25f));
    l.range = 5.0f;  // d == range is inside
    CHECK(lightTerms(l, p, n, eye, white).direct.x == expected);
    l.range = std::nextafter(5.0f, 0.0f);
    CHECK(lightTerms(l, p, n, eye, white).direct.x == 0.0f);
    l.range = 5.0f;
    const LightTerms<FloatV> lt = lightTerms(l, lanes(p), lanes(n), lanes(eye), lanes(white));
    CHECK(lt.direct.x[2] == expected);
    // Ambient survives the range cut-off (it is not a direct term).
    l.ambient = glm::vec3(0.25f);
    l.range = 1.0f;
    const LightTerms<float> far = lightTerms(l, p, n, eye, white);
    CHECK(far.direct.y == 0.0f);
    CHECK(far.ambient.y == 0.25f);
}

// ---- normal mapping: the seed's -x / -z bug ------------------------------------------

namespace {

// Renders the floor seen from straight above (orthographic) with only the normal map
// and one directional light: ambient 0, white albedo and light, no specular, point
// sampling of 1x1 maps, so every pixel holds exactly saturate(N.L) as the shader
// computed it.
ColorTarget renderNormalMappedFloor(const Texture2D& normalMap, const glm::vec3& lightDirection,
                                    const glm::mat4& world, ShadePath path) {
    const Mesh floor = makeFloor();
    ColorTarget color(32, 32);
    DepthTarget depth(32, 32);
    color.clear({-1.0f, -1.0f, -1.0f, -1.0f});
    NormalShadowShaderVS vs;
    vs.world = world;
    vs.normalMatrix = glm::transpose(glm::inverse(glm::mat3(world)));
    vs.viewProjection = glm::orthoRH_ZO(-2.0f, 2.0f, -2.0f, 2.0f, 0.1f, 10.0f) *
                        glm::lookAtRH(glm::vec3(0.0f, 4.0f, 0.0f), glm::vec3(0.0f), glm::vec3(0.0f, 0.0f, -1.0f));
    NormalShadowShaderPS ps;
    Light light;
    light.type = LightType::Directional;
    light.direction = lightDirection;
    ps.lights.add(light);
    ps.eye = {0.0f, 4.0f, 0.0f};
    ps.diffuseMap = Texture2D::fromFloat(1, 1, {Rgba{1.0f, 1.0f, 1.0f, 1.0f}});
    ps.normalMap = normalMap;
    ps.sampler = Sampler::make(Filter::Point, AddressMode::Wrap);
    PipelineState state;
    state.path = path;
    state.raster.frontCounterClockwise = true;
    Pipeline().draw(Targets{&color, &depth}, state, floor.vertices, floor.indices, vs, ps);
    return color;
}

}  // namespace

TEST_CASE("normal-mapped N.L on the floor equals the analytic value for lights along +-x, +-z, -y",
          "[lighting][normalmap]") {
    struct Case {
        const char* name;
        Texture2D map;
        glm::dvec3 tangentNormal;  // decoded exactly as the shader does: texel * 2 - 1
    };
    auto fromFloat = [](float r, float g, float b) {
        return Case{"float", Texture2D::fromFloat(1, 1, {Rgba{r, g, b, 1.0f}}),
                    {double(r * 2.0f - 1.0f), double(g * 2.0f - 1.0f), double(b * 2.0f - 1.0f)}};
    };
    auto fromUnorm = [](std::uint8_t r, std::uint8_t g, std::uint8_t b) {
        const Texture2D t = Texture2D::fromRgba8(1, 1, {r, g, b, 255});
        const Rgba c = t.fetch(0, 0);
        return Case{"unorm8", t, {double(c.r * 2.0f - 1.0f), double(c.g * 2.0f - 1.0f), double(c.b * 2.0f - 1.0f)}};
    };
    std::vector<Case> cases = {
        fromFloat(0.5f, 0.5f, 1.0f),    // flat: n = (0, 0, 1) exactly
        fromFloat(0.8f, 0.5f, 0.9f),    // tilted towards +u (+x)
        fromFloat(0.2f, 0.5f, 0.9f),    // towards -u
        fromFloat(0.5f, 0.8f, 0.9f),    // towards +v (+z)
        fromFloat(0.5f, 0.2f, 0.9f),    // towards -v
        fromFloat(0.75f, 0.25f, 0.8f),  // both, unnormalised in the map
        fromUnorm(128, 128, 255),       // the procedural maps' flat texel
        fromUnorm(40, 200, 220),
    };
    const glm::vec3 lights[] = {{1, 0, 0}, {-1, 0, 0}, {0, 0, 1}, {0, 0, -1}, {0, -1, 0}, {-1, -1, -1}};
    const float turns[] = {0.0f, 90.0f, 200.0f};  // floor rotated about y: the frame follows
    for (const Case& c : cases)
        for (const glm::vec3& dir : lights)
            for (float turn : turns) {
                const glm::mat4 world = glm::rotate(glm::mat4(1.0f), glm::radians(turn), glm::vec3(0, 1, 0));
                // Analytic: world frame T = R(+x), B = R(+z), N = +y, taken from the same
                // float matrix the shader gets, in double.
                const glm::dmat3 r{glm::mat3(world)};
                const glm::dvec3 t = r * glm::dvec3(1, 0, 0), b = r * glm::dvec3(0, 0, 1), n(0, 1, 0);
                const glm::dvec3 nw = glm::normalize(c.tangentNormal.x * t + c.tangentNormal.y * b +
                                                     c.tangentNormal.z * n);
                const double exact = std::clamp(glm::dot(nw, -glm::normalize(glm::dvec3(dir))), 0.0, 1.0);
                const ColorTarget simd = renderNormalMappedFloor(c.map, dir, world, ShadePath::Simd);
                const ColorTarget scalar = renderNormalMappedFloor(c.map, dir, world, ShadePath::Scalar);
                INFO(c.name << " map (" << c.tangentNormal.x << ", " << c.tangentNormal.y << ", " << c.tangentNormal.z
                            << "), light (" << dir.x << ", " << dir.y << ", " << dir.z << "), turn " << turn);
                CHECK(test::sameBits(simd, scalar));
                // Bound: 8 ulps of 1 (2^-21 ~ 4.8e-7): the rotation's cos/sin entries, the
                // frame normalisations and the final normalize and dot each round a few
                // times. The seed's bug is off by tens of percent.
                const float got = simd.at(16, 16).r;
                CHECK(std::fabs(double(got) - exact) <= 8.0 * 0x1p-24);
                CHECK(simd.at(3, 29).r == got);  // the floor is flat: every pixel alike
            }
}

TEST_CASE("normal shadow shader: lanes equal float with one frame over the floor and with frames that vary",
          "[lighting][normalmap]") {
    // The floor's frame is one constant, which interpolation keeps exactly; the pixel
    // stage must agree with its float build as well where the frame varies. Each case
    // changes one axis at each vertex (a shortcut that took a block's frame as uniform
    // from too few of its axes would show here); signed zeros come out of
    // interpolation as +0 or -0 by the signs of the sums.
    const Texture2D normalMap = test::randomRgba8Texture(16, 16, 3), diffuseMap = test::randomRgba8Texture(16, 16, 4);
    auto render = [&](const Mesh& floor, ShadePath path) {
        ColorTarget color(48, 40);
        DepthTarget depth(48, 40);
        color.clear({0.0f, 0.0f, 0.0f, 0.0f});
        NormalShadowShaderVS vs;
        vs.viewProjection = glm::perspectiveRH_ZO(glm::radians(60.0f), 48.0f / 40.0f, 0.1f, 100.0f) *
                            glm::lookAtRH(glm::vec3(0.3f, 1.5f, 4.0f), glm::vec3(0.0f, -1.0f, 0.0f),
                                          glm::vec3(0.0f, 1.0f, 0.0f));
        NormalShadowShaderPS ps;
        Light point;
        point.position = {1.0f, 2.0f, 1.5f};
        point.diffuse = {0.9f, 0.8f, 0.7f};
        Light sun;
        sun.type = LightType::Directional;
        sun.direction = {-0.3f, -1.0f, -0.2f};
        sun.diffuse = {0.3f, 0.4f, 0.5f};
        ps.lights.add(point);
        ps.lights.add(sun);
        ps.lights.ambient = glm::vec3(0.1f);
        ps.eye = {0.3f, 1.5f, 4.0f};
        ps.diffuseMap = diffuseMap;
        ps.normalMap = normalMap;
        PipelineState state;
        state.path = path;
        state.raster.frontCounterClockwise = true;
        Pipeline().draw(Targets{&color, &depth}, state, floor.vertices, floor.indices, vs, ps);
        return color;
    };
    const Mesh uniform = makeFloor(2.0f);
    const ColorTarget uniformImage = render(uniform, ShadePath::Simd);
    CHECK(test::sameBits(uniformImage, render(uniform, ShadePath::Scalar)));
    struct Case {
        const char* name;
        glm::vec3 MeshVertex::*axis;
        glm::vec3 perVertex[4];
        bool changesPicture;  // the signed zeros are the same values
    };
    const Case cases[] = {
        {"tangent", &MeshVertex::tangent, {{1, 0, 0}, {1, 0.3f, 0}, {1, 0, -0.4f}, {0.8f, 0.1f, 0.2f}}, true},
        {"binormal", &MeshVertex::binormal, {{0, 0, 1}, {0.2f, 0, 1}, {0, -0.3f, 1}, {0.1f, 0.1f, 0.9f}}, true},
        {"normal", &MeshVertex::normal, {{0, 1, 0}, {0.3f, 1, 0}, {0, 1, 0.2f}, {-0.2f, 0.9f, -0.1f}}, true},
        {"normal's signed zeros",
         &MeshVertex::normal,
         {{-0.0f, 1, -0.0f}, {0, 1, -0.0f}, {-0.0f, 1, 0}, {0, 1, 0}},
         false},
    };
    for (const Case& c : cases) {
        Mesh floor = uniform;
        REQUIRE(floor.vertices.size() == 4);
        for (size_t k = 0; k < 4; ++k) floor.vertices[k].*c.axis = c.perVertex[k];
        const ColorTarget simd = render(floor, ShadePath::Simd);
        INFO(c.name);
        CHECK(test::sameBits(simd, render(floor, ShadePath::Scalar)));
        if (c.changesPicture) CHECK_FALSE(test::sameBits(simd, uniformImage));
    }
}

// ---- tangent frames -------------------------------------------------------------------

TEST_CASE("tangent generator: plane, mirrored and rotated UVs", "[lighting][tangents]") {
    Mesh plane = makePlane(2.0f, 0.0f, 3.0f);
    const Mesh given = plane;
    for (auto& v : plane.vertices) v.tangent = v.binormal = glm::vec3(0.0f);
    computeTangents(plane);
    for (size_t i = 0; i < plane.vertices.size(); ++i) {
        CHECK(plane.vertices[i].tangent == given.vertices[i].tangent);
        CHECK(plane.vertices[i].binormal == given.vertices[i].binormal);
    }
    // The floor's stored frame is what the generator derives from its UVs.
    Mesh floor = makeFloor();
    const Mesh floorGiven = floor;
    computeTangents(floor);
    for (size_t i = 0; i < floor.vertices.size(); ++i) CHECK(floor.vertices[i].tangent == floorGiven.vertices[i].tangent);

    SECTION("u mirrored: T flips to -x, B keeps following +v") {
        for (auto& v : plane.vertices) v.uv.x = -v.uv.x;
        computeTangents(plane);
        for (const auto& v : plane.vertices) {
            CHECK(v.tangent == glm::vec3(-1.0f, 0.0f, 0.0f));
            CHECK(v.binormal == glm::vec3(0.0f, 0.0f, 1.0f));
        }
    }
    SECTION("UVs rotated by 30 degrees: T is the world direction of +u") {
        const double a = 30.0 * kPi / 180.0;
        for (auto& v : plane.vertices) {
            const double x = v.position.x, z = v.position.z;
            v.uv = glm::vec2(float(x * std::cos(a) + z * std::sin(a)), float(-x * std::sin(a) + z * std::cos(a)));
        }
        computeTangents(plane);
        for (const auto& v : plane.vertices) {
            // u = x cos + z sin grows fastest along (cos, 0, sin); v along (-sin, 0, cos).
            CHECK(glm::length(glm::dvec3(v.tangent) - glm::dvec3(std::cos(a), 0, std::sin(a))) < 1e-6);
            CHECK(glm::length(glm::dvec3(v.binormal) - glm::dvec3(-std::sin(a), 0, std::cos(a))) < 1e-6);
        }
    }
}

TEST_CASE("tangent generator on a UV sphere matches the analytic dP/du, dP/dv", "[lighting][tangents]") {
    const int segments = 48, rings = 24;
    const Mesh s = makeUvSphere({0.0f, 0.0f, 0.0f}, 1.0f, segments, rings);
    double worstT = 0.0, worstB = 0.0, worstSeam = 0.0, worstOrtho = 0.0;
    for (int r = 1; r < rings; ++r)  // the poles have no defined tangent
        for (int k = 0; k <= segments; ++k) {
            const MeshVertex& v = s.vertices[size_t(r * (segments + 1) + k)];
            const double theta = kPi * r / rings, phi = 2.0 * kPi * k / segments;
            // P = (sin t cos p, cos t, -sin t sin p): dP/dphi and dP/dtheta, normalised.
            const glm::dvec3 t(-std::sin(phi), 0.0, -std::cos(phi));
            const glm::dvec3 b(std::cos(theta) * std::cos(phi), -std::sin(theta), -std::cos(theta) * std::sin(phi));
            const glm::dvec3 gt(v.tangent), gb(v.binormal), gn(v.normal);
            const double et = std::acos(std::clamp(glm::dot(gt, t), -1.0, 1.0));
            const double eb = std::acos(std::clamp(glm::dot(gb, b), -1.0, 1.0));
            if (k == 0 || k == segments) {
                worstSeam = std::max({worstSeam, et, eb});
            } else {
                worstT = std::max(worstT, et);
                worstB = std::max(worstB, eb);
            }
            worstOrtho = std::max({worstOrtho, std::fabs(glm::dot(gt, gn)), std::fabs(glm::dot(gb, gn)),
                                   std::fabs(glm::dot(gt, gb)), std::fabs(glm::length(gt) - 1.0),
                                   std::fabs(glm::length(gb) - 1.0)});
            // Handedness: the floor maps' frame, T x B = -N.
            CHECK(glm::dot(glm::cross(gt, gb), gn) < -0.999);
        }
    // The per-triangle derivatives are chords, off the true tangent by up to half a
    // segment's angle; averaging over both sides cancels most of it (measured 1/6 of a
    // segment, near the poles). Bound: a quarter segment. The seam's split vertices see
    // one side only, so there the bound is the chord's own half segment.
    const double segmentAngle = 2.0 * kPi / segments;
    INFO("worst tangent error " << worstT << " rad, binormal " << worstB << " rad, seam " << worstSeam
                                 << " rad, orthonormality " << worstOrtho);
    CHECK(worstT <= 0.25 * segmentAngle);
    CHECK(worstB <= 0.25 * segmentAngle);
    CHECK(worstSeam <= 0.5 * segmentAngle * (1.0 + 1e-6));
    CHECK(worstOrtho <= 1e-6);  // float rounding of a double-orthonormalised frame
}

// ---- scenes and user inputs -----------------------------------------------------------

TEST_CASE("bad user files name the file", "[lighting][errors]") {
    const fs::path missing = tempPath("missing.obj");
    const fs::path garbagePng = tempPath("garbage.png");
    const fs::path tinyObj = tempPath("tiny.obj");
    {
        std::ofstream(garbagePng, std::ios::binary) << "definitely not a png";
        std::ofstream(tinyObj) << "v 10 10 10\nv 14 10 10\nv 14 12 11\nf 1 2 3\n";
    }
    auto expectError = [](const MainSceneOptions& o, const fs::path& named) {
        try {
            MainScene scene(o);
            FAIL("no InputError for " << named);
        } catch (const InputError& e) {
            CHECK_THAT(e.what(), Catch::Contains(named.filename().string()));
        }
    };
    MainSceneOptions o;
    o.model = missing;
    expectError(o, missing);
    o.model = garbagePng;  // not an OBJ
    expectError(o, garbagePng);
    o.model = tinyObj;
    o.floorDiffuse = missing;
    expectError(o, missing);
    o.floorDiffuse.clear();
    o.floorNormal = garbagePng;
    expectError(o, garbagePng);
    o.floorNormal.clear();
    o.shadowMapSize = 0;
    CHECK_THROWS_AS(MainScene(o), InputError);

    SECTION("a user model is fitted into [-1, 1], centred, by its bounds") {
        o.shadowMapSize = 64;
        const MainScene scene(o);
        const glm::vec4 lo = scene.modelWorld * glm::vec4(10, 10, 10, 1), hi = scene.modelWorld * glm::vec4(14, 12, 11, 1);
        CHECK(lo.x == Approx(-1.0f));
        CHECK(hi.x == Approx(1.0f));
        CHECK(lo.y == Approx(-0.5f));
        CHECK(hi.y == Approx(0.5f));
        CHECK(lo.z + hi.z == Approx(0.0f).margin(1e-6));
    }
    fs::remove(garbagePng);
    fs::remove(tinyObj);
}

TEST_CASE("bonus scene: scalar and SIMD agree, and each light shows its effect", "[lighting][bonus]") {
    const BonusScene scene;
    ColorTarget a(320, 180), b(320, 180);
    DepthTarget da(320, 180), db(320, 180);
    Pipeline pipeline;
    scene.render(pipeline, a, da, ShadePath::Simd);
    scene.render(pipeline, b, db, ShadePath::Scalar);
    INFO(test::firstDifference(a, b));
    CHECK(test::sameBits(a, b));

    // The range light: on the floor the lit disc ends at a hard rim. Its contribution at
    // a floor point just inside range is positive and exactly zero just outside.
    const Light& disc = scene.lights.lights[3];
    const float below = disc.position.y - (-1.0f);
    const float rim = std::sqrt(disc.range * disc.range - below * below);
    const Vec3<float> up{0.0f, 1.0f, 0.0f}, eye = toVec3(scene.camera.eye), white{1.0f, 1.0f, 1.0f};
    const Vec3<float> inside{disc.position.x + rim * 0.99f, -1.0f, disc.position.z};
    const Vec3<float> outside{disc.position.x + rim * 1.01f, -1.0f, disc.position.z};
    CHECK(lightTerms(disc, inside, up, eye, white).direct.x > 0.01f);
    CHECK(lightTerms(disc, outside, up, eye, white).direct.x == 0.0f);
    // Specular powers differ per light, and so do attenuations.
    CHECK(scene.lights.lights[0].specularPower != scene.lights.lights[1].specularPower);
    CHECK(scene.lights.lights[2].attenuationQuadratic > scene.lights.lights[0].attenuationQuadratic);
}

TEST_CASE("the shadow shader's specular term sees the direction to the eye, with and without other lights",
          "[lighting]") {
    // The shader skips the eye direction when no light has a specular term; the
    // expected colour is built from lightTerms with that direction always computed.
    Light matte;
    matte.position = {2.0f, 3.0f, 1.0f};
    matte.diffuse = glm::vec3(0.7f);
    Light shiny = matte;
    shiny.position = {-1.0f, 2.0f, 2.0f};
    shiny.specular = glm::vec3(0.9f);
    shiny.specularPower = 16.0f;
    ShadowShaderPS ps;
    ps.eye = {0.5f, 3.0f, 2.0f};
    ps.colour = {0.8f, 0.6f, 0.4f};
    const Vec3<float> p{0.2f, -1.0f, 0.3f}, n{0.1f, 1.0f, -0.2f}, albedo{0.8f, 0.6f, 0.4f};
    const ShadowVaryings<float> in{{10.5f, 20.5f, 0.5f, 1.0f}, p, n};
    const ShadowVaryings<FloatV> inLanes{{FloatV(10.5f), FloatV(20.5f), FloatV(0.5f), FloatV(1.0f)}, lanes(p), lanes(n)};
    for (const std::vector<Light>& set : {std::vector<Light>{matte}, std::vector<Light>{matte, shiny},
                                          std::vector<Light>{shiny, matte}}) {
        INFO(set.size() << " lights, the first " << (hasSpecular(set[0]) ? "shiny" : "matte"));
        ps.lights = {};
        ps.lights.ambient = glm::vec3(0.1f);
        for (const Light& l : set) ps.lights.add(l);
        CHECK(ps.lights.anySpecular() == (set.size() == 2));
        const Vec3<float> toEye = normalize(toVec3(ps.eye) - p);
        Vec3<float> expected = albedo * Vec3<float>{0.1f, 0.1f, 0.1f};
        for (const Light& l : set) {
            const LightTerms<float> t = lightTerms(l, p, normalize(n), toEye, albedo);
            expected = expected + (t.ambient + t.direct);
            if (hasSpecular(l))  // the highlight is there to be got wrong
                CHECK(t.direct.x > lambert(normalize(n), normalize(toVec3(l.position) - p)) * 0.7f * albedo.x);
        }
        const Vec4<float> got = ps(in);
        const Vec4<FloatV> gotLanes = ps(inLanes);
        CHECK(std::bit_cast<std::uint32_t>(got.x) == std::bit_cast<std::uint32_t>(expected.x));
        CHECK(std::bit_cast<std::uint32_t>(got.y) == std::bit_cast<std::uint32_t>(expected.y));
        CHECK(std::bit_cast<std::uint32_t>(got.z) == std::bit_cast<std::uint32_t>(expected.z));
        CHECK(std::bit_cast<std::uint32_t>(float(gotLanes.x[5])) == std::bit_cast<std::uint32_t>(expected.x));
        CHECK(std::bit_cast<std::uint32_t>(float(gotLanes.z[5])) == std::bit_cast<std::uint32_t>(expected.z));
    }
}

TEST_CASE("texture shader: a full-target quad reproduces the texels, no lighting", "[lighting][texture]") {
    // A 2x2-unit quad facing +z, seen head-on by an identity transform: pixel centres of
    // the 8x8 target land on texel centres of the 8x8 texture.
    Mesh quad;
    const float xs[4] = {-1, 1, 1, -1}, ys[4] = {1, 1, -1, -1}, us[4] = {0, 1, 1, 0}, vs[4] = {0, 0, 1, 1};
    for (int k = 0; k < 4; ++k) {
        MeshVertex v;
        v.position = {xs[k], ys[k], 0.5f};
        v.uv = {us[k], vs[k]};
        quad.vertices.push_back(v);
    }
    quad.indices = {0, 1, 2, 0, 2, 3};
    std::vector<Rgba> texels(64);
    for (int i = 0; i < 64; ++i) texels[size_t(i)] = {float(i) / 64.0f, 1.0f - float(i) / 64.0f, 0.5f, 0.25f};
    TextureShaderPS ps;
    ps.texture = Texture2D::fromFloat(8, 8, texels);
    ps.sampler = Sampler::make(Filter::Point, AddressMode::Clamp);
    PipelineState state;
    state.raster.cull = CullMode::None;
    for (ShadePath path : {ShadePath::Simd, ShadePath::Scalar}) {
        state.path = path;
        ColorTarget color(8, 8);
        Pipeline().draw(Targets{&color, nullptr}, state, quad.vertices, quad.indices, TextureShaderVS{}, ps);
        for (int y = 0; y < 8; ++y)
            for (int x = 0; x < 8; ++x) CHECK(color.at(x, y) == texels[size_t(y * 8 + x)]);
    }
}
