// One draw of clip-space triangles with test::EchoPS into fresh targets, and the same
// draw checked bit for bit against the scalar reference rasteriser: what the extremes
// tests (test_raster_extremes.cpp, test_extremes.cpp) do case after case.
#pragma once

#include <span>
#include <vector>

#include <catch2/catch.hpp>

#include "raster/pipeline.hpp"
#include "tests/reference_raster.hpp"
#include "tests/test_support.hpp"

namespace ts::test {

struct EchoDrawn {
    DrawStats stats;
    ColorTarget color;
    DepthTarget depth;
};

struct EchoDrawOptions {
    DepthFunc func = DepthFunc::Less;
    ShadePath path = ShadePath::Simd;
    float clearDepth = 1.0f;
};

// Culling off, colour cleared to 0, depth to options.clearDepth.
inline EchoDrawn drawEcho(const std::vector<Attr4<float>>& v, int width, int height,
                          const std::vector<uint32_t>& indices = {}, const EchoDrawOptions& options = {}) {
    EchoDrawn r{{}, ColorTarget(width, height), DepthTarget(width, height)};
    r.color.clear({0, 0, 0, 0});
    r.depth.clear(options.clearDepth);
    Pipeline pipeline;
    PipelineState state;
    state.raster.cull = CullMode::None;
    state.depth.func = options.func;
    state.path = options.path;
    r.stats = pipeline.drawTransformed<Attr4<float>>({&r.color, &r.depth}, state, v, indices, EchoPS{});
    return r;
}

// The tiled path equals the reference bit for bit (the reference shares only the clipper).
inline void requireEchoMatchesReference(const std::vector<Attr4<float>>& v, int width, int height) {
    const EchoDrawn tiled = drawEcho(v, width, height);
    ColorTarget color(width, height);
    DepthTarget depth(width, height);
    color.clear({0, 0, 0, 0});
    depth.clear(1.0f);
    ref::draw<Attr4<float>>(std::span<const Attr4<float>>(v), {}, ref::RefState{CullMode::None}, EchoPS{}, &color,
                            &depth);
    INFO(firstDifference(tiled.color, color));
    REQUIRE(sameBits(tiled.color, color));
    REQUIRE(sameBits(tiled.depth, depth));
}

}  // namespace ts::test
