// The numerical extremes suite (issue [7/9]): every case the issue lists, each with the
// behaviour it must end in written beside it: what D3D11 specifies, or what tileshade
// chooses where D3D11 leaves it open, and why. Run alone with
//   build/release/tests/tileshade_tests "[extremes]"
// which also runs the older extremes cases this file builds on (test_raster_extremes.cpp,
// the [tess][extremes] cases of test_tess_pipeline.cpp); where one of those already
// checks a case, the case here names it and checks only what it leaves out.
//
// D3D11 rules used below (D3D11.3 functional spec; docs "Floating-point rules"):
//   R1 NaN (any op) x = NaN; comparisons with NaN are false, except !=.
//   R2 min/max with one NaN operand return the other operand (IEEE 754-2008 minNum);
//      saturate(NaN) = 0.
//   R3 FLOAT -> UNORM: NaN -> 0, then saturate, then scale and round.
//   R4 ftoi/ftou clamp to the integer range and NaN -> 0: a float -> int conversion is
//      never undefined. C++ makes an out-of-range cast UB, so tileshade converts only
//      values it has bounded first (checked by the UBSan build with float-cast-overflow).
//   R5 Tessellation: an edge factor <= 0 or NaN culls the patch (11.7.12); factors clamp
//      to [1, 64] (fractional_odd [1, 63], fractional_even [2, 64]) and integer/pow2 round
//      up (11.7.11); inside factors never cull, NaN clamps to the minimum (R2).
//   R6 Texture coordinates: full precision is required only within
//      D3D11_COMMONSHADER_TEXCOORD_RANGE_REDUCTION_MIN/MAX = [-10, 10]; beyond it the
//      precision is the implementation's.
#include <catch2/catch.hpp>

#include <cfloat>
#include <cmath>
#include <cstring>
#include <limits>
#include <sstream>
#include <string>
#include <vector>

#include <glm/glm.hpp>
#include <glm/gtc/matrix_transform.hpp>

#include "app/cli.hpp"
#include "raster/pipeline.hpp"
#include "raster/sampler.hpp"
#include "raster/tessellator.hpp"
#include "raster/texture.hpp"
#include "scene/image_io.hpp"
#include "scene/lighting.hpp"
#include "scene/main_scene.hpp"
#include "stages/lights.hpp"
#include "stages/shadow_shader.hpp"
#include "tests/echo_draw.hpp"
#include "tests/test_support.hpp"

using namespace ts;
using test::Attr4;

namespace {

const float kNaN = std::numeric_limits<float>::quiet_NaN();
const float kInf = std::numeric_limits<float>::infinity();

Attr4<float> clipVertex(float x, float y, float z, float w, Vec4<float> attr = {1, 1, 1, 1}) {
    return {{x, y, z, w}, attr};
}

using Drawn = test::EchoDrawn;

Drawn draw(const std::vector<Attr4<float>>& v, int width, int height, DepthFunc func = DepthFunc::Less,
           ShadePath path = ShadePath::Simd, const std::vector<uint32_t>& indices = {}) {
    return test::drawEcho(v, width, height, indices, {func, path});
}

bool finite(const Rgba& p) {
    return std::isfinite(p.r) && std::isfinite(p.g) && std::isfinite(p.b) && std::isfinite(p.a);
}
size_t countNonFinite(const ColorTarget& c) {
    size_t n = 0;
    for (const Rgba& p : c.texels()) n += finite(p) ? 0 : 1;
    return n;
}
bool covered(const Drawn& d, int x, int y) { return d.depth.at(x, y) != 1.0f; }  // drawn at depth < 1

// Pixel coordinates (y down) -> clip space, for a 64x64 target: x / 32 and y / 32 are
// exact, so the rasteriser snaps back to exactly these positions.
Attr4<float> pixel64(float x, float y, Vec4<float> attr = {1, 1, 1, 1}) {
    return clipVertex(x / 32.0f - 1.0f, 1.0f - y / 32.0f, 0.5f, 1.0f, attr);
}

// Samples a texture, wrap and bilinear, at uv = attr.xy.
struct SamplePS {
    const Texture2D* tex;
    template <class L> Vec4<L> operator()(const Attr4<L>& in) const {
        return sample(*tex, Sampler::make(Filter::Bilinear, AddressMode::Wrap), Vec2<L>{in.attr.x, in.attr.y});
    }
};

}  // namespace

// ---- geometry ------------------------------------------------------------------------

// Expected: exactly the coverage of the same triangle clipped with exact arithmetic.
// D3D11 clips whatever lies past the guard band (spec 15.5); tileshade's guard band is
// +-16000 px (fixed_point.hpp) and beyond it the clipper computes each crossing from
// 2x2 determinants in double (clip.hpp), so vertices at 1e20, 1e38 and FLT_MAX beside
// the screen give the same pixels as 1e8. Regression: before, 1e10..1e38 lost a quarter
// of the screen (1e38 + 501 == 1e38 in the crossing's parameter) and FLT_MAX drew
// nothing (Inf / Inf = NaN in the parameter).
TEST_CASE("triangles far past the guard band cover exactly their analytic pixels", "[extremes][clip]") {
    const float B = GENERATE(1e8f, 1e20f, 1e38f, FLT_MAX);
    INFO("vertices at +-" << B);
    const int W = 64, H = 48;
    SECTION("a half-screen triangle: exactly the pixel centres below the diagonal y = x") {
        const std::vector<Attr4<float>> v = {clipVertex(-B, -B, 0.5f, 1), clipVertex(B, -B, 0.5f, 1),
                                             clipVertex(B, B, 0.5f, 1)};
        const Drawn d = draw(v, W, H, DepthFunc::Always);
        size_t wrong = 0, expected = 0;
        for (int y = 0; y < H; ++y)
            for (int x = 0; x < W; ++x) {
                // No centre is within 0.1 px of the diagonal, so snapping cannot decide it.
                const double nx = (x + 0.5) / 32.0 - 1.0, ny = 1.0 - (y + 0.5) / 24.0;
                expected += ny < nx ? 1 : 0;
                wrong += (ny < nx) != covered(d, x, y) ? 1 : 0;
            }
        CHECK(expected == 1536);
        CHECK(wrong == 0);
        CHECK(d.stats.pixelsCovered == expected);
        CHECK(countNonFinite(d.color) == 0);
        test::requireEchoMatchesReference(v, W, H);
    }
    SECTION("a screen-covering quad: every pixel exactly once") {
        const std::vector<Attr4<float>> v = {clipVertex(-B, -B, 0.5f, 1), clipVertex(B, -B, 0.5f, 1),
                                             clipVertex(B, B, 0.5f, 1),   clipVertex(-B, -B, 0.5f, 1),
                                             clipVertex(B, B, 0.5f, 1),   clipVertex(-B, B, 0.5f, 1)};
        const Drawn d = draw(v, W, H, DepthFunc::Always);
        CHECK(d.stats.pixelsCovered == uint64_t(W * H));
        CHECK(countNonFinite(d.color) == 0);
        for (const Rgba& p : d.color.texels()) CHECK((p.r == 1.0f && p.a == 1.0f));  // a constant stays exact
    }
}

