// Texel fetches for a block of lanes: Texture2D::fetch for 8 texel indices at once, the
// FloatV sampler's fast path (raster/sampler.hpp). Contract: every index is in
// [0, width * height) and fitsLaneIndex(texture) holds; lane i of the result has exactly
// the bits of fetch() of texel index[i] (RGBA8 converted as k / 255.0f, the same
// correctly rounded quotient as detail::kUnorm8ToFloat). With AVX2 the texels are loaded
// as whole vectors and transposed in registers; without it, a plain loop over lanes.
#pragma once

#include <cstdint>
#include <cstring>

#include "raster/lanes.hpp"
#include "raster/texture.hpp"

#ifdef __AVX2__
#include <immintrin.h>
#endif

namespace ts {

namespace detail {

// Texel indices are int32 lanes (y * width + x): up to 2^29 texels (far above the
// 2048^2 shadow maps) they cannot overflow. Larger textures take the per-lane path.
inline constexpr std::int64_t kMaxLaneIndexedTexels = std::int64_t(1) << 29;
inline bool fitsLaneIndex(const Texture2D& t) {
    return std::int64_t(t.width()) * std::int64_t(t.height()) <= kMaxLaneIndexedTexels;
}

#ifdef __AVX2__
// FloatV and IntV are 8 x 32 bits, one AVX register; these only change the C++ type
// (the aligned store and load fold away at -O2).
inline __m256i toNative(const IntV& v) {
    alignas(32) int a[kLanes];
    v.copy_to(a, stdx::vector_aligned);
    return _mm256_load_si256(reinterpret_cast<const __m256i*>(a));
}
inline FloatV fromNative(__m256 v) {
    alignas(32) float a[kLanes];
    _mm256_store_ps(a, v);
    return FloatV(a, stdx::vector_aligned);
}
inline IntV fromNative(__m256i v) {
    alignas(32) int a[kLanes];
    _mm256_store_si256(reinterpret_cast<__m256i*>(a), v);
    return IntV(a, stdx::vector_aligned);
}
#endif

#ifdef __AVX2__
// Texel lo's RGBA in the low 128 bits, texel hi's in the high 128 bits.
[[gnu::always_inline]] inline __m256 loadTexelPair(const float* base, int lo, int hi) {
    return _mm256_insertf128_ps(_mm256_castps128_ps256(_mm_loadu_ps(base + 4 * std::size_t(lo))),
                                _mm_loadu_ps(base + 4 * std::size_t(hi)), 1);
}
#endif

// 8 RGBA32F texels into 4 channel lanes.
[[gnu::always_inline]] inline Vec4<FloatV> fetchFloatLanes(const Rgba* texels, const IntV& index) {
#ifdef __AVX2__
    // Two texels per register (lane i in the low half, lane i + 4 in the high half),
    // then a 4x4 transpose within each half: 8 loads and 8 shuffles, no scalar stores.
    // Four vgatherdps (one per channel) were slower on Zen 4: point-sampling a 2048^2
    // map for 1280x720 pixels took 8-11 ms with gathers, 4.5-5.5 ms with this.
    alignas(32) int at[kLanes];
    index.copy_to(at, stdx::vector_aligned);
    const float* base = &texels[0].r;
    static_assert(sizeof(Rgba) == 4 * sizeof(float));
    const __m256 t04 = loadTexelPair(base, at[0], at[4]), t15 = loadTexelPair(base, at[1], at[5]);
    const __m256 t26 = loadTexelPair(base, at[2], at[6]), t37 = loadTexelPair(base, at[3], at[7]);
    const __m256d rg01 = _mm256_castps_pd(_mm256_unpacklo_ps(t04, t15));  // r0 r1 g0 g1 | r4 r5 g4 g5
    const __m256d ba01 = _mm256_castps_pd(_mm256_unpackhi_ps(t04, t15));  // b0 b1 a0 a1 | b4 b5 a4 a5
    const __m256d rg23 = _mm256_castps_pd(_mm256_unpacklo_ps(t26, t37));
    const __m256d ba23 = _mm256_castps_pd(_mm256_unpackhi_ps(t26, t37));
    return {fromNative(_mm256_castpd_ps(_mm256_unpacklo_pd(rg01, rg23))),
            fromNative(_mm256_castpd_ps(_mm256_unpackhi_pd(rg01, rg23))),
            fromNative(_mm256_castpd_ps(_mm256_unpacklo_pd(ba01, ba23))),
            fromNative(_mm256_castpd_ps(_mm256_unpackhi_pd(ba01, ba23)))};
#else
    return {FloatV([&](auto i) { return texels[index[i]].r; }), FloatV([&](auto i) { return texels[index[i]].g; }),
            FloatV([&](auto i) { return texels[index[i]].b; }), FloatV([&](auto i) { return texels[index[i]].a; })};
#endif
}

// 8 R32Float texels (one float each) into a lane.
[[gnu::always_inline]] inline FloatV fetchR32Lanes(const float* texels, const IntV& index) {
#ifdef __AVX2__
    // One gather; eight scalar loads measured the same (B4 main pass, 63.5 ms either way).
    return fromNative(_mm256_i32gather_ps(texels, toNative(index), 4));
#else
    return FloatV([&](auto i) { return texels[index[i]]; });
#endif
}

// 8 RGBA8 texels as 32-bit words, R in the low byte (the memory order R, G, B, A).
[[gnu::always_inline]] inline IntV fetchRgba8Words(const std::uint8_t* rgba, const IntV& index) {
#ifdef __AVX2__
    // x86 is little-endian: the word loaded at byte 4 * index has R in its low byte.
    // (Eight scalar loads instead of the gather measured the same on the floor pass.)
    return fromNative(_mm256_i32gather_epi32(reinterpret_cast<const int*>(rgba), toNative(index), 4));
#else
    return IntV([&](auto i) {
        const std::uint8_t* p = rgba + 4 * std::size_t(int(index[i]));
        return int(std::uint32_t(p[0]) | std::uint32_t(p[1]) << 8 | std::uint32_t(p[2]) << 16 |
                   std::uint32_t(p[3]) << 24);
    });
#endif
}

// 8 pairs of RGBA8 texels side by side in memory: lane i of `left` is the word at texel
// index[i], of `right` the word at index[i] + 1 (both within the texture). A bilinear
// footprint's two columns in one 8-byte load per lane where two gathers would read them
// a word at a time: a vpgatherdd of 8 words takes about 12 cycles on Zen 4, the eight
// loads and eight shuffles and inserts that replace two of them about a third of that
// (a loop over the floor's footprints, 1 thread).
[[gnu::always_inline]] inline void fetchRgba8WordPairs(const std::uint8_t* rgba, const IntV& index, IntV& left,
                                                       IntV& right) {
#ifdef __AVX2__
    alignas(32) int at[kLanes];
    index.copy_to(at, stdx::vector_aligned);
    auto pairOf = [&](int lane) {  // (left, right) of one lane in the low 64 bits
        return _mm_loadl_epi64(reinterpret_cast<const __m128i*>(rgba + 4 * std::size_t(at[lane])));
    };
    auto twoLanes = [&](int a, int b) { return _mm_unpacklo_epi64(pairOf(a), pairOf(b)); };
    // Lanes 0, 1 | 4, 5 and 2, 3 | 6, 7, each lane's left word first.
    const __m256 lanes0145 = _mm256_castsi256_ps(_mm256_inserti128_si256(_mm256_castsi128_si256(twoLanes(0, 1)),
                                                                        twoLanes(4, 5), 1));
    const __m256 lanes2367 = _mm256_castsi256_ps(_mm256_inserti128_si256(_mm256_castsi128_si256(twoLanes(2, 3)),
                                                                        twoLanes(6, 7), 1));
    left = fromNative(_mm256_castps_si256(_mm256_shuffle_ps(lanes0145, lanes2367, _MM_SHUFFLE(2, 0, 2, 0))));
    right = fromNative(_mm256_castps_si256(_mm256_shuffle_ps(lanes0145, lanes2367, _MM_SHUFFLE(3, 1, 3, 1))));
#else
    left = fetchRgba8Words(rgba, index);
    right = fetchRgba8Words(rgba, index + IntV(1));
#endif
}

// UNORM8 -> float in lanes: the IEEE quotient k / 255.0f, the value kUnorm8ToFloat holds.
[[gnu::always_inline]] inline FloatV unorm8Lanes(const IntV& k) {
#ifdef __AVX2__
    // The intrinsic because GCC 12 does not always inline the simd division (a call
    // per channel and tap); same IEEE division.
    return fromNative(_mm256_div_ps(_mm256_cvtepi32_ps(toNative(k)), _mm256_set1_ps(255.0f)));
#else
    return stdx::static_simd_cast<FloatV>(k) / FloatV(255.0f);
#endif
}

// One channel of 8 RGBA8 words (R in the low byte): the byte at bit `shift`, as float.
[[gnu::always_inline]] inline FloatV unorm8Channel(const IntV& words, int shift) {
    return unorm8Lanes((words >> shift) & IntV(0xFF));
}

[[gnu::always_inline]] inline Vec4<FloatV> fetchLanes(const Texture2D& t, const IntV& index) {
    if (t.format() == TexelFormat::Rgba32Float) return fetchFloatLanes(t.floatTexels(), index);
    if (t.format() == TexelFormat::R32Float)
        return {fetchR32Lanes(t.r32Texels(), index), FloatV(0.0f), FloatV(0.0f), FloatV(1.0f)};
    const IntV words = fetchRgba8Words(t.rgba8Texels(), index);
    return {unorm8Channel(words, 0), unorm8Channel(words, 8), unorm8Channel(words, 16), unorm8Channel(words, 24)};
}

// WholeTilePlane::at for 8 pixels (x, y) in lanes, bit for bit: each edge value is an
// exact integer as a double (below 2^53: products of |A| < 2^23 and pixel centres
// below 2^21, plus |C| < 2^47), rounded once to float as the scalar int64 is.
[[gnu::always_inline]] inline FloatV planeDepthLanes(const WholeTilePlane& p, const IntV& x, const IntV& y) {
    // GCC's vector types: stdx's double lanes go through 512-bit intrinsics that GCC 12
    // warns about (their undefined-register idiom).
    using D8 = double __attribute__((vector_size(kLanes * sizeof(double))));
    using I8 = int __attribute__((vector_size(kLanes * sizeof(int))));
    using F8 = float __attribute__((vector_size(kLanes * sizeof(float))));
    alignas(32) int xs[kLanes], ys[kLanes];
    x.copy_to(xs, stdx::vector_aligned);
    y.copy_to(ys, stdx::vector_aligned);
    I8 xi, yi;
    std::memcpy(&xi, xs, sizeof(xi));
    std::memcpy(&yi, ys, sizeof(yi));
    const D8 px = __builtin_convertvector(xi, D8) * double(kSubpixelOne) + double(kSubpixelHalf);
    const D8 py = __builtin_convertvector(yi, D8) * double(kSubpixelOne) + double(kSubpixelHalf);
    auto edge = [&](int64_t c, int32_t a, int32_t b) {
        return __builtin_convertvector((double(c) + double(a) * px) + double(b) * py, F8);
    };
    const F8 e0 = edge(p.C0, p.A0, p.B0), e2 = edge(p.C2, p.A2, p.B2);
    const F8 l1 = e2 * p.rcpArea, l2 = e0 * p.rcpArea;
    const F8 z = (p.z0 + p.dz1 * l1) + p.dz2 * l2;
    auto splat = [](float v) { return F8{v, v, v, v, v, v, v, v}; };  // -0 stays -0
    const F8 above = z > p.minDepth ? z : splat(p.minDepth);
    const F8 clamped = above < p.maxDepth ? above : splat(p.maxDepth);
    alignas(32) float out[kLanes];
    std::memcpy(out, &clamped, sizeof(out));
    return FloatV(out, stdx::vector_aligned);
}

// A hint, no value: asks the cache for the texels of 8 lanes that a later block will
// read. Indices as fetchLanes takes them.
[[gnu::always_inline]] inline void prefetchLanes(const Texture2D& t, const IntV& index) {
    alignas(32) int at[kLanes];
    index.copy_to(at, stdx::vector_aligned);
    const char* base = t.format() == TexelFormat::Rgba32Float ? reinterpret_cast<const char*>(t.floatTexels())
                       : t.format() == TexelFormat::R32Float  ? reinterpret_cast<const char*>(t.r32Texels())
                                                               : reinterpret_cast<const char*>(t.rgba8Texels());
    const std::size_t stride = t.format() == TexelFormat::Rgba32Float ? sizeof(Rgba) : 4;
    for (int i = 0; i < kLanes; ++i) __builtin_prefetch(base + stride * std::size_t(at[i]));
}

}  // namespace detail

}  // namespace ts
