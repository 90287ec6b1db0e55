// Shadow shader: renders objects with light and shadow (the seed's scene-pass shader
// for the model). Every light of the LightSet shades the fragment; a light with a bound
// shadow map is tested against it (bias against acne), and where lit its contribution
// is multiplied by the tint the map's rgb holds (light passed through a transparent
// object); where shadowed only its ambient remains. Output: rgb lit, a = svPosition.z
// (the seed keeps view depth in alpha). The normal shadow shader reuses the pieces.
#pragma once

#include <array>
#include <cassert>

#include <glm/glm.hpp>

#include "raster/arithmetic.hpp"
#include "raster/lanes.hpp"
#include "raster/sampler.hpp"
#include "raster/state.hpp"
#include "raster/texel_lanes.hpp"
#include "raster/texture.hpp"
#include "stages/light_shader.hpp"
#include "stages/lights.hpp"
#include "stages/vertex_formats.hpp"

namespace ts {

// SCENES.md: depth bias 0.002 in [0, 1] shadow-map depth. Why it is enough: with
// near 0.5, far 20 the depth slope is f/(f-n) * n/d^2 = 0.0142 per world unit at d = 6.
// Point sampling reads the texel whose centre is up to half a texel (2 d tan30 / 2048
// / 2 = 0.0017 units at d = 6) across the ray from the fragment; on a plane at angle a
// to the ray that is 0.0017 / tan(a) along it, 2.4e-5 / tan(a) in depth. It exceeds
// the bias only for a < 0.7 degrees (tests/test_shadows.cpp checks 2 to 45 degrees).
inline constexpr float kShadowBias = 0.002f;

// One light's shadow map as the pixel stage sees it: the RGBA float map (rgb = tint,
// a = depth; see depth_shader.hpp) and the matrix that rendered it. An empty map means
// the light casts no shadow here.
// Optionally also `depth`, the map's depth target viewed as R32Float, of the map's
// size, and `tinted`, a texel rectangle. Whoever binds them promises, at every texel:
// map.a has the bits of depth, and map.rgb is (1, 1, 1) outside `tinted`. (The depth
// shader writes (1, 1, 1, depth) from the depth; only transparent casters, RGB-only,
// leave another rgb, and a draw's DrawStats::written bounds where.) The point test then
// reads the 4-byte depth texel, and the 16-byte colour texel only inside `tinted`: the
// same values from a quarter of the memory (the maps are mostly cache misses). Without
// `depth`, every test reads the colour map.
// With `depth`, optionally `depthPlanes`, the depth target's whole-tile planes
// (raster/depth_planes.hpp; `depth` then views the target's memory, whose texels in
// a plane's tile are stale): a texel in such a tile is its plane's value, computed
// instead of read, as the tile loop would have written it.
struct ShadowBinding {
    Texture2D map;
    glm::mat4 viewProjection{1.0f};
    Texture2D depth;
    ScreenRect tinted;
    const WholeTilePlanes* depthPlanes = nullptr;
};

namespace detail {
// The depth texels at (x, y) of a binding with a depth view; index = y * width + x.
// A lane block lies in one tile of the planes but at a tile's edge: then one plane's
// lanes, or one gather; else lane by lane.
[[gnu::always_inline]] inline FloatV shadowDepthLanes(const ShadowBinding& b, const IntV& x, const IntV& y,
                                                      const IntV& index) {
    const WholeTilePlanes* planes = b.depthPlanes;
    if (!planes || planes->tileSize() == 0) return fetchR32Lanes(b.depth.r32Texels(), index);
    const IntV tile = (y >> planes->tileShift()) * IntV(planes->tilesX()) + (x >> planes->tileShift());
    const int first = tile[0];
    if (stdx::all_of(tile == IntV(first)))
        return planes->holds(first) ? planeDepthLanes(planes->plane(first), x, y)
                                    : fetchR32Lanes(b.depth.r32Texels(), index);
    return FloatV([&](auto i) {
        float d;
        return planes->depthAt(x[i], y[i], d) ? d : b.depth.r32Texels()[index[i]];
    });
}
}  // namespace detail

// The shadow-filtering knob. Point is the seed's test and the default: one texel, lit
// or not. The PCF modes compare several texels and blend the results (soft edges,
// less aliasing of the map's texels on the receiver), trading taps for smoothness:
//   Pcf2x2: the four texels around the projected point, each compared, the results
//           weighted bilinearly (what D3D11's SampleCmp with a linear comparison
//           filter does, with float weights);
//   Pcf3x3: nine such 2x2 comparisons one texel apart, averaged (16 texels, a tent).
enum class ShadowFilter { Point, Pcf2x2, Pcf3x3 };

// Point filtering at the projected coordinate: a shadow test on blended depths would
// be a different (PCF-like) technique than the seed's.
inline Sampler shadowSampler() { return Sampler::make(Filter::Point, AddressMode::Clamp); }

// Where a fragment lands in a light's map: D3D texture space (u right, v down), depth,
// and whether it is inside the map at all (in front of the light, x, y in [-1, 1],
// depth in [0, 1]). Outside is lit and untinted.
template <class L> struct ShadowCoord {
    Vec2<L> uv;
    L depth;
    Mask<L> inside;
};

template <Arithmetic A, class L> inline ShadowCoord<L> projectToShadowMap(const glm::mat4& m, const Vec3<L>& p) {
    // column-major: m[column][row]
    auto row = [&](int r) {
        return mulAdd<A>(L(m[2][r]), p.z, mulAdd<A>(L(m[1][r]), p.y, L(m[0][r]) * p.x)) + L(m[3][r]);
    };
    const L cx = row(0), cy = row(1), cz = row(2), cw = row(3);
    const Mask<L> front = cw > L(0.0f);
    const L invW = reciprocal<A>(select(front, cw, L(1.0f)));
    const L x = cx * invW, y = cy * invW, z = cz * invW;
    const Mask<L> inside = front && vabs(x) <= L(1.0f) && vabs(y) <= L(1.0f) && z >= L(0.0f) && z <= L(1.0f);
    return {{x * L(0.5f) + L(0.5f), y * L(-0.5f) + L(0.5f)}, z, inside};
}

// The point-sampled texel at uv as the test uses it: the depth (map.a) and the tint (map.rgb).
template <class L> struct ShadowTexel {
    L depth;
    Vec3<L> tint;
};

// shadowSampler()'s texel: through sample() on the colour map when the binding has no
// depth view; else its depth from the depth view and its rgb from the colour map where
// `tinted` holds it, (1, 1, 1) elsewhere: by the binding's promise, the same bits.
template <class L> inline ShadowTexel<L> pointShadowTexel(const ShadowBinding& b, const Vec2<L>& uv) {
    if (b.depth.empty()) {
        const Vec4<L> t = sample(b.map, shadowSampler(), uv);
        return {t.w, {t.x, t.y, t.z}};
    }
    assert(b.depth.format() == TexelFormat::R32Float && b.depth.width() == b.map.width() &&
           b.depth.height() == b.map.height());
    const int w = b.depth.width(), h = b.depth.height();
    const L x0 = detail::pointTexelCoordinate(uv.x, w), y0 = detail::pointTexelCoordinate(uv.y, h);
    if constexpr (detail::kLaneCount<L> > 1) {
        IntV x, y;
        if (detail::fitsLaneIndex(b.depth) && detail::addressLanes(x0, w, AddressMode::Clamp, x) &&
            detail::addressLanes(y0, h, AddressMode::Clamp, y)) {
            const IntV index = y * IntV(w) + x;
            const FloatV depth = detail::shadowDepthLanes(b, x, y, index);
            // Texel coordinates are below 2^24, exact as floats.
            const FloatV fx = stdx::static_simd_cast<FloatV>(x), fy = stdx::static_simd_cast<FloatV>(y);
            const MaskV tinted = fx >= FloatV(float(b.tinted.x0)) && fx < FloatV(float(b.tinted.x1)) &&
                                 fy >= FloatV(float(b.tinted.y0)) && fy < FloatV(float(b.tinted.y1));
            const Vec3<L> white = splat<L>(1.0f, 1.0f, 1.0f);
            if (stdx::none_of(tinted)) return {depth, white};
            const Vec4<L> c = detail::fetchLanes(b.map, index);
            return {depth, select(tinted, Vec3<L>{c.x, c.y, c.z}, white)};
        }
    }
    detail::Taps<L> taps;  // rgb = tint, a = depth
    for (int i = 0; i < detail::kLaneCount<L>; ++i) {
        const int x = detail::addressTexel(detail::laneOf(x0, i), w, AddressMode::Clamp);
        const int y = detail::addressTexel(detail::laneOf(y0, i), h, AddressMode::Clamp);
        float depth;
        if (!(b.depthPlanes && b.depthPlanes->depthAt(x, y, depth))) depth = b.depth.fetch(x, y).r;
        const Rgba c = b.tinted.contains(x, y) ? b.map.fetch(x, y) : Rgba{1.0f, 1.0f, 1.0f, 0.0f};
        taps.set(i, {c.r, c.g, c.b, depth});
    }
    const Vec4<L> t = taps.lanes();
    return {t.w, {t.x, t.y, t.z}};
}

template <class L> struct ShadowSample {
    Mask<L> lit;
    Vec3<L> tint;  // (1, 1, 1) where nothing transparent lies between light and fragment
};

// The shadow lookups are mostly cache misses (two 64 MiB maps, or their 16 MiB depth
// views, read along the receiver's footprint), and the lighting maths between two
// blocks is too long for the CPU to run ahead to the next block's loads. So each
// lookup also prefetches the texels of the lane block kShadowPrefetchRows pixel rows
// below: the tile loop shades an 8x8 block as four rows of two 4x2 lane blocks, so
// that one comes two blocks later. uv is extrapolated from the block's own rows (lanes
// 0-3 are a pixel row, 4-7 the row below: laneDx/laneDy in raster/tile_raster.hpp).
// Only a hint: no value depends on it, a wrong guess costs a wasted line. Measured on
// the shadow shader alone (1280x720, two 2048^2 maps, tile order, 1 thread): 56-63 ->
// 41 ms, best of runs. Four rows below (four blocks later) against two, B4's lit pass,
// alternated medians: 1 thread 21.15 -> 20.92 ms, 2 threads 11.33 -> 11.05; eight rows
// were slower than four.
inline constexpr float kShadowPrefetchRows = 2.0f;

// The texels pointShadowTexel will read there: the colour map's without a depth view;
// else the depth view's, and the colour map's for the lanes inside `tinted` (where
// the sphere's shadow falls, a good part of the floor).
[[gnu::always_inline]] inline void prefetchShadowTexelsBelow(const ShadowBinding& b, const Vec2<FloatV>& uv) {
    const Texture2D& map = b.depth.empty() ? b.map : b.depth;
    if (!detail::fitsLaneIndex(map)) return;
    auto below = [](const FloatV& v) {
        const FloatV row0([&](auto i) { return float(v[i & 3]); }), row1([&](auto i) { return float(v[i | 4]); });
        return v + FloatV(kShadowPrefetchRows) * (row1 - row0);
    };
    IntV x, y;
    // Point sampling's texel (floor(u * W)), clamped into the map; NaN clamps to 0.
    detail::addressLanes(vfloor(below(uv.x) * FloatV(float(map.width()))), map.width(), AddressMode::Clamp, x);
    detail::addressLanes(vfloor(below(uv.y) * FloatV(float(map.height()))), map.height(), AddressMode::Clamp, y);
    const IntV index = y * IntV(map.width()) + x;
    // A plane's texels are computed, not read (the first lane's tile stands for the block's).
    const WholeTilePlanes* planes = b.depth.empty() ? nullptr : b.depthPlanes;
    if (!(planes && planes->tileSize() != 0 && planes->holds(planes->tileOf(x[0], y[0]))))
        detail::prefetchLanes(map, index);
    if (b.depth.empty() || b.tinted.empty() || b.map.format() != TexelFormat::Rgba32Float) return;
    alignas(32) int xs[kLanes], ys[kLanes], at[kLanes];
    x.copy_to(xs, stdx::vector_aligned);
    y.copy_to(ys, stdx::vector_aligned);
    index.copy_to(at, stdx::vector_aligned);
    for (int i = 0; i < kLanes; ++i)
        if (b.tinted.contains(xs[i], ys[i])) __builtin_prefetch(b.map.floatTexels() + at[i]);
}

// The seed's test: outside the map is lit and untinted; inside, lit when
// depth - bias < the map's alpha.
template <Arithmetic A = Arithmetic::Exact, class L>
inline ShadowSample<L> shadowTest(const ShadowBinding& b, const Vec3<L>& worldPosition, float bias) {
    const ShadowCoord<L> c = projectToShadowMap<A>(b.viewProjection, worldPosition);
    if constexpr (detail::kLaneCount<L> > 1) prefetchShadowTexelsBelow(b, c.uv);
    const ShadowTexel<L> texel = pointShadowTexel(b, c.uv);
    const Mask<L> closer = c.depth - L(bias) < texel.depth;
    const Mask<L> litInside = c.inside && closer;
    const Vec3<L> one = splat<L>(1.0f, 1.0f, 1.0f);
    return {!c.inside || closer, select(litInside, texel.tint, one)};
}

// The light a 2x2 PCF footprint lets through: sum over its four texels of
// bilinear weight * (depth - bias < texel.a ? texel.rgb : 0). (offsetX, offsetY) moves
// the footprint by whole texels; addressing clamps, like shadowSampler().
template <class L>
inline Vec3<L> pcf2x2(const Texture2D& map, const ShadowCoord<L>& c, float bias, float offsetX, float offsetY) {
    const L x = c.uv.x * L(float(map.width())) - L(0.5f) + L(offsetX);
    const L y = c.uv.y * L(float(map.height())) - L(0.5f) + L(offsetY);
    const L x0 = vfloor(x), y0 = vfloor(y);
    const L fx = x - x0, fy = y - y0;
    const L gx = L(1.0f) - fx, gy = L(1.0f) - fy;
    const L compared = c.depth - L(bias);
    if constexpr (detail::kLaneCount<L> > 1) {
        // The loop below in lanes (detail::footprintIndices): the same clamp, texels
        // and comparisons, hence the same bits.
        IntV at[4];
        if (detail::footprintIndices(map, x0, y0, AddressMode::Clamp, AddressMode::Clamp, at)) {
            const detail::FootprintTaps taps = detail::fetchFootprint(map, at);
            const Vec4<L>&t00 = taps.t00, &t10 = taps.t10, &t01 = taps.t01, &t11 = taps.t11;
            const Mask<L> p00 = compared < t00.w, p10 = compared < t10.w;
            const Mask<L> p01 = compared < t01.w, p11 = compared < t11.w;
            const L zero(0.0f);
            auto blend = [&](const L& c00, const L& c10, const L& c01, const L& c11) {
                return (select(p00, c00, zero) * gx + select(p10, c10, zero) * fx) * gy +
                       (select(p01, c01, zero) * gx + select(p11, c11, zero) * fx) * fy;
            };
            return {blend(t00.x, t10.x, t01.x, t11.x), blend(t00.y, t10.y, t01.y, t11.y),
                    blend(t00.z, t10.z, t01.z, t11.z)};
        }
    }
    detail::Taps<L> t00, t10, t01, t11;
    auto clampTo = [](float v, int n) { return int(v < 0.0f ? 0.0f : (v > float(n - 1) ? float(n - 1) : v)); };
    for (int i = 0; i < detail::kLaneCount<L>; ++i) {
        const float xi = detail::laneOf(x0, i), yi = detail::laneOf(y0, i), d = detail::laneOf(compared, i);
        const int xa = clampTo(xi, map.width()), xb = clampTo(xi + 1.0f, map.width());
        const int ya = clampTo(yi, map.height()), yb = clampTo(yi + 1.0f, map.height());
        auto passed = [&](int tx, int ty) {
            const Rgba t = map.fetch(tx, ty);
            return d < t.a ? Rgba{t.r, t.g, t.b, 1.0f} : Rgba{0.0f, 0.0f, 0.0f, 0.0f};
        };
        t00.set(i, passed(xa, ya));
        t10.set(i, passed(xb, ya));
        t01.set(i, passed(xa, yb));
        t11.set(i, passed(xb, yb));
    }
    const Vec4<L> v = (t00.lanes() * gx + t10.lanes() * fx) * gy + (t01.lanes() * gx + t11.lanes() * fx) * fy;
    return {v.x, v.y, v.z};
}

// Light passed by a filtered test, (1, 1, 1) outside the map.
template <Arithmetic A = Arithmetic::Exact, class L>
inline Vec3<L> filteredShadow(const ShadowBinding& b, const Vec3<L>& worldPosition, float bias, ShadowFilter filter) {
    // NaN positions fail every comparison, so `inside` is false for them and the lane
    // reads texel (0, 0) harmlessly; its value is then discarded by the select.
    const ShadowCoord<L> c = projectToShadowMap<A>(b.viewProjection, worldPosition);
    ShadowCoord<L> safe = c;
    safe.uv = {select(c.inside, c.uv.x, L(0.5f)), select(c.inside, c.uv.y, L(0.5f))};
    Vec3<L> passed{};
    if (filter == ShadowFilter::Pcf2x2) {
        passed = pcf2x2(b.map, safe, bias, 0.0f, 0.0f);
    } else {
        passed = splat<L>(0.0f, 0.0f, 0.0f);
        for (int dy = -1; dy <= 1; ++dy)
            for (int dx = -1; dx <= 1; ++dx) passed = passed + pcf2x2(b.map, safe, bias, float(dx), float(dy));
        passed = passed * L(1.0f / 9.0f);
    }
    return select(c.inside, passed, splat<L>(1.0f, 1.0f, 1.0f));
}

// Sum over the lights: scene ambient, each light's ambient, and each light's direct
// term where its shadow map (if any) says lit, times that map's tint.
template <Arithmetic A = Arithmetic::Exact, class L>
inline Vec3<L> shadeWithShadows(const LightSet& lights, const std::array<ShadowBinding, LightSet::kMaxLights>& shadows,
                                float bias, const glm::vec3& eye, const Vec3<L>& position, const Vec3<L>& n,
                                const Vec3<L>& albedo, ShadowFilter filter = ShadowFilter::Point) {
    // Every light's shadow lookup first: the texel loads (mostly cache misses in the
    // 2048^2 maps) are then in flight while the lighting maths below runs, instead of
    // each light's maths waiting for its own map. Each value is computed as before.
    std::array<ShadowSample<L>, LightSet::kMaxLights> gates;
    for (int i = 0; i < lights.count; ++i) {
        const ShadowBinding& b = shadows[size_t(i)];
        if (b.map.empty()) continue;  // uniform: a light either has a map for this draw or not
        if (filter == ShadowFilter::Point) {
            gates[size_t(i)] = shadowTest<A>(b, position, bias);
        } else {
            // select(true, direct * passed, zero) below is direct * passed.
            gates[size_t(i)] = {Mask<L>(true), filteredShadow<A>(b, position, bias, filter)};
        }
    }
    // Only a specular term reads the direction to the eye: without one (the main
    // scene's two lights) its normalisation, a square root and a division per lane
    // block, is not done.
    const Vec3<L> zero = splat<L>(0.0f, 0.0f, 0.0f);
    const Vec3<L> toEye = lights.anySpecular() ? normalize<A>(splat3<L>(eye) - position) : zero;
    Vec3<L> sum = albedo * splat3<L>(lights.ambient);
    for (int i = 0; i < lights.count; ++i) {
        const LightTerms<L> t = lightTerms<A>(lights.lights[size_t(i)], position, n, toEye, albedo);
        Vec3<L> direct = t.direct;
        if (!shadows[size_t(i)].map.empty()) {
            const ShadowSample<L>& g = gates[size_t(i)];
            direct = select(g.lit, direct * g.tint, zero);
        }
        sum = sum + (t.ambient + direct);
    }
    return sum;
}

// The shadow shader's vertex stage is the light shader's: world position and normal
// for the pixel stage, the clip position for the rasteriser.
template <class L> using ShadowVaryings = LightVaryings<L>;
using ShadowShaderVS = LightShaderVS;

struct ShadowShaderPS {
    LightSet lights;
    std::array<ShadowBinding, LightSet::kMaxLights> shadows{};  // index = light index
    float bias = kShadowBias;
    glm::vec3 eye{0.0f};         // camera position, for specular
    glm::vec3 colour{1.0f};      // the object's tint (its albedo; the model has no texture)
    ShadowFilter shadowFilter = ShadowFilter::Point;  // knobs: the seed's exact test
    Arithmetic arithmetic = Arithmetic::Exact;

    template <class L> TS_FLATTEN Vec4<L> operator()(const ShadowVaryings<L>& in) const {
        return arithmetic == Arithmetic::Exact ? shade<Arithmetic::Exact>(in) : shade<Arithmetic::Fast>(in);
    }

    template <Arithmetic A, class L> TS_FLATTEN Vec4<L> shade(const ShadowVaryings<L>& in) const {
        const Vec3<L> c = shadeWithShadows<A>(lights, shadows, bias, eye, in.worldPosition, normalize<A>(in.normal),
                                              splat3<L>(colour), shadowFilter);
        return {c.x, c.y, c.z, in.svPosition.z};
    }
};

}  // namespace ts