// Expected: the near plane is z >= 0 and the far plane z <= w (D3D11 clip space); w is
// clipped at w >= kMinClipW = 1e-30 (fixed_point.hpp: keeps 1/w finite; D3D11 says only
// w > 0, and a denormal w flushes to 0 there). Measured in powers of two, so the
// expected images are exact:
//   - three w = 2^-99 (> 1e-30): the same triangle as at w = 1, bit for bit;
//   - three w = 2^-100 (< 1e-30): clipped away, counted;
//   - three w < 0: 0 <= z <= w cannot hold, clipped away (D3D11 draws no "external"
//     triangle through infinity);
//   - one w of 0, -0, a negative denormal or -1: cut at the w plane, finite, depth in
//     [0, 1] (test_raster_extremes.cpp covers 1e-30 and w = 0 with x = y = 0);
//   - three w = 2^127 or FLT_MAX: the same image as w = 1. Regression: setup now rescales
//     all three 1/w by 2^64 when they are below 2^-64 (setup.hpp), before which the
//     interpolated 1/w underflowed and w = FLT_MAX gave NaN in every varying.
TEST_CASE("w -> 0+, w < 0 and w -> FLT_MAX", "[extremes][clip]") {
    auto scaled = [](float s, bool gradient = true) {  // one triangle, positions times s
        auto a = [&](float r) { return gradient ? Vec4<float>{r, 1 - r, 0.25f, 1} : Vec4<float>{1, 1, 1, 1}; };
        return std::vector<Attr4<float>>{clipVertex(-s, -s, 0.5f * s, s, a(0)), clipVertex(s, -s, 0.5f * s, s, a(1)),
                                         clipVertex(-s, s, 0.5f * s, s, a(0.5f))};
    };
    const Drawn unit = draw(scaled(1.0f), 64, 48);
    REQUIRE(unit.stats.pixelsCovered > 1000);
    SECTION("w = 2^-99 and 2^127: bit-identical to w = 1") {
        for (float s : {0x1p-99f, 0x1p127f}) {
            INFO("w = " << s);
            const Drawn d = draw(scaled(s), 64, 48);
            CHECK(d.stats.clipped == 0);
            CHECK(test::sameBits(d.color, unit.color));
            CHECK(test::sameBits(d.depth, unit.depth));
            test::requireEchoMatchesReference(scaled(s), 64, 48);
        }
    }
    SECTION("w = FLT_MAX: the same pixels, constant varyings exact, nothing NaN") {
        // 1/FLT_MAX rounds to 2^-128, so z/w is 0.5 - 2^-25 there: depth within 1e-7.
        const Drawn d = draw(scaled(FLT_MAX, false), 64, 48);
        const Drawn flat = draw(scaled(1.0f, false), 64, 48);
        CHECK(d.stats.pixelsCovered == flat.stats.pixelsCovered);
        CHECK(test::sameBits(d.color, flat.color));
        for (size_t i = 0; i < d.depth.values().size(); ++i)
            CHECK(std::fabs(d.depth.values()[i] - flat.depth.values()[i]) <= 1e-7f);
        test::requireEchoMatchesReference(scaled(FLT_MAX, false), 64, 48);
    }
    SECTION("w = 2^-100 is below kMinClipW: clipped away") {
        const Drawn d = draw(scaled(0x1p-100f), 64, 48);
        CHECK(d.stats.clippedAway == 1);
        CHECK(d.stats.pixelsCovered == 0);
    }
    SECTION("all three w < 0: clipped away whatever x/w and y/w show") {
        const Drawn d = draw(scaled(-1.0f), 64, 48);
        CHECK(d.stats.clippedAway == 1);
        CHECK(d.stats.pixelsCovered == 0);
    }
    SECTION("one vertex at w = 0, -0, -denormal, -1: cut, finite, depth in range") {
        for (float w : {0.0f, -0.0f, -std::numeric_limits<float>::denorm_min(), -1.0f}) {
            INFO("w = " << w);
            // y = 3 at the far vertex: with y = 1 and w = -1 every point of the visible
            // part (w > 0) would project onto y/w = -1, a zero-area sliver.
            const std::vector<Attr4<float>> v = {clipVertex(-1, -1, 0.5f, 1), clipVertex(1, -1, 0.5f, 1),
                                                 clipVertex(0.5f, 3, 0.5f * w, w, {2, 2, 2, 2})};
            const Drawn d = draw(v, 64, 48);
            CHECK(d.stats.clipped == 1);
            CHECK(d.stats.pixelsCovered > 0);
            CHECK(countNonFinite(d.color) == 0);
            for (float z : d.depth.values()) CHECK((z >= 0.0f && z <= 1.0f));
            test::requireEchoMatchesReference(v, 64, 48);
        }
    }
}

