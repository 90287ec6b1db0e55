// The tiled rasteriser against the scalar reference, bit for bit: coverage, depth,
// every varying (echoed as colour) and the final colour, on seeded random triangles
// of every size class and on adversarial sets.
#include <catch2/catch.hpp>

#include <cmath>
#include <cstring>
#include <limits>
#include <random>

#include "raster/pipeline.hpp"
#include "tests/reference_raster.hpp"
#include "tests/test_support.hpp"

using namespace ts;
using test::Attr4;

namespace {

constexpr int kW = 250, kH = 190;  // deliberately not multiples of the tile or block

// A screen-space point (pixels, y down) and depth, lifted to clip space with a
// chosen w so that perspective division is exercised.
Attr4<float> vertexAt(float sx, float sy, float z, float w, const Vec4<float>& attr, int width = kW,
                      int height = kH) {
    const float ndcX = sx / (0.5f * float(width)) - 1.0f;
    const float ndcY = 1.0f - sy / (0.5f * float(height));
    return {{ndcX * w, ndcY * w, z * w, w}, attr};
}

enum class SizeClass { SubPixel, Small, Medium, Large, Huge, Sliver };

std::vector<Attr4<float>> randomTriangles(std::mt19937& rng, int count) {
    std::uniform_real_distribution<float> unit(0.0f, 1.0f), attr(-10.0f, 10.0f), wDist(0.5f, 4.0f);
    std::vector<Attr4<float>> v;
    for (int t = 0; t < count; ++t) {
        const auto cls = SizeClass(rng() % 6);
        const float extent = cls == SizeClass::SubPixel ? 1.0f
                             : cls == SizeClass::Small  ? 8.0f
                             : cls == SizeClass::Medium ? 64.0f
                             : cls == SizeClass::Large  ? 400.0f
                             : cls == SizeClass::Huge   ? 6000.0f
                                                        : 300.0f;
        const float cx = unit(rng) * kW, cy = unit(rng) * kH;
        float px[3], py[3];
        for (int i = 0; i < 3; ++i) {
            px[i] = cx + (unit(rng) - 0.5f) * extent;
            py[i] = cy + (unit(rng) - 0.5f) * extent;
        }
        if (cls == SizeClass::Sliver) {  // a long edge with the third vertex within a pixel of it
            const float s = unit(rng);
            px[2] = px[0] + (px[1] - px[0]) * s + (unit(rng) - 0.5f);
            py[2] = py[0] + (py[1] - py[0]) * s + (unit(rng) - 0.5f);
        }
        for (int i = 0; i < 3; ++i)
            v.push_back(vertexAt(px[i], py[i], unit(rng), wDist(rng), {attr(rng), attr(rng), attr(rng), attr(rng)}));
    }
    return v;
}

// Triangles of 1 to 12 pixels packed over the whole target and past its edges, as a
// dense mesh's are: each lane block is touched by several, and many blocks of a
// triangle's window are not covered by it.
std::vector<Attr4<float>> denseSmallTriangles(std::mt19937& rng, int count) {
    std::uniform_real_distribution<float> unit(0.0f, 1.0f), size(1.0f, 12.0f), wDist(0.5f, 4.0f);
    std::vector<Attr4<float>> v;
    for (int t = 0; t < count; ++t) {
        const float cx = unit(rng) * float(kW + 8) - 4.0f, cy = unit(rng) * float(kH + 8) - 4.0f, extent = size(rng);
        for (int i = 0; i < 3; ++i)
            v.push_back(vertexAt(cx + (unit(rng) - 0.5f) * extent, cy + (unit(rng) - 0.5f) * extent, unit(rng),
                                 wDist(rng), {}));
    }
    return v;
}

struct Frame {
    ColorTarget color{kW, kH};
    DepthTarget depth{kW, kH};
    void clear() {
        color.clear({0.25f, 0.5f, 0.75f, 1.0f});
        depth.clear(1.0f);
    }
};

// Draws `verts` with the tiled path (both shading paths) and the reference; checks all
// three agree to the bit.
void compareWithReference(const std::vector<Attr4<float>>& verts, const std::vector<uint32_t>& indices, CullMode cull,
                          DepthFunc func = DepthFunc::Less, BlendMode blend = BlendMode::Opaque,
                          uint8_t writeMask = kWriteAll) {
    Pipeline pipeline;
    Frame simd, scalar, ref;
    simd.clear();
    scalar.clear();
    ref.clear();
    PipelineState state;
    state.raster.cull = cull;
    state.depth.func = func;
    state.blend = {blend, writeMask};
    state.path = ShadePath::Simd;
    pipeline.drawTransformed<Attr4<float>>({&simd.color, &simd.depth}, state, verts, indices, test::EchoPS{});
    state.path = ShadePath::Scalar;
    pipeline.drawTransformed<Attr4<float>>({&scalar.color, &scalar.depth}, state, verts, indices, test::EchoPS{});
    ref::RefState rs{cull, func, true, blend, writeMask};
    ref::draw<Attr4<float>>(std::span<const Attr4<float>>(verts), std::span<const uint32_t>(indices), rs,
                            test::EchoPS{}, &ref.color, &ref.depth);
    INFO("simd vs reference: " << test::firstDifference(simd.color, ref.color));
    CHECK(test::sameBits(simd.color, ref.color));
    CHECK(test::sameBits(simd.depth, ref.depth));
    INFO("scalar vs simd: " << test::firstDifference(scalar.color, simd.color));
    CHECK(test::sameBits(scalar.color, simd.color));
    CHECK(test::sameBits(scalar.depth, simd.depth));
}

}  // namespace

