// Sampler state and sample(): HLSL Texture2D.Sample at mip 0 (no mips, no
// anisotropy: the seed's passes sample screen-sized targets 1:1 or at a fixed ratio).
// Lane-generic over L = float | FloatV; the coordinate and weight maths run in L. The
// float path fetches one texel at a time (the reference, and the one to step through);
// the FloatV path addresses and fetches 8 lanes at once in int lanes (raster/texel_lanes.hpp)
// and returns the float result lane by lane, bit for bit (same IEEE operations in the
// same order, -ffp-contract=off).
#pragma once

#include <cassert>
#include <cfloat>
#include <cmath>
#include <cstdint>
#include <utility>

#include "raster/lanes.hpp"
#include "raster/texel_lanes.hpp"
#include "raster/texture.hpp"

namespace ts {

enum class Filter : std::uint8_t {
    Point,     // D3D11_FILTER_MIN_MAG_MIP_POINT
    Bilinear,  // D3D11_FILTER_MIN_MAG_MIP_LINEAR at mip 0
};

enum class AddressMode : std::uint8_t {
    Wrap,    // D3D11_TEXTURE_ADDRESS_WRAP: texel index modulo the extent
    Clamp,   // D3D11_TEXTURE_ADDRESS_CLAMP: texel index clamped to [0, extent - 1]
    Border,  // D3D11_TEXTURE_ADDRESS_BORDER: taps outside the texture read `border`
};

// Defaults are D3D11's default sampler state: linear, clamp, border (1, 1, 1, 1).
struct Sampler {
    Filter filter = Filter::Bilinear;
    AddressMode addressU = AddressMode::Clamp;
    AddressMode addressV = AddressMode::Clamp;
    Rgba border{1.0f, 1.0f, 1.0f, 1.0f};