// Expected: a camera standing on a floor that runs 1000 units behind and ahead of it.
// The part behind the eye has w < 0 and is cut at the near plane (whose image lies far
// below the screen); the far plane cuts the floor at distance 100, which a 90-degree
// camera sees at ndc y = -1/100. So the floor covers exactly the rows whose centres lie
// below ndc y = -0.01 (rows 24..47 of 48: the cut is at row 24.24), every pixel once
// (the two triangles' shared diagonal passes under the eye, through w = 0), nothing
// above; depth grows towards the horizon.
TEST_CASE("vertices behind the camera: a floor under the eye covers exactly the rows below its far cut",
          "[extremes][clip]") {
    const int W = 64, H = 48;
    const glm::mat4 vp = glm::perspectiveRH_ZO(glm::radians(90.0f), float(W) / float(H), 0.1f, 100.0f) *
                         glm::lookAtRH(glm::vec3(0.0f), glm::vec3(0, 0, -1), glm::vec3(0, 1, 0));
    auto at = [&](float x, float z) {
        const glm::vec4 c = vp * glm::vec4(x, -1.0f, z, 1.0f);
        return clipVertex(c.x, c.y, c.z, c.w);
    };
    const std::vector<Attr4<float>> v = {at(-1000, 1000), at(1000, 1000),   at(1000, -1000),
                                         at(-1000, 1000), at(1000, -1000), at(-1000, -1000)};
    REQUIRE(v[0].svPosition.w < 0.0f);  // behind the eye
    const Drawn d = draw(v, W, H, DepthFunc::Always);
    CHECK(d.stats.clipped == 2);
    CHECK(d.stats.pixelsCovered == uint64_t(W * 24));
    for (int y = 0; y < H; ++y)
        for (int x = 0; x < W; ++x) CHECK(covered(d, x, y) == (y >= 24));
    CHECK(countNonFinite(d.color) == 0);
    CHECK(d.depth.at(0, 47) < d.depth.at(0, 24));
    CHECK(d.depth.at(0, 24) < 1.0f);
    test::requireEchoMatchesReference(v, W, H);
}

// Expected: a non-finite position drops its triangle before clipping, counted in
// droppedNonFinite (D3D11 leaves NaN positions undefined except that they must not
// corrupt other primitives; tileshade drops any NaN or Inf in x, y, z, w). Every
// triangle sharing that vertex is dropped, no other. The 12 single-component cases
// are in test_raster_extremes.cpp ("NaN and Inf positions drop the triangle").
TEST_CASE("NaN and Inf positions: the triangles sharing the vertex are dropped and counted", "[extremes][clip]") {
    const std::vector<Attr4<float>> v = {clipVertex(-1, -1, 0.5f, 1), clipVertex(1, -1, 0.5f, 1),
                                         clipVertex(1, 1, 0.5f, 1),   clipVertex(-1, 1, 0.5f, 1),
                                         clipVertex(0, kNaN, 0.5f, 1), clipVertex(kInf, 0, 0.5f, 1e30f)};
    const std::vector<uint32_t> indices = {0, 1, 2, 0, 2, 3, 0, 4, 1, 4, 2, 3, 5, 0, 1};
    const Drawn d = draw(v, 32, 32, DepthFunc::Always, ShadePath::Simd, indices);
    CHECK(d.stats.droppedNonFinite == 3);
    CHECK(d.stats.trianglesRasterised == 2);
    CHECK(d.stats.pixelsCovered == 32u * 32u);  // the two good ones: the screen, once
    CHECK(countNonFinite(d.color) == 0);
}

// Expected: varyings are not checked (D3D11 does not either): a NaN in one vertex's
// varying makes that varying NaN at every covered pixel (R1: a0 + da * q with da NaN is
// NaN even where q = 0), an Inf makes it Inf or NaN; coverage, depth and the other
// varyings are untouched, on both shading paths. Written to an 8-bit image, NaN is 0
// and +Inf 255 (R3, floatToUnorm8).
TEST_CASE("NaN and Inf in varyings poison only that varying", "[extremes][raster]") {
    auto tri = [](Vec4<float> a) {
        return std::vector<Attr4<float>>{clipVertex(-1, -1, 0.5f, 1, {0.1f, 0.2f, 0.3f, 0.4f}),
                                         clipVertex(1, -1, 0.25f, 1, a), clipVertex(0, 1, 0.75f, 1, {1, 1, 1, 1})};
    };
    const Drawn clean = draw(tri({0.5f, 0.5f, 0.5f, 0.5f}), 48, 32);
    for (ShadePath path : {ShadePath::Simd, ShadePath::Scalar}) {
        const Drawn d = draw(tri({kNaN, kInf, 0.5f, 0.5f}), 48, 32, DepthFunc::Less, path);
        CHECK(d.stats.pixelsCovered == clean.stats.pixelsCovered);
        CHECK(test::sameBits(d.depth, clean.depth));
        size_t checked = 0;
        for (int y = 0; y < 32; ++y)
            for (int x = 0; x < 48; ++x) {
                if (!covered(d, x, y)) continue;
                const Rgba p = d.color.at(x, y), q = clean.color.at(x, y);
                CHECK(std::isnan(p.r));
                CHECK_FALSE(std::isfinite(p.g));
                CHECK(p.b == q.b);
                CHECK(p.a == q.a);
                ++checked;
            }
        CHECK(checked == clean.stats.pixelsCovered);
    }
    CHECK(floatToUnorm8(kNaN) == 0);
    CHECK(floatToUnorm8(-kNaN) == 0);
    CHECK(floatToUnorm8(kInf) == 255);
    CHECK(floatToUnorm8(-kInf) == 0);
}

