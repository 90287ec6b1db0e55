// The shaders' speed-for-accuracy knobs (fast arithmetic, shadow filtering, floor
// texture filtering), the image metrics and sphere error the study reports, and the
// study command itself. Each knob: off is the exact result; on, its error is bounded
// by what the knob promises and the scalar and SIMD builds still agree bit for bit.
#include <catch2/catch.hpp>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>

#include "app/cli.hpp"
#include "raster/arithmetic.hpp"
#include "scene/frame.hpp"
#include "scene/image_compare.hpp"
#include "scene/sphere_error.hpp"
#include "stages/shadow_shader.hpp"
#include "tests/test_support.hpp"

using namespace ts;

namespace {

FloatV lanesOf(const float (&v)[kLanes]) { return FloatV(v, stdx::element_aligned); }

// Positive floats spread over the exponent range the shaders meet (1e-30 .. 1e30).
std::vector<float> spreadPositives(unsigned seed, int count) {
    std::mt19937 rng(seed);
    std::uniform_real_distribution<float> exponent(-30.0f, 30.0f), mantissa(1.0f, 10.0f);
    std::vector<float> v;
    for (int i = 0; i < count; ++i) v.push_back(mantissa(rng) * std::pow(10.0f, exponent(rng)));
    return v;
}

// Scalar and SIMD results of f on the same inputs, lane by lane.
template <class F> void requireScalarEqualsSimd(const std::vector<float>& xs, F f) {
    for (size_t i = 0; i + kLanes <= xs.size(); i += kLanes) {
        float block[kLanes];
        for (int l = 0; l < kLanes; ++l) block[l] = xs[i + size_t(l)];
        const FloatV wide = f(lanesOf(block));
        for (int l = 0; l < kLanes; ++l) {
            const float narrow = f(block[l]), wideLane = wide[l];
            REQUIRE(std::memcmp(&narrow, &wideLane, sizeof(float)) == 0);
        }
    }
}

FrameSettings smallFrame() {
    FrameSettings s;
    s.width = 96;
    s.height = 54;
    s.shadowMapSize = 256;
    return s;
}

// With `trace`, pixel history is on: the shadow passes then draw the maps' colour
// through the depth shader, alpha included, instead of leaving it to resolveAlpha.
ColorTarget renderLit(const FrameSettings& s, PixelTrace* trace = nullptr) {
    MainFrame frame;
    Pipeline pipeline;
    pipeline.setTrace(trace);
    frame.render(pipeline, s);
    return frame.litScene;
}

}  // namespace

TEST_CASE("fast arithmetic: reciprocal and rsqrt within 2^-21 relative, scalar == SIMD", "[knobs][arith]") {
    const std::vector<float> xs = spreadPositives(7, 8 * 500);
    for (float x : xs) {
        const double r = 1.0 / double(x), q = 1.0 / std::sqrt(double(x));
        // The 12-bit estimate squared by one Newton step: ~2^-22, with rounding 2^-21.
        CHECK(std::fabs(double(reciprocal<Arithmetic::Fast>(x)) - r) <= std::ldexp(r, -21));
        CHECK(std::fabs(double(reciprocalSqrt<Arithmetic::Fast>(x)) - q) <= std::ldexp(q, -21));
        // Exact is IEEE division and sqrt, bit for bit.
        CHECK(reciprocal<Arithmetic::Exact>(x) == 1.0f / x);
        CHECK(reciprocalSqrt<Arithmetic::Exact>(x) == 1.0f / std::sqrt(x));
    }
    requireScalarEqualsSimd(xs, [](auto x) { return reciprocal<Arithmetic::Fast>(x); });
    requireScalarEqualsSimd(xs, [](auto x) { return reciprocalSqrt<Arithmetic::Fast>(x); });
}

