// A draw's load actions (Targets::clearColor, clearDepth) against Pipeline::clear just
// before the same draw: the same bits, whichever path runs them (the tile loop when its
// tiles cover the targets, a whole-target clear up front when the viewport is smaller,
// the line rasteriser), with or without primitives, over targets that held garbage.
#include <catch2/catch.hpp>

#include <bit>
#include <cstdint>
#include <cstring>
#include <limits>
#include <random>

#include "raster/line_raster.hpp"
#include "raster/pipeline.hpp"
#include "tests/test_support.hpp"

using namespace ts;
using test::Attr4;
using test::randomTriangles;

namespace {

constexpr int kW = 203, kH = 141;  // not multiples of the tile: the edge tiles are cut
const Rgba kClearColour{0.25f, -0.0f, 2.0f, 1.0f};
constexpr float kClearDepth = 0.75f;

struct Frame {
    ColorTarget color{kW, kH};
    DepthTarget depth{kW, kH};
};

// What a pixel the clear missed would still show: a different value everywhere, NaN
// among them.
Frame garbage() {
    Frame f;
    std::mt19937 rng(5);
    std::uniform_real_distribution<float> any(-4.0f, 4.0f);
    for (int y = 0; y < kH; ++y)
        for (int x = 0; x < kW; ++x) {
            f.color.at(x, y) = {any(rng), float(x), float(y), (x + y) % 7 ? any(rng) : std::nanf("")};
            f.depth.at(x, y) = (x * y) % 5 ? any(rng) : -0.0f;
        }
    return f;
}

bool coversWholeTarget(const ScreenRect& r) { return r.x0 == 0 && r.y0 == 0 && r.x1 == kW && r.y1 == kH; }

}  // namespace

TEST_CASE("a draw's load clears leave what Pipeline::clear before the draw leaves", "[raster][clears]") {
    const int triangles = GENERATE(0, 1, 400);
    const bool fullViewport = GENERATE(true, false);
    const bool clearColour = GENERATE(true, false);
    CAPTURE(triangles, fullViewport, clearColour);
    const auto verts = randomTriangles(triangles);
    PipelineState state;
    state.raster.cull = CullMode::None;
    if (!fullViewport) state.viewport = Viewport{37, 21, 100, 80, 0.0f, 1.0f};

    Pipeline pipeline;
    Frame expected = garbage(), loaded = garbage();
    if (clearColour) Pipeline::clear(expected.color, kClearColour);
    Pipeline::clear(expected.depth, kClearDepth);
    const DrawStats plain =
        pipeline.drawTransformed<Attr4<float>>({&expected.color, &expected.depth}, state, verts, {}, test::EchoPS{});

    Targets targets{&loaded.color, &loaded.depth};
    if (clearColour) targets.clearColor = kClearColour;
    targets.clearDepth = kClearDepth;
    const DrawStats stats = pipeline.drawTransformed<Attr4<float>>(targets, state, verts, {}, test::EchoPS{});
    INFO(test::firstDifference(loaded.color, expected.color));
    CHECK(test::sameBits(loaded.color, expected.color));
    CHECK(test::sameBits(loaded.depth, expected.depth));
    CHECK(coversWholeTarget(stats.written));  // the clear wrote every pixel
    // What the triangles drew is the same with or without the clear.
    CHECK(plain.drawn == plain.written);
    CHECK(stats.drawn == plain.written);
    if (triangles == 0) CHECK(stats.drawn.empty());
}

TEST_CASE("the line rasteriser runs a draw's load clears before its lines", "[lines][clears]") {
    std::vector<Attr4<float>> verts = randomTriangles(50);
    verts.resize(148);  // pairs of vertices: 74 lines
    Frame expected = garbage(), loaded = garbage();
    Pipeline::clear(expected.color, kClearColour);
    Pipeline::clear(expected.depth, kClearDepth);
    LineRasteriser lines;
    const LineStats plain =
        lines.drawLines<Attr4<float>>({&expected.color, &expected.depth}, PipelineState{}, verts, test::EchoPS{});
    const Targets targets{&loaded.color, &loaded.depth, kClearColour, kClearDepth};
    const LineStats stats = lines.drawLines<Attr4<float>>(targets, PipelineState{}, verts, test::EchoPS{});
    CHECK(test::sameBits(loaded.color, expected.color));
    CHECK(test::sameBits(loaded.depth, expected.depth));
    CHECK(coversWholeTarget(stats.draw.written));
    CHECK(plain.draw.drawn == plain.draw.written);
    CHECK(stats.draw.drawn == plain.draw.written);
}