// Expected: a target holds one NaN, 0x7FC00000. D3D11 leaves a NaN result's bits open
// (R1: only NaN-ness is kept), and so do compilers: with NaN payloads on two vertices,
// which payload an interpolation returns depends on the order of an add's operands,
// which clang may swap on one path and not the other (fuzz_raster found the SIMD and
// scalar colours differing so). The output merger stores every NaN as the positive
// quiet NaN, on both paths and in the reference. Sign and payload here are the ones
// x86 would otherwise pass through.
TEST_CASE("a NaN reaching a target is stored as the one quiet NaN", "[extremes][raster]") {
    auto nanBits = [](uint32_t b) {
        float f;
        std::memcpy(&f, &b, 4);
        return f;
    };
    const std::vector<Attr4<float>> tri = {
        clipVertex(-1, -1, 0.5f, 1, {nanBits(0x7FC00001u), nanBits(0xFFC12345u), 0.5f, nanBits(0x7F800001u)}),
        clipVertex(1, -1, 0.25f, 1, {nanBits(0xFFFFFFFFu), 0.5f, nanBits(0x7FD00000u), 0.25f}),
        clipVertex(0, 1, 0.75f, 1, {0.5f, nanBits(0xFFC00000u), 0.5f, 0.5f})};
    auto expectOneNaN = [](const ColorTarget& c, const DepthTarget& d) {
        size_t checked = 0;
        for (int y = 0; y < c.height(); ++y)
            for (int x = 0; x < c.width(); ++x) {
                if (d.at(x, y) == 1.0f) continue;
                uint32_t bits[4];
                std::memcpy(bits, &c.at(x, y), sizeof bits);
                for (uint32_t b : bits) CHECK(b == 0x7FC00000u);
                ++checked;
            }
        CHECK(checked > 100);
    };
    for (ShadePath path : {ShadePath::Simd, ShadePath::Scalar}) {
        const Drawn d = draw(tri, 48, 32, DepthFunc::Less, path);
        expectOneNaN(d.color, d.depth);
    }
    ColorTarget color(48, 32);
    DepthTarget depth(48, 32);
    color.clear({0, 0, 0, 0});
    depth.clear(1.0f);
    ref::draw<Attr4<float>>(std::span<const Attr4<float>>(tri), {}, ref::RefState{CullMode::None}, test::EchoPS{},
                            &color, &depth);
    expectOneNaN(color, depth);
}

// Expected: coverage by the top-left rule on the snapped (16.8) vertices, exactly; a
// triangle whose snapped area is 0 is culled and counted as zero-area (D3D11 treats it
// as degenerate), one that covers no pixel centre draws nothing and is not an error.
TEST_CASE("sub-pixel slivers cover exactly the centres inside them", "[extremes][raster]") {
    SECTION("a 0.25 px high sliver along row 10 covers the 25 centres x = 25.5 .. 49.5") {
        // Top edge y = 10.375 from x = 0 to 50, hypotenuse down to (50, 10.625): the row's
        // centres (y = 10.5) are inside from x = 25 on; all vertices are exact in 16.8.
        const std::vector<Attr4<float>> v = {pixel64(0, 10.375f), pixel64(50, 10.375f), pixel64(50, 10.625f)};
        const Drawn d = draw(v, 64, 64);
        CHECK(d.stats.pixelsCovered == 25);
        for (int x = 0; x < 64; ++x) CHECK(covered(d, x, 10) == (x >= 25 && x < 50));
        test::requireEchoMatchesReference(v, 64, 64);
    }
    SECTION("a sliver that snaps to zero area is culled as zero-area") {
        const Drawn d = draw({pixel64(10, 10), pixel64(50, 10.001f), pixel64(30, 10.0005f)}, 64, 64);
        CHECK(d.stats.culledZeroArea == 1);
        CHECK(d.stats.pixelsCovered == 0);
    }
    SECTION("a triangle between pixel centres covers nothing") {
        const Drawn d = draw({pixel64(10.6f, 10.6f), pixel64(10.9f, 10.6f), pixel64(10.6f, 10.9f)}, 64, 64);
        CHECK(d.stats.culledZeroArea == 0);
        CHECK(d.stats.pixelsCovered == 0);
    }
    SECTION("a half-pixel triangle around one centre covers that pixel only") {
        const std::vector<Attr4<float>> v = {pixel64(10.25f, 10.25f), pixel64(10.75f, 10.25f),
                                             pixel64(10.5f, 10.75f)};
        const Drawn d = draw(v, 64, 64);
        CHECK(d.stats.pixelsCovered == 1);
        CHECK(covered(d, 10, 10));
        test::requireEchoMatchesReference(v, 64, 64);
    }
}

// ---- depth ---------------------------------------------------------------------------