TEST_CASE("tiled path equals the reference on 10,000 random triangles", "[raster][reference]") {
    const uint32_t seed = GENERATE(1u, 2u, 3u, 4u);
    std::mt19937 rng(seed);
    for (int batch = 0; batch < 25; ++batch) {
        const auto verts = randomTriangles(rng, 100);
        const CullMode cull = batch % 3 == 0 ? CullMode::Back : batch % 3 == 1 ? CullMode::None : CullMode::Front;
        compareWithReference(verts, {}, cull, batch % 2 ? DepthFunc::Less : DepthFunc::LessEqual);
    }
}

TEST_CASE("tiled path equals the reference with blending and write masks", "[raster][reference]") {
    std::mt19937 rng(99);
    for (int batch = 0; batch < 8; ++batch) {
        auto verts = randomTriangles(rng, 50);
        for (auto& v : verts) v.attr.w = std::fabs(v.attr.w) / 10.0f;  // alpha in [0, 1]
        compareWithReference(verts, {}, CullMode::None, DepthFunc::Always, BlendMode::Alpha,
                             uint8_t(batch % 2 ? kWriteRGB : kWriteR | kWriteA));
    }
}

TEST_CASE("small triangles sharing pixel-stage calls are written in draw order", "[raster][reference][packing]") {
    // The tile loop hands the partly covered lane blocks of a tile's consecutive
    // triangles to shared pixel-stage calls, each lane with its own triangle's
    // constants. Overlapping small triangles under Always (the last write wins) and
    // under alpha blending (each write reads the one before) show any write out of
    // order or any lane shaded with another triangle's constants; the large triangles
    // among them write whole lane blocks directly, which must come after the pixels
    // still pending from the triangles before them. One cluster lies inside a tile, one
    // straddles four (what is pending is written before the tile is left).
    std::mt19937 rng(7);
    std::uniform_real_distribution<float> unit(0.0f, 1.0f), attr(-10.0f, 10.0f);
    std::vector<Attr4<float>> verts;
    auto triangle = [&](float cx, float cy, float extent) {
        for (int i = 0; i < 3; ++i)
            verts.push_back(vertexAt(cx + (unit(rng) - 0.5f) * extent, cy + (unit(rng) - 0.5f) * extent, unit(rng),
                                     0.5f + unit(rng), {attr(rng), attr(rng), attr(rng), unit(rng)}));
    };
    for (const float centre : {32.0f, 64.0f})
        for (int i = 0; i < 600; ++i) {
            if (i % 40 == 20) triangle(centre, centre, 120.0f);
            else triangle(centre - 20.0f + 40.0f * unit(rng), centre - 20.0f + 40.0f * unit(rng), 1.0f + 5.0f * unit(rng));
        }
    compareWithReference(verts, {}, CullMode::None, DepthFunc::Always, BlendMode::Opaque);
    compareWithReference(verts, {}, CullMode::None, DepthFunc::Always, BlendMode::Alpha);
    compareWithReference(verts, {}, CullMode::None, DepthFunc::Less, BlendMode::Opaque);
    compareWithReference(verts, {}, CullMode::None, DepthFunc::LessEqual, BlendMode::Alpha, kWriteRGB);
}