TEST_CASE("a load clear of a target the draw does not bind is refused", "[raster][clears][bad-input]") {
    Frame f;
    Pipeline pipeline;
    const auto verts = randomTriangles(3);
    const Targets colourOnly{&f.color, nullptr, std::nullopt, 1.0f};
    CHECK_THROWS_WITH(pipeline.drawTransformed<Attr4<float>>(colourOnly, PipelineState{}, verts, {}, test::EchoPS{}),
                      Catch::Contains("depth clear without a depth target"));
    const Targets depthOnly{nullptr, &f.depth, kClearColour, std::nullopt};
    CHECK_THROWS_WITH(pipeline.drawTransformed<Attr4<float>>(depthOnly, PipelineState{}, verts, {}, test::EchoPS{}),
                      Catch::Contains("colour clear without a colour target"));
}

// fillSpan writes whole 64-byte blocks and then the values left over: every length
// across a few blocks, from every start within one block, for the colour's 16-byte and
// the depth's 4-byte values. Each value in the span must carry the clear's bits (a NaN
// payload and -0 included), and nothing before or after it may change.
template <class Value> void checkFillSpan(const Value& value, const Value& guard) {
    constexpr int kBlock = int(64 / sizeof(Value)), kMaxLength = 3 * kBlock + 1;
    std::vector<Value> buffer(size_t(2 * kBlock + kMaxLength), guard);
    for (int start = 0; start <= kBlock; ++start)
        for (int length = 0; length <= kMaxLength; ++length) {
            std::fill(buffer.begin(), buffer.end(), guard);
            fillSpan(buffer.data() + start, buffer.data() + start + length, value);
            for (int i = 0; i < int(buffer.size()); ++i) {
                const bool inside = i >= start && i < start + length;
                INFO("start " << start << ", length " << length << ", value " << i);
                REQUIRE(std::memcmp(&buffer[size_t(i)], inside ? &value : &guard, sizeof(Value)) == 0);
            }
        }
}

TEST_CASE("fillSpan sets every value of the span to the clear's bits and nothing else", "[raster][clears]") {
    const float nanWithPayload = std::bit_cast<float>(0x7fc01234u);
    checkFillSpan(Rgba{nanWithPayload, -0.0f, 2.0f, 1.0f}, Rgba{9.0f, 9.0f, 9.0f, 9.0f});
    checkFillSpan(-0.0f, 9.0f);
    checkFillSpan(nanWithPayload, 9.0f);
}

// ColorTarget::clear and DepthTarget::clear go through fillSpan too; a size that is no
// multiple of a 64-byte block leaves a tail for the scalar fill.
TEST_CASE("ColorTarget::clear and DepthTarget::clear set every texel to the clear's bits", "[raster][clears]") {
    const float nanWithPayload = std::bit_cast<float>(0x7fc01234u);
    const Rgba colour{nanWithPayload, -0.0f, 2.0f, 1.0f};
    ColorTarget c(17, 3);
    c.clear(colour);
    DepthTarget d(17, 3);
    d.clear(-0.0f);
    for (int y = 0; y < 3; ++y)
        for (int x = 0; x < 17; ++x) {
            INFO("pixel " << x << ", " << y);
            REQUIRE(std::memcmp(&c.at(x, y), &colour, sizeof colour) == 0);
            REQUIRE(std::bit_cast<std::uint32_t>(d.at(x, y)) == 0x80000000u);
        }
}

// Targets::storeDepth = Discard: where the tiles cover the targets, each tile's depth
// lives in the tile task's own buffer and the depth target is never touched; the
// colour must be the bits the same draw leaves when it keeps its depth. A misplaced
// buffer (a tile's origin off, a row stride wrong) or a tile that starts from the
// wrong depth changes which of the overlapping triangles wins somewhere.
TEST_CASE("a draw that discards its depth shades what the same draw keeping it shades", "[raster][clears]") {
    const int triangles = GENERATE(1, 400);
    const bool fullViewport = GENERATE(true, false);
    const ShadePath path = GENERATE(ShadePath::Simd, ShadePath::Scalar);
    const DepthFunc func = GENERATE(DepthFunc::Less, DepthFunc::LessEqual);
    CAPTURE(triangles, fullViewport, int(path), int(func));
    const auto verts = randomTriangles(triangles);
    PipelineState state;
    state.raster.cull = CullMode::None;
    state.path = path;
    state.depth.func = func;
    if (!fullViewport) state.viewport = Viewport{37, 21, 100, 80, 0.0f, 1.0f};

    Pipeline pipeline;
    Frame kept = garbage(), discarded = garbage();
    const Frame untouched = garbage();
    const DrawStats keptStats = pipeline.drawTransformed<Attr4<float>>(
        {&kept.color, &kept.depth, kClearColour, kClearDepth}, state, verts, {}, test::EchoPS{});
    const DrawStats stats = pipeline.drawTransformed<Attr4<float>>(
        {&discarded.color, &discarded.depth, kClearColour, kClearDepth, DepthStore::Discard}, state, verts, {},
        test::EchoPS{});
    INFO(test::firstDifference(discarded.color, kept.color));
    CHECK(test::sameBits(discarded.color, kept.color));
    CHECK(stats.pixelsCovered == keptStats.pixelsCovered);
    CHECK(stats.pixelsShaded == keptStats.pixelsShaded);
    CHECK(stats.written == keptStats.written);
    // The tile path leaves the depth target as it was; a smaller viewport clears the
    // whole target first and draws in memory, as a kept depth does.
    CHECK(test::sameBits(discarded.depth, fullViewport ? untouched.depth : kept.depth));
}