// Expected, through glm::perspectiveRH_ZO with near 0.1 and far 1e6 (D3D depth [0, 1];
// the clip-space z = 0 and z = w cases themselves are in test_raster_extremes.cpp,
// "depth exactly at near and far"). A quad's depth is the float image of
// f/(f-n) * (1 - n/d), computed through the float matrix, and the clip test is z >= 0,
// z <= w on those floats:
//   - at d = near: z rounds to 7.45e-8 >= 0, so it is drawn, depth just above 0;
//     at 0.999 near it is clipped away;
//   - 100 and 101 resolve (depths 1e-5 apart) in either draw order; 1000 and 1001 do
//     not: 1e-7 apart in exact arithmetic, the matrix's rounding gives both the same
//     float, so the first drawn wins (z-fighting, as D32F hardware fed the same floats);
//   - from 0.999 far to 1.1 far, z rounds to w exactly: depth 1, not clipped, hidden by
//     LESS against a cleared 1 and shown by LESS_EQUAL; at 2 far it is clipped away.
TEST_CASE("depth at near and far, and the far plane at 1e6", "[extremes][depth]") {
    const float nearZ = 0.1f, farZ = 1e6f;
    const glm::mat4 proj = glm::perspectiveRH_ZO(glm::radians(60.0f), 1.0f, nearZ, farZ);
    auto quadAt = [&](float d, float colour) {  // a screen-covering quad at view distance d
        std::vector<Attr4<float>> v;
        const float s = 2.0f * d;  // wider than the view at any d (tan 30 < 1)
        for (const auto& [x, y] : {std::pair{-s, -s}, std::pair{s, -s}, std::pair{s, s}, std::pair{-s, -s},
                                   std::pair{s, s}, std::pair{-s, s}}) {
            const glm::vec4 c = proj * glm::vec4(x, y, -d, 1.0f);
            v.push_back(clipVertex(c.x, c.y, c.z, c.w, {colour, colour, colour, 1}));
        }
        return v;
    };
    auto drawBoth = [&](float d0, float d1) {  // d0 first, then d1, depth LESS: the colour seen
        std::vector<Attr4<float>> v = quadAt(d0, 0.25f), second = quadAt(d1, 0.75f);
        v.insert(v.end(), second.begin(), second.end());
        return draw(v, 16, 16, DepthFunc::Less).color.at(8, 8).r;
    };
    SECTION("the near plane") {
        const Drawn n = draw(quadAt(nearZ, 1), 16, 16);
        CHECK(n.stats.pixelsShaded == 256);
        for (float z : n.depth.values()) CHECK((z >= 0.0f && z < 1e-6f));
        CHECK(draw(quadAt(nearZ * 0.999f, 1), 16, 16, DepthFunc::Always).stats.clippedAway == 2);
    }
    SECTION("depth resolution at far = 1e6") {
        CHECK(drawBoth(100.0f, 101.0f) == 0.25f);
        CHECK(drawBoth(101.0f, 100.0f) == 0.75f);
        CHECK(draw(quadAt(1000.0f, 1), 16, 16).depth.at(8, 8) == draw(quadAt(1001.0f, 1), 16, 16).depth.at(8, 8));
        CHECK(drawBoth(1000.0f, 1001.0f) == 0.25f);
        CHECK(drawBoth(1001.0f, 1000.0f) == 0.25f);
        const Drawn half = draw(quadAt(0.5f * farZ, 1), 16, 16);  // still below 1: visible
        CHECK(half.stats.pixelsShaded == 256);
        CHECK(half.depth.at(8, 8) < 1.0f);
    }
    SECTION("the far plane: depth 1 from 0.999 far to 1.1 far, clipped at 2 far") {
        for (float d : {0.999f * farZ, farZ, 1.1f * farZ}) {
            INFO("d = " << d);
            const Drawn less = draw(quadAt(d, 1), 16, 16, DepthFunc::Less);
            CHECK(less.stats.clippedAway == 0);
            CHECK(less.stats.pixelsCovered == 256);
            CHECK(less.stats.pixelsShaded == 0);
            const Drawn lessEqual = draw(quadAt(d, 1), 16, 16, DepthFunc::LessEqual);
            CHECK(lessEqual.stats.pixelsShaded == 256);
            for (float z : lessEqual.depth.values()) CHECK(z == 1.0f);
        }
        CHECK(draw(quadAt(2.0f * farZ, 1), 16, 16, DepthFunc::Always).stats.clippedAway == 2);
    }
}

// ---- targets -------------------------------------------------------------------------

// Expected: 1 .. kMaxTargetSize (8192) a side draws, every pixel of a covering triangle
// exactly once (its sample positions are inside the +-16384 px guard band, so the edge
// functions stay exact: fixed_point.hpp); 8193 is a PipelineError naming the size. The
// command line allows 8192 a side but at most 7680x4320 pixels, and says so. 1x1,
// 4096x4096 and odd sizes against the reference are in test_raster_extremes.cpp.
TEST_CASE("1x1, odd-sized and 8192x8192 targets", "[extremes][raster]") {
    const std::vector<Attr4<float>> v = {clipVertex(-1, -1, 0.5f, 1), clipVertex(3, -1, 0.5f, 1),
                                         clipVertex(-1, 3, 0.5f, 1)};
    SECTION("1x1 and odd sizes: every pixel once, as the reference") {
        for (const auto& [w, h] : {std::pair{1, 1}, std::pair{1, 7}, std::pair{13, 1}, std::pair{67, 35}}) {
            INFO(w << "x" << h);
            CHECK(draw(v, w, h).stats.pixelsCovered == uint64_t(w) * uint64_t(h));
            test::requireEchoMatchesReference(v, w, h);
        }
    }
    SECTION("8192x8192, depth only (256 MB): every pixel once") {
        DepthTarget depth(kMaxTargetSize, kMaxTargetSize);
        depth.clear(1.0f);
        PipelineState state;
        state.raster.cull = CullMode::None;
        const DrawStats s = Pipeline().drawTransformed<Attr4<float>>({nullptr, &depth}, state, v, {}, test::EchoPS{});
        CHECK(s.pixelsCovered == uint64_t(kMaxTargetSize) * uint64_t(kMaxTargetSize));
        for (const auto& [x, y] : {std::pair{0, 0}, std::pair{8191, 0}, std::pair{0, 8191}, std::pair{8191, 8191}})
            CHECK(depth.at(x, y) == 0.5f);
    }
    SECTION("8193 a side is refused") {
        ColorTarget wide(kMaxTargetSize + 1, 1);
        CHECK_THROWS_WITH(Pipeline().drawTransformed<Attr4<float>>({&wide, nullptr}, {}, v, {}, test::EchoPS{}),
                          Catch::Contains("target 8193x1 outside 1..8192"));
    }
    SECTION("the command line refuses 8192x8192 and 0 sides with one line naming --size") {
        for (const char* size : {"8192x8192", "8193x1", "0x1"}) {
            std::ostringstream out, err;
            CHECK(app::run({"render", "--size", size, "--out", "/tmp/tileshade_extremes_never.png"}, out, err) == 2);
            CHECK_THAT(err.str(), Catch::StartsWith("tileshade: ") && Catch::Contains("--size"));
        }
    }
}

// ---- shader arithmetic ---------------------------------------------------------------

