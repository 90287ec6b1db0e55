// Line rasterisation against D3D11's aliased-line rule: analytic pixel sets for
// horizontal, vertical, 45-degree and sub-pixel lines and the spec's boundary cases;
// the tiled path equal to the reference bit for bit (coverage, depth, varyings) on
// seeded random lines; points; clipping; thread-count determinism.
#include <catch2/catch.hpp>

#include <cmath>
#include <cstring>
#include <limits>
#include <memory>
#include <random>
#include <set>
#include <utility>

#include "raster/line_raster.hpp"
#include "tests/reference_lines.hpp"
#include "tests/test_support.hpp"

using namespace ts;
using test::Attr4;

namespace {

constexpr int kW = 250, kH = 190;  // several 64-pixel tiles, not multiples of one

using Pixel = std::pair<int, int>;
using PixelSet = std::set<Pixel>;

// A screen-space point (pixels, y down) lifted to clip space with a chosen w.
Attr4<float> at(float sx, float sy, float z = 0.5f, float w = 1.0f, Vec4<float> attr = {1, 1, 1, 1}, int width = kW,
                int height = kH) {
    const float ndcX = sx / (0.5f * float(width)) - 1.0f;
    const float ndcY = 1.0f - sy / (0.5f * float(height));
    return {{ndcX * w, ndcY * w, z * w, w}, attr};
}

struct Frame {
    ColorTarget color{kW, kH};
    DepthTarget depth{kW, kH};
    LineStats stats;
};

Frame drawFast(const std::vector<Attr4<float>>& v, DepthFunc func = DepthFunc::Less, bool write = true) {
    Frame f;
    f.color.clear({0, 0, 0, 0});
    f.depth.clear(1.0f);
    PipelineState state;
    state.depth.func = func;
    state.depth.write = write;
    LineRasteriser lines;
    f.stats = lines.drawLines<Attr4<float>>({&f.color, &f.depth}, state, v, test::EchoPS{});
    return f;
}

Frame drawRef(const std::vector<Attr4<float>>& v, DepthFunc func = DepthFunc::Less, bool write = true) {
    Frame f;
    f.color.clear({0, 0, 0, 0});
    f.depth.clear(1.0f);
    ref::LineRefState st;
    st.depthFunc = func;
    st.depthWrite = write;
    ref::drawLines<Attr4<float>>(std::span<const Attr4<float>>(v), st, test::EchoPS{}, &f.color, &f.depth);
    return f;
}

PixelSet lit(const ColorTarget& c) {
    PixelSet s;
    for (int y = 0; y < c.height(); ++y)
        for (int x = 0; x < c.width(); ++x)
            if (c.at(x, y).a != 0.0f) s.insert({x, y});
    return s;
}

// One line drawn by both paths; they must agree, and the set is returned.
PixelSet litBoth(float x0, float y0, float x1, float y1) {
    const std::vector<Attr4<float>> v = {at(x0, y0), at(x1, y1)};
    const PixelSet fast = lit(drawFast(v).color), slow = lit(drawRef(v).color);
    INFO("line (" << x0 << "," << y0 << ") -> (" << x1 << "," << y1 << ")");
    REQUIRE(fast == slow);
    return fast;
}

std::string describe(const PixelSet& s) {
    std::string r;
    for (const auto& [x, y] : s)  // append: GCC 12's false -Wrestrict at -O3 (CMakeLists.txt)
        r.append("(").append(std::to_string(x)).append(",").append(std::to_string(y)).append(")");
    return r;
}

// A third, 1-D statement of the rule for a line along the major axis at minor offset
// `off` (subpixels from the centre row/column c of the pixels it can light; |off| <=
// 128). The diamond meets the line in an interval of half-width r = 128 - |off|
// around c, its ends on the diamond's edges: for a horizontal (x-major) line both
// ends are on lower edges when off > 0 (closed interval; at off == 128 the bottom
// corner alone) and on upper edges or the left/right corners otherwise (open); for
// a vertical (y-major) line the far end (larger y) is on a lower edge (in) and the
// near end on an upper one (out), and at off == +128 only the right corner (in).
// The pixel is lit when the segment meets the interval and does not end in it.
bool axisLineLights(int64_t a0, int64_t a1, int64_t c, int64_t off, bool horizontal) {
    const int64_t r = 128 - (off < 0 ? -off : off);
    int64_t lo = c - r, hi = c + r;
    bool loIn, hiIn;
    if (horizontal) {
        loIn = hiIn = off > 0;
    } else if (off == 128) {
        loIn = hiIn = true;
    } else if (off == -128) {
        return false;
    } else {
        loIn = false;
        hiIn = true;
    }
    auto inside = [&](int64_t p) { return (p > lo || (loIn && p == lo)) && (p < hi || (hiIn && p == hi)); };
    const int64_t s0 = std::min(a0, a1), s1 = std::max(a0, a1);
    if (lo == hi && !(loIn && hiIn)) return false;
    const bool meets = (s1 > lo || (loIn && s1 == lo)) && (s0 < hi || (hiIn && s0 == hi));
    return meets && !inside(a1);
}

}  // namespace