// KnownClearTiles: a load clear leaves alone the tiles that still hold its value from
// the last one. Checked against the same step on a copy of the targets that knows
// nothing (its record forgotten, so every clear runs): after every step of a seeded
// sequence of draws of a few small triangles (most tiles untouched, some touched one
// frame and not the next), clear values that change (+0 and -0 among them), draws
// without clears, scissored draws, discarded depth, and writes from outside the tile
// loop (at(), row(), clear()), into RGBA32F, RGBA8 and depth targets.
namespace {

struct KnownClearFrame {
    ColorTarget color{kW, kH};
    Rgba8Target rgba8{kW, kH};
    DepthTarget depth{kW, kH};

    KnownClearFrame forgetfulCopy() const {
        KnownClearFrame copy = *this;
        copy.color.row(0);  // a non-const access: the copy knows no tile
        copy.rgba8.row(0);
        copy.depth.row(0);
        return copy;
    }
};

std::vector<Attr4<float>> fewSmallTriangles(std::mt19937& rng) {
    std::uniform_real_distribution<float> ndc(-1.0f, 1.0f), unit(0.0f, 1.0f);
    std::vector<Attr4<float>> v;
    const int count = int(rng() % 4);
    for (int t = 0; t < count; ++t) {
        const float cx = ndc(rng), cy = ndc(rng);
        for (int i = 0; i < 3; ++i)
            v.push_back({{cx + 0.1f * ndc(rng), cy + 0.1f * ndc(rng), unit(rng), 1.0f},
                         {unit(rng), unit(rng), unit(rng), 1.0f}});
    }
    return v;
}

}  // namespace

TEST_CASE("a load clear skips only the tiles that still hold its value", "[raster][clears]") {
    const bool rgba8 = GENERATE(false, true);
    CAPTURE(rgba8);
    std::mt19937 rng(rgba8 ? 11 : 7);
    const Rgba clears[] = {kClearColour, {0.0f, 0.0f, 0.0f, 1.0f}, {-0.0f, 0.0f, 0.0f, 1.0f}};
    const float depthClears[] = {kClearDepth, 1.0f};
    Pipeline pipeline;
    KnownClearFrame reused;
    for (int step = 0; step < 300; ++step) {
        const int kind = int(rng() % 10);
        KnownClearFrame reference = reused.forgetfulCopy();
        for (KnownClearFrame* f : {&reused, &reference}) {
            std::mt19937 stepRng{uint32_t(step)};  // the same operation on both
            if (kind == 0) {
                const int x = int(stepRng() % kW), y = int(stepRng() % kH);
                f->color.at(x, y) = {9.0f, 9.0f, 9.0f, 9.0f};
                f->rgba8.at(x, y) = {9, 9, 9, 9};
                f->depth.at(x, y) = 9.0f;
            } else if (kind == 1) {
                f->color.row(int(stepRng() % kH))[0] = {8.0f, 8.0f, 8.0f, 8.0f};
                f->rgba8.row(int(stepRng() % kH))[0] = {8, 8, 8, 8};
                f->depth.row(int(stepRng() % kH))[0] = 8.0f;
            } else if (kind == 2) {
                f->color.clear({7.0f, 7.0f, 7.0f, 7.0f});
                f->rgba8.clear({0.5f, 0.5f, 0.5f, 0.5f});
                f->depth.clear(0.5f);
            } else {
                const auto verts = fewSmallTriangles(stepRng);
                PipelineState state;
                state.raster.cull = CullMode::None;
                if (stepRng() % 8 == 0) state.viewport = Viewport{37, 21, 100, 80, 0.0f, 1.0f};
                Targets targets;
                if (rgba8) targets.colorRgba8 = &f->rgba8;
                else targets.color = &f->color;
                targets.depth = &f->depth;
                if (stepRng() % 4 != 0) targets.clearColor = clears[stepRng() % 3];
                if (stepRng() % 4 != 0) targets.clearDepth = depthClears[stepRng() % 2];
                if (targets.clearDepth && stepRng() % 3 == 0) targets.storeDepth = DepthStore::Discard;
                pipeline.drawTransformed<Attr4<float>>(targets, state, verts, {}, test::EchoPS{});
            }
        }
        INFO("step " << step << ", kind " << kind);
        INFO(test::firstDifference(reused.color, reference.color));
        REQUIRE(test::sameBits(reused.color, reference.color));
        REQUIRE(std::memcmp(reused.rgba8.texels().data(), reference.rgba8.texels().data(),
                            reused.rgba8.texels().size() * sizeof(Rgba8)) == 0);
        REQUIRE(test::sameBits(reused.depth, reference.depth));
    }
}
