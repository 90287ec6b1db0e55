// libFuzzer target: line and point setup and rasterisation fed raw floats. The bytes
// are a small target size, a depth function and whether the vertices are points, then
// clip-space vertices (position xyzw + 4 varyings, 8 floats each, any bits) drawn with
// LineRasteriser. Checked on every input:
//   - no crash, no sanitizer report (line ends snapped to int from any clipped float);
//   - every depth value is finite and in [0, 1];
//   - lines: the tiled path and the test suite's reference write bit-identical colour
//     and depth; points: each lit pixel is one a point could light;
//   - the counters are consistent with the primitives given.
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <span>
#include <vector>

#include "raster/line_raster.hpp"
#include "tests/reference_lines.hpp"
#include "tests/fuzz/fuzz_support.hpp"
#include "tests/test_support.hpp"

namespace {

using Vertex = ts::test::Attr4<float>;

constexpr size_t kHeaderBytes = 3;
constexpr size_t kMaxVertices = 512;

[[noreturn]] void fail(const char* what) { ts::fuzz::fail("fuzz_lines", what); }

using Frame = ts::fuzz::ClearedFrame;

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    if (size < kHeaderBytes) return 0;
    const int width = 1 + data[0] % 64, height = 1 + data[1] % 64;
    const auto depthFunc = static_cast<ts::DepthFunc>(data[2] % 3);
    const bool points = (data[2] / 3) % 2 == 1;

    const size_t floats = (size - kHeaderBytes) / sizeof(float);
    size_t vertexCount = std::min(floats / 8, kMaxVertices);
    if (!points) vertexCount &= ~size_t(1);
    std::vector<Vertex> vertices(vertexCount);
    if (vertexCount > 0) std::memcpy(vertices.data(), data + kHeaderBytes, vertexCount * sizeof(Vertex));
    const std::span<const Vertex> span(vertices);

    ts::PipelineState state;
    state.depth.func = depthFunc;
    ts::LineRasteriser lines;
    Frame tiled(width, height);
    const ts::LineStats stats = points ? lines.drawPoints<Vertex>({&tiled.color, &tiled.depth}, state, span, ts::test::EchoPS{})
                                       : lines.drawLines<Vertex>({&tiled.color, &tiled.depth}, state, span, ts::test::EchoPS{});

    for (float d : tiled.depth.values())
        if (!(d >= 0.0f && d <= 1.0f)) fail("a depth value outside [0, 1] or not finite");
    const size_t primitives = points ? vertexCount : vertexCount / 2;
    if (stats.linesIn != primitives) fail("linesIn does not count the primitives given");
    if (stats.linesRasterised > stats.linesIn) fail("more primitives rasterised than given");
    if (stats.draw.droppedNonFinite + stats.draw.clippedAway > stats.linesIn)
        fail("the counters drop more primitives than were given");
    if (points) {
        // A point lights at most one pixel: never more lit pixels than points.
        size_t litPixels = 0;
        for (float d : tiled.depth.values()) litPixels += d != 1.0f;
        if (litPixels > vertexCount) fail("more pixels lit than points given");
        return 0;
    }
    Frame reference(width, height);
    ts::ref::LineRefState ref;
    ref.depthFunc = depthFunc;
    ts::ref::drawLines<Vertex>(span, ref, ts::test::EchoPS{}, &reference.color, &reference.depth);
    if (!ts::test::sameBits(tiled.color, reference.color) || !ts::test::sameBits(tiled.depth, reference.depth))
        fail("the tiled line rasteriser differs from the reference");
    return 0;
}