TEST_CASE("horizontal lines light exactly the pixels whose diamonds they exit", "[lines]") {
    std::mt19937 rng(5);
    std::uniform_int_distribution<int> coord(2 * 256, 60 * 256), sub(0, 255);
    for (int i = 0; i < 300; ++i) {
        const int64_t x0 = coord(rng), x1 = coord(rng);
        if (x0 == x1) continue;
        // Rows: at the centre (off 0), anywhere inside, on the row boundary (+128).
        const int row = 20;
        const int64_t offs[] = {0, sub(rng) - 127, 128, -127, 127};
        for (int64_t off : offs) {
            const int64_t y = int64_t(row) * 256 + 128 + off;
            const PixelSet got = litBoth(float(x0) / 256.0f, float(y) / 256.0f, float(x1) / 256.0f, float(y) / 256.0f);
            PixelSet want;
            for (int px = 0; px < kW; ++px)
                if (axisLineLights(x0, x1, int64_t(px) * 256 + 128, off, true)) want.insert({px, row});
            INFO("x " << x0 << " -> " << x1 << " at row offset " << off);
            CHECK(describe(got) == describe(want));
        }
    }
}

TEST_CASE("vertical lines light exactly the pixels whose diamonds they exit", "[lines]") {
    std::mt19937 rng(6);
    std::uniform_int_distribution<int> coord(2 * 256, 60 * 256), sub(0, 255);
    for (int i = 0; i < 300; ++i) {
        const int64_t y0 = coord(rng), y1 = coord(rng);
        if (y0 == y1) continue;
        const int col = 33;
        const int64_t offs[] = {0, sub(rng) - 127, 128, -127, 127};
        for (int64_t off : offs) {
            const int64_t x = int64_t(col) * 256 + 128 + off;
            const PixelSet got = litBoth(float(x) / 256.0f, float(y0) / 256.0f, float(x) / 256.0f, float(y1) / 256.0f);
            PixelSet want;
            for (int py = 0; py < kH; ++py)
                if (axisLineLights(y0, y1, int64_t(py) * 256 + 128, off, false)) want.insert({col, py});
            INFO("y " << y0 << " -> " << y1 << " at column offset " << off);
            CHECK(describe(got) == describe(want));
        }
    }
}

TEST_CASE("lengths: a line between pixel centres lights max(|dx|, |dy|) pixels, start in, end out", "[lines]") {
    std::mt19937 rng(7);
    std::uniform_int_distribution<int> px(1, kW - 2), py(1, kH - 2);
    for (int i = 0; i < 400; ++i) {
        const int ax = px(rng), ay = py(rng), bx = px(rng), by = py(rng);
        if (ax == bx && ay == by) continue;
        const PixelSet s = litBoth(float(ax) + 0.5f, float(ay) + 0.5f, float(bx) + 0.5f, float(by) + 0.5f);
        INFO("(" << ax << "," << ay << ") -> (" << bx << "," << by << ")");
        CHECK(s.size() == size_t(std::max(std::abs(bx - ax), std::abs(by - ay))));
        CHECK(s.count({ax, ay}) == 1);
        CHECK(s.count({bx, by}) == 0);
    }
}