TEST_CASE("fast arithmetic: normalize keeps the zero-vector rule and unit length", "[knobs][arith]") {
    const Vec3<float> zero{0.0f, 0.0f, 0.0f};
    const Vec3<float> n0 = normalize<Arithmetic::Fast>(zero);
    CHECK((n0.x == 0.0f && n0.y == 0.0f && n0.z == 0.0f));
    std::mt19937 rng(3);
    std::uniform_real_distribution<float> coord(-100.0f, 100.0f);
    for (int i = 0; i < 2000; ++i) {
        const Vec3<float> v{coord(rng), coord(rng), coord(rng)};
        const Vec3<float> n = normalize<Arithmetic::Fast>(v);
        const double len = std::sqrt(double(n.x) * n.x + double(n.y) * n.y + double(n.z) * n.z);
        CHECK(std::fabs(len - 1.0) < 4e-7);
        const Vec3<float> e = normalize<Arithmetic::Exact>(v), ref = normalize(v);
        CHECK((e.x == ref.x && e.y == ref.y && e.z == ref.z));
    }
}

TEST_CASE("fast arithmetic: integer powers by squaring, others by pow", "[knobs][arith]") {
    std::mt19937 rng(5);
    std::uniform_real_distribution<float> base(0.0f, 1.0f);
    for (float p : {1.0f, 2.0f, 7.0f, 32.0f, 100.0f, 256.0f}) {
        for (int i = 0; i < 500; ++i) {
            const float b = base(rng);
            const double exact = std::pow(double(b), double(p));
            // Each squaring doubles the relative error carried in and adds one rounding,
            // so b^p by squaring is within about p roundings (p * 2^-24 relative, with
            // the input's own rounding carried p-fold too); below FLT_MIN it is denormal.
            const double got = double(power<Arithmetic::Fast>(b, p));
            CHECK(std::fabs(got - exact) <= std::max(exact * p * std::ldexp(1.0, -23), 1e-38));
        }
    }
    CHECK(power<Arithmetic::Fast>(0.5f, 2.5f) == std::pow(0.5f, 2.5f));  // not an integer: pow
    CHECK(power<Arithmetic::Fast>(0.5f, 300.0f) == std::pow(0.5f, 300.0f));  // beyond 256: pow
}

TEST_CASE("fast arithmetic in the frame: close to exact, scalar == SIMD, exact stays exact", "[knobs][arith][frame]") {
    FrameSettings exact = smallFrame(), fast = smallFrame();
    fast.arithmetic = Arithmetic::Fast;
    const ColorTarget e = renderLit(exact), f = renderLit(fast);
    const ImageError err = compareImages(f, e);
    CHECK(err.fractionDiffering > 0.0);  // the knob does something
    CHECK(err.maxAbs < 1e-4);            // a few ulps of the lighting sums
    FrameSettings fastScalar = fast;
    fastScalar.path = ShadePath::Scalar;
    CHECK(test::sameBits(renderLit(fastScalar), f));
}

namespace {

// A map whose left half (columns 0..3 of 8) holds an occluder at depth 0.2 and whose
// right half is empty (depth 1), every texel tinted `tint`, bound with an identity
// matrix: world (x, y, z) projects to u = 0.5 x + 0.5, v = 0.5 - 0.5 y, depth z.
struct HalfShadowedMap {
    ColorTarget target{8, 8};
    ShadowBinding binding;
    explicit HalfShadowedMap(Rgba tint) {
        for (int y = 0; y < 8; ++y)
            for (int x = 0; x < 8; ++x) target.at(x, y) = {tint.r, tint.g, tint.b, x < 4 ? 0.2f : 1.0f};
        binding.map = Texture2D::viewOf(target);
    }
};

// World x of the point whose map coordinate is x texels (texel centres at i + 0.5).
float worldXAtTexel(float texelX) { return (texelX / 8.0f - 0.5f) * 2.0f; }

}  // namespace

