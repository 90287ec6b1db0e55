// R8G8B8A8_UNORM colour targets (Targets::colorRgba8): the tile loop shades them in a
// float tile buffer and converts each tile as it stores it. Checked against what D3D
// defines: the same draw into RGBA32F with every texel converted afterwards (opaque
// writes), blends that read the converted value (worked out here step by step), and
// the conversion itself against floatToUnorm8 channel by channel.
#include <catch2/catch.hpp>

#include <bit>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <random>

#include "raster/line_raster.hpp"
#include "raster/pipeline.hpp"
#include "raster/trace.hpp"
#include "tests/test_support.hpp"

using namespace ts;
using test::Attr4;
using test::randomTriangles;

namespace {

constexpr int kW = 203, kH = 141;  // not multiples of the tile: the edge tiles are cut
const Rgba kClearColour{0.25f, -0.0f, 2.0f, 0.5f};
constexpr float kClearDepth = 0.75f;

// Bytes a missed or misplaced store would leave visible.
Rgba8Target garbageBytes() {
    Rgba8Target t(kW, kH);
    std::mt19937 rng(11);
    for (int y = 0; y < kH; ++y)
        for (int x = 0; x < kW; ++x) {
            const uint32_t v = rng();
            t.at(x, y) = {uint8_t(v), uint8_t(v >> 8), uint8_t(v >> 16), uint8_t(v >> 24)};
        }
    return t;
}

std::string describe(const Rgba8& c) {
    return std::to_string(c.r) + "," + std::to_string(c.g) + "," + std::to_string(c.b) + "," + std::to_string(c.a);
}

// Every texel of `got` against toUnorm8 of the float reference's.
void requireConverted(const Rgba8Target& got, const ColorTarget& reference) {
    REQUIRE(got.width() == reference.width());
    REQUIRE(got.height() == reference.height());
    for (int y = 0; y < got.height(); ++y)
        for (int x = 0; x < got.width(); ++x) {
            const Rgba8 expected = toUnorm8(reference.at(x, y));
            INFO("pixel (" << x << "," << y << "): " << describe(got.at(x, y)) << " vs " << describe(expected));
            REQUIRE(got.at(x, y) == expected);
        }
}

// A triangle over the whole viewport, every vertex the same colour.
std::vector<Attr4<float>> coveringTriangle(const Vec4<float>& colour) {
    return {{{-1.0f, -1.0f, 0.5f, 1.0f}, colour}, {{3.0f, -1.0f, 0.5f, 1.0f}, colour}, {{-1.0f, 3.0f, 0.5f, 1.0f}, colour}};
}

}  // namespace

TEST_CASE("convertToUnorm8 converts every channel as floatToUnorm8 does", "[raster][rgba8]") {
    // The values either side of each rounding boundary (k + 0.5) / 255, the specials,
    // and random values around [0, 1].
    std::vector<float> values = {0.0f, -0.0f, 1.0f, std::nanf(""), -std::nanf(""),
                                 std::numeric_limits<float>::infinity(), -std::numeric_limits<float>::infinity(),
                                 std::numeric_limits<float>::denorm_min(), -std::numeric_limits<float>::denorm_min(),
                                 std::numeric_limits<float>::max(), std::bit_cast<float>(0x7f800001u),
                                 std::nextafter(1.0f, 2.0f), std::nextafter(1.0f, 0.0f)};
    for (int k = 0; k < 256; ++k) {
        float c = (float(k) + 0.5f) / 255.0f;
        for (int i = 0; i < 3; ++i) c = std::nextafter(c, 0.0f);
        for (int i = 0; i < 7; ++i, c = std::nextafter(c, 2.0f)) values.push_back(c);
        values.push_back(float(k) / 255.0f);
    }
    std::mt19937 rng(3);
    std::uniform_real_distribution<float> around(-0.25f, 1.25f);
    while (values.size() % 4 != 0 || values.size() < 2400) values.push_back(around(rng));
    std::vector<Rgba> texels;
    for (size_t i = 0; i < values.size(); i += 4) texels.push_back({values[i], values[i + 1], values[i + 2], values[i + 3]});

    // Every span length across a few 8-texel steps and from several starts, so that
    // both the vector loop and the texels after it are checked, and nothing outside
    // the span is written.
    for (int start = 0; start < 9; ++start)
        for (int length = 0; length <= 35; ++length) {
            const Rgba8 guard{1, 2, 3, 4};
            std::vector<Rgba8> out(size_t(length + 2), guard);
            convertToUnorm8(texels.data() + start, out.data() + 1, length);
            INFO("start " << start << ", length " << length);
            REQUIRE(out.front() == guard);
            REQUIRE(out.back() == guard);
            for (int i = 0; i < length; ++i) REQUIRE(out[size_t(i + 1)] == toUnorm8(texels[size_t(start + i)]));
        }
    std::vector<Rgba8> all(texels.size());
    convertToUnorm8(texels.data(), all.data(), int(texels.size()));
    for (size_t i = 0; i < texels.size(); ++i) {
        const Rgba& c = texels[i];
        INFO("texel " << i << ": " << c.r << " " << c.g << " " << c.b << " " << c.a);
        REQUIRE(all[i] == Rgba8{floatToUnorm8(c.r), floatToUnorm8(c.g), floatToUnorm8(c.b), floatToUnorm8(c.a)});
    }
}