TEST_CASE("dense small triangles equal the reference under every depth test", "[raster][reference][packing]") {
    // A colour draw's small triangles take every lane block of their window through the
    // pending pixels, covered or not, and pass or fail the depth test without a branch;
    // the blocks at the target's right edge (250 is not a multiple of 4) take the
    // per-block path instead. Depth and blending show any pixel written that should
    // not be, or written out of order; the last two batches write opaque colour under
    // a write mask (a shadow map's tint writes RGB only), which pending pixels merge
    // texel by texel.
    std::mt19937 rng(23);
    std::uniform_real_distribution<float> attr(-10.0f, 10.0f), unit(0.0f, 1.0f);
    for (int batch = 0; batch < 8; ++batch) {
        auto verts = denseSmallTriangles(rng, 3000);
        for (auto& v : verts) v.attr = {attr(rng), attr(rng), attr(rng), unit(rng)};
        const DepthFunc func = batch % 3 == 0   ? DepthFunc::Less
                               : batch % 3 == 1 ? DepthFunc::LessEqual
                                                : DepthFunc::Always;
        const BlendMode blend = batch < 3 || batch >= 6 ? BlendMode::Opaque : BlendMode::Alpha;
        const uint8_t writeMask = batch == 6   ? uint8_t(kWriteRGB)
                                  : batch == 7 ? uint8_t(kWriteR | kWriteA)
                                               : uint8_t(kWriteAll);
        compareWithReference(verts, {}, CullMode::None, func, blend, writeMask);
    }
}

TEST_CASE("small triangles drawn twice resolve their depth ties as the depth test says",
          "[raster][reference][packing]") {
    // Every triangle comes twice in one draw, the copy with other attributes: each pixel
    // of the copy ties with the original's depth, so Less keeps the first colour and
    // LessEqual takes the second. Random depths almost never tie, so only this tells the
    // two tests apart on the small-triangle walks.
    std::mt19937 rng(31);
    std::uniform_real_distribution<float> unit(0.0f, 1.0f);
    for (const DepthFunc func : {DepthFunc::Less, DepthFunc::LessEqual}) {
        CAPTURE(int(func));
        auto verts = denseSmallTriangles(rng, 1500);
        for (auto& v : verts) v.attr = {unit(rng), unit(rng), unit(rng), 1.0f};
        const size_t originals = verts.size();
        for (size_t i = 0; i < originals; ++i) {
            Attr4<float> copy = verts[i];
            copy.attr = {unit(rng), unit(rng), unit(rng), 1.0f};
            verts.push_back(copy);
        }
        compareWithReference(verts, {}, CullMode::None, func);
    }
}

TEST_CASE("adversarial: fans around one vertex and shared edges", "[raster][reference]") {
    // A fan of 64 triangles around a vertex on a pixel centre, and one around a vertex
    // on a pixel corner: every spoke is an edge shared by two triangles.
    for (float cx : {125.5f, 125.0f, 125.37f}) {
        std::vector<Attr4<float>> verts;
        std::vector<uint32_t> indices;
        verts.push_back(vertexAt(cx, 95.5f, 0.5f, 1.0f, {1, 2, 3, 4}));
        const int spokes = 64;
        for (int i = 0; i < spokes; ++i) {
            const float a = float(i) * 6.2831853f / float(spokes);
            verts.push_back(vertexAt(cx + 80.0f * std::cos(a), 95.5f + 80.0f * std::sin(a), 0.3f, 2.0f,
                                     {float(i), float(i) * 0.5f, 1.0f, 0.0f}));
        }
        for (int i = 0; i < spokes; ++i) {
            indices.push_back(0);
            indices.push_back(uint32_t(1 + (i + 1) % spokes));
            indices.push_back(uint32_t(1 + i));
        }
        compareWithReference(verts, indices, CullMode::None, DepthFunc::Always);
    }
}

