// The rasteriser at its extremes: non-finite positions, vertices behind the eye and
// at w -> 0, clip coordinates of 1e8, depth exactly at near and far, tiny and large
// targets. Each case states what D3D11 (and so tileshade) does.
#include <catch2/catch.hpp>

#include <cmath>
#include <limits>

#include "raster/pipeline.hpp"
#include "tests/echo_draw.hpp"
#include "tests/test_support.hpp"

using namespace ts;
using test::Attr4;

namespace {

Attr4<float> clipVertex(float x, float y, float z, float w, Vec4<float> attr = {1, 1, 1, 1}) {
    return {{x, y, z, w}, attr};
}

bool allFinite(const ColorTarget& c) {
    for (const Rgba& p : c.texels())
        if (!std::isfinite(p.r) || !std::isfinite(p.g) || !std::isfinite(p.b) || !std::isfinite(p.a)) return false;
    return true;
}

using Result = test::EchoDrawn;

Result drawWith(const std::vector<Attr4<float>>& v, int width, int height, DepthFunc func = DepthFunc::Less,
                float clearDepth = 1.0f) {
    return test::drawEcho(v, width, height, {}, {func, ShadePath::Simd, clearDepth});
}

}  // namespace

TEST_CASE("NaN and Inf positions drop the triangle, counted, and nothing else", "[raster][extremes]") {
    const float nan = std::numeric_limits<float>::quiet_NaN(), inf = std::numeric_limits<float>::infinity();
    std::vector<Attr4<float>> v;
    const float bad[] = {nan, inf, -inf};
    for (float b : bad)
        for (int component = 0; component < 4; ++component) {
            Attr4<float> corner = clipVertex(0.5f, 0.5f, 0.5f, 1.0f);
            (&corner.svPosition.x)[component] = b;
            v.insert(v.end(), {clipVertex(-1, -1, 0.5f, 1), clipVertex(1, -1, 0.5f, 1), corner});
        }
    v.insert(v.end(), {clipVertex(-1, -1, 0.5f, 1), clipVertex(1, -1, 0.5f, 1), clipVertex(0, 1, 0.5f, 1)});
    const Result r = drawWith(v, 64, 48);
    CHECK(r.stats.droppedNonFinite == 12);
    CHECK(r.stats.trianglesRasterised == 1);
    CHECK(r.stats.pixelsCovered > 0);
    CHECK(allFinite(r.color));
}

TEST_CASE("vertices behind the eye and at w near 0 are clipped; no NaN reaches the target", "[raster][extremes]") {
    // A ground plane through the eye's position, extending behind it: typical of a
    // camera standing on a large floor.
    const float tiny = 1e-30f;
    const std::vector<Attr4<float>> v = {
        clipVertex(-2, -1, 0.5f, 1), clipVertex(2, -1, -3, -2, {2, 2, 2, 2}), clipVertex(0, 1, 0.9f, 1),
        clipVertex(-1, -1, 0.0f, tiny), clipVertex(1, -1, 0.5f, 1), clipVertex(0, 1, 0.5f, 1),
        clipVertex(-1, -1, 0.0f, 0.0f), clipVertex(1, -1, 0.0f, -0.0f), clipVertex(0, 1, 0.5f, 1),
        clipVertex(0, 0, -1, -1), clipVertex(1, 0, -1, -1), clipVertex(0, 1, -1, -1)};  // wholly behind
    const Result r = drawWith(v, 96, 64);
    CHECK(allFinite(r.color));
    CHECK(r.stats.clippedAway == 1);
    CHECK(r.stats.clipped >= 2);
    for (float d : r.depth.values()) CHECK((d >= 0.0f && d <= 1.0f));
    test::requireEchoMatchesReference(v, 96, 64);
}

TEST_CASE("clip coordinates of 1e8 are clipped to the guard band and cover the screen once", "[raster][extremes]") {
    const float big = 1e8f;
    // Two triangles forming a quad far larger than the screen.
    const std::vector<Attr4<float>> v = {clipVertex(-big, -big, 0.5f, 1), clipVertex(big, -big, 0.5f, 1),
                                         clipVertex(big, big, 0.5f, 1),   clipVertex(-big, -big, 0.5f, 1),
                                         clipVertex(big, big, 0.5f, 1),   clipVertex(-big, big, 0.5f, 1)};
    const Result r = drawWith(v, 77, 53, DepthFunc::Always);
    CHECK(r.stats.pixelsCovered == 77u * 53u);  // every pixel, exactly once
    CHECK(allFinite(r.color));
    test::requireEchoMatchesReference(v, 77, 53);
}