TEST_CASE("the spec's cases: endpoints inside diamonds, corners and edges", "[lines]") {
    SECTION("start inside a diamond lights it; end inside does not") {
        CHECK(describe(litBoth(5.5f, 5.5f, 9.5f, 5.5f)) == "(5,5)(6,5)(7,5)(8,5)");
        CHECK(describe(litBoth(9.5f, 5.5f, 5.5f, 5.5f)) == "(6,5)(7,5)(8,5)(9,5)");
    }
    SECTION("start and end in one diamond light nothing; leaving it lights it once") {
        CHECK(litBoth(5.4f, 5.5f, 5.7f, 5.55f).empty());
        CHECK(describe(litBoth(5.4f, 5.5f, 6.05f, 5.5f)) == "(5,5)");  // ends in (6,5)'s diamond
        CHECK(describe(litBoth(5.4f, 5.5f, 6.0f, 5.5f)) == "(5,5)");   // ends between diamonds
    }
    SECTION("x-major: the bottom corner is in, the top, left and right corners are out") {
        // On the boundary between rows 5 and 6: only row 5's bottom corners are touched.
        CHECK(describe(litBoth(2.5f, 6.0f, 6.5f, 6.0f)) == "(2,5)(3,5)(4,5)(5,5)");
        // Starting on the shared left/right corner of pixels 2 and 3: 2 is not lit.
        CHECK(describe(litBoth(3.0f, 5.5f, 5.0f, 5.5f)) == "(3,5)(4,5)");
        // Ending on that corner lights the pixel it leaves.
        CHECK(describe(litBoth(5.0f, 5.5f, 3.0f, 5.5f)) == "(3,5)(4,5)");
    }
    SECTION("y-major: the right corner is in as well") {
        // On the boundary between columns 5 and 6: column 5's right corners.
        CHECK(describe(litBoth(6.0f, 2.0f, 6.0f, 5.0f)) == "(5,2)(5,3)(5,4)");
        CHECK(describe(litBoth(6.0f, 5.0f, 6.0f, 2.0f)) == "(5,2)(5,3)(5,4)");
    }
    SECTION("45 degrees: along lower edges is in, along upper edges is out") {
        // From (2,2)'s left corner along lower-left edges: each (k, k) is lit.
        PixelSet diag;
        for (int k = 2; k <= 11; ++k) diag.insert({k, k});
        CHECK(describe(litBoth(2.0f, 2.5f, 12.0f, 12.5f)) == describe(diag));
        // From (2,2)'s top corner, which is (2,1)'s bottom corner (in, and left at once),
        // along upper-right edges of (k, k) (out) and lower-left edges of (k+1, k) (in);
        // the last lower-left edge ends on (12,11)'s bottom corner, inside it.
        PixelSet shifted = {{2, 1}};
        for (int k = 2; k <= 10; ++k) shifted.insert({k + 1, k});
        CHECK(describe(litBoth(2.5f, 2.0f, 12.5f, 12.0f)) == describe(shifted));
        // Through centres: one pixel per step.
        CHECK(litBoth(10.5f, 30.5f, 40.5f, 0.5f).size() == 30);
    }
    SECTION("sub-pixel lines") {
        // Crosses the diamond of (7,7) without ending in it.
        CHECK(describe(litBoth(7.1f, 7.3f, 7.9f, 7.65f)) == "(7,7)");
        // Ending on (7,7)'s lower-right edge is ending inside it.
        CHECK(litBoth(7.1f, 7.3f, 7.9f, 7.6f).empty());
        // Inside no diamond at all: the corner region between four pixels.
        CHECK(litBoth(7.95f, 7.98f, 8.05f, 8.02f).empty());
        // Zero length after snapping.
        CHECK(litBoth(7.5f, 7.5f, 7.5f + 1e-4f, 7.5f).empty());
    }
}

