// Output merger: depth test, blending and the colour write mask, per pixel.
// Both shading paths end here one pixel at a time, so their writes are the same
// operations in the same order (D3D11.3 spec 17: output merger).
#pragma once

#include <cstdint>
#include <limits>

#include "raster/lanes.hpp"

#ifdef __AVX__
#include <immintrin.h>
#endif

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

#ifdef __AVX__
// Eight lanes of colour, canonicalised (one NaN) and transposed into texels in
// registers: pairs[p] holds texels 2p and 2p + 1, rgba each.
inline void canonicalTexelPairs(const float* r, const float* g, const float* b, const float* a, __m256 (&pairs)[4]) {
    static_assert(kLanes == 8 && sizeof(Rgba) == 4 * sizeof(float));
    const __m256 quietNaN = _mm256_set1_ps(std::numeric_limits<float>::quiet_NaN());
    auto canonical = [&](const float* v) {
        const __m256 x = _mm256_loadu_ps(v);
        return _mm256_blendv_ps(quietNaN, x, _mm256_cmp_ps(x, x, _CMP_ORD_Q));
    };
    const __m256 R = canonical(r), G = canonical(g), B = canonical(b), A = canonical(a);
    const __m256 rg01 = _mm256_unpacklo_ps(R, G), rg23 = _mm256_unpackhi_ps(R, G);  // r0 g0 r1 g1 | r4 g4 r5 g5
    const __m256 ba01 = _mm256_unpacklo_ps(B, A), ba23 = _mm256_unpackhi_ps(B, A);
    const __m256 t04 = _mm256_shuffle_ps(rg01, ba01, 0x44), t15 = _mm256_shuffle_ps(rg01, ba01, 0xEE);  // texels 0|4, 1|5
    const __m256 t26 = _mm256_shuffle_ps(rg23, ba23, 0x44), t37 = _mm256_shuffle_ps(rg23, ba23, 0xEE);
    pairs[0] = _mm256_permute2f128_ps(t04, t15, 0x20);
    pairs[1] = _mm256_permute2f128_ps(t26, t37, 0x20);
    pairs[2] = _mm256_permute2f128_ps(t04, t15, 0x31);
    pairs[3] = _mm256_permute2f128_ps(t26, t37, 0x31);
}

// One texel's channels as lanes (r, g, b, a): all ones where `writeMask` lets the
// channel be written, for a blend that keeps the stored bits elsewhere.
inline __m128i channelsEnabled(uint8_t writeMask) {
    const __m128i channel = _mm_setr_epi32(kWriteR, kWriteG, kWriteB, kWriteA);
    return _mm_cmpeq_epi32(_mm_and_si128(_mm_set1_epi32(writeMask), channel), channel);
}
#endif

// Eight lanes of colour to eight consecutive texels, dst[i] = canonicalNaN(lane i):
// what a whole-pass kernel's row loop writes. With AVX the lanes are canonicalised
// and transposed into texels in registers and stored as four 32-byte halves of two
// cache lines, instead of eight 16-byte stores each after four NaN tests.
inline void storeCanonicalTexels(Rgba* dst, const Vec4<FloatV>& c) {
    alignas(32) float r[kLanes], g[kLanes], b[kLanes], a[kLanes];
    c.x.copy_to(r, stdx::vector_aligned);
    c.y.copy_to(g, stdx::vector_aligned);
    c.z.copy_to(b, stdx::vector_aligned);
    c.w.copy_to(a, stdx::vector_aligned);
#ifdef __AVX__
    __m256 pairs[4];
    canonicalTexelPairs(r, g, b, a, pairs);
    float* out = &dst[0].r;
    for (int p = 0; p < 4; ++p) _mm256_storeu_ps(out + 8 * p, pairs[p]);
#else
    for (int i = 0; i < kLanes; ++i) dst[i] = canonicalNaN(Rgba{r[i], g[i], b[i], a[i]});
#endif
}

// n texels copied as a pass writes them: dst[i] = canonicalNaN(src[i]), or with
// alpha 1 when `opaque` (a view shows a buffer whose alpha holds depth). Two texels
// per AVX register: GCC vectorised the scalar loop as de-interleaves and single-float
// stores (B5's view pass at 1 thread: 1.1 ms against a 0.5 ms streaming copy).
// `streaming`: non-temporal stores, for an output nothing in the frame reads again
// (they skip reading the lines in first; the caller fences before others read them).
inline void copyCanonicalTexels(Rgba* dst, const Rgba* src, int n, bool opaque = false, bool streaming = false) {
    auto copyOne = [&](int at) {
        dst[at] = canonicalNaN(opaque ? Rgba{src[at].r, src[at].g, src[at].b, 1.0f} : src[at]);
    };
    int i = 0;
#ifdef __AVX__
    const __m256 one = _mm256_set1_ps(1.0f), nan = _mm256_set1_ps(std::numeric_limits<float>::quiet_NaN());
    auto pair = [&](int at) {
        __m256 t = _mm256_loadu_ps(&src[at].r);
        if (opaque) t = _mm256_blend_ps(t, one, 0x88);  // lanes 3 and 7: the two alphas
        return _mm256_blendv_ps(t, nan, _mm256_cmp_ps(t, t, _CMP_UNORD_Q));
    };
    if (streaming) {
        if (n > 0 && reinterpret_cast<std::uintptr_t>(dst) % 32 != 0) copyOne(i++);
        if (reinterpret_cast<std::uintptr_t>(dst + i) % 32 == 0)
            for (; i + 2 <= n; i += 2) _mm256_stream_ps(&dst[i].r, pair(i));
    }
    for (; i + 2 <= n; i += 2) _mm256_storeu_ps(&dst[i].r, pair(i));
#endif
    for (; i < n; ++i) copyOne(i);
}

