// Lane vocabulary for shaders: one source, two builds.
// A shader is written once as a template over its lane type L. L = float is the
// scalar path (the reference, and the one to step through in gdb); L = FloatV is
// a block of kLanes pixels in std::experimental::simd registers. Every operation
// here is an IEEE-exact element-wise operation, so both builds agree to the bit
// when compiled with -ffp-contract=off.
#pragma once

#include <cmath>
#include <experimental/simd>

namespace ts {

namespace stdx = std::experimental;

// Shader maths is built from these helpers; at -O2 GCC leaves some of them (normalize,
// vmax) out of line, and every call then passes its lane vectors through memory.
// Unoptimised builds keep them as calls, to step into in gdb.
#ifdef __OPTIMIZE__
#define TS_LANE_INLINE [[gnu::always_inline]] inline
#else
#define TS_LANE_INLINE inline
#endif
// The same for whole shader stages: a stage marked TS_FLATTEN has every call in it
// inlined in optimised builds. GCC's -O2 heuristics left GLM's mat4 * vec4 (7% of a
// bunny frame) and std::experimental::simd's operators (where(), *) out of line, and
// each such call passed its lane vectors through memory: flattening halved the lit
// pass. The stage itself stays a function to break in, and unoptimised builds inline
// nothing, so gdb steps through every helper.
// Sanitizer builds keep the calls too: instrumented, a flattened stage is one huge
// function that took GCC over 15 minutes to compile (main_scene.cpp under ASan).
#if defined(__has_feature)
#if __has_feature(address_sanitizer) || __has_feature(thread_sanitizer)
#define TS_SANITIZED_BUILD 1
#endif
#endif
#if defined(__SANITIZE_ADDRESS__) || defined(__SANITIZE_THREAD__)
#define TS_SANITIZED_BUILD 1
#endif
#if defined(__OPTIMIZE__) && !defined(TS_SANITIZED_BUILD)
#define TS_FLATTEN [[gnu::flatten]]
#else
#define TS_FLATTEN
#endif

// 8 lanes = two 2x2 quads side by side (a 4x2 pixel block): one AVX register of
// floats, and the block shape the tile loop walks.
inline constexpr int kLanes = 8;
using FloatV = stdx::fixed_size_simd<float, kLanes>;
using IntV = stdx::fixed_size_simd<int, kLanes>;
using MaskV = FloatV::mask_type;

// Lane i holds i: the offsets of eight consecutive texels or pixels.
TS_LANE_INLINE IntV laneIndices() { return IntV([](auto i) { return int(i); }); }

template <class L> struct MaskOf { using type = bool; };
template <> struct MaskOf<FloatV> { using type = MaskV; };
template <class L> using Mask = typename MaskOf<L>::type;

// ---- scalar/lane-generic primitives -------------------------------------------------

TS_LANE_INLINE float select(bool m, float a, float b) { return m ? a : b; }
TS_LANE_INLINE FloatV select(const MaskV& m, const FloatV& a, const FloatV& b) {
    FloatV r = b;
    stdx::where(m, r) = a;
    return r;
}

// HLSL max/min (D3D11.3 spec 3.1.2, IEEE 754-2008 maxNum/minNum): with one NaN operand
// the result is the other operand, in either position; so saturate(NaN) is 0.
TS_LANE_INLINE float vmax(float a, float b) { return (a > b || b != b) ? a : b; }
TS_LANE_INLINE float vmin(float a, float b) { return (a < b || b != b) ? a : b; }
TS_LANE_INLINE FloatV vmax(const FloatV& a, const FloatV& b) { return select(a > b || b != b, a, b); }
TS_LANE_INLINE FloatV vmin(const FloatV& a, const FloatV& b) { return select(a < b || b != b, a, b); }

TS_LANE_INLINE float vabs(float a) { return std::fabs(a); }
TS_LANE_INLINE FloatV vabs(const FloatV& a) { return stdx::abs(a); }
TS_LANE_INLINE float vsqrt(float a) { return std::sqrt(a); }
TS_LANE_INLINE FloatV vsqrt(const FloatV& a) { return stdx::sqrt(a); }
TS_LANE_INLINE float vfloor(float a) { return std::floor(a); }
TS_LANE_INLINE FloatV vfloor(const FloatV& a) { return stdx::floor(a); }

// pow has no correctly rounded SIMD form; applying the scalar libm pow per lane keeps
// the SIMD build bit-identical to the scalar one (specular is the only user).
inline float vpow(float a, float b) { return std::pow(a, b); }
inline FloatV vpow(const FloatV& a, const FloatV& b) {
    return FloatV([&](auto i) { return std::pow(float(a[i]), float(b[i])); });
}

template <class L> TS_LANE_INLINE L saturate(const L& a) { return vmin(vmax(a, L(0.0f)), L(1.0f)); }
template <class L> TS_LANE_INLINE L lerp(const L& a, const L& b, const L& t) { return a + (b - a) * t; }

TS_LANE_INLINE bool anyOf(bool m) { return m; }
TS_LANE_INLINE bool anyOf(const MaskV& m) { return stdx::any_of(m); }

// ---- small vectors over lanes -------------------------------------------------------

template <class L> struct Vec2 {
    L x, y;
};
template <class L> struct Vec3 {
    L x, y, z;
};
template <class L> struct Vec4 {
    L x, y, z, w;
};

#define TS_VEC_BINOP(V, OP, ...)                                                              \
    template <class L> TS_LANE_INLINE V<L> operator OP(const V<L>& a, const V<L>& b) {               \
        return {__VA_ARGS__};                                                                 \
    }
TS_VEC_BINOP(Vec2, +, a.x + b.x, a.y + b.y)
TS_VEC_BINOP(Vec2, -, a.x - b.x, a.y - b.y)
TS_VEC_BINOP(Vec2, *, a.x * b.x, a.y * b.y)
TS_VEC_BINOP(Vec3, +, a.x + b.x, a.y + b.y, a.z + b.z)
TS_VEC_BINOP(Vec3, -, a.x - b.x, a.y - b.y, a.z - b.z)
TS_VEC_BINOP(Vec3, *, a.x * b.x, a.y * b.y, a.z * b.z)
TS_VEC_BINOP(Vec4, +, a.x + b.x, a.y + b.y, a.z + b.z, a.w + b.w)
TS_VEC_BINOP(Vec4, -, a.x - b.x, a.y - b.y, a.z - b.z, a.w - b.w)
TS_VEC_BINOP(Vec4, *, a.x * b.x, a.y * b.y, a.z * b.z, a.w * b.w)
#undef TS_VEC_BINOP

template <class L> TS_LANE_INLINE Vec2<L> operator*(const Vec2<L>& a, const L& s) { return {a.x * s, a.y * s}; }
template <class L> TS_LANE_INLINE Vec3<L> operator*(const Vec3<L>& a, const L& s) {
    return {a.x * s, a.y * s, a.z * s};
}
template <class L> TS_LANE_INLINE Vec4<L> operator*(const Vec4<L>& a, const L& s) {
    return {a.x * s, a.y * s, a.z * s, a.w * s};
}

template <class L> TS_LANE_INLINE L dot(const Vec3<L>& a, const Vec3<L>& b) {
    return a.x * b.x + a.y * b.y + a.z * b.z;
}
template <class L> TS_LANE_INLINE Vec3<L> cross(const Vec3<L>& a, const Vec3<L>& b) {
    return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x};
}
template <class L> TS_LANE_INLINE L length(const Vec3<L>& a) { return vsqrt(dot(a, a)); }