// Expected: R2 on both lane types, in both operand positions (regression: vmax(0, NaN)
// and vmin(1, NaN) returned NaN, so the rule held only for a NaN first operand, the
// form every call site happens to use); so saturate(NaN) = 0 and saturate(+-Inf) is
// 1 or 0.
TEST_CASE("min, max and saturate with NaN follow D3D11", "[extremes][lanes]") {
    CHECK(vmax(kNaN, 2.0f) == 2.0f);
    CHECK(vmax(2.0f, kNaN) == 2.0f);
    CHECK(vmin(kNaN, -3.0f) == -3.0f);
    CHECK(vmin(-3.0f, kNaN) == -3.0f);
    CHECK(std::isnan(vmax(kNaN, kNaN)));
    CHECK(saturate(kNaN) == 0.0f);
    CHECK(saturate(kInf) == 1.0f);
    CHECK(saturate(-kInf) == 0.0f);
    const float a[kLanes] = {kNaN, 1, kNaN, -kInf, 5, kNaN, 0.5f, 2};
    const float b[kLanes] = {1, kNaN, kNaN, 0, -kInf, 7, kNaN, 3};
    const FloatV va(a, stdx::element_aligned), vb(b, stdx::element_aligned);
    const FloatV mx = vmax(va, vb), mn = vmin(va, vb), sat = saturate(va);
    for (int i = 0; i < kLanes; ++i) {
        INFO("lane " << i);
        const float sx = vmax(a[i], b[i]), sn = vmin(a[i], b[i]);
        CHECK((float(mx[i]) == sx || (std::isnan(float(mx[i])) && std::isnan(sx))));
        CHECK((float(mn[i]) == sn || (std::isnan(float(mn[i])) && std::isnan(sn))));
        CHECK(float(sat[i]) == saturate(a[i]));
    }
    CHECK(float(mx[1]) == 1.0f);
    CHECK(float(mn[5]) == 7.0f);
    CHECK(float(mx[6]) == 0.5f);
}

// Expected: HLSL normalize(0) is 0 * rsqrt(0) = 0 * Inf = NaN; tileshade returns the
// zero vector (lanes.hpp), so a degenerate normal lights nothing instead of poisoning
// the image. A vector whose squared length underflows to 0 (below ~1e-23) is treated
// the same; one whose squared length overflows (above ~1.8e19) gives 0, exactly as
// HLSL's x * rsqrt(Inf) = x * 0; NaN stays NaN (R1).
TEST_CASE("normalising a zero vector gives the zero vector", "[extremes][lanes]") {
    auto isZero = [](const Vec3<float>& v) { return v.x == 0.0f && v.y == 0.0f && v.z == 0.0f; };
    CHECK(isZero(normalize(Vec3<float>{0, 0, 0})));
    CHECK(isZero(normalize(Vec3<float>{-0.0f, 0, -0.0f})));
    CHECK(isZero(normalize(Vec3<float>{1e-23f, 0, 0})));
    CHECK(isZero(normalize(Vec3<float>{1e20f, 0, 0})));
    // The smallest lengths whose square is still a normal float: unit length to an ulp.
    CHECK(std::fabs(normalize(Vec3<float>{1e-18f, 0, 0}).x - 1.0f) <= 0x1p-23f);
    CHECK(std::isnan(normalize(Vec3<float>{kNaN, 0, 0}).x));
    const Vec3<FloatV> lanes{FloatV([](int i) { return i % 2 ? 3.0f : 0.0f; }), FloatV(0.0f),
                             FloatV([](int i) { return i % 2 ? 4.0f : 0.0f; })};
    const Vec3<FloatV> n = normalize(lanes);
    for (int i = 0; i < kLanes; ++i) {
        CHECK(float(n.x[i]) == (i % 2 ? 0.6f : 0.0f));
        CHECK(float(n.z[i]) == (i % 2 ? 0.8f : 0.0f));
    }
}

// Expected: a point light at the fragment itself (distance 0) has no direction, so it
// adds no diffuse or specular term, only its ambient; finite even with pure inverse-
// square attenuation (c = 0), where 1/0 = Inf would meet the zero diffuse term as
// 0 * Inf = NaN (R1). Regression: lights.hpp now skips attenuation at distance 0.
TEST_CASE("a light at distance 0 adds only its ambient", "[extremes][lighting]") {
    Light l;
    l.position = {1.0f, 2.0f, 3.0f};
    l.ambient = {0.125f, 0.25f, 0.5f};
    l.specular = {1.0f, 1.0f, 1.0f};
    const Vec3<float> p{1.0f, 2.0f, 3.0f}, n{0, 1, 0}, toEye{0, 1, 0}, albedo{1, 1, 1};
    for (float c : {1.0f, 0.0f}) {
        INFO("attenuation constant " << c);
        l.attenuationConstant = c;
        l.attenuationQuadratic = 1.0f;
        const LightTerms<float> t = lightTerms(l, p, n, toEye, albedo);
        CHECK(t.direct.x == 0.0f);
        CHECK(t.direct.y == 0.0f);
        CHECK(t.direct.z == 0.0f);
        CHECK(t.ambient.z == 0.5f);
    }
    // A hair away it lights fully again: N.L = 1, attenuation 1 / (0 + d^2) is finite.
    const LightTerms<float> t = lightTerms(l, Vec3<float>{1.0f, 2.0f - 1e-3f, 3.0f}, n, toEye, albedo);
    CHECK(std::isfinite(t.direct.x));
    CHECK(t.direct.x > 1e5f);
}