// Opaque blending of a 4x2 lane block (lanes 0-3 the pixels row0[0..3], lanes 4-7
// row1[0..3]) under a write mask: for each lane in `bits`, the channels `writeMask`
// enables get canonicalNaN of the lane, the rest keep their bits; what writePixel
// does pixel by pixel. With AVX2: the texels are transposed in registers and merged
// into the loaded block by a channel mask, four 32-byte loads and stores instead of
// up to eight pixel writes of four tested channels each. The caller owns all eight
// texels (they exist and no other task writes them), since lanes outside `bits` are
// written back as they were.
inline void writeOpaqueLaneBlock(Rgba* row0, Rgba* row1, const float* r, const float* g, const float* b,
                                 const float* a, unsigned bits, uint8_t writeMask) {
#ifdef __AVX2__
    __m256 pairs[4];
    canonicalTexelPairs(r, g, b, a, pairs);
    const __m256i enabled = _mm256_broadcastsi128_si256(channelsEnabled(writeMask));  // for both texels
    float* rows[2] = {&row0[0].r, &row1[0].r};
    for (int p = 0; p < 4; ++p) {
        // Lane 2p in the low texel, lane 2p + 1 in the high one.
        const __m256i laneBit = _mm256_setr_epi32(1 << (2 * p), 1 << (2 * p), 1 << (2 * p), 1 << (2 * p),
                                                  2 << (2 * p), 2 << (2 * p), 2 << (2 * p), 2 << (2 * p));
        const __m256i covered = _mm256_cmpeq_epi32(_mm256_and_si256(_mm256_set1_epi32(int(bits)), laneBit), laneBit);
        const __m256 take = _mm256_castsi256_ps(_mm256_and_si256(covered, enabled));
        float* at = rows[p / 2] + 8 * (p % 2);
#ifdef __AVX512VL__
        // A masked store leaves the other floats as they are without reading them: the
        // block's store no longer waits for its lines to arrive (the lit pass's floor
        // spent half its tile-raster samples on those loads).
        _mm256_mask_storeu_ps(at, __mmask8(_mm256_movemask_ps(take)), pairs[p]);
#else
        _mm256_storeu_ps(at, _mm256_blendv_ps(_mm256_loadu_ps(at), pairs[p], take));
#endif
    }
#else
    const BlendState opaque{BlendMode::Opaque, writeMask};
    for (int i = 0; i < kLanes; ++i)
        if ((bits >> i) & 1u) writePixel(opaque, Rgba{r[i], g[i], b[i], a[i]}, (i < 4 ? row0 : row1)[i % 4]);
#endif
}

// Opaque blending of eight lanes into pixels anywhere in the target (pending pixels
// of several triangles), under a write mask: writePixel's result for each lane in
// `bits`, in lane order, with `texelAt(i)` lane i's pixel. With AVX the lanes are
// canonicalised and transposed into texels in registers once, and each pixel takes
// its enabled channels in one 16-byte blend, instead of a call per pixel that tests
// four channels (the shadow maps' RGB-only tint: 7% of its draw's samples).
template <class TexelAt>
inline void writeOpaqueLanes(const float* r, const float* g, const float* b, const float* a, unsigned bits,
                             uint8_t writeMask, const TexelAt& texelAt) {
#ifdef __AVX__
    __m256 pairs[4];
    canonicalTexelPairs(r, g, b, a, pairs);
    alignas(32) float texels[kLanes * 4];  // lane i's texel at 4 i
    for (int p = 0; p < 4; ++p) _mm256_store_ps(texels + 8 * p, pairs[p]);
    const __m128 enabled = _mm_castsi128_ps(channelsEnabled(writeMask));
#ifdef __AVX512VL__
    const auto channels = __mmask8(_mm_movemask_ps(enabled));  // as writeOpaqueLaneBlock: no load
#endif
    for (unsigned rest = bits; rest != 0; rest &= rest - 1) {
        const int i = __builtin_ctz(rest);
        float* dst = &texelAt(i)->r;
#ifdef __AVX512VL__
        _mm_mask_storeu_ps(dst, channels, _mm_load_ps(texels + 4 * i));
#else
        _mm_storeu_ps(dst, _mm_blendv_ps(_mm_loadu_ps(dst), _mm_load_ps(texels + 4 * i), enabled));
#endif
    }
#else
    const BlendState opaque{BlendMode::Opaque, writeMask};
    for (unsigned rest = bits; rest != 0; rest &= rest - 1) {
        const int i = __builtin_ctz(rest);
        writePixel(opaque, Rgba{r[i], g[i], b[i], a[i]}, *texelAt(i));
    }
#endif
}

}  // namespace ts
