// Full-screen passes: one triangle that covers the viewport, and Load by pixel.
// Post-processing passes (blend, blur, depth of field, stage views) are pixel
// shaders run once per output pixel; they read their inputs by the pixel's own
// position (SV_Position), so "the texel under this pixel" is exact, not a
// bilinear sample at an interpolated uv.
#pragma once

#include <cmath>
#include <concepts>
#include <cstdint>
#include <vector>

#include "raster/lanes.hpp"
#include "raster/pipeline.hpp"
#include "raster/sampler.hpp"
#include "raster/texture.hpp"

namespace ts {

template <class L> struct ScreenVaryings {
    Vec4<L> svPosition;  // pixel centre (x + 0.5, y + 0.5), depth 0
};

// Runs `ps` once for every pixel of the bound colour target through the rasteriser
// (no depth test, no culling; the blend state and write mask apply).
template <class PS>
DrawStats drawFullscreenPerPixel(Pipeline& pipeline, ColorTarget& target, const PS& ps, BlendState blend = {}) {
    // A triangle with corners (-1,-1), (3,-1), (-1,3) in clip space covers [-1,1]^2.
    static const std::vector<ScreenVaryings<float>> kTriangle = {
        {{-1.0f, -1.0f, 0.0f, 1.0f}}, {{-1.0f, 3.0f, 0.0f, 1.0f}}, {{3.0f, -1.0f, 0.0f, 1.0f}}};
    PipelineState state;
    state.raster.cull = CullMode::None;
    state.depth = {DepthFunc::Always, false};
    state.blend = blend;
    return pipeline.drawTransformed<ScreenVaryings<float>>({&target, nullptr}, state, kTriangle, {}, ps);
}

// A full-screen shader may bring a whole-pass kernel, `bool drawTarget(ColorTarget&)
// const`, that writes every pixel exactly as running the shader per pixel would
// (bit for bit; its tests say so) but shares work between pixels, which a pixel
// shader cannot. It returns false when it does not handle the inputs.
template <class PS>
concept HasPassKernel = requires(const PS& ps, ColorTarget& t) {
    { ps.drawTarget(t) } -> std::convertible_to<bool>;
};

// What the rasteriser reports for the full-screen triangle over a w x h target,
// so a pass kernel's counters are the per-pixel path's.
inline DrawStats fullscreenStats(int width, int height) {
    DrawStats s;
    s.trianglesIn = 1;
    s.trianglesRasterised = 1;
    s.tileEntries = uint64_t(TileGrid::over({0, 0, width, height}).count());
    s.pixelsCovered = s.pixelsShaded = uint64_t(width) * uint64_t(height);
    s.written = s.drawn = {0, 0, width, height};
    return s;
}

// Runs `ps` once for every pixel of the bound colour target (no depth test, no
// culling; the blend state and write mask apply): through the shader's pass kernel
// when it has one and the pass is a plain overwrite with no pixel history bound,
// else through the rasteriser. Both write the same bits.
template <class PS>
DrawStats drawFullscreen(Pipeline& pipeline, ColorTarget& target, const PS& ps, BlendState blend = {}) {
    if constexpr (HasPassKernel<PS>) {
        if (blend.mode == BlendMode::Opaque && blend.writeMask == kWriteAll && !pipeline.trace() &&
            ps.drawTarget(target))
            return fullscreenStats(target.width(), target.height());
    }
    return drawFullscreenPerPixel(pipeline, target, ps, blend);
}

// HLSL Texture2D.Load(int3(svPosition.xy, 0)) scaled by `ratio`: the texel under
// pixel position `pos` * ratio (clamped to the texture), per lane.
// One axis of it: the texel index loadAt reads for coordinate `p` over `extent`
// texels. Pass kernels index with it, so they read the texels the shader reads.
inline int loadIndex(float p, float ratio, int extent) {
    const float f = std::floor(p * ratio), hi = float(extent - 1);
    return int(f < 0.0f ? 0.0f : (f > hi ? hi : f));
}

template <class L> inline Vec4<L> loadAt(const Texture2D& tex, const Vec4<L>& pos, float ratio = 1.0f) {
    detail::Taps<L> taps;
    for (int i = 0; i < detail::kLaneCount<L>; ++i) {
        const int x = loadIndex(detail::laneOf(pos.x, i), ratio, tex.width());
        const int y = loadIndex(detail::laneOf(pos.y, i), ratio, tex.height());
        taps.set(i, tex.fetch(x, y));
    }
    return taps.lanes();
}

// A pixel centre as the rasteriser gives it to a full-screen shader.
inline float pixelCentre(int i) { return float(i) + 0.5f; }

// Output rows per task of the per-pixel pass kernels (blend, depth of field).
inline constexpr int kPassBand = 16;

}  // namespace ts