TEST_CASE("PCF 2x2: bilinear weights of the four compared texels, analytically", "[knobs][shadow]") {
    const HalfShadowedMap m({1.0f, 0.5f, 0.25f, 0.0f});
    const float bias = 0.002f;
    // Across the edge between column 3 (shadowed) and 4 (lit): x - 0.5 runs 3 -> 4, so
    // the lit weight is fx = (texel - 3.5), clamped to [0, 1] (dyadic: exact in float).
    for (float texelX : {3.0f, 3.5f, 3.75f, 4.0f, 4.25f, 4.5f, 5.0f}) {
        const Vec3<float> p{worldXAtTexel(texelX), 0.0f, 0.5f};
        const float lit = std::clamp(texelX - 3.5f, 0.0f, 1.0f);
        const Vec3<float> passed = filteredShadow(m.binding, p, bias, ShadowFilter::Pcf2x2);
        CHECK(passed.x == lit * 1.0f);
        CHECK(passed.y == lit * 0.5f);
        CHECK(passed.z == lit * 0.25f);
        // Point filtering is a step at the edge, PCF's ramp ends on it.
        const ShadowSample<float> point = shadowTest(m.binding, p, bias);
        CHECK(point.lit == (texelX >= 4.0f));
    }
    // In front of the occluder everything is lit; outside the map untouched light.
    CHECK(filteredShadow(m.binding, Vec3<float>{worldXAtTexel(2.0f), 0.0f, 0.1f}, bias, ShadowFilter::Pcf2x2).x ==
          1.0f);
    CHECK(filteredShadow(m.binding, Vec3<float>{1.5f, 0.0f, 0.5f}, bias, ShadowFilter::Pcf3x3).y == 1.0f);
}

TEST_CASE("PCF 3x3: nine 2x2 footprints one texel apart, averaged", "[knobs][shadow]") {
    const HalfShadowedMap m({1.0f, 1.0f, 1.0f, 0.0f});
    // At the edge (texel 4.0) the footprints at -1, 0, +1 see 0, 0.5, 1: mean 0.5;
    // two texels into the lit side all nine are lit.
    const auto at = [&](float texelX) {
        return filteredShadow(m.binding, Vec3<float>{worldXAtTexel(texelX), 0.0f, 0.5f}, 0.002f, ShadowFilter::Pcf3x3)
            .x;
    };
    CHECK(at(4.0f) == Approx(0.5f).margin(1e-6));
    CHECK(at(6.0f) == Approx(1.0f).margin(1e-6));
    CHECK(at(2.0f) == Approx(0.0f).margin(1e-6));
    CHECK(at(3.5f) < at(4.0f));
    CHECK(at(4.0f) < at(4.5f));
}

TEST_CASE("shadow filters and floor filter in the frame: scalar == SIMD, point is the default", "[knobs][shadow][frame]") {
    const ColorTarget exact = renderLit(smallFrame());
    for (ShadowFilter f : {ShadowFilter::Pcf2x2, ShadowFilter::Pcf3x3}) {
        FrameSettings s = smallFrame();
        s.shadowFilter = f;
        const ColorTarget simd = renderLit(s);
        CHECK(compareImages(simd, exact).fractionDiffering > 0.0);
        // PCF compares the maps' alpha: resolved from the depth, it is what the depth
        // shader writes when it draws the colour.
        PixelTrace trace;
        CHECK(test::sameBits(renderLit(s, &trace), simd));
        s.path = ShadePath::Scalar;
        CHECK(test::sameBits(renderLit(s), simd));
    }
    FrameSettings point = smallFrame();
    point.floorFilter = Filter::Point;
    const ColorTarget p = renderLit(point);
    CHECK(compareImages(p, exact).fractionDiffering > 0.0);
    point.path = ShadePath::Scalar;
    CHECK(test::sameBits(renderLit(point), p));
}

TEST_CASE("image metrics on images with known differences", "[knobs][study]") {
    ColorTarget a(4, 2), b(4, 2);
    a.clear({0.5f, 0.5f, 0.5f, 1.0f});
    b.clear({0.5f, 0.5f, 0.5f, 0.0f});  // alpha is not compared
    ImageError same = compareImages(a, b);
    CHECK(same.comparable);
    CHECK(same.maxAbs == 0.0);
    CHECK(std::isinf(same.psnrDb));
    b.at(1, 1).g = 0.25f;  // one channel of one pixel of 8, off by 0.25
    const ImageError e = compareImages(b, a);
    CHECK(e.maxAbs == 0.25);
    CHECK(e.rmse == Approx(std::sqrt(0.0625 / 24.0)));
    CHECK(e.psnrDb == Approx(10.0 * std::log10(24.0 / 0.0625)));
    CHECK(e.fractionDiffering == 1.0 / 8.0);
    CHECK_FALSE(compareImages(a, ColorTarget(2, 2)).comparable);
}