TEST_CASE("Rgba8Target::clear stores the clear colour converted in every texel", "[raster][rgba8][clears]") {
    // 17 texels a row: no multiple of fillSpan's 16-texel block, so the tail is filled too.
    Rgba8Target t(17, 3);
    t.clear({std::nanf(""), -0.0f, 2.0f, 0.5f});
    for (int y = 0; y < 3; ++y)
        for (int x = 0; x < 17; ++x) {
            INFO("pixel " << x << ", " << y << ": " << describe(t.at(x, y)));
            REQUIRE(t.at(x, y) == Rgba8{0, 0, 255, 128});  // NaN -> 0, saturated, 127.5 + 0.5 truncated
        }
}

TEST_CASE("a draw into an RGBA8 target stores the same draw into RGBA32F, converted", "[raster][rgba8]") {
    const int triangles = GENERATE(0, 1, 400);
    const bool fullViewport = GENERATE(true, false);
    const bool clear = GENERATE(true, false);
    const ShadePath path = GENERATE(ShadePath::Simd, ShadePath::Scalar);
    const uint8_t writeMask = GENERATE(uint8_t(kWriteAll), uint8_t(kWriteR | kWriteB));
    CAPTURE(triangles, fullViewport, clear, int(path), int(writeMask));
    const auto verts = randomTriangles(triangles, -0.1f, 1.1f);  // some colours saturate
    PipelineState state;
    state.raster.cull = CullMode::None;
    state.path = path;
    state.blend.writeMask = writeMask;
    if (!fullViewport) state.viewport = Viewport{37, 21, 100, 80, 0.0f, 1.0f};

    // The reference starts from the same bytes as floats, draws in float, and is
    // converted at the end: an opaque write replaces a texel, so converting once
    // at the end is converting every write.
    Rgba8Target bytes = garbageBytes();
    ColorTarget reference;
    expandToFloat(bytes, reference);
    DepthTarget referenceDepth(kW, kH), depth(kW, kH);
    const std::optional<Rgba> clearColour = clear ? std::optional<Rgba>(kClearColour) : std::nullopt;
    Pipeline pipeline;
    const DrawStats expected = pipeline.drawTransformed<Attr4<float>>(
        {&reference, &referenceDepth, clearColour, kClearDepth}, state, verts, {}, test::EchoPS{});
    const DrawStats stats = pipeline.drawTransformed<Attr4<float>>(
        {.depth = &depth, .clearColor = clearColour, .clearDepth = kClearDepth, .colorRgba8 = &bytes}, state, verts,
        {}, test::EchoPS{});
    requireConverted(bytes, reference);
    CHECK(test::sameBits(depth, referenceDepth));
    CHECK(stats.pixelsShaded == expected.pixelsShaded);
    CHECK(stats.written == expected.written);
    if (triangles > 1) CHECK(stats.pixelsShaded > 1000);  // the draw wrote much of the target
}

