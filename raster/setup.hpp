// Triangle setup: clip-space triangle -> SetupTriangle, between clipping and binning.
// Viewport transform, snapping to 16.8 fixed point, culling on the snapped
// positions, the three integer edge functions with the top-left rule, and the
// per-triangle constants of depth and varying interpolation. The tile loop only
// evaluates what is computed here.
#pragma once

#include <algorithm>
#include <cstdint>
#include <type_traits>

#include "raster/check.hpp"
#include "raster/fixed_point.hpp"
#include "raster/state.hpp"
#include "raster/target.hpp"

namespace ts {

// Interpolation, as both the tiled path and the reference compute it (float,
// -ffp-contract=off, in this order). E0, E1, E2 are the exact edge functions at the
// pixel centre (edge k runs from vertex k to vertex k+1, so E1 weighs vertex 0):
//   l0 = float(E1) * rcpArea, l1 = float(E2) * rcpArea, l2 = float(E0) * rcpArea
//   depth = (z0 + dz1 * l1) + dz2 * l2,        clamped to the viewport's depth range
//   p_i = l_i * invW_i,  s = (p0 + p1) + p2,  w = 1 / s
//   q1 = p1 * w,  q2 = p2 * w,  a = (a0 + da1 * q1) + da2 * q2   (perspective-correct)
// Writing attributes as a0 + deltas keeps a constant varying exactly constant.
// Aligned to a cache line, so that a record takes the fewest lines (M = 6: three of 192
// bytes, where 184 packed bytes straddled four in three records of four; M = 0: two)
// for setup to write and the tile loop to read, often from the other core. Alternated
// medians at 2 threads: B1 2.15 -> 2.05 ms, B5 20.44 -> 19.75, B4 14.68 -> 14.38 (a
// noisy host; minima 13.02 -> 12.70); B2 unchanged.
template <int M> struct alignas(64) SetupTriangle {
    // Edge k: E = A*px + B*py + C in fixed-point sample coordinates; covered when
    // E >= threshold, 0 for a top or left edge and 1 otherwise (E is an integer, so
    // that is E > 0: the top-left rule). A and B are differences of snapped
    // coordinates (below 2^23 in magnitude: the guard band), so int32; C reaches 2^46
    // (fixed_point.hpp), so int64. All three are exact as doubles, which the larger
    // triangles' walks evaluate E in. As doubles, A, B and the threshold made the
    // record 36 bytes longer and each small walk converted them back.
    int32_t A[3], B[3];
    int64_t C[3];
    int32_t threshold[3];
    int minX, minY, maxX, maxY;  // inclusive pixel bounds of possible sample hits
    uint32_t primitiveId;
    float rcpArea;
    float z0, dz1, dz2;
    float invW[3];
    float wScale;  // svPosition.w = wScale / s: 1, or 2^64 when invW was rescaled (see below)
    float a0[M > 0 ? M : 1], da1[M > 0 ? M : 1], da2[M > 0 ? M : 1];
};

// Resolves a draw's viewport against its bound targets (width 0 = the whole target)
// and returns the scissor: the viewport clipped to the target. Checks that the
// targets agree in size and that sizes and depth range are in range.
inline ScreenRect resolveViewport(const Targets& targets, Viewport& vp) {
    TS_CHECK(targets.hasColor() || targets.depth, "a draw needs a colour or a depth target");
    TS_CHECK(!(targets.color && targets.colorRgba8), "a draw binds one colour target, RGBA32F or RGBA8");
    TS_CHECK(targets.hasColor() || !targets.clearColor, "a colour clear without a colour target");
    TS_CHECK(targets.depth || !targets.clearDepth, "a depth clear without a depth target");
    const ScreenRect whole = wholeTarget(targets);
    const int w = whole.x1, h = whole.y1;
    if (targets.hasColor() && targets.depth)
        TS_CHECK(targets.depth->width() == w && targets.depth->height() == h,
                 "colour " << w << "x" << h << " and depth " << targets.depth->width() << "x"
                           << targets.depth->height() << " targets differ in size");
    TS_CHECK(w >= 1 && h >= 1 && w <= kMaxTargetSize && h <= kMaxTargetSize,
             "target " << w << "x" << h << " outside 1.." << kMaxTargetSize);
    if (vp.width == 0 || vp.height == 0) vp = Viewport{0, 0, w, h, vp.minDepth, vp.maxDepth};
    TS_CHECK(vp.width > 0 && vp.height > 0 && vp.width <= kMaxTargetSize && vp.height <= kMaxTargetSize,
             "viewport " << vp.width << "x" << vp.height);
    TS_CHECK(vp.minDepth >= 0.0f && vp.minDepth <= vp.maxDepth && vp.maxDepth <= 1.0f,
             "depth range " << vp.minDepth << ".." << vp.maxDepth);
    return {std::max(0, vp.x), std::max(0, vp.y), std::min(w, vp.x + vp.width), std::min(h, vp.y + vp.height)};
}

enum class SetupResult { Ok, BackFace, ZeroArea, Empty };

// D3D11 top-left rule for a clockwise (positive-area, y-down) triangle: a top edge
// is horizontal with the interior below it (it runs towards +x); a left edge runs
// upwards (towards -y).
// Bitwise operators, not || and &&: whether an edge is top-left is a coin toss per
// triangle, and GCC turned the short-circuit form into branches that the predictor
// lost (7% of setupTriangle's samples in B1 sat after them).
inline bool isTopLeftEdge(int64_t dx, int64_t dy) { return (dy < 0) | ((dy == 0) & (dx > 0)); }

struct ViewportTransform {
    float halfW, halfH, centreX, centreY, depthScale, depthOffset;
    int coarseShift = 0;  // kSubpixelBits - RasterKnobs::subpixelBits
    bool affine = false;  // RasterKnobs::affineVaryings

