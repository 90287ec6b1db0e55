// Homogeneous clipping, between primitive assembly and setup.
// Input: a triangle of clip-space vertices (position first, then the varyings, all
// floats). Output: a convex polygon inside the near (z >= 0) and far (z <= w) planes
// and inside the guard band in x and y, fanned back into triangles by the caller.
// Triangles inside the guard band pass untouched, so exact snapping and the
// top-left rule decide their edges, not clipping arithmetic (D3D11.3 spec 15.5).
#pragma once

#include <algorithm>
#include <array>
#include <cfloat>
#include <cmath>
#include <cstdint>

#ifdef __AVX__
#include <immintrin.h>
#endif

#include "raster/fixed_point.hpp"

namespace ts {

// The six planes plus w > 0, as a = dot(plane, (x, y, z, w)) >= 0.
struct ClipPlanes {
    std::array<std::array<float, 4>, 7> plane;

    // Guard band in NDC for a viewport: screen x = ndc.x * w/2 + (x0 + w/2) must stay
    // within +-kClipGuardBandPixels, and likewise y (flipped).
    static ClipPlanes forViewport(int x0, int y0, int width, int height) {
        const float halfW = 0.5f * float(width), halfH = 0.5f * float(height);
        const float g = kClipGuardBandPixels;
        const float xMin = (-g - (float(x0) + halfW)) / halfW, xMax = (g - (float(x0) + halfW)) / halfW;
        const float yMin = -((g - (float(y0) + halfH)) / halfH), yMax = -((-g - (float(y0) + halfH)) / halfH);
        ClipPlanes p;
        p.plane[0] = {0, 0, 1, 0};          // near: z >= 0
        p.plane[1] = {0, 0, -1, 1};         // far:  z <= w
        p.plane[2] = {1, 0, 0, -xMin};      // x >= xMin * w
        p.plane[3] = {-1, 0, 0, xMax};      // x <= xMax * w
        p.plane[4] = {0, 1, 0, -yMin};      // y >= yMin * w
        p.plane[5] = {0, -1, 0, yMax};      // y <= yMax * w
        p.plane[6] = {0, 0, 0, 1};          // w >= kMinClipW (tested with that offset)
        for (int i = 0; i < 8; ++i) {  // lane 7 repeats plane 0, so it computes on real values; outcode drops it
            for (int c = 0; c < 4; ++c) p.column[size_t(c)][size_t(i)] = p.plane[size_t(i % 7)][size_t(c)];
            p.offset[size_t(i)] = i == 6 ? kMinClipW : 0.0f;
        }
        return p;
    }
    // The planes by coefficient, lane i holding plane i's: outcode's vector form.
    alignas(32) std::array<std::array<float, 8>, 4> column{};
    alignas(32) std::array<float, 8> offset{};  // what distance() subtracts: kMinClipW for plane 6

    float distance(int i, const float* pos) const {
        const auto& q = plane[size_t(i)];
        const float d = ((q[0] * pos[0] + q[1] * pos[1]) + q[2] * pos[2]) + q[3] * pos[3];
        return i == 6 ? d - kMinClipW : d;
    }