TEST_CASE("adversarial: vertices on pixel centres, collinear and zero-area triangles", "[raster][reference]") {
    std::mt19937 rng(7);
    std::uniform_int_distribution<int> px(-20, kW + 20), py(-20, kH + 20);
    std::vector<Attr4<float>> verts;
    for (int t = 0; t < 2000; ++t) {
        const bool collinear = t % 4 == 0, repeated = t % 4 == 1;
        float x[3], y[3];
        for (int i = 0; i < 3; ++i) {
            x[i] = float(px(rng)) + 0.5f;
            y[i] = float(py(rng)) + 0.5f;
        }
        if (collinear) {
            x[2] = x[0] + 2.0f * (x[1] - x[0]);
            y[2] = y[0] + 2.0f * (y[1] - y[0]);
        }
        if (repeated) {
            x[2] = x[1];
            y[2] = y[1];
        }
        for (int i = 0; i < 3; ++i) verts.push_back(vertexAt(x[i], y[i], 0.5f, 1.0f, {x[i], y[i], float(t), 1.0f}));
    }
    compareWithReference(verts, {}, CullMode::None, DepthFunc::Always);
}

TEST_CASE("adversarial: a grid mesh of shared edges at sub-pixel offsets", "[raster][reference]") {
    const float offset = GENERATE(0.0f, 0.5f, 0.125f, 1.0f / 256.0f);
    std::vector<Attr4<float>> verts;
    std::vector<uint32_t> indices;
    const int n = 13;
    for (int j = 0; j <= n; ++j)
        for (int i = 0; i <= n; ++i)
            verts.push_back(vertexAt(offset + float(i) * 19.3f - 5.0f, offset + float(j) * 15.1f - 3.0f, 0.5f,
                                     1.0f + float(i + j) * 0.1f, {float(i), float(j), 0.0f, 1.0f}));
    for (int j = 0; j < n; ++j)
        for (int i = 0; i < n; ++i) {
            const uint32_t a = uint32_t(j * (n + 1) + i), b = a + 1, c = a + uint32_t(n + 1), d = c + 1;
            indices.insert(indices.end(), {a, b, c, b, d, c});
        }
    compareWithReference(verts, indices, CullMode::None, DepthFunc::Always);
}

namespace {

// A triangle whose legs span about `span` subpixels across and down from vertex 0,
// with vertex 0 a few pixels before a tile corner: the tile holding it then meets the
// triangle in a window of at most 15x15 pixels, which the small-triangle path takes,
// and the opposite edge's E there is the triangle's doubled area, about span^2.
std::vector<Attr4<float>> triangleSpanningFromTileCorner(std::mt19937& rng, float span) {
    std::uniform_real_distribution<float> unit(0.0f, 1.0f), attr(-10.0f, 10.0f);
    const float px = span / 256.0f;  // subpixels to pixels
    const float sx = rng() % 2 ? px : -px, sy = rng() % 2 ? px : -px;
    const int cornerX = 64 * int(1 + rng() % 3), cornerY = 64 * int(1 + rng() % 2);  // inside the 250x190 target
    const float dx = 1.0f + unit(rng) * 14.0f, dy = 1.0f + unit(rng) * 14.0f;
    const float x = float(cornerX) + (sx > 0 ? -dx : dx), y = float(cornerY) + (sy > 0 ? -dy : dy);
    const float a = unit(rng), b = unit(rng);
    const float xs[3] = {x, x + sx, x + sx * a}, ys[3] = {y, y + sy * b, y + sy};
    std::vector<Attr4<float>> v;
    for (int i = 0; i < 3; ++i)
        v.push_back(vertexAt(xs[i], ys[i], unit(rng), 1.0f, {attr(rng), attr(rng), attr(rng), attr(rng)}));
    return v;
}

}  // namespace

TEST_CASE("small windows of triangles at and past the int32 edge limit equal the reference",
          "[raster][reference][smalltri]") {
    // The small path evaluates edges in int32 only when every |A|, |B| <= 2^14
    // subpixels (tile_raster.hpp: SmallTriangleEdges); past that, E could leave int32
    // and the doubles take over. Spans just under, at and over the limit, and up to 4x
    // it, must all match the reference, with and without a colour target. One triangle
    // a draw, so that no other triangle hides a wrongly covered or missed pixel.
    const float span = GENERATE(16380.0f, 16384.0f, 16388.0f, 32768.0f, 65536.0f);
    CAPTURE(span);
    std::mt19937 rng{static_cast<uint32_t>(span)};
    for (int i = 0; i < 40; ++i) {
        const auto verts = triangleSpanningFromTileCorner(rng, span);
        CAPTURE(i);
        compareWithReference(verts, {}, CullMode::None, DepthFunc::LessEqual);

        Pipeline pipeline;
        DepthTarget depthOnly(kW, kH);
        depthOnly.clear(1.0f);
        PipelineState state;
        state.raster.cull = CullMode::None;
        state.depth.func = DepthFunc::LessEqual;
        pipeline.drawTransformed<Attr4<float>>({nullptr, &depthOnly}, state, verts, {}, test::EchoPS{});
        Frame ref;
        ref.clear();
        ref::RefState rs{CullMode::None, DepthFunc::LessEqual, true, BlendMode::Opaque, kWriteAll};
        ref::draw<Attr4<float>>(std::span<const Attr4<float>>(verts), std::span<const uint32_t>(), rs, test::EchoPS{},
                                &ref.color, &ref.depth);
        CHECK(test::sameBits(depthOnly, ref.depth));
    }
}