// Expected, per light parameter. In the pixel stage (IEEE, R1 and R2): a NaN position
// makes the distance NaN, so the distance test (d > 0) fails and the light adds only its
// ambient; an infinite position makes the direction NaN (Inf * 0 in normalize) and the
// attenuation 1 / (c + 0 * Inf + ...) NaN, so the direct term is NaN, as the same HLSL
// would give; a NaN colour would make the pixel NaN. That is why the scene
// refuses both before drawing: checkLights (scene/lighting.hpp), called by every frame
// through MainScene::prepareShadowMaps, throws InputError naming the light and the
// parameter; range may be +Inf (no cut-off); the shadow bias must be finite.
TEST_CASE("NaN and Inf in light parameters: ambient only in the shader, refused by the scene",
          "[extremes][lighting]") {
    const Vec3<float> p{0, 0, 0}, n{0, 1, 0}, toEye{0, 1, 0}, albedo{1, 1, 1};
    for (float bad : {kNaN, kInf, -kInf}) {
        Light l;
        l.position = {0.0f, bad, 0.0f};
        l.ambient = {0.25f, 0.25f, 0.25f};
        const LightTerms<float> t = lightTerms(l, p, n, toEye, albedo);
        if (std::isnan(bad)) CHECK(t.direct.x == 0.0f);
        else CHECK(std::isnan(t.direct.y));
        CHECK(t.ambient.x == 0.25f);
    }
    auto refused = [](auto edit, const std::string& what) {
        LightSet set;
        set.add(Light{});
        set.add(Light{});
        edit(set.lights[1]);
        INFO(what);
        CHECK_THROWS_AS(checkLights(set), InputError);
        CHECK_THROWS_WITH(checkLights(set), Catch::Contains("light 1: ") && Catch::Contains(what));
    };
    refused([](Light& l) { l.position.x = kNaN; }, "position");
    refused([](Light& l) { l.direction.z = kInf; }, "direction");
    refused([](Light& l) { l.diffuse.y = kNaN; }, "colour");
    refused([](Light& l) { l.specular.x = -kInf; }, "colour");
    refused([](Light& l) { l.specularPower = kNaN; }, "specular power");
    refused([](Light& l) { l.specularPower = 0.0f; }, "specular power");
    refused([](Light& l) { l.attenuationLinear = kInf; }, "attenuation");
    refused([](Light& l) { l.range = kNaN; }, "range");
    LightSet ok;
    ok.add(Light{});  // range +Inf by default
    CHECK_NOTHROW(checkLights(ok));

    MainScene scene;
    scene.lights.lights[0].diffuse.x = kNaN;
    CHECK_THROWS_WITH(scene.prepareShadowMaps(), Catch::Contains("light 0: a colour is not finite"));
    scene.lights = mainSceneLights();
    scene.shadowBias = kNaN;
    CHECK_THROWS_WITH(scene.prepareShadowMaps(), Catch::Contains("shadow bias"));
}

// Expected: the seed's test is lit when depth - bias < the map's depth (strict). So with
// bias 0 a fragment at exactly the stored depth (the caster itself) is in its own shadow:
// acne, by design of the test rather than by rounding. Any bias above the depth error
// lights it (0.002 is the scene's, shadow_shader.hpp derives it). A huge bias (1e30,
// +Inf) lights everything: no shadows at all. A negative huge bias shadows every
// fragment inside the map; outside the map is always lit. NaN is refused by the scene
// (previous case).
TEST_CASE("shadow bias 0 and huge", "[extremes][shadow]") {
    // Identity matrix: world (x, y, z) is the light's clip space; a 2x2 map holding depth 0.5.
    ShadowBinding b;
    b.map = Texture2D::fromFloat(2, 2, std::vector<Rgba>(4, Rgba{1, 1, 1, 0.5f}));
    auto lit = [&](float z, float bias) { return shadowTest(b, Vec3<float>{0.25f, 0.25f, z}, bias).lit; };
    CHECK_FALSE(lit(0.5f, 0.0f));  // on the caster: self-shadowed with bias 0
    CHECK(lit(0.5f, kShadowBias));
    CHECK(lit(0.4999f, 0.0f));     // in front of the caster
    CHECK_FALSE(lit(0.9f, kShadowBias));  // behind it: shadowed
    CHECK(lit(0.9f, 1e30f));
    CHECK(lit(0.9f, kInf));
    CHECK_FALSE(lit(0.1f, -1e30f));
    CHECK(shadowTest(b, Vec3<float>{3.0f, 0.0f, 0.9f}, -1e30f).lit);  // outside the map
}

// ---- textures ------------------------------------------------------------------------

// Expected (R6): D3D11 guarantees wrap's precision only within [-10, 10]; tileshade's
// sampler (sampler.hpp) wraps the integer texel index exactly (fmod of the float index,
// never a cast of an unbounded value) and takes the weights from what float keeps. At
// u = 1e7 every float is an integer, so u * W is exact for W a power of two and the
// wrapped texel is the exact one (texel 0, fraction 0); for W = 3, 3 * (1e7 + 1) rounds
// to an even number and the texel is the rounded product's (1, not the exact 0), still
// in range. Drawn: a quad whose uv runs from 1e7 to 1e7 + 1 samples texel 0 at every
// pixel. NaN and Inf uv act as 0 on that axis (sampler.hpp's choice; the sampler tests
// in test_texture.cpp cover every mode and magnitude up to FLT_MAX).
TEST_CASE("texture coordinates of 1e7 with wrap", "[extremes][texture]") {
    std::vector<Rgba> texels(16);
    for (int i = 0; i < 16; ++i) texels[size_t(i)] = {float(i % 4) / 4.0f, float(i / 4) / 4.0f, 0.5f, 1.0f};
    const Texture2D t4 = Texture2D::fromFloat(4, 4, texels);
    const Texture2D t3 = Texture2D::fromFloat(3, 1, {{0, 0, 0, 1}, {1, 0, 0, 1}, {2, 0, 0, 1}});
    auto s = [](const Texture2D& t, Filter f, float u, float v) {
        const Vec4<float> c = sample(t, Sampler::make(f, AddressMode::Wrap), Vec2<float>{u, v});
        return Rgba{c.x, c.y, c.z, c.w};
    };
    for (Filter f : {Filter::Point, Filter::Bilinear}) {
        CHECK(s(t4, f, 1e7f, 1e7f) == t4.fetch(0, 0));
        CHECK(s(t4, f, 1e7f + 1.0f, -1e7f) == t4.fetch(0, 0));
        CHECK(s(t3, f, 1e7f + 1.0f, 0.5f).r == 1.0f);  // the rounded product's texel
        CHECK(s(t4, f, 9.625f, 0.125f) == t4.fetch(2, 0));  // inside [-10, 10]: exact
        const Rgba nanU = s(t4, f, kNaN, 0.375f), zeroU = s(t4, f, 0.0f, 0.375f);
        CHECK(std::memcmp(&nanU, &zeroU, sizeof(Rgba)) == 0);
    }
    const float u0 = 1e7f, u1 = 1e7f + 1.0f;
    const std::vector<Attr4<float>> quad = {
        clipVertex(-1, -1, 0.5f, 1, {u0, u0, 0, 0}), clipVertex(1, -1, 0.5f, 1, {u1, u0, 0, 0}),
        clipVertex(1, 1, 0.5f, 1, {u1, u1, 0, 0}),   clipVertex(-1, -1, 0.5f, 1, {u0, u0, 0, 0}),
        clipVertex(1, 1, 0.5f, 1, {u1, u1, 0, 0}),   clipVertex(-1, 1, 0.5f, 1, {u0, u1, 0, 0})};
    ColorTarget target(24, 16);
    target.clear({0, 0, 0, 0});
    PipelineState state;
    state.raster.cull = CullMode::None;
    const DrawStats st = Pipeline().drawTransformed<Attr4<float>>({&target, nullptr}, state, quad, {}, SamplePS{&t4});
    CHECK(st.pixelsShaded == 24u * 16u);
    for (const Rgba& p : target.texels()) CHECK(p == t4.fetch(0, 0));
}