TEST_CASE("seeded random lines: tiled path equals the reference bit for bit", "[lines]") {
    const uint32_t seed = GENERATE(1u, 2u, 3u, 4u);
    std::mt19937 rng(seed);
    std::uniform_real_distribution<float> unit(0.0f, 1.0f), attr(-10.0f, 10.0f), wDist(0.5f, 4.0f);
    std::vector<Attr4<float>> v;
    for (int i = 0; i < 3000; ++i) {
        const int kind = int(rng() % 8);
        const float extent = kind == 0 ? 1.5f : kind == 1 ? 12.0f : kind == 2 ? 120.0f : 400.0f;
        const float cx = unit(rng) * kW, cy = unit(rng) * kH;
        float x0 = cx + (unit(rng) - 0.5f) * extent, y0 = cy + (unit(rng) - 0.5f) * extent;
        float x1 = cx + (unit(rng) - 0.5f) * extent, y1 = cy + (unit(rng) - 0.5f) * extent;
        if (kind == 4) {  // ties: endpoints on the half-pixel grid
            x0 = std::round(x0 * 2) / 2;
            y0 = std::round(y0 * 2) / 2;
            x1 = std::round(x1 * 2) / 2;
            y1 = std::round(y1 * 2) / 2;
        }
        if (kind == 5) {  // exact 45 degrees or axis-aligned, on the quarter-pixel grid
            x0 = std::round(x0 * 4) / 4;
            y0 = std::round(y0 * 4) / 4;
            const float d = std::round((unit(rng) - 0.5f) * 160.0f) / 4;
            const int dir = int(rng() % 4);
            x1 = x0 + (dir == 1 ? 0.0f : d);
            y1 = y0 + (dir == 0 ? 0.0f : dir == 3 ? -d : d);
        }
        if (kind == 7) {  // short lines on the 1/8-pixel grid: ends on diamond edges and corners
            x0 = std::round(x0 * 8) / 8;
            y0 = std::round(y0 * 8) / 8;
            x1 = x0 + std::round((unit(rng) - 0.5f) * 48.0f) / 8;
            y1 = y0 + std::round((unit(rng) - 0.5f) * 48.0f) / 8;
        }
        const float w0 = wDist(rng), w1 = wDist(rng);
        float z0 = unit(rng), z1 = unit(rng);
        if (kind == 6) {  // crosses the near or far plane
            z0 = -0.5f + unit(rng) * 0.4f;
            z1 = 1.5f - unit(rng) * 0.4f;
        }
        v.push_back(at(x0, y0, z0, w0, {attr(rng), attr(rng), attr(rng), 1.0f}));
        v.push_back(at(x1, y1, z1, w1, {attr(rng), attr(rng), attr(rng), 1.0f}));
    }
    for (DepthFunc func : {DepthFunc::Less, DepthFunc::Always}) {
        const Frame fast = drawFast(v, func), slow = drawRef(v, func);
        INFO("seed " << seed << ": " << test::firstDifference(fast.color, slow.color));
        CHECK(test::sameBits(fast.color, slow.color));
        CHECK(test::sameBits(fast.depth, slow.depth));
        CHECK(fast.stats.linesIn == 3000);
        CHECK(fast.stats.draw.pixelsCovered > 10000);
    }
    // Coverage on its own: each line into a fresh reference coverage count.
    std::vector<int> coverage;
    ref::drawLines<Attr4<float>>(std::span<const Attr4<float>>(v), {}, test::EchoPS{}, nullptr,
                                 std::make_unique<DepthTarget>(kW, kH).get(), &coverage);
    uint64_t total = 0;
    for (int c : coverage) total += uint64_t(c);
    CHECK(drawFast(v).stats.draw.pixelsCovered == total);
}

TEST_CASE("lines far outside the guard band and behind the eye clip like the reference", "[lines]") {
    std::vector<Attr4<float>> v;
    v.push_back(at(-40000.0f, 30.0f, 0.5f));  // beyond the guard band on the left
    v.push_back(at(200.0f, 100.0f, 0.5f));
    v.push_back(at(10.0f, 10.0f, 0.5f, 1.0f));
    v.push_back({{0.2f, 0.1f, 0.5f, -1.0f}, {1, 1, 1, 1}});  // behind the eye
    v.push_back(at(5.0f, 150.0f, 1.5f));                       // beyond far at one end
    v.push_back(at(240.0f, 20.0f, 0.5f));
    v.push_back(at(5.0f, 5.0f, 1.2f));  // wholly beyond far
    v.push_back(at(100.0f, 5.0f, 1.3f));
    const Frame fast = drawFast(v), slow = drawRef(v);
    INFO(test::firstDifference(fast.color, slow.color));
    CHECK(test::sameBits(fast.color, slow.color));
    CHECK(test::sameBits(fast.depth, slow.depth));
    CHECK(fast.stats.draw.clipped == 3);
    CHECK(fast.stats.draw.clippedAway == 1);
    CHECK(lit(fast.color).size() > 200);
}

TEST_CASE("a clipped line end that would snap outside the guard band drops the line (fuzz finding)",
          "[lines][extremes]") {
    // tests/fuzz/corpus/lines/regression_w_span: ends with w = 2 and 1e-30, and with w =
    // 1e30 and x = 1e20. Clipping moved an end in float and snapping it converted Inf to
    // int (UBSan, raster/fixed_point.hpp). Such lines are dropped, by the reference too;
    // the sanitizer build of this test is what proves no undefined conversion remains.
    const std::vector<Attr4<float>> v = {{{-1.0f, -1.0f, 0.5f, 2.0f}, {1, 0.5f, 0.25f, 1}},
                                         {{1.0f, -1.0f, 0.5f, 1e-30f}, {1, 0.5f, 0.25f, 1}},
                                         {{0.0f, 1.0f, 0.5f, 1e30f}, {1, 0.5f, 0.25f, 1}},
                                         {{1e20f, 0.0f, 0.5f, 1.0f}, {1, 0.5f, 0.25f, 1}}};
    const Frame fast = drawFast(v), slow = drawRef(v);
    CHECK(fast.stats.draw.clipped == 2);
    CHECK(test::sameBits(fast.color, slow.color));
    CHECK(test::sameBits(fast.depth, slow.depth));
    for (float d : fast.depth.values()) CHECK((d >= 0.0f && d <= 1.0f));
    // A line between the same kind of ends but within range is still clipped and drawn.
    const std::vector<Attr4<float>> sane = {at(-30000.0f, 40.0f, 0.5f, 2.0f), at(120.0f, 90.0f, 0.5f, 1.0f)};
    CHECK(lit(drawFast(sane).color).size() > 100);
}