TEST_CASE("depth exactly at near and far", "[raster][extremes]") {
    auto quadAt = [](float z) {  // full-screen quad at NDC depth z
        return std::vector<Attr4<float>>{clipVertex(-1, -1, z, 1), clipVertex(1, -1, z, 1), clipVertex(1, 1, z, 1),
                                         clipVertex(-1, -1, z, 1), clipVertex(1, 1, z, 1), clipVertex(-1, 1, z, 1)};
    };
    SECTION("z = 0 is inside the near plane and writes depth 0") {
        const Result r = drawWith(quadAt(0.0f), 16, 16);
        CHECK(r.stats.pixelsShaded == 256);
        for (float d : r.depth.values()) CHECK(d == 0.0f);
    }
    SECTION("z = w is inside the far plane: it fails LESS against a cleared 1 and passes LESS_EQUAL") {
        CHECK(drawWith(quadAt(1.0f), 16, 16, DepthFunc::Less).stats.pixelsShaded == 0);
        CHECK(drawWith(quadAt(1.0f), 16, 16, DepthFunc::LessEqual).stats.pixelsShaded == 256);
    }
    SECTION("just past far or near is clipped away") {
        CHECK(drawWith(quadAt(1.0001f), 16, 16, DepthFunc::Always).stats.clippedAway == 2);
        CHECK(drawWith(quadAt(-0.0001f), 16, 16, DepthFunc::Always).stats.clippedAway == 2);
    }
}

TEST_CASE("1x1, 4096x4096 and odd-sized targets", "[raster][extremes]") {
    const auto [w, h] = GENERATE(std::pair{1, 1}, std::pair{4096, 4096}, std::pair{65, 1}, std::pair{1, 129},
                                 std::pair{63, 65});
    const std::vector<Attr4<float>> v = {clipVertex(-1, -1, 0.5f, 1), clipVertex(3, -1, 0.5f, 1),
                                         clipVertex(-1, 3, 0.5f, 1)};  // one triangle over the whole screen
    const Result r = drawWith(v, w, h);
    CHECK(r.stats.pixelsCovered == uint64_t(w) * uint64_t(h));
    if (w * h < 100000) test::requireEchoMatchesReference(v, w, h);
}

TEST_CASE("misuse of the API is a clear check failure", "[raster][extremes]") {
    Pipeline pipeline;
    ColorTarget color(8, 8);
    DepthTarget depth(9, 8);
    const std::vector<Attr4<float>> v = {clipVertex(0, 0, 0.5f, 1), clipVertex(1, 0, 0.5f, 1), clipVertex(0, 1, 0.5f, 1)};
    const std::vector<uint32_t> badIndex = {0, 1, 3};
    CHECK_THROWS_WITH(pipeline.drawTransformed<Attr4<float>>({&color, nullptr}, {}, v, badIndex, test::EchoPS{}),
                      Catch::Contains("index 3 >= vertex count 3"));
    CHECK_THROWS_WITH(pipeline.drawTransformed<Attr4<float>>({&color, &depth}, {}, v, {}, test::EchoPS{}),
                      Catch::Contains("differ in size"));
    CHECK_THROWS_AS(pipeline.drawTransformed<Attr4<float>>({}, {}, v, {}, test::EchoPS{}), PipelineError);
}

TEST_CASE("bad indices in several chunks: the first in the buffer is named, on any thread count",
          "[raster][extremes]") {
    // Chunks of triangles check their own indices in parallel; the error must still name
    // the first bad index of the buffer, whichever chunk's check finishes first.
    Pipeline pipeline;
    ColorTarget color(16, 16);
    const std::vector<Attr4<float>> v = {clipVertex(0, 0, 0.5f, 1), clipVertex(1, 0, 0.5f, 1), clipVertex(0, 1, 0.5f, 1)};
    std::vector<uint32_t> indices;
    for (int t = 0; t < 4 * kChunkTriangles; ++t) indices.insert(indices.end(), {0, 1, 2});
    indices[size_t(3 * (kChunkTriangles + 7) + 2)] = 1000;      // chunk 1, last index of its triangle
    indices[size_t(3 * (3 * kChunkTriangles + 1))] = 2000;      // chunk 3
    indices[size_t(3 * (kChunkTriangles + 9) + 1)] = 3000;      // chunk 1, later
    indices.back() = 4000;                                      // the last index of all
    for (const int threads : {1, 2})
        for (int repeat = 0; repeat < 20; ++repeat)
            test::withThreads(threads, [&] {
                CHECK_THROWS_WITH(pipeline.drawTransformed<Attr4<float>>({&color, nullptr}, {}, v, indices,
                                                                         test::EchoPS{}),
                                  Catch::Contains("index 1000 >= vertex count 3"));
            });
    indices[size_t(3 * (kChunkTriangles + 7) + 2)] = 2;
    indices[size_t(3 * (kChunkTriangles + 9) + 1)] = 1;
    indices[size_t(3 * (3 * kChunkTriangles + 1))] = 0;
    CHECK_THROWS_WITH(pipeline.drawTransformed<Attr4<float>>({&color, nullptr}, {}, v, indices, test::EchoPS{}),
                      Catch::Contains("index 4000 >= vertex count 3"));
    indices.back() = 2;
    CHECK_NOTHROW(pipeline.drawTransformed<Attr4<float>>({&color, nullptr}, {}, v, indices, test::EchoPS{}));
}