// ---- tessellation --------------------------------------------------------------------

// Expected (R5), per partitioning, the segments of a uniform quad patch ((n + 1)^2
// points, 2 n^2 triangles) at each boundary: 0, -0, NaN and -Inf cull; 1e-30 and 0.5 are
// > 0, so they clamp to the minimum (1, or 2 for fractional_even); 1 and just above 1;
// the pow2 steps 2, 2.0001, 4.0001, 32.0001; the odd/even boundaries 3 / 3.0001 and
// 2 / 2.0001; 63 / 63.5; 64 and anything above (64.0001, Inf, FLT_MAX) clamp to 64 (63
// for fractional_odd). A NaN inside factor does not cull; it clamps to the minimum
// (R2). The pipeline's own cases (a culled patch is counted, 64.0001 and Inf render as
// 64) are the [tess][extremes] cases of test_tess_pipeline.cpp; the command line refuses
// --tess nan, 0.5 and 64.0001 ("finite, 1..64").
TEST_CASE("tess factors at every boundary", "[extremes][tessellator]") {
    using P = Partitioning;
    struct Row {
        float factor;
        int integer, pow2, odd, even;  // segments; 0 = culled
    };
    const Row rows[] = {
        {0.0f, 0, 0, 0, 0},      {-0.0f, 0, 0, 0, 0},     {kNaN, 0, 0, 0, 0},       {-kInf, 0, 0, 0, 0},
        {1e-30f, 1, 1, 1, 2},    {0.5f, 1, 1, 1, 2},      {1.0f, 1, 1, 1, 2},       {1.0001f, 2, 2, 3, 2},
        {2.0f, 2, 2, 3, 2},      {2.0001f, 3, 4, 3, 4},   {3.0f, 3, 4, 3, 4},       {3.0001f, 4, 4, 5, 4},
        {4.0001f, 5, 8, 5, 6},   {32.0001f, 33, 64, 33, 34}, {63.0f, 63, 64, 63, 64}, {63.5f, 64, 64, 63, 64},
        {64.0f, 64, 64, 63, 64}, {64.0001f, 64, 64, 63, 64}, {kInf, 64, 64, 63, 64},  {FLT_MAX, 64, 64, 63, 64},
    };
    for (const Row& r : rows) {
        const std::pair<P, int> modes[] = {{P::Integer, r.integer}, {P::Pow2, r.pow2}, {P::FractionalOdd, r.odd},
                                           {P::FractionalEven, r.even}};
        for (const auto& [mode, n] : modes) {
            INFO("factor " << r.factor << " partitioning " << int(mode));
            TessellatedPatch patch;
            const bool drawn = tessellateQuad({{r.factor, r.factor, r.factor, r.factor}, {r.factor, r.factor}}, mode,
                                              OutputTopology::TriangleCW, patch);
            CHECK(drawn == (n > 0));
            CHECK(patch.points.size() == size_t((n + 1) * (n + 1)) * (n > 0 ? 1 : 0));
            CHECK(patch.indices.size() == size_t(3 * 2 * n * n));
            if (n > 0 && (mode == P::Integer || mode == P::Pow2)) CHECK(effectiveTessFactor(r.factor, mode) == float(n));
            if (n == 0) CHECK(effectiveTessFactor(r.factor, mode) == 0.0f);
        }
    }
    // NaN inside factors clamp, they do not cull: the same patch as inside factors at the minimum.
    for (P mode : {P::Integer, P::Pow2, P::FractionalOdd, P::FractionalEven}) {
        TessellatedPatch withNaN, atMinimum;
        CHECK(tessellateQuad({{4, 4, 4, 4}, {kNaN, kNaN}}, mode, OutputTopology::TriangleCW, withNaN));
        CHECK(tessellateQuad({{4, 4, 4, 4}, {1e-30f, 1e-30f}}, mode, OutputTopology::TriangleCW, atMinimum));
        CHECK(withNaN.points.size() == atMinimum.points.size());
        CHECK(withNaN.indices == atMinimum.indices);
    }
    for (const char* tess : {"nan", "0.5", "64.0001", "-inf"}) {
        std::ostringstream out, err;
        CHECK(app::run({"render", "--tess", tess, "--out", "/tmp/tileshade_extremes_never.png"}, out, err) == 2);
        CHECK_THAT(err.str(), Catch::Contains("--tess"));
    }
}