TEST_CASE("sphere geometry error: F = 1 is the cube's corners, analytically; it falls with F", "[knobs][study][tess]") {
    MagicSphere sphere;
    // F = 1: each face is two triangles through four corners (+-1, +-1, 1) / sqrt 3 * r.
    // Their plane is at r / sqrt 3 from the centre, and the centre's foot on it lies on
    // the shared diagonal: the deepest point, r (1 - 1 / sqrt 3) below the sphere.
    const SphereGeometryError one = sphereGeometryError(sphere, 1.0f);
    CHECK(one.triangles == 12);
    const double r = double(sphere.radius);
    CHECK(one.maxRadial == Approx(r * (1.0 - 1.0 / std::sqrt(3.0))).epsilon(1e-6));
    CHECK(one.rmsRadial > 0.0);
    CHECK(one.rmsRadial < one.maxRadial);
    double previous = one.maxRadial;
    for (float f : {2.0f, 4.0f, 8.0f, 16.0f, 32.0f, 64.0f}) {
        const SphereGeometryError e = sphereGeometryError(sphere, f);
        CHECK(e.maxRadial < previous);
        CHECK(e.rmsRadial < e.maxRadial);
        previous = e.maxRadial;
    }
    // Quadratic convergence of a chord's sagitta: doubling F quarters the error, within
    // the cube map's non-uniform spacing.
    const double ratio = sphereGeometryError(sphere, 32.0f).maxRadial / sphereGeometryError(sphere, 64.0f).maxRadial;
    CHECK(ratio == Approx(4.0).epsilon(0.1));
}

TEST_CASE("tileshade study writes its CSV with the exact reference first", "[knobs][study][cli]") {
    const std::filesystem::path dir = std::filesystem::temp_directory_path() / "tileshade_study_test";
    std::filesystem::remove_all(dir);
    std::ostringstream out, err;
    const int rc = app::run({"study", "--size", "64x36", "--repeats", "1", "--knobs", "arith,blur-ratio,tess-curve",
                             "--out-dir", dir.string(), "--no-plot", "--threads", "1"},
                            out, err);
    INFO(err.str());
    REQUIRE(rc == 0);
    std::ifstream csv(dir / "study.csv");
    std::string header, reference, arith, blur;
    std::getline(csv, header);
    std::getline(csv, reference);
    std::getline(csv, arith);
    std::getline(csv, blur);
    CHECK(header.rfind("knob,value,frame_ms", 0) == 0);
    CHECK(reference.rfind("exact,,", 0) == 0);
    CHECK(reference.find(",0,0,,0,") != std::string::npos);  // max abs 0, RMSE 0, PSNR inf (empty), 0 differing
    CHECK(arith.rfind("arith,fast,", 0) == 0);
    CHECK(blur.rfind("blur-ratio,4,", 0) == 0);
    CHECK(std::filesystem::exists(dir / "study.json"));
    CHECK(std::filesystem::exists(dir / "study.gp"));
    std::ifstream curve(dir / "tess_curve.csv");
    int lines = 0;
    for (std::string line; std::getline(curve, line);) ++lines;
    CHECK(lines == 1 + 12);
    std::filesystem::remove_all(dir);

    std::ostringstream out2, err2;
    CHECK(app::run({"study", "--knobs", "warp-drive", "--out-dir", dir.string()}, out2, err2) == 2);
    CHECK(err2.str().find("warp-drive") != std::string::npos);
}

TEST_CASE("knob flags are checked on the command line", "[knobs][cli]") {
    for (const std::vector<std::string>& args :
         {std::vector<std::string>{"render", "--subpixel-bits", "9"}, {"render", "--shadow-map", "0"},
          {"render", "--blur-ratio", "3"}, {"render", "--blur-ratio", "17", "--blur-taps", "exact"},
          {"render", "--shadow-filter", "pcf5x5"}, {"render", "--arith", "sloppy"}}) {
        std::ostringstream out, err;
        CHECK(app::run(args, out, err) == 2);
        CHECK(err.str().find(args[1]) != std::string::npos);
    }
}
