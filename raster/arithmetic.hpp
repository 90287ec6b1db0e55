// The arithmetic knob: exact IEEE operations (the default, what the reference and
// every bit-exact test use) or fast ones a GPU driver would pick - fused multiply-add,
// hardware reciprocal and reciprocal-square-root estimates refined by one Newton step,
// and integer powers by repeated squaring. Shaders take it as a template parameter
// (Arithmetic A) on their maths and choose it once per draw with a uniform branch, so
// the exact instantiation contains no trace of the fast one.
//
// What stays true in Fast: the scalar (float) and SIMD (FloatV) builds still agree bit
// for bit on one machine - the same estimate instruction (rcpss/rcpps, rsqrtss/
// rsqrtps read the same table), std::fma and stdx::fma are both one rounding - and
// results are deterministic across thread counts. What changes: results differ from
// Exact by a few ulps (the Newton step leaves ~2^-22 relative error; repeated squaring
// rounds once per step) and, because the estimate tables are the CPU's, between CPU
// vendors. Without AVX the estimates fall back to exact division and sqrt.
// tests/test_knobs.cpp bounds the error; bench/ and `tileshade study` measure the gain.
#pragma once

#include <cmath>
#include <cstring>

#if defined(__AVX__)
#include <immintrin.h>
#endif

#include "raster/lanes.hpp"

namespace ts {

enum class Arithmetic { Exact, Fast };

namespace detail {

#if defined(__AVX__)
inline float rcpEstimate(float x) { return _mm_cvtss_f32(_mm_rcp_ss(_mm_set_ss(x))); }
inline float rsqrtEstimate(float x) { return _mm_cvtss_f32(_mm_rsqrt_ss(_mm_set_ss(x))); }
// stdx::fixed_size_simd has no documented conversion to __m256; going through an
// aligned array is free after optimisation (the register is reused).
template <class Op> inline FloatV onM256(const FloatV& x, Op op) {
    alignas(32) float lanes[kLanes];
    x.copy_to(lanes, stdx::vector_aligned);
    _mm256_store_ps(lanes, op(_mm256_load_ps(lanes)));
    return FloatV(lanes, stdx::vector_aligned);
}
inline FloatV rcpEstimate(const FloatV& x) { return onM256(x, [](__m256 v) { return _mm256_rcp_ps(v); }); }
inline FloatV rsqrtEstimate(const FloatV& x) { return onM256(x, [](__m256 v) { return _mm256_rsqrt_ps(v); }); }
#else
template <class L> inline L rcpEstimate(const L& x) { return L(1.0f) / x; }
template <class L> inline L rsqrtEstimate(const L& x) { return L(1.0f) / vsqrt(x); }
#endif

inline float fusedMulAdd(float a, float b, float c) { return std::fma(a, b, c); }
#if defined(__AVX__) && defined(__FMA__)
// stdx::fma on fixed_size lanes is an out-of-line call per use in GCC 12; the
// instruction is one vfmadd (one rounding, as std::fma).
inline FloatV fusedMulAdd(const FloatV& a, const FloatV& b, const FloatV& c) {
    alignas(32) float la[kLanes], lb[kLanes], lc[kLanes];
    a.copy_to(la, stdx::vector_aligned);
    b.copy_to(lb, stdx::vector_aligned);
    c.copy_to(lc, stdx::vector_aligned);
    _mm256_store_ps(la, _mm256_fmadd_ps(_mm256_load_ps(la), _mm256_load_ps(lb), _mm256_load_ps(lc)));
    return FloatV(la, stdx::vector_aligned);
}
#else
inline FloatV fusedMulAdd(const FloatV& a, const FloatV& b, const FloatV& c) { return stdx::fma(a, b, c); }
#endif

}  // namespace detail

// a * b + c: two roundings (Exact) or one (Fast).
template <Arithmetic A, class L> inline L mulAdd(const L& a, const L& b, const L& c) {
    if constexpr (A == Arithmetic::Fast) return detail::fusedMulAdd(a, b, c);
    else return a * b + c;
}

template <Arithmetic A, class L> inline L dot(const Vec3<L>& a, const Vec3<L>& b) {
    if constexpr (A == Arithmetic::Fast) return mulAdd<A>(a.z, b.z, mulAdd<A>(a.y, b.y, a.x * b.x));
    else return dot(a, b);
}

// 1 / x. Fast: the estimate (12 bits) and one Newton step y (2 - x y), fused.
template <Arithmetic A, class L> inline L reciprocal(const L& x) {
    if constexpr (A == Arithmetic::Fast) {
        const L y = detail::rcpEstimate(x);
        return y * mulAdd<A>(-x, y, L(2.0f));
    } else {
        return L(1.0f) / x;
    }
}

// 1 / sqrt(x) for x > 0. Fast: the estimate and one Newton step y (1.5 - 0.5 x y^2).
template <Arithmetic A, class L> inline L reciprocalSqrt(const L& x) {
    if constexpr (A == Arithmetic::Fast) {
        const L y = detail::rsqrtEstimate(x);
        const L halfX = x * L(0.5f);
        return y * mulAdd<A>(-halfX, y * y, L(1.5f));
    } else {
        return L(1.0f) / vsqrt(x);
    }
}

template <Arithmetic A, class L> inline L length(const Vec3<L>& a) {
    if constexpr (A == Arithmetic::Fast) {
        const L len2 = dot<A>(a, a);
        // sqrt(x) = x / sqrt(x); x = 0 would give 0 * Inf.
        return select(len2 > L(0.0f), len2 * reciprocalSqrt<A>(select(len2 > L(0.0f), len2, L(1.0f))), L(0.0f));
    } else {
        return length(a);
    }
}

// normalize with the same zero-vector rule as the exact one (zero in, zero out).
template <Arithmetic A, class L> inline Vec3<L> normalize(const Vec3<L>& a) {
    if constexpr (A == Arithmetic::Fast) {
        const L len2 = dot<A>(a, a);
        const Mask<L> ok = len2 > L(0.0f);
        const L s = select(ok, reciprocalSqrt<A>(select(ok, len2, L(1.0f))), L(0.0f));
        return a * s;
    } else {
        return normalize(a);
    }
}

// base^power for base in [0, 1] (the specular term). Fast: when power is an integer
// in [1, 256], repeated squaring (at most 15 multiplies instead of a libm pow per lane).
template <Arithmetic A, class L> inline L power(const L& base, float p) {
    if constexpr (A == Arithmetic::Fast) {
        if (p >= 1.0f && p <= 256.0f && p == std::floor(p)) {
            unsigned n = unsigned(p);
            L result(1.0f), square = base;
            while (n != 0) {
                if (n & 1u) result = result * square;
                n >>= 1;
                if (n != 0) square = square * square;
            }
            return result;
        }
    }
    return vpow(base, L(p));
}

}  // namespace ts