TEST_CASE("a NaN varying on a line is stored as the one quiet NaN", "[lines][extremes]") {
    uint32_t payload = 0xFFC01234u;
    float nan;
    std::memcpy(&nan, &payload, 4);
    const std::vector<Attr4<float>> v = {at(10, 10, 0.5f, 1.0f, {nan, 0.5f, 0.5f, 1}), at(200, 50, 0.5f, 1.0f)};
    const Frame fast = drawFast(v), slow = drawRef(v);
    CHECK(test::sameBits(fast.color, slow.color));
    size_t checked = 0;
    for (const Rgba& p : fast.color.texels()) {
        if (p.a == 0.0f) continue;
        uint32_t bits;
        std::memcpy(&bits, &p.r, 4);
        CHECK(bits == 0x7FC00000u);
        ++checked;
    }
    CHECK(checked > 150);
}

TEST_CASE("non-finite line ends are dropped", "[lines]") {
    const float nan = std::numeric_limits<float>::quiet_NaN(), inf = std::numeric_limits<float>::infinity();
    std::vector<Attr4<float>> v = {at(10, 10), {{nan, 0, 0.5f, 1}, {1, 1, 1, 1}}, {{inf, 0, 0.5f, 1}, {1, 1, 1, 1}},
                                   at(20, 20), at(30, 30), at(40, 30)};
    const Frame f = drawFast(v);
    CHECK(f.stats.draw.droppedNonFinite == 2);
    CHECK(lit(f.color).size() == 10);
}

TEST_CASE("points light the one pixel of the D3D11 point rule", "[lines]") {
    auto pointPixelOf = [](float x, float y) {
        ColorTarget c(kW, kH);
        c.clear({0, 0, 0, 0});
        std::vector<Attr4<float>> v = {at(x, y)};
        LineRasteriser r;
        r.drawPoints<Attr4<float>>({&c, nullptr}, PipelineState{}, v, test::EchoPS{});
        return describe(lit(c));
    };
    CHECK(pointPixelOf(5.5f, 5.5f) == "(5,5)");
    CHECK(pointPixelOf(6.0f, 6.0f) == "(5,5)");  // square [5.5, 6.5): left and top edges in
    CHECK(pointPixelOf(5.999f, 6.001f) == "(5,5)");
    CHECK(pointPixelOf(5.99f, 5.0f) == "(5,4)");
    CHECK(pointPixelOf(7.0f, 5.0f) == "(6,4)");  // square [6.5, 7.5) holds centre 6.5
    CHECK(pointPixelOf(7.01f, 5.0f) == "(7,4)");
    CHECK(pointPixelOf(0.2f, 0.2f) == "(0,0)");  // square [-0.3, 0.7)
    CHECK(pointPixelOf(-0.2f, -0.2f).empty());   // its pixel would be (-1, -1)
}

TEST_CASE("line output is bit-identical on 1, 2 and 4 threads, last line wins at equal depth", "[lines][threads]") {
    std::mt19937 rng(11);
    std::uniform_real_distribution<float> unit(0.0f, 1.0f);
    std::vector<Attr4<float>> v;
    for (int i = 0; i < 6000; ++i) {
        const Vec4<float> colour{unit(rng), unit(rng), float(i), 1.0f};
        v.push_back(at(unit(rng) * kW, unit(rng) * kH, 0.5f, 1.0f, colour));
        v.push_back(at(unit(rng) * kW, unit(rng) * kH, 0.5f, 1.0f, colour));
    }
    auto run = [&](int threads) {
        Frame f;
        test::withThreads(threads, [&] { f = drawFast(v, DepthFunc::LessEqual); });
        return f;
    };
    const Frame one = run(1);
    for (int threads : {2, 4}) {
        const Frame many = run(threads);
        INFO(threads << " threads: " << test::firstDifference(one.color, many.color));
        CHECK(test::sameBits(one.color, many.color));
        CHECK(test::sameBits(one.depth, many.depth));
    }
}