TEST_CASE("a blend into an RGBA8 target reads the converted value of the write before", "[raster][rgba8]") {
    // Two blended covering triangles over a clear: D3D converts after each write, so
    // the second blend reads the first one's bytes, not its float result.
    const ShadePath path = GENERATE(ShadePath::Simd, ShadePath::Scalar);
    CAPTURE(int(path));
    const Rgba clear{0.2f, 0.4f, 0.6f, 1.0f};
    const Rgba src{0.38f, 0.5f, 0.7f, 0.12f};
    auto verts = coveringTriangle({src.r, src.g, src.b, src.a});
    const auto second = coveringTriangle({src.r, src.g, src.b, src.a});
    verts.insert(verts.end(), second.begin(), second.end());

    // D3D's sequence, worked out here: convert the clear, blend, convert, blend, convert.
    auto blend = [&](const Rgba& dst) {
        const float inv = 1.0f - src.a;
        return Rgba{src.r * src.a + dst.r * inv, src.g * src.a + dst.g * inv, src.b * src.a + dst.b * inv,
                    src.a + dst.a * inv};
    };
    const Rgba8 once = toUnorm8(blend(quantisedToUnorm8(clear)));
    const Rgba8 twice = toUnorm8(blend(fromUnorm8(once)));
    // The case is chosen so that converting only at the end would give other bytes.
    REQUIRE_FALSE(toUnorm8(blend(blend(quantisedToUnorm8(clear)))) == twice);

    PipelineState state;
    state.raster.cull = CullMode::None;
    state.path = path;
    state.blend.mode = BlendMode::Alpha;
    state.depth.func = DepthFunc::Always;
    Rgba8Target target = garbageBytes();
    Pipeline pipeline;
    pipeline.drawTransformed<Attr4<float>>({.clearColor = clear, .colorRgba8 = &target}, state, verts, {},
                                           test::EchoPS{});
    for (int y = 0; y < kH; ++y)
        for (int x = 0; x < kW; ++x) {
            INFO("pixel (" << x << "," << y << "): " << describe(target.at(x, y)) << " vs " << describe(twice));
            REQUIRE(target.at(x, y) == twice);
        }
}

TEST_CASE("pixel history of an RGBA8 target shows what the target holds", "[raster][rgba8][trace]") {
    const Rgba colour{0.3f, 0.5f, 0.7f, 1.0f};
    const auto verts = coveringTriangle({colour.r, colour.g, colour.b, colour.a});
    PixelTrace trace;
    trace.x = 70;
    trace.y = 33;
    PipelineState state;
    state.raster.cull = CullMode::None;
    state.trace = &trace;
    Rgba8Target target(kW, kH);
    DepthTarget depth(kW, kH);
    Pipeline pipeline;
    pipeline.drawTransformed<Attr4<float>>(
        {.depth = &depth, .clearColor = kClearColour, .clearDepth = kClearDepth, .colorRgba8 = &target}, state, verts,
        {}, test::EchoPS{});
    REQUIRE(trace.fragments.size() == 1);
    const FragmentRecord& f = trace.fragments[0];
    CHECK(f.output == colour);  // the shader's float output, unconverted
    CHECK(f.before == quantisedToUnorm8(kClearColour));
    CHECK(f.after == fromUnorm8(target.at(trace.x, trace.y)));
    CHECK(target.at(trace.x, trace.y) == toUnorm8(colour));
}

TEST_CASE("a draw binding two colour targets, or lines into RGBA8, is refused", "[raster][rgba8][bad-input]") {
    ColorTarget floats(kW, kH);
    Rgba8Target bytes(kW, kH);
    DepthTarget smaller(kW - 1, kH);
    Pipeline pipeline;
    const auto verts = randomTriangles(3);
    CHECK_THROWS_WITH(pipeline.drawTransformed<Attr4<float>>({.color = &floats, .colorRgba8 = &bytes}, PipelineState{},
                                                             verts, {}, test::EchoPS{}),
                      Catch::Contains("one colour target"));
    CHECK_THROWS_WITH(pipeline.drawTransformed<Attr4<float>>({.depth = &smaller, .colorRgba8 = &bytes}, PipelineState{},
                                                             verts, {}, test::EchoPS{}),
                      Catch::Contains("differ in size"));
    LineRasteriser lines;
    std::vector<Attr4<float>> pair(verts.begin(), verts.begin() + 2);
    CHECK_THROWS_WITH(lines.drawLines<Attr4<float>>({.colorRgba8 = &bytes}, PipelineState{}, pair, test::EchoPS{}),
                      Catch::Contains("RGBA32F"));
}