TEST_CASE("depth-only draws (no colour target) leave the reference's depth", "[raster][reference][depthonly]") {
    // Without a colour target, whole 8x8 blocks inside a triangle take the depth-only
    // block loop: large random triangles make most blocks whole. Small triangles take
    // every lane block of their window through the depth stage, covered or not
    // (tile_raster.hpp), except where the window reaches past the target's last whole
    // block: the dense batches have both.
    std::mt19937 rng(77);
    for (int batch = 0; batch < 18; ++batch) {
        const auto verts = batch < 12 ? randomTriangles(rng, 60) : denseSmallTriangles(rng, 3000);
        const DepthFunc func = batch % 3 == 0   ? DepthFunc::Less
                               : batch % 3 == 1 ? DepthFunc::LessEqual
                                                : DepthFunc::Always;
        CAPTURE(batch, int(func));
        Pipeline pipeline;
        Frame ref;
        ref.clear();
        DepthTarget depthOnly(kW, kH);
        depthOnly.clear(1.0f);
        PipelineState state;
        state.raster.cull = CullMode::None;
        state.depth.func = func;
        const DrawStats st =
            pipeline.drawTransformed<Attr4<float>>({nullptr, &depthOnly}, state, verts, {}, test::EchoPS{});
        ref::RefState rs{CullMode::None, func, true, BlendMode::Opaque, kWriteAll};
        ref::draw<Attr4<float>>(std::span<const Attr4<float>>(verts), std::span<const uint32_t>(), rs, test::EchoPS{},
                                &ref.color, &ref.depth);
        CHECK(test::sameBits(depthOnly, ref.depth));
        // Coverage is counted the same with and without a colour target.
        Frame both;
        both.clear();
        const DrawStats withColour =
            pipeline.drawTransformed<Attr4<float>>({&both.color, &both.depth}, state, verts, {}, test::EchoPS{});
        CHECK(st.pixelsCovered == withColour.pixelsCovered);
        CHECK(st.pixelsShaded == 0);
    }
}

namespace {

// A viewport of power-of-two size at an integer offset, and vertices on the 16.8 grid
// with power-of-two w: the viewport transform is then exact, so the tiled path's
// snapped positions are the reference's (drawn into a viewport-sized target) shifted
// by the offset, and every edge value, depth and varying is the same bits.
struct OffsetViewportCase {
    int targetW, targetH;
    Viewport vp;  // width and height powers of two
};

std::vector<Attr4<float>> smallTrianglesOnGrid(std::mt19937& rng, int count, int vpW, int vpH) {
    std::uniform_int_distribution<int> gx(-8 * 256, (vpW + 8) * 256), gy(-8 * 256, (vpH + 8) * 256);
    std::uniform_int_distribution<int> leg(-5 * 256, 5 * 256), wExp(-1, 2);
    std::uniform_real_distribution<float> unit(0.0f, 1.0f), attr(-10.0f, 10.0f);
    std::vector<Attr4<float>> v;
    for (int t = 0; t < count; ++t) {
        // Mostly a few pixels across (a lane block or two), some up to 40 px.
        const int scale = t % 8 == 0 ? 8 : 1;
        const int ax = gx(rng), ay = gy(rng);
        const int px[3] = {ax, ax + scale * leg(rng), ax + scale * leg(rng)};
        const int py[3] = {ay, ay + scale * leg(rng), ay + scale * leg(rng)};
        for (int i = 0; i < 3; ++i) {
            const float w = std::ldexp(1.0f, wExp(rng));
            const float sx = float(px[i]) / 256.0f, sy = float(py[i]) / 256.0f;
            const float ndcX = sx / (0.5f * float(vpW)) - 1.0f, ndcY = 1.0f - sy / (0.5f * float(vpH));
            v.push_back({{ndcX * w, ndcY * w, unit(rng) * w, w}, {attr(rng), attr(rng), attr(rng), attr(rng)}});
        }
    }
    return v;
}

// Stored values the draw must leave alone outside its viewport, specials included.
float patternDepth(std::mt19937& rng) {
    static const float specials[] = {std::numeric_limits<float>::quiet_NaN(), -0.0f, 0.0f, 1.0f,
                                     std::numeric_limits<float>::infinity(), 1e-40f, -2.0f};
    const uint32_t r = rng();
    return r % 8 < 7 ? std::uniform_real_distribution<float>(0.0f, 1.0f)(rng) : specials[r % 7];
}

}  // namespace