// HLSL normalize(0) is NaN; ours returns the zero vector, so a degenerate normal
// darkens one pixel instead of poisoning a blend chain.
template <class L> TS_LANE_INLINE Vec3<L> normalize(const Vec3<L>& a) {
    const L len2 = dot(a, a);
    const Mask<L> ok = len2 > L(0.0f);
    const L inv = L(1.0f) / vsqrt(select(ok, len2, L(1.0f)));
    const L s = select(ok, inv, L(0.0f));
    return a * s;
}

template <class L> TS_LANE_INLINE Vec3<L> saturate(const Vec3<L>& a) {
    return {saturate(a.x), saturate(a.y), saturate(a.z)};
}
template <class L> TS_LANE_INLINE Vec4<L> saturate(const Vec4<L>& a) {
    return {saturate(a.x), saturate(a.y), saturate(a.z), saturate(a.w)};
}
template <class L> TS_LANE_INLINE Vec3<L> lerp(const Vec3<L>& a, const Vec3<L>& b, const L& t) {
    return {lerp(a.x, b.x, t), lerp(a.y, b.y, t), lerp(a.z, b.z, t)};
}
template <class L> TS_LANE_INLINE Vec4<L> lerp(const Vec4<L>& a, const Vec4<L>& b, const L& t) {
    return {lerp(a.x, b.x, t), lerp(a.y, b.y, t), lerp(a.z, b.z, t), lerp(a.w, b.w, t)};
}
template <class L> TS_LANE_INLINE Vec3<L> select(const Mask<L>& m, const Vec3<L>& a, const Vec3<L>& b) {
    return {select(m, a.x, b.x), select(m, a.y, b.y), select(m, a.z, b.z)};
}
template <class L> TS_LANE_INLINE Vec4<L> select(const Mask<L>& m, const Vec4<L>& a, const Vec4<L>& b) {
    return {select(m, a.x, b.x), select(m, a.y, b.y), select(m, a.z, b.z), select(m, a.w, b.w)};
}

// Broadcast a CPU-side (scalar) vector into lanes: uniforms enter shader maths this way.
template <class L> TS_LANE_INLINE Vec3<L> splat(float x, float y, float z) { return {L(x), L(y), L(z)}; }
template <class L> TS_LANE_INLINE Vec4<L> splat(float x, float y, float z, float w) { return {L(x), L(y), L(z), L(w)}; }

}  // namespace ts