TEST_CASE("a vertex at w = 0 clipped only by the w plane yields no NaN (fuzz finding)", "[raster][extremes]") {
    // tests/fuzz/findings/raster_clip_w0_nan: the intersection parameter rounds to 1.
    const std::vector<Attr4<float>> v = {clipVertex(-1, -1, 0.5f, 1), clipVertex(1, -1, 0.5f, 1),
                                         clipVertex(0, 0, 0, 0)};
    const Result r = drawWith(v, 64, 48);
    CHECK(r.stats.clipped == 1);
    CHECK(allFinite(r.color));
    for (float d : r.depth.values()) CHECK((d >= 0.0f && d <= 1.0f));
    test::requireEchoMatchesReference(v, 64, 48);
}

TEST_CASE("a clipped polygon that would snap outside the guard band is dropped (fuzz finding)", "[raster][extremes]") {
    // tests/fuzz/corpus/raster/regression_clip_w_span: w from 1e-30 to 1e30. The far
    // plane's intersection rounds onto the outside vertex with w cancelled to 0, and the
    // polygon left after the w plane has x/w near 1e30: snapping it converted Inf to int
    // (UBSan: raster/fixed_point.hpp). Such a polygon is dropped, by the reference too.
    const std::vector<Attr4<float>> v = {clipVertex(-1, -1, 0.5f, 2.0f), clipVertex(1, -1, 0.5f, 1e-30f),
                                         clipVertex(0, 1, 0.5f, 1e30f)};
    // Since clip.hpp computes each crossing from 2x2 determinants in double, w no longer
    // cancels there and the polygon is drawn; the guard-band check (setup.hpp,
    // snapsInsideGuardBand) stays for whatever still would snap outside. Either way:
    // finite, depth in range, the reference's pixels.
    const Result r = drawWith(v, 32, 32);
    CHECK(r.stats.clipped == 1);
    CHECK(allFinite(r.color));
    for (float d : r.depth.values()) CHECK((d >= 0.0f && d <= 1.0f));
    test::requireEchoMatchesReference(v, 32, 32);
    // The same triangle with a sane far vertex is still clipped and drawn.
    const std::vector<Attr4<float>> sane = {clipVertex(-1, -1, 0.5f, 2.0f), clipVertex(1, -1, 0.5f, 0.25f),
                                            clipVertex(0, 1, 0.5f, 1.0f)};
    CHECK(drawWith(sane, 32, 32).stats.trianglesRasterised > 0);
    test::requireEchoMatchesReference(sane, 32, 32);
}

TEST_CASE("a -0 varying interpolates to the same bits on both shading paths (fuzz finding)", "[raster][extremes]") {
    // tests/fuzz/findings/raster_simd_scalar_differ: denormal and -0 varyings, so a pixel's
    // (a0 + da1 q1) + da2 q2 is (-0 + -0) + -0 = -0. The SIMD path splatted its constants
    // as 0 + v, which made a0 = -0 into +0 and the pixel +0; the scalar path kept -0.
    const std::vector<Attr4<float>> v = {
        {{0x1.c1d3p-131f, -0.75f, -0.75f, 0.0f}, {1.0f, -0x1p-149f, 0.5f, 0.25f}},
        {{1.0f, 0.75f, 0x1.01fep+1f, -0x1.7ep-142f}, {-0x1.f8p-144f, -0x1.f8p-144f, 0x1.0007ep-130f, 0x1.f8p-144f}},
        {{-0x1.8p-85f, -0x1.a6b5f8p-128f, 0x1.00007ep+1f, 0x1.00017ep+1f}, {0x1.f8p-144f, -0.0f, -0x1.f8p-144f, 0x1.f8p-144f}}};
    const test::EchoDrawn simd = test::drawEcho(v, 33, 61, {}, {DepthFunc::Less, ShadePath::Simd});
    const test::EchoDrawn scalar = test::drawEcho(v, 33, 61, {}, {DepthFunc::Less, ShadePath::Scalar});
    REQUIRE(simd.stats.pixelsShaded > 0);
    INFO(test::firstDifference(simd.color, scalar.color));
    CHECK(test::sameBits(simd.color, scalar.color));
    int negativeZero = 0;
    for (const Rgba& p : simd.color.texels()) negativeZero += p.g == 0.0f && std::signbit(p.g);
    CHECK(negativeZero > 0);  // the case is still exercised
    test::requireEchoMatchesReference(v, 33, 61);
}