    static ViewportTransform of(const Viewport& vp, const RasterKnobs& knobs = {}) {
        const float halfW = 0.5f * float(vp.width), halfH = 0.5f * float(vp.height);
        return {halfW, halfH, float(vp.x) + halfW, float(vp.y) + halfH, vp.maxDepth - vp.minDepth, vp.minDepth,
                kSubpixelBits - knobs.subpixelBits, knobs.affineVaryings};
    }
};

// A vertex after the viewport transform: snapped position, depth, 1/w. Computed
// once per vertex for triangles that need no clipping (most of them), and per
// clipped vertex otherwise; the same function either way, so the bits agree.
struct ScreenVertex {
    int32_t x, y;  // 16.8 fixed point
    float z, invW;
};

inline ScreenVertex toScreen(const float* clip, const ViewportTransform& vt) {
    ScreenVertex s;
    s.invW = 1.0f / clip[3];
    const float ndcX = clip[0] * s.invW, ndcY = clip[1] * s.invW, ndcZ = clip[2] * s.invW;
    s.x = snapToFixed(ndcX * vt.halfW + vt.centreX, vt.coarseShift);
    s.y = snapToFixed(-ndcY * vt.halfH + vt.centreY, vt.coarseShift);
    s.z = ndcZ * vt.depthScale + vt.depthOffset;
    if (vt.affine) s.invW = 1.0f;  // every vertex weighs the same: screen-space linear varyings
    return s;
}

// Whether a clipped vertex lands where snapping is defined: w >= kMinClipW and a
// screen position inside the fixed-point guard band. Clipping keeps every vertex
// there in exact arithmetic; in float, a polygon whose w spans tens of orders of
// magnitude (1e-30 to 1e30) can come out of the far plane with w collapsed to ~0 and
// x/w ~1e30 (fuzz finding corpus/raster/regression_clip_w_span). The caller drops
// such a polygon instead of converting an out-of-range float to int (undefined).
inline bool snapsInsideGuardBand(const float* clip, const ViewportTransform& vt) {
    const float invW = 1.0f / clip[3];
    const float x = clip[0] * invW * vt.halfW + vt.centreX, y = -(clip[1] * invW) * vt.halfH + vt.centreY;
    const float g = float(kGuardBandPixels);
    return clip[3] >= kMinClipW && std::fabs(x) <= g && std::fabs(y) <= g;
}

// Twice the signed area of the snapped triangle, positive when it runs clockwise on
// screen (y down). Exact: snapped coordinates lie in the guard band (2^22 in 16.8).
inline int64_t snappedArea(const ScreenVertex& a, const ScreenVertex& b, const ScreenVertex& c) {
    return (int64_t(b.x) - a.x) * (int64_t(c.y) - a.y) - (int64_t(b.y) - a.y) * (int64_t(c.x) - a.x);
}

// The windings a state culls, as bits: bit 1 for a triangle that runs clockwise on
// screen (snappedArea > 0), bit 0 for one that runs counter-clockwise. Worked out
// once per draw so that facing() is a shift and a mask: written as the compare of
// `front` with the cull mode, GCC branched on the facing, which in mesh order is a
// coin toss the predictor loses.
inline unsigned culledWindings(const RasterState& rs) {
    unsigned bits = 0;
    for (unsigned clockwise = 0; clockwise < 2; ++clockwise) {
        const bool front = (clockwise != 0) != rs.frontCounterClockwise;
        if ((rs.cull == CullMode::Back && !front) || (rs.cull == CullMode::Front && front)) bits |= 1u << clockwise;
    }
    return bits;
}

// What the cull stage makes of a triangle of that area: Ok when it is drawn.
// `culled` is culledWindings(state).
inline SetupResult facing(int64_t area, unsigned culled) {
    static_assert(int(SetupResult::Ok) == 0 && int(SetupResult::BackFace) == 1);
    const SetupResult byWinding = SetupResult((culled >> unsigned(area > 0)) & 1u);
    return area == 0 ? SetupResult::ZeroArea : byWinding;  // D3D11: zero area is back-facing; covers nothing
}

// `sv` are the triangle's screen vertices, `v` its vertices of 4 + M floats each
// (clip position first, then the varyings), `culled` the draw's culledWindings.
template <int M>
SetupResult setupTriangle(const ScreenVertex sv[3], const float* const v[3], unsigned culled,
                          const ScreenRect& scissor, uint32_t primitiveId, SetupTriangle<M>& out) {
    const int64_t X[3] = {sv[0].x, sv[1].x, sv[2].x};
    const int64_t Y[3] = {sv[0].y, sv[1].y, sv[2].y};
    int64_t area = snappedArea(sv[0], sv[1], sv[2]);
    if (const SetupResult f = facing(area, culled); f != SetupResult::Ok) return f;
    const bool clockwise = area > 0;

    int order[3] = {0, 1, 2};
    if (!clockwise) {  // make the triangle clockwise so inside is E >= 0 for all three edges
        std::swap(order[1], order[2]);
        area = -area;
    }
    const int64_t x[3] = {X[order[0]], X[order[1]], X[order[2]]};
    const int64_t y[3] = {Y[order[0]], Y[order[1]], Y[order[2]]};

    // Pixel bounds: pixels whose centre x*256+128 lies within [min, max].
    auto firstPixel = [](int64_t lo) { return int(-((-(lo - kSubpixelHalf)) >> kSubpixelBits)); };  // ceil
    auto lastPixel = [](int64_t hi) { return int((hi - kSubpixelHalf) >> kSubpixelBits); };         // floor
    out.minX = std::max(scissor.x0, firstPixel(std::min({x[0], x[1], x[2]})));
    out.maxX = std::min(scissor.x1 - 1, lastPixel(std::max({x[0], x[1], x[2]})));
    out.minY = std::max(scissor.y0, firstPixel(std::min({y[0], y[1], y[2]})));
    out.maxY = std::min(scissor.y1 - 1, lastPixel(std::max({y[0], y[1], y[2]})));
    if (out.minX > out.maxX || out.minY > out.maxY) return SetupResult::Empty;

    for (int k = 0; k < 3; ++k) {
        const int j = (k + 1) % 3;
        const int64_t dx = x[j] - x[k], dy = y[j] - y[k];
        // E(p) = dx * (py - yk) - dy * (px - xk), positive inside a clockwise triangle.
        out.A[k] = int32_t(-dy);
        out.B[k] = int32_t(dx);
        out.C[k] = dy * x[k] - dx * y[k];
        out.threshold[k] = int32_t(!isTopLeftEdge(dx, dy));
    }
    out.primitiveId = primitiveId;
    out.rcpArea = 1.0f / float(area);

    const float* a = v[order[0]];
    const float* b = v[order[1]];
    const float* c = v[order[2]];
    out.z0 = sv[order[0]].z;
    out.dz1 = sv[order[1]].z - sv[order[0]].z;
    out.dz2 = sv[order[2]].z - sv[order[0]].z;
    for (int i = 0; i < 3; ++i) out.invW[i] = sv[order[i]].invW;
    // All three w beyond 2^64: s = sum l_i / w_i can round to a denormal whose reciprocal
    // overflows (w near FLT_MAX: every varying NaN). Perspective weights are invariant
    // under scaling all 1/w alike, and a power of two scales exactly, so rescale those.
    out.wScale = 1.0f;
    if (std::max({out.invW[0], out.invW[1], out.invW[2]}) < kLargeInvWThreshold) {
        for (float& iw : out.invW) iw *= kLargeInvWFactor;
        out.wScale = kLargeInvWFactor;
    }
    for (int m = 0; m < M; ++m) {
        out.a0[m] = a[4 + m];
        out.da1[m] = b[4 + m] - a[4 + m];
        out.da2[m] = c[4 + m] - a[4 + m];
    }
    return SetupResult::Ok;
}

}  // namespace ts
