// Output merger: depth test, blending and the colour write mask, per pixel.
// Both shading paths end here one pixel at a time, so their writes are the same
// operations in the same order (D3D11.3 spec 17: output merger).
#pragma once

#include <cstdint>
#include <limits>

#include "raster/state.hpp"
#include "raster/target.hpp"

namespace ts {

inline bool depthPasses(DepthFunc func, float incoming, float stored) {
    switch (func) {
        case DepthFunc::Always: return true;
        case DepthFunc::Less: return incoming < stored;
        case DepthFunc::LessEqual: return incoming <= stored;
    }
    return false;
}

// Alpha blending is SRC_ALPHA / INV_SRC_ALPHA on colour and ONE / INV_SRC_ALPHA on
// alpha (premultiplied-over for the alpha channel), the usual transparency state.
inline Rgba blendPixel(BlendMode mode, const Rgba& src, const Rgba& dst) {
    if (mode == BlendMode::Opaque) return src;
    const float inv = 1.0f - src.a;
    return {src.r * src.a + dst.r * inv, src.g * src.a + dst.g * inv, src.b * src.a + dst.b * inv,
            src.a + dst.a * inv};
}

// D3D11 keeps NaN a NaN through arithmetic but leaves its bits unspecified, and so
// does the compiler: clang may swap the operands of a commutative add, and with two
// NaN inputs x86 returns the first one's payload, so the SIMD and scalar builds of a
// shader can disagree on which NaN they produce. Every colour written to a target is
// therefore one NaN, the positive quiet NaN, which keeps targets bit-identical across
// paths, thread counts and compilers (fuzz_raster found the difference under clang).
inline float canonicalNaN(float v) { return v == v ? v : std::numeric_limits<float>::quiet_NaN(); }
inline Rgba canonicalNaN(const Rgba& c) {
    return {canonicalNaN(c.r), canonicalNaN(c.g), canonicalNaN(c.b), canonicalNaN(c.a)};
}

inline void writePixel(const BlendState& bs, const Rgba& src, Rgba& dst) {
    const Rgba out = canonicalNaN(blendPixel(bs.mode, src, dst));
    if (bs.writeMask & kWriteR) dst.r = out.r;
    if (bs.writeMask & kWriteG) dst.g = out.g;
    if (bs.writeMask & kWriteB) dst.b = out.b;
    if (bs.writeMask & kWriteA) dst.a = out.a;
}

}  // namespace ts