TEST_CASE("small triangles under an offset viewport: partial lane blocks keep the pixels they do not cover",
          "[raster][reference][smalltri]") {
    // The tile loop loads and stores a lane block's depth whole whenever its eight pixels
    // exist, also when the triangle's box or the scissor cuts it: pixels outside either
    // must keep their bits (NaN, -0 and denormals included) while those inside match the
    // reference. Viewport edges at odd offsets cut lane blocks; the second and third
    // cases also run past odd target edges, where lane blocks lose pixels.
    const OffsetViewportCase c = GENERATE(OffsetViewportCase{150, 75, {5, 3, 128, 64}},
                                          OffsetViewportCase{150, 75, {101, 41, 64, 64}},
                                          OffsetViewportCase{37, 21, {1, 1, 32, 32}});
    const bool withColour = GENERATE(true, false);
    const DepthFunc func = GENERATE(DepthFunc::Less, DepthFunc::LessEqual, DepthFunc::Always);
    CAPTURE(c.targetW, c.targetH, c.vp.x, c.vp.y, withColour, int(func));
    std::mt19937 rng(uint32_t(c.vp.x * 131 + c.targetW + int(func) * 7 + withColour));
    const auto verts = smallTrianglesOnGrid(rng, 1500, c.vp.width, c.vp.height);

    ColorTarget colour(c.targetW, c.targetH), refColour(c.vp.width, c.vp.height);
    DepthTarget depth(c.targetW, c.targetH), refDepth(c.vp.width, c.vp.height);
    for (int y = 0; y < c.targetH; ++y)
        for (int x = 0; x < c.targetW; ++x) {
            depth.at(x, y) = patternDepth(rng);
            colour.at(x, y) = {float(x), float(y), patternDepth(rng), 1.0f};
        }
    const ColorTarget colourBefore = colour;
    const DepthTarget depthBefore = depth;
    auto inViewport = [&](int x, int y) {
        return x >= c.vp.x && x < c.vp.x + c.vp.width && y >= c.vp.y && y < c.vp.y + c.vp.height;
    };
    for (int y = 0; y < c.vp.height; ++y)
        for (int x = 0; x < c.vp.width; ++x) {
            const int tx = x + c.vp.x, ty = y + c.vp.y;
            const bool exists = tx < c.targetW && ty < c.targetH;
            refDepth.at(x, y) = exists ? depth.at(tx, ty) : 1.0f;
            refColour.at(x, y) = exists ? colour.at(tx, ty) : Rgba{};
        }

    for (const ShadePath path : {ShadePath::Simd, ShadePath::Scalar}) {
        CAPTURE(int(path));
        ColorTarget col = colourBefore;
        DepthTarget dep = depthBefore;
        Pipeline pipeline;
        PipelineState state;
        state.viewport = c.vp;
        state.raster.cull = CullMode::None;
        state.depth.func = func;
        state.path = path;
        pipeline.drawTransformed<Attr4<float>>({withColour ? &col : nullptr, &dep}, state, verts, {},
                                               test::EchoPS{});
        if (path == ShadePath::Simd) {
            ref::RefState rs{CullMode::None, func, true, BlendMode::Opaque, kWriteAll};
            ref::draw<Attr4<float>>(std::span<const Attr4<float>>(verts), std::span<const uint32_t>(), rs,
                                    test::EchoPS{}, withColour ? &refColour : nullptr, &refDepth);
        }
        int depthDiffs = 0, colourDiffs = 0;
        for (int y = 0; y < c.targetH; ++y)
            for (int x = 0; x < c.targetW; ++x) {
                const bool inside = inViewport(x, y);
                const float wantDepth = inside ? refDepth.at(x - c.vp.x, y - c.vp.y) : depthBefore.at(x, y);
                const Rgba wantColour =
                    inside && withColour ? refColour.at(x - c.vp.x, y - c.vp.y) : colourBefore.at(x, y);
                depthDiffs += std::memcmp(&dep.at(x, y), &wantDepth, sizeof(float)) != 0;
                colourDiffs += std::memcmp(&col.at(x, y), &wantColour, sizeof(Rgba)) != 0;
            }
        CHECK(depthDiffs == 0);
        CHECK(colourDiffs == 0);
    }
}