    // Bit i set when the vertex is outside plane i (or its distance is NaN), plane by
    // plane: the scalar form, which the reference rasterisers use.
    uint32_t outcodeByPlane(const float* pos) const {
        uint32_t code = 0;
        for (int i = 0; i < 7; ++i)
            if (!(distance(i, pos) >= 0.0f)) code |= 1u << i;
        return code;
    }
    // outcodeByPlane's bits with the seven distances in one vector: each lane makes the
    // same products and sums in the same order (no FMA: these are separate IEEE
    // operations), and d - 0 is d for every d, -0 and NaN included. Per vertex of every
    // draw: the scalar form was half of the samples of B2's vertex pass at F=64.
    uint32_t outcode(const float* pos) const {
#ifdef __AVX__
        auto term = [&](int c) {
            return _mm256_mul_ps(_mm256_load_ps(column[size_t(c)].data()), _mm256_set1_ps(pos[c]));
        };
        const __m256 sum = _mm256_add_ps(_mm256_add_ps(_mm256_add_ps(term(0), term(1)), term(2)), term(3));
        const __m256 d = _mm256_sub_ps(sum, _mm256_load_ps(offset.data()));
        const __m256 outside = _mm256_cmp_ps(d, _mm256_setzero_ps(), _CMP_NGE_UQ);  // !(d >= 0)
        return uint32_t(_mm256_movemask_ps(outside)) & 0x7Fu;
#else
        return outcodeByPlane(pos);
#endif
    }
};

// A polygon of K-float vertices. A triangle cut by p planes has at most 3 + p
// vertices; 7 planes give 10.
template <int K> struct ClipPolygon {
    static constexpr int kMaxVertices = 10;
    std::array<std::array<float, K>, kMaxVertices> v;
    int count = 0;
};

// The point where the edge in -> outside crosses plane p, whose distances are dIn >= 0 >
// dOut. Written as P = (dIn * outside - dOut * in) / (dIn - dOut) and expanded, each
// position coordinate is a sum of 2x2 determinants q_m * (in_m * out_k - out_m * in_k):
// the products of floats are exact in double and each determinant is rounded once, so a
// vertex at 1e38 or FLT_MAX beside one near the screen gives the crossing to double
// precision (forming dIn first would lose the guard band's offset: 1e38 + 501 == 1e38;
// tests/test_extremes.cpp). Varyings interpolate with t = dIn / (dIn - dOut), no
// cancellation there (dIn - dOut = |dIn| + |dOut|). The coordinate of the plane itself is
// then set on the plane exactly; every result is rounded once to float, within range.
template <size_t K>
void intersect(const ClipPlanes& planes, int p, const std::array<float, K>& in, const std::array<float, K>& out,
               std::array<float, K>& n) {
    const auto& q = planes.plane[size_t(p)];
    const double offset = p == 6 ? double(kMinClipW) : 0.0;  // distance(6) = w - kMinClipW
    auto distance = [&](const std::array<float, K>& v) {
        return (((double(q[0]) * v[0] + double(q[1]) * v[1]) + double(q[2]) * v[2]) + double(q[3]) * v[3]) - offset;
    };
    const double dIn = distance(in), dOut = distance(out), denom = dIn - dOut;
    auto toFloat = [](double x) {  // a finite double beyond FLT_MAX must not be cast (UB)
        return std::isfinite(x) ? float(std::clamp(x, -double(FLT_MAX), double(FLT_MAX))) : float(x);
    };
    if (!(denom > 0.0)) {  // the float and double signs disagree at a distance of ~0: keep `in`
        n = in;
        return;
    }
    const double t = dIn / denom;
    for (size_t k = 4; k < K; ++k) n[k] = toFloat(double(in[k]) + (double(out[k]) - double(in[k])) * t);
    for (size_t k = 0; k < 4; ++k) {
        double num = offset * (double(in[k]) - double(out[k]));
        for (size_t m = 0; m < 4; ++m)
            if (q[m] != 0.0f && m != k) num += double(q[m]) * (double(in[m]) * out[k] - double(out[m]) * in[k]);
        n[k] = toFloat(num / denom);
    }
    for (size_t j = 0; j < 3; ++j)
        if (q[j] != 0.0f) n[j] = toFloat(-(double(q[3]) * n[3]) / double(q[j]) + 0.0);
}

// Sutherland-Hodgman against the planes named in `planesToClip`. A new vertex is
// always interpolated from the inside end of its edge towards the outside end, so
// the two triangles sharing a clipped edge compute bit-identical points.
template <int K>
void clipPolygon(ClipPolygon<K>& poly, const ClipPlanes& planes, uint32_t planesToClip) {
    ClipPolygon<K> out;
    for (int p = 0; p < 7 && poly.count > 0; ++p) {
        if (!(planesToClip & (1u << p))) continue;
        out.count = 0;
        for (int i = 0; i < poly.count; ++i) {
            const auto& a = poly.v[size_t(i)];
            const auto& b = poly.v[size_t((i + 1) % poly.count)];
            const float da = planes.distance(p, a.data());
            const float db = planes.distance(p, b.data());
            const bool aIn = da >= 0.0f, bIn = db >= 0.0f;
            if (aIn) out.v[size_t(out.count++)] = a;
            if (aIn != bIn) {
                const auto& in = aIn ? a : b;
                const auto& outside = aIn ? b : a;
                auto& n = out.v[size_t(out.count++)];
                intersect(planes, p, in, outside, n);
                // Against w >= kMinClipW, t = dIn / (dIn + tiny) can round to exactly 1 and
                // land on the outside vertex (w = 0: 1/w is Inf, x/w NaN). Found by fuzzing.
                if (p == 6 && !(n[3] >= kMinClipW)) n[3] = kMinClipW;
            }
        }
        poly = out;
    }
}

}  // namespace ts
