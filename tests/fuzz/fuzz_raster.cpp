// libFuzzer target: triangle setup and rasterisation fed raw floats. The bytes are
// a small target size, a cull mode and depth function, then clip-space vertices
// (position xyzw + 4 varyings, 8 floats each, any bits: NaN, Inf, huge, denormal)
// drawn with Pipeline::drawTransformed. Checked on every input:
//   - no crash, no sanitizer report;
//   - every depth value is finite and in [0, 1];
//   - the SIMD and scalar paths and the test suite's reference rasteriser write
//     bit-identical colour and depth;
//   - the same draw into an RGBA8 target (cleared by the draw, its depth kept in the
//     tile) stores the RGBA32F colour converted, byte for byte;
//   - the counters are consistent with the triangles given.
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <span>
#include <vector>

#include "raster/pipeline.hpp"
#include "tests/fuzz/fuzz_support.hpp"
#include "tests/reference_raster.hpp"
#include "tests/test_support.hpp"

namespace {

using Vertex = ts::test::Attr4<float>;

constexpr size_t kHeaderBytes = 3;
constexpr size_t kMaxTriangles = 256;

[[noreturn]] void fail(const char* what) { ts::fuzz::fail("fuzz_raster", what); }

using Frame = ts::fuzz::ClearedFrame;

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    if (size < kHeaderBytes) return 0;
    const int width = 1 + data[0] % 64, height = 1 + data[1] % 64;
    const auto cull = static_cast<ts::CullMode>(data[2] % 3);
    const auto depthFunc = static_cast<ts::DepthFunc>((data[2] / 3) % 3);

    const size_t floats = (size - kHeaderBytes) / sizeof(float);
    const size_t vertexCount = std::min(floats / 8 / 3, kMaxTriangles) * 3;
    std::vector<Vertex> vertices(vertexCount);
    if (vertexCount > 0) std::memcpy(vertices.data(), data + kHeaderBytes, vertexCount * sizeof(Vertex));

    ts::PipelineState state;
    state.raster.cull = cull;
    state.depth.func = depthFunc;
    ts::Pipeline pipeline;
    const std::span<const Vertex> span(vertices);

    Frame simd(width, height), scalar(width, height), reference(width, height);
    state.path = ts::ShadePath::Simd;
    const ts::DrawStats stats =
        pipeline.drawTransformed<Vertex>({&simd.color, &simd.depth}, state, span, {}, ts::test::EchoPS{});
    ts::Rgba8Target bytes(width, height);
    ts::DepthTarget bytesDepth(width, height);
    pipeline.drawTransformed<Vertex>({.depth = &bytesDepth,
                                      .clearColor = ts::Rgba{},
                                      .clearDepth = 1.0f,
                                      .storeDepth = ts::DepthStore::Discard,
                                      .colorRgba8 = &bytes},
                                     state, span, {}, ts::test::EchoPS{});
    state.path = ts::ShadePath::Scalar;
    pipeline.drawTransformed<Vertex>({&scalar.color, &scalar.depth}, state, span, {}, ts::test::EchoPS{});
    ts::ref::RefState ref;
    ref.cull = cull;
    ref.depthFunc = depthFunc;
    ts::ref::draw<Vertex>(span, {}, ref, ts::test::EchoPS{}, &reference.color, &reference.depth);

    for (float d : simd.depth.values())
        if (!(d >= 0.0f && d <= 1.0f)) fail("a depth value outside [0, 1] or not finite");
    if (!ts::test::sameBits(simd.color, scalar.color) || !ts::test::sameBits(simd.depth, scalar.depth))
        fail("the SIMD and scalar paths differ");
    if (!ts::test::sameBits(simd.color, reference.color) || !ts::test::sameBits(simd.depth, reference.depth))
        fail("the tiled rasteriser differs from the reference");
    for (int y = 0; y < height; ++y)
        for (int x = 0; x < width; ++x)
            if (!(bytes.at(x, y) == ts::toUnorm8(simd.color.at(x, y))))
                fail("the RGBA8 target differs from the RGBA32F colour converted");
    if (stats.trianglesIn != vertexCount / 3) fail("trianglesIn does not count the triangles given");
    // Each triangle given is dropped (non-finite), clipped away, clipped, or neither.
    if (stats.droppedNonFinite + stats.clippedAway + stats.clipped > stats.trianglesIn)
        fail("the counters account for more triangles than were given");
    return 0;
}