    static Sampler make(Filter f, AddressMode a, Rgba borderColour = {1.0f, 1.0f, 1.0f, 1.0f}) {
        return Sampler{f, a, a, borderColour};
    }
};

// ---- The arithmetic, exactly (all float, IEEE round-to-nearest, no FMA) -------------
//
// W, H = texture extent as float (exact: W, H <= 2^24).
// Bilinear (D3D11 texel centres at integer + 0.5):
//   x  = u * W - 0.5f               two roundings: the product, then the subtraction
//   x  = finite(x) ? x : -0.5f      NaN / +-Inf / overflowed u*W act as u = 0
//   x0 = floor(x)                   exact
//   fx = x - x0                     exact for x >= 0; one rounding for x < 0
//   gx = 1.0f - fx                  one rounding
//   (y, y0, fy, gy likewise from v and H)
//   taps t00 = T[x0, y0], t10 = T[x0 + 1, y0], t01 = T[x0, y0 + 1], t11 = T[x0 + 1, y0 + 1]
//   result = (t00 * gx + t10 * fx) * gy + (t01 * gx + t11 * fx) * fy
//            per channel, evaluated in exactly this order, each * and + rounded.
// So at an exact texel centre (fx = fy = 0) the result is the texel itself
// (t * 1 + t' * 0 = t for finite t'; a -0.0 texel comes back as +0.0).
// Full float weights, not D3D11's 8-bit sub-texel fixed point: the blend and DOF
// passes compare against analytic box filters, which quantised weights would blur.
// Point: x = u * W (one rounding), non-finite -> 0, x0 = floor(x): the texel whose
// centre is nearest to x - 0.5 (ties go up), as D3D11 point sampling picks.
//
// Addressing works on the integer-valued float x0 (never a cast of an unbounded
// value to int, so huge u cannot overflow):
//   Wrap:   i = fmod(x0, W), + W if negative    (fmod is exact; result in [0, W))
//   Clamp:  i = min(max(x0, 0), W - 1)
//   Border: i = x0 if 0 <= x0 < W, else the tap is the border colour
// Beyond |x| = 2^23 every float is an integer, so fx = 0 and the x0 + 1 tap has
// weight 0: huge wrapped coordinates degrade to point sampling, never out of range.
// A tap weight of 0 times an infinite texel would give NaN; targets hold no Inf.

namespace detail {

template <class L> inline constexpr int kLaneCount = 1;
template <> inline constexpr int kLaneCount<FloatV> = kLanes;

inline float laneOf(float v, int) { return v; }
inline float laneOf(const FloatV& v, int i) { return v[i]; }
// NaN fails every comparison, so |x| <= FLT_MAX is false for NaN and for +-Inf.
template <class L> [[gnu::always_inline]] inline L finiteOr(const L& x, float fallback) {
    return select(vabs(x) <= L(FLT_MAX), x, L(fallback));
}

// Integer-valued finite float texel index -> index in [0, n), or -1 for a border tap.
inline int addressTexel(float i, int n, AddressMode mode) {
    const float fn = float(n);
    switch (mode) {
    case AddressMode::Wrap: {
        // fmod of integer-valued floats is exact and truncates towards zero, as the
        // integer remainder does: below 2^31 the two are the same number, and the
        // integer one costs a division instead of a libm call.
        if (std::fabs(i) < 2147483648.0f) {
            int r = int(i) % n;
            if (r < 0) r += n;
            return r;
        }
        float r = std::fmod(i, fn);  // exact, in (-n, n)
        if (r < 0.0f) r += fn;       // exact: an integer below 2^24
        return int(r);
    }
    case AddressMode::Clamp:
        return int(i < 0.0f ? 0.0f : (i > fn - 1.0f ? fn - 1.0f : i));
    case AddressMode::Border:
        return (i >= 0.0f && i < fn) ? int(i) : -1;
    }
    return 0;  // unreachable: every enumerator returns above
}

inline Rgba tap(const Texture2D& t, const Sampler& s, int x, int y) {
    return (x < 0 || y < 0) ? s.border : t.fetch(x, y);
}

// Gathered taps for a block of lanes: each tap fetched once into plain arrays, then
// loaded into lanes in one go (writing simd lanes one by one goes through memory).
template <class L> struct Taps {
    float r[kLaneCount<L>], g[kLaneCount<L>], b[kLaneCount<L>], a[kLaneCount<L>];
    void set(int i, const Rgba& c) { r[i] = c.r, g[i] = c.g, b[i] = c.b, a[i] = c.a; }
    Vec4<L> lanes() const {
        if constexpr (kLaneCount<L> == 1) {
            return {r[0], g[0], b[0], a[0]};
        } else {
            return {L(r, stdx::element_aligned), L(g, stdx::element_aligned), L(b, stdx::element_aligned),
                    L(a, stdx::element_aligned)};
        }
    }
};

// Integer-valued finite texel coordinates in lanes -> texel indices in int lanes, as
// addressTexel computes them lane by lane; false when some lane needs addressTexel
// itself (Border taps, or a wrapped coordinate far outside the texture).
[[gnu::always_inline]] inline bool addressLanes(const FloatV& i, int n, AddressMode mode, IntV& index) {
    const FloatV fn = FloatV(float(n));
    switch (mode) {
    case AddressMode::Wrap: {
        // Within [-n, 2n) the remainder is one add or subtract, exact in float (its
        // result is an integer in [0, n), n <= 2^24). Beyond it (|u| well past 1, rare)
        // addressTexel decides.
        if (!stdx::all_of(i >= -fn && i < fn * FloatV(2.0f))) return false;
        index = stdx::static_simd_cast<IntV>(select(i < FloatV(0.0f), i + fn, select(i >= fn, i - fn, i)));
        return true;
    }
    case AddressMode::Clamp:
        // addressTexel's clamp: i is finite, so vmin/vmax see no NaN and agree with it.
        index = stdx::static_simd_cast<IntV>(vmin(vmax(i, FloatV(0.0f)), fn - FloatV(1.0f)));
        return true;
    case AddressMode::Border:
        return false;
    }
    return false;  // unreachable: every enumerator returns above
}

// The four taps of a 2x2 footprint in lanes: texels (x0, y0), (x0 + 1, y0), (x0, y0 + 1),
// (x0 + 1, y0 + 1) for integer-valued finite x0, y0, each axis addressed with its mode
// as addressTexel would. footprintIndices gives their texel indices, and false when
// addressLanes declines some lane (the caller then takes its per-lane path; `at` is
// then unset). The indices depend only on the texture's size, so textures of one size
// share them.
struct FootprintTaps {
    Vec4<FloatV> t00, t10, t01, t11;
};
[[gnu::always_inline]] inline bool footprintIndices(const Texture2D& t, const FloatV& x0, const FloatV& y0,
                                                    AddressMode modeU, AddressMode modeV, IntV at[4]) {
    IntV xa, xb, ya, yb;
    if (!(fitsLaneIndex(t) && addressLanes(x0, t.width(), modeU, xa) &&
          addressLanes(x0 + FloatV(1.0f), t.width(), modeU, xb) && addressLanes(y0, t.height(), modeV, ya) &&
          addressLanes(y0 + FloatV(1.0f), t.height(), modeV, yb)))
        return false;
    const IntV w(t.width());
    const IntV rowA = ya * w, rowB = yb * w;
    at[0] = rowA + xa, at[1] = rowA + xb, at[2] = rowB + xa, at[3] = rowB + xb;
    return true;
}
[[gnu::always_inline]] inline FootprintTaps fetchFootprint(const Texture2D& t, const IntV at[4]) {
    return {fetchLanes(t, at[0]), fetchLanes(t, at[1]), fetchLanes(t, at[2]), fetchLanes(t, at[3])};
}

// Point sampling's texel coordinate on one axis of n texels, before addressing:
// floor(u * n), with a non-finite product read as 0. Integer-valued and finite.
template <class L> [[gnu::always_inline]] inline L pointTexelCoordinate(const L& u, int n) {
    return vfloor(finiteOr(u * L(float(n)), 0.0f));
}

template <class L> inline Vec4<L> samplePoint(const Texture2D& t, const Sampler& s, const Vec2<L>& uv) {
    const L x0 = pointTexelCoordinate(uv.x, t.width());
    const L y0 = pointTexelCoordinate(uv.y, t.height());
    if constexpr (kLaneCount<L> > 1) {
        IntV x, y;
        if (fitsLaneIndex(t) && addressLanes(x0, t.width(), s.addressU, x) &&
            addressLanes(y0, t.height(), s.addressV, y))
            return fetchLanes(t, y * IntV(t.width()) + x);
    }
    Taps<L> taps;
    for (int i = 0; i < kLaneCount<L>; ++i) {
        const int x = addressTexel(laneOf(x0, i), t.width(), s.addressU);
        const int y = addressTexel(laneOf(y0, i), t.height(), s.addressV);
        taps.set(i, tap(t, s, x, y));
    }
    return taps.lanes();
}

// Bilinear filtering's footprint at uv in a texture of t's size: its first texel
// (x0, y0) before addressing, and the weights of its columns (gx, fx) and rows (gy, fy).
template <class L> struct BilinearFootprint {
    L x0, y0, fx, fy, gx, gy;
};
template <class L>
[[gnu::always_inline]] inline BilinearFootprint<L> bilinearFootprint(const Texture2D& t, const Vec2<L>& uv) {
    const L x = finiteOr(uv.x * L(float(t.width())) - L(0.5f), -0.5f);
    const L y = finiteOr(uv.y * L(float(t.height())) - L(0.5f), -0.5f);
    const L x0 = vfloor(x), y0 = vfloor(y);
    const L fx = x - x0, fy = y - y0;
    return {x0, y0, fx, fy, L(1.0f) - fx, L(1.0f) - fy};
}

// The blend of sampleBilinear's per-lane path, one channel at a time (the same operations
// in the same order; GCC keeps these in registers where Vec4 temporaries went to memory).
[[gnu::always_inline]] inline FloatV blendChannel(const BilinearFootprint<FloatV>& f, const FloatV& c00,
                                                 const FloatV& c10, const FloatV& c01, const FloatV& c11) {
    return (c00 * f.gx + c10 * f.fx) * f.gy + (c01 * f.gx + c11 * f.fx) * f.fy;
}
[[gnu::always_inline]] inline Vec4<FloatV> blendFootprint(const BilinearFootprint<FloatV>& f,
                                                          const FootprintTaps& taps) {
    const Vec4<FloatV>&t00 = taps.t00, &t10 = taps.t10, &t01 = taps.t01, &t11 = taps.t11;
    return {blendChannel(f, t00.x, t10.x, t01.x, t11.x), blendChannel(f, t00.y, t10.y, t01.y, t11.y),
            blendChannel(f, t00.z, t10.z, t01.z, t11.z), blendChannel(f, t00.w, t10.w, t01.w, t11.w)};
}

// blendFootprint(f, fetchFootprint(t, at)). An RGBA8 footprint whose columns neither wrap
// nor clamp apart in any lane (at[1] == at[0] + 1, hence at[3] == at[2] + 1) has each
// row's right texel next to its left one in memory: its words are read in pairs, and
// each channel converted and blended from them on its own (the same operations, so
// the same bits), so that a channel the caller drops is never converted and the taps
// stay in registers.
[[gnu::always_inline]] inline Vec4<FloatV> sampleFootprint(const Texture2D& t, const BilinearFootprint<FloatV>& f,
                                                           const IntV at[4]) {
    if (t.format() != TexelFormat::Rgba8Unorm || !stdx::all_of(at[1] == at[0] + IntV(1)))
        return blendFootprint(f, fetchFootprint(t, at));
    IntV w00, w10, w01, w11;
    fetchRgba8WordPairs(t.rgba8Texels(), at[0], w00, w10);
    fetchRgba8WordPairs(t.rgba8Texels(), at[2], w01, w11);
    auto channel = [&](int shift) {
        return blendChannel(f, unorm8Channel(w00, shift), unorm8Channel(w10, shift), unorm8Channel(w01, shift),
                            unorm8Channel(w11, shift));
    };
    return {channel(0), channel(8), channel(16), channel(24)};
}

template <class L> inline Vec4<L> sampleBilinear(const Texture2D& t, const Sampler& s, const Vec2<L>& uv) {
    const BilinearFootprint<L> f = bilinearFootprint(t, uv);
    const L &x0 = f.x0, &y0 = f.y0, &fx = f.fx, &fy = f.fy, &gx = f.gx, &gy = f.gy;
    if constexpr (kLaneCount<L> > 1) {
        IntV at[4];
        if (footprintIndices(t, x0, y0, s.addressU, s.addressV, at)) return sampleFootprint(t, f, at);
    }
    Taps<L> t00, t10, t01, t11;
    for (int i = 0; i < kLaneCount<L>; ++i) {
        const float xi = laneOf(x0, i), yi = laneOf(y0, i);
        const int xa = addressTexel(xi, t.width(), s.addressU);
        const int xb = addressTexel(xi + 1.0f, t.width(), s.addressU);
        const int ya = addressTexel(yi, t.height(), s.addressV);
        const int yb = addressTexel(yi + 1.0f, t.height(), s.addressV);
        t00.set(i, tap(t, s, xa, ya));
        t10.set(i, tap(t, s, xb, ya));
        t01.set(i, tap(t, s, xa, yb));
        t11.set(i, tap(t, s, xb, yb));
    }
    return (t00.lanes() * gx + t10.lanes() * fx) * gy + (t01.lanes() * gx + t11.lanes() * fx) * fy;
}

}  // namespace detail

// HLSL tex.Sample(sampler, uv) at mip 0. Precondition: !tex.empty().
template <class L> inline Vec4<L> sample(const Texture2D& tex, const Sampler& s, const Vec2<L>& uv) {
    assert(!tex.empty());
    if (s.filter == Filter::Point) return detail::samplePoint(tex, s, uv);
    return detail::sampleBilinear(tex, s, uv);
}

// sample() of two textures at the same uv, each result sample()'s bits. For bilinear
// lanes in two textures of one size (the floor's diffuse and normal maps) the
// footprint, its weights and its texel indices are worked out once for both.
template <class L>
inline std::pair<Vec4<L>, Vec4<L>> sampleBoth(const Texture2D& a, const Texture2D& b, const Sampler& s,
                                              const Vec2<L>& uv) {
    if constexpr (detail::kLaneCount<L> > 1) {
        if (s.filter == Filter::Bilinear && a.width() == b.width() && a.height() == b.height()) {
            const detail::BilinearFootprint<L> f = detail::bilinearFootprint(a, uv);
            IntV at[4];
            if (detail::footprintIndices(a, f.x0, f.y0, s.addressU, s.addressV, at))
                return {detail::sampleFootprint(a, f, at), detail::sampleFootprint(b, f, at)};
        }
    }
    return {sample(a, s, uv), sample(b, s, uv)};
}

}  // namespace ts