namespace {

// `count` triangles over a width x height target, each within a square of side
// minExtent..maxExtent pixels around a random centre (some reach past the edges).
std::vector<Attr4<float>> trianglesOver(std::mt19937& rng, int count, int width, int height, float minExtent,
                                        float maxExtent) {
    std::uniform_real_distribution<float> unit(0.0f, 1.0f), extentDist(minExtent, maxExtent), wDist(0.5f, 4.0f);
    std::uniform_real_distribution<float> attr(-10.0f, 10.0f);
    std::vector<Attr4<float>> v;
    for (int t = 0; t < count; ++t) {
        const float cx = unit(rng) * float(width + 16) - 8.0f, cy = unit(rng) * float(height + 16) - 8.0f;
        const float extent = extentDist(rng);
        for (int i = 0; i < 3; ++i)
            v.push_back(vertexAt(cx + (unit(rng) - 0.5f) * extent, cy + (unit(rng) - 0.5f) * extent, unit(rng),
                                 wDist(rng), {attr(rng), attr(rng), attr(rng), attr(rng)}, width, height));
    }
    return v;
}

}  // namespace

TEST_CASE("draws into large targets kept in memory take the large tiles and equal the reference",
          "[raster][reference][largetiles]") {
    // 12 x 12 tiles of kLargeTileSize, neither side a multiple of a tile: binned in the
    // large tiles (Pipeline::tileSizeFor), with dense small triangles across the tile
    // edges and larger ones spanning several tiles, with and without a colour target.
    constexpr int w = 1500, h = 1430;
    ColorTarget colour(w, h), refColour(w, h);
    DepthTarget depth(w, h), refDepth(w, h);
    REQUIRE(Pipeline::tileSizeFor({&colour, &depth}, {0, 0, w, h}) == kLargeTileSize);
    REQUIRE(Pipeline::tileSizeFor({nullptr, &depth}, {0, 0, w, h}) == kLargeTileSize);
    REQUIRE(Pipeline::tileSizeFor({&colour, &depth}, {0, 0, kW, kH}) == kTileSize);  // too few large tiles
    std::mt19937 rng(1234);
    for (int batch = 0; batch < 2; ++batch) {
        auto verts = trianglesOver(rng, 4000, w, h, 1.0f, 12.0f);
        const auto larger = trianglesOver(rng, 100, w, h, 8.0f, 400.0f);
        verts.insert(verts.end(), larger.begin(), larger.end());
        for (const bool withColour : {true, false}) {
            CAPTURE(batch, withColour);
            const DepthFunc func = batch == 0 ? DepthFunc::Less : DepthFunc::LessEqual;
            for (auto* c : {&colour, &refColour}) c->clear({0.25f, 0.5f, 0.75f, 1.0f});
            for (auto* d : {&depth, &refDepth}) d->clear(1.0f);
            Pipeline pipeline;
            PipelineState state;
            state.raster.cull = CullMode::None;
            state.depth.func = func;
            pipeline.drawTransformed<Attr4<float>>({withColour ? &colour : nullptr, &depth}, state, verts, {},
                                                   test::EchoPS{});
            ref::RefState rs{CullMode::None, func, true, BlendMode::Opaque, kWriteAll};
            ref::draw<Attr4<float>>(std::span<const Attr4<float>>(verts), std::span<const uint32_t>(), rs,
                                    test::EchoPS{}, withColour ? &refColour : nullptr, &refDepth);
            CHECK(test::sameBits(depth, refDepth));
            INFO("simd vs reference: " << test::firstDifference(colour, refColour));
            CHECK(test::sameBits(colour, refColour));
        }
    }
}
