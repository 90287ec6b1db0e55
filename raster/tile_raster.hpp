// Tile rasterisation: one setup triangle inside one tile, between binning and the
// output merger. Tile -> 8x8 blocks (whole blocks outside an edge are skipped,
// whole blocks inside all three skip the per-pixel edge tests) -> 4x2 lane blocks,
// two 2x2 quads side by side. Depth is tested before shading: no shader of ours
// discards or writes depth, so early depth gives the result late depth would.
// A tile is owned by one task, so nothing here is shared or atomic.
#pragma once

#include <algorithm>
#include <cassert>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <optional>

#ifdef __AVX__
#include <immintrin.h>
#endif

#include "raster/bin.hpp"
#include "raster/lanes.hpp"
#include "raster/output_merger.hpp"
#include "raster/setup.hpp"
#include "raster/state.hpp"
#include "raster/target.hpp"
#include "raster/trace.hpp"
#include "raster/varyings.hpp"

namespace ts {

inline constexpr int kBlockSize = 8;
struct Pixel {
    int x, y;
};
inline constexpr int kLaneBlockW = 4, kLaneBlockH = 2;

// The texels a tile's triangles test and write: a target's own rows, or a tile-sized
// buffer of the task's (a depth the draw discards, Targets::storeDepth; an RGBA8
// target's tile, shaded in float). Addressed by target pixel either way; `width` and
// `height` are the target's, so the lane blocks that exist are the same whichever
// buffer holds them.
template <class Texel> struct PixelView {
    Texel* origin = nullptr;    // the pixel (x0, y0); null: no target bound
    std::ptrdiff_t stride = 0;  // texels from one row to the next
    int x0 = 0, y0 = 0;
    int width = 0, height = 0;

    template <class Target> static PixelView ofTarget(Target* t) {
        return t ? PixelView{t->rowInDraw(0), t->width(), 0, 0, t->width(), t->height()} : PixelView{};
    }
    // `buffer` holds kTileSize x kTileSize texels for the tile whose pixels include
    // `tile`; its first is that tile's top-left pixel, a multiple of kTileSize (the
    // lane blocks are aligned to the target's origin, not to a scissor's edge).
    template <class Target> static PixelView ofTileBuffer(Texel* buffer, const ScreenRect& tile, const Target& t) {
        return {buffer, kTileSize, tile.x0 - tile.x0 % kTileSize, tile.y0 - tile.y0 % kTileSize, t.width(), t.height()};
    }
    explicit operator bool() const { return origin != nullptr; }
    Texel* at(int x, int y) const { return origin + std::ptrdiff_t(y - y0) * stride + (x - x0); }
};

using DepthView = PixelView<float>;

// The colour: an RGBA32F target's rows, or the float buffer that holds an RGBA8
// target's tile until the tile loop converts and stores it.
struct ColorView : PixelView<Rgba> {
    // The buffer stands for an RGBA8 target: a blended write reads what that target
    // would hold, so blending converts the result at once (opaque writes are converted
    // when the tile is stored, which gives the same bytes).
    bool unorm8 = false;

    static ColorView ofTarget(ColorTarget* t) { return {PixelView::ofTarget(t), false}; }
    static ColorView ofTileBuffer(Rgba* buffer, const ScreenRect& tile, const Rgba8Target& t) {
        return {PixelView::ofTileBuffer(buffer, tile, t), true};
    }

    // The output merger's per-pixel write (output_merger.hpp) into this view.
    void write(const BlendState& blend, const Rgba& src, int x, int y) const {
        Rgba& dst = *at(x, y);
        writePixel(blend, src, dst);
        if (unorm8 && blend.mode != BlendMode::Opaque) dst = quantisedToUnorm8(dst);
    }
    // What the target holds at (x, y) once the tile is stored (pixel history).
    Rgba stored(int x, int y) const { return unorm8 ? quantisedToUnorm8(*at(x, y)) : *at(x, y); }
};

// An RGBA8 target's tile into its float buffer `view`: the (converted) clear colour,
// or the target's texels as k / 255. The whole tile that exists, not only the part
// the scissor leaves: the lane-block writes load and store back all eight texels of
// a block, and those outside the scissor must hold what the target holds.
inline void loadRgba8Tile(const ColorView& view, const Rgba8Target& target, const std::optional<Rgba>& clear) {
    const int x1 = std::min(view.x0 + kTileSize, target.width()), y1 = std::min(view.y0 + kTileSize, target.height());
    if (clear) {
        const Rgba value = quantisedToUnorm8(*clear);
        for (int y = view.y0; y < y1; ++y) fillSpan(view.at(view.x0, y), view.at(x1, y), value);
        return;
    }
    for (int y = view.y0; y < y1; ++y)
        for (int x = view.x0; x < x1; ++x) *view.at(x, y) = fromUnorm8(target.at(x, y));
}

// The tile's pixels `rect` from the float buffer back to the RGBA8 target.
inline void storeRgba8Tile(const ColorView& view, Rgba8Target& target, const ScreenRect& rect) {
    for (int y = rect.y0; y < rect.y1; ++y)
        convertToUnorm8(view.at(rect.x0, y), target.rowInDraw(y) + rect.x0, rect.x1 - rect.x0);
}

struct TileJob {
    ScreenRect rect;  // this tile, clipped to the scissor
    const Targets* targets;
    const PipelineState* state;
    DepthView depth;
    ColorView color;
};

namespace detail {

// The fixed-function inner loop works on GCC vector types: exact double edge values
// (see fixed_point.hpp), their float images, and 32-bit lane masks (-1 or 0). The
// programmable part receives FloatV, built from these.
static_assert(kLanes == 8 && kLaneBlockW * kLaneBlockH == kLanes);
using D8 = double __attribute__((vector_size(8 * sizeof(double))));
using L8 = long long __attribute__((vector_size(8 * sizeof(long long))));
using F8 = float __attribute__((vector_size(8 * sizeof(float))));
using I8 = int32_t __attribute__((vector_size(8 * sizeof(int32_t))));

inline constexpr int laneDx(int lane) { return lane % kLaneBlockW; }
inline constexpr int laneDy(int lane) { return lane / kLaneBlockW; }
inline constexpr I8 kLaneDxI = {0, 1, 2, 3, 0, 1, 2, 3};
inline constexpr I8 kLaneDyI = {0, 0, 0, 0, 1, 1, 1, 1};
inline constexpr D8 kLaneDxFixed = {0, 256, 512, 768, 0, 256, 512, 768};
inline constexpr D8 kLaneDyFixed = {0, 0, 0, 0, 256, 256, 256, 256};
static_assert(kSubpixelOne == 256);

// Every lane v, bit for bit: a zero vector plus v would turn -0 into +0 (a -0 varying
// then interpolated to +0 on the SIMD path and -0 on the scalar one; fuzz finding).
inline F8 splatF(float v) { return F8{v, v, v, v, v, v, v, v}; }
// Lane masks are -1 or 0, so a mask's sign bits are its lanes.
inline bool anyLane(const I8& m) {
#ifdef __AVX__
    const __m256i v = reinterpret_cast<__m256i>(m);
    return !_mm256_testz_si256(v, v);
#else
    uint64_t q[4];
    std::memcpy(q, &m, sizeof(q));
    return (q[0] | q[1] | q[2] | q[3]) != 0;
#endif
}
inline unsigned laneBits(const I8& m) {
#ifdef __AVX__
    return unsigned(_mm256_movemask_ps(reinterpret_cast<__m256>(m)));
#else
    unsigned bits = 0;
    for (int i = 0; i < kLanes; ++i) bits |= unsigned(m[i] != 0) << i;
    return bits;
#endif
}
inline FloatV toFloatV(const F8& v) {
    alignas(32) float tmp[kLanes];
    std::memcpy(tmp, &v, sizeof(tmp));
    return FloatV(tmp, stdx::element_aligned);
}
// Element-wise max/min written as lanes.hpp's vmax/vmin (a NaN operand yields the
// other), so the scalar path's float results are the same bits, NaN included.
inline F8 maxLanes(F8 a, F8 b) { return ((a > b) | (b != b)) ? a : b; }
inline F8 minLanes(F8 a, F8 b) { return ((a < b) | (b != b)) ? a : b; }
// minLanes(maxLanes(z, lo), hi) for bounds that are not NaN (a viewport's depth range:
// resolveViewport checks 0 <= lo <= hi <= 1). x86's max and min return their second
// operand when either is NaN, and when the two compare equal (+0 against -0), which is
// what maxLanes and minLanes do with a non-NaN second operand: the same bits in two
// instructions instead of eight (two compares, an or and a blend each).
inline F8 clampLanes(F8 z, float lo, float hi) {
#ifdef __AVX__
    return reinterpret_cast<F8>(
        _mm256_min_ps(_mm256_max_ps(reinterpret_cast<__m256>(z), _mm256_set1_ps(lo)), _mm256_set1_ps(hi)));
#else
    return minLanes(maxLanes(z, splatF(lo)), splatF(hi));
#endif
}

// A triangle's depth over lanes with barycentric weights l1 and l2 (vertex 0's weight
// does not enter), interpolateScalar's expression, clamped to the viewport's depth
// range: what every lane-block path tests. Its splats are made once, so that a loop
// that stores depth does not reload the triangle's fields (the stores may alias them).
struct DepthPlane {
    F8 z0, dz1, dz2;
    float minDepth, maxDepth;
    template <int M>
    DepthPlane(const SetupTriangle<M>& t, float lo, float hi)
        : z0(splatF(t.z0)), dz1(splatF(t.dz1)), dz2(splatF(t.dz2)), minDepth(lo), maxDepth(hi) {}
    F8 at(const F8& l1, const F8& l2) const { return clampLanes((z0 + dz1 * l1) + dz2 * l2, minDepth, maxDepth); }
};

// The lanes where depth `z` passes the test Func against `stored`.
template <DepthFunc Func> inline I8 passesDepthTest(const F8& z, const F8& stored) {
    static_assert(Func == DepthFunc::Less || Func == DepthFunc::LessEqual);
    return Func == DepthFunc::Less ? I8(z < stored) : I8(z <= stored);
}

inline Rgba toRgba(const Vec4<float>& c) { return {c.x, c.y, c.z, c.w}; }

// The interpolation of setup.hpp, on one pixel (scalar path and the reference's twin).
template <int M> struct PixelWeights {
    float depth, w, q1, q2;
};
template <int M>
inline PixelWeights<M> interpolateScalar(const SetupTriangle<M>& t, float e0, float e1, float e2, float minDepth,
                                         float maxDepth) {
    const float l0 = e1 * t.rcpArea, l1 = e2 * t.rcpArea, l2 = e0 * t.rcpArea;
    PixelWeights<M> r;
    r.depth = vmin(vmax((t.z0 + t.dz1 * l1) + t.dz2 * l2, minDepth), maxDepth);
    const float p0 = l0 * t.invW[0], p1 = l1 * t.invW[1], p2 = l2 * t.invW[2];
    r.w = 1.0f / ((p0 + p1) + p2);
    r.q1 = p1 * r.w;
    r.q2 = p2 * r.w;
    return r;
}

template <class Out, int M>
inline Out pixelInputScalar(const SetupTriangle<M>& t, const PixelWeights<M>& ip, float cx, float cy) {
    using Traits = VaryingTraits<Out>;
    float values[Traits::kFloats];
    values[0] = cx;
    values[1] = cy;
    values[2] = ip.depth;
    values[3] = ip.w * t.wScale;  // svPosition.w (setup.hpp: wScale)
    for (int m = 0; m < M; ++m) values[4 + m] = (t.a0[m] + t.da1[m] * ip.q1) + t.da2[m] * ip.q2;
    return Traits::template fromArray<float>(values);
}

// Loads/stores the 4x2 block of a row-major float plane: all eight pixels when the
// block lies inside the tile's rectangle (a store writes back what it loaded in the
// lanes it does not change), else only the lanes in `mask`.
inline F8 loadBlock(const float* row0, const float* row1, bool full, const I8& mask) {
    F8 v{};
    if (full) {
#ifdef __AVX__
        // Two 16-byte loads joined in a register. Copied into the halves of `v`, GCC
        // stored each half to the stack and loaded the whole back: a 32-byte load from
        // two 16-byte stores, which the store buffer cannot forward, a stall on every
        // block (8% of the depth-only block loop's samples sat on that load).
        return reinterpret_cast<F8>(_mm256_insertf128_ps(_mm256_castps128_ps256(_mm_loadu_ps(row0)),
                                                         _mm_loadu_ps(row1), 1));
#else
        std::memcpy(&v, row0, 4 * sizeof(float));
        std::memcpy(reinterpret_cast<float*>(&v) + 4, row1, 4 * sizeof(float));
#endif
    } else {
        for (int i = 0; i < kLanes; ++i)
            if (mask[i]) v[i] = (i < 4 ? row0 : row1)[laneDx(i)];
    }
    return v;
}
inline void storeBlock(float* row0, float* row1, bool full, const I8& mask, const F8& v) {
    if (full) {
        std::memcpy(row0, &v, 4 * sizeof(float));
        std::memcpy(row1, reinterpret_cast<const float*>(&v) + 4, 4 * sizeof(float));
    } else {
        for (int i = 0; i < kLanes; ++i)
            if (mask[i]) (i < 4 ? row0 : row1)[laneDx(i)] = v[i];
    }
}

inline constexpr unsigned kAllLanes = (1u << kLanes) - 1u;

// The edge values of a small triangle over its window in one tile, in int32 lanes: half
// the width of the doubles and converted to float without narrowing 64-bit lanes.
// Exact when every edge has |A|, |B| <= kMaxStep = L = 2^14 subpixels (then the
// triangle spans at most 64 pixels each way): every lane the small path evaluates,
// including the step past the last block of a row, lies within 8 pixels (2048
// subpixels) of the triangle's box, so |E| = |A (px - xk) + B (py - yk)| <=
// 2 L (L + 2048) < 2^30. The int32 lanes then hold the same integers as the double
// path, and float(E) is the same rounding of the same integer
// (tests/test_raster_reference.cpp draws edges at and just past the limit).
struct SmallTriangleEdges {
    static constexpr int32_t kMaxStep = 16384;
    I8 origin[3];                // E at the lanes of the lane block at the window's origin
    int32_t stepX[3], stepY[3];  // E's change from one lane block to the next across / down
    int32_t threshold[3];

    template <int M> bool fit(const SetupTriangle<M>& t, int x, int y) {
        for (int k = 0; k < 3; ++k)
            if (!(std::abs(t.A[k]) <= kMaxStep && std::abs(t.B[k]) <= kMaxStep)) return false;
        // E at the origin in 32-bit wrapping arithmetic: its low 32 bits are those of
        // the exact integer, which fits in int32, so they are that integer.
        const auto spx = uint32_t(pixelCentreFixed(x)), spy = uint32_t(pixelCentreFixed(y));
        for (int k = 0; k < 3; ++k) {
            const int32_t a = t.A[k], b = t.B[k];
            const auto atOrigin = int32_t(uint32_t(t.C[k]) + uint32_t(a) * spx + uint32_t(b) * spy);
            origin[k] = atOrigin + a * (kLaneDxI * kSubpixelOne) + b * (kLaneDyI * kSubpixelOne);
            stepX[k] = a * (kLaneBlockW * kSubpixelOne);
            stepY[k] = b * (kLaneBlockH * kSubpixelOne);
            threshold[k] = t.threshold[k];
        }
        return true;
    }
};

// The small-triangle walk for a window whose lane blocks all lie whole inside the
// tile's rectangle, in a draw that tests depth with Func (and writes it, unless
// !WriteDepth): for each lane block, the lanes covered, their depth, the depth test
// and write, then `passed(x, y, lanes, z, e1, l1, l2)` with the lanes that passed
// (often none); e1 is edge 1's value, whose weight l0 depth does not need. No
// rectangle mask and no flags of the other paths: the callers below are functions of
// their own, so that the walk's dozen values stay in registers (inlined into
// rasteriseTriangleInTile beside the shading paths, GCC kept the edge values, flags
// and row pointers on the stack and reloaded them for every block). `bx0`, `by0` is
// the window's first lane block, x1, y1 its end (exclusive pixel bounds). Returns the
// number of lanes covered.
template <DepthFunc Func, bool WriteDepth = true, int M, class Passed>
[[gnu::always_inline]] inline unsigned walkSmallWindow(const SmallTriangleEdges& se, const SetupTriangle<M>& t,
                                                       int bx0, int by0, int x1, int y1, const DepthView& depth,
                                                       float minDepth, float maxDepth, Passed&& passed) {
    const F8 rcp = splatF(t.rcpArea);
    const DepthPlane plane(t, minDepth, maxDepth);
    const I8 threshold0 = I8{} + se.threshold[0], threshold1 = I8{} + se.threshold[1],
             threshold2 = I8{} + se.threshold[2];
    I8 rowStart0 = se.origin[0], rowStart1 = se.origin[1], rowStart2 = se.origin[2];
    unsigned covered = 0;
    for (int y = by0; y < y1; y += kLaneBlockH) {
        float* row0 = depth.at(bx0, y);
        float* row1 = row0 + depth.stride;
        I8 e0 = rowStart0, e1 = rowStart1, e2 = rowStart2;
        for (int x = bx0; x < x1; x += kLaneBlockW, row0 += kLaneBlockW, row1 += kLaneBlockW) {
            const I8 mask = (e0 >= threshold0) & (e1 >= threshold1) & (e2 >= threshold2);
            covered += unsigned(__builtin_popcount(laneBits(mask)));
            const F8 f0 = __builtin_convertvector(e0, F8), f2 = __builtin_convertvector(e2, F8);
            const F8 l1 = f2 * rcp, l2 = f0 * rcp;
            const F8 z = plane.at(l1, l2);
            const F8 stored = loadBlock(row0, row1, true, mask);
            const I8 pass = mask & passesDepthTest<Func>(z, stored);
            if constexpr (WriteDepth) storeBlock(row0, row1, true, pass, pass ? z : stored);
            passed(x, y, pass, z, e1, l1, l2);
            e0 += se.stepX[0], e1 += se.stepX[1], e2 += se.stepX[2];
        }
        rowStart0 += se.stepY[0], rowStart1 += se.stepY[1], rowStart2 += se.stepY[2];
    }
    return covered;
}

// A window of up to this many pixels a side counts as small: its edges then take
// int32 lanes (SmallTriangleEdges) when their steps fit, instead of the 8x8 walk in
// doubles.
inline constexpr int kSmallWindow = 4 * kBlockSize;

// A small triangle's window in one tile, for the walks of their own below: its first
// lane block (bx0, by0), its exclusive pixel bounds (x1, y1) and its int32 edges.
// fit() says whether the triangle is small, its window's lane blocks all lie inside the
// tile's rectangle (so inside the target too, and no mask is needed for the tile) and
// its edges fit SmallTriangleEdges.
// The lane blocks start at the window's first pixel, not on the grid of 4x2 blocks, so
// that the window takes the fewest of them: a window 3 pixels wide is one column of
// blocks from wherever it starts, where on the grid it was two for half the starting
// columns (B1: 95,922 -> 62,417 blocks a frame, B2 F=64: 181,354 -> 135,250 in two
// frames). A window near the tile's right or bottom edge starts as far right or down
// as the tile allows. Any grouping of pixels into blocks gives each pixel the same
// values: the edges are evaluated exactly at each pixel, and a triangle covers a pixel
// once, so only the order in which its pixels join `pending` changes.
struct SmallWindow {
    SmallTriangleEdges edges;
    int bx0 = 0, by0 = 0, x1 = 0, y1 = 0;

    template <int M> [[gnu::always_inline]] bool fit(const SetupTriangle<M>& t, const ScreenRect& tile) {
        const int x0 = std::max(t.minX, tile.x0), y0 = std::max(t.minY, tile.y0);
        x1 = std::min(t.maxX + 1, tile.x1), y1 = std::min(t.maxY + 1, tile.y1);
        if (x0 >= x1 || y0 >= y1 || x1 - x0 > kSmallWindow || y1 - y0 > kSmallWindow) return false;
        // The window's size in whole lane blocks, in pixels.
        const int paddedWidth = (x1 - x0 + kLaneBlockW - 1) & ~(kLaneBlockW - 1);
        const int paddedHeight = (y1 - y0 + kLaneBlockH - 1) & ~(kLaneBlockH - 1);
        bx0 = std::min(x0, tile.x1 - paddedWidth), by0 = std::min(y0, tile.y1 - paddedHeight);
        if (bx0 < tile.x0 || by0 < tile.y0) return false;
        return edges.fit(t, bx0, by0);
    }
};

// The walks of their own (SmallTriangleWalk below picks one per draw): each does what
// rasteriseTriangleInTile would do for a triangle that SmallWindow::fit admits, and
// returns false, having done nothing, for any other. The tile loop calls them before
// rasteriseTriangleInTile, whose preamble serves all of its paths: through it, a shadow
// map's small triangles cost 7% of B4 before they reached their walk.

// A depth-only draw that tests and writes depth (a shadow map's opaque casters).
template <DepthFunc Func, int M>
[[gnu::noinline]] bool depthOnlySmallTriangleInTile(const SetupTriangle<M>& t, const TileJob& job,
                                                    DrawStats& stats) {
    SmallWindow w;
    if (!w.fit(t, job.rect)) return false;
    auto nothingToShade = [](int, int, const I8&, const F8&, const I8&, const F8&, const F8&) {};
    const Viewport& vp = job.state->viewport;
    stats.pixelsCovered += walkSmallWindow<Func>(w.edges, t, w.bx0, w.by0, w.x1, w.y1, job.depth, vp.minDepth,
                                                 vp.maxDepth, nothingToShade);
    return true;
}

// An 8x8 block inside all three edges and the tile's rectangle, in a depth-only draw
// that tests and writes depth (a shadow map's floor): each lane block's depth tested
// and written, no masks to build and nothing to shade; a function of its own for
// walkSmallWindow's reason. Edges 0 and 2 are stepped from lane block to lane block
// in doubles: every value is an integer below 2^47 (fixed_point.hpp), so the sums are
// exact and equal the edge function evaluated at each lane. Edge 1 only weighs vertex
// 0, which depth does not read (z0 + dz1 * l1 + dz2 * l2).
template <DepthFunc Func, int M>
[[gnu::noinline]] void depthOnlyInsideBlock(const SetupTriangle<M>& t, int bx, int by, const DepthView& depth,
                                            float minDepth, float maxDepth) {
    const F8 rcp = splatF(t.rcpArea);
    const DepthPlane plane(t, minDepth, maxDepth);
    const double spx = double(pixelCentreFixed(bx)), spy = double(pixelCentreFixed(by));
    auto atFirstLaneBlock = [&](int k) {
        const double a = t.A[k], b = t.B[k], c = double(t.C[k]);
        return ((c + a * spx) + b * spy) + (a * kLaneDxFixed + b * kLaneDyFixed);
    };
    D8 rowStart0 = atFirstLaneBlock(0), rowStart2 = atFirstLaneBlock(2);
    constexpr double kStepW = kLaneBlockW * kSubpixelOne, kStepH = kLaneBlockH * kSubpixelOne;
    const double stepX0 = t.A[0] * kStepW, stepX2 = t.A[2] * kStepW;
    const double stepY0 = t.B[0] * kStepH, stepY2 = t.B[2] * kStepH;
    for (int y = by; y < by + kBlockSize; y += kLaneBlockH) {
        float* row0 = depth.at(bx, y);
        float* row1 = row0 + depth.stride;
        D8 e0 = rowStart0, e2 = rowStart2;
        for (int x = 0; x < kBlockSize; x += kLaneBlockW, row0 += kLaneBlockW, row1 += kLaneBlockW) {
            const F8 l1 = __builtin_convertvector(e2, F8) * rcp, l2 = __builtin_convertvector(e0, F8) * rcp;
            const F8 z = plane.at(l1, l2);
            const F8 stored = loadBlock(row0, row1, true, I8{});
            const I8 pass = passesDepthTest<Func>(z, stored);
            storeBlock(row0, row1, true, pass, pass ? z : stored);
            e0 += stepX0, e2 += stepX2;
        }
        rowStart0 += stepY0, rowStart2 += stepY2;
    }
}

// The per-triangle values the pixel stage's interpolation reads besides a lane's own
// weights (setup.hpp), numbered so that PendingLanes can keep them in one table.
template <int M> struct TriangleConstants {
    static constexpr int kInvW = 0, kWScale = 3, kA0 = 4, kDa1 = 4 + M, kDa2 = 4 + 2 * M, kCount = 4 + 3 * M;
};

// Each lane's triangle constants as a splat of one triangle's: a lane block of it.
template <int M> struct SplatConstants {
    const SetupTriangle<M>& t;
    F8 invW(int i) const { return splatF(t.invW[i]); }
    F8 wScale() const { return splatF(t.wScale); }
    F8 a0(int m) const { return splatF(t.a0[m]); }
    F8 da1(int m) const { return splatF(t.da1[m]); }
    F8 da2(int m) const { return splatF(t.da2[m]); }
};

// Covered pixels waiting to fill a shader call: for each, what the pixel stage's input
// is built from (its pixel, depth, edge weights, and which triangle's constants). Room
// for two calls, so that a block's pixels can be appended whole before the first eight
// go. Pixels of consecutive triangles of one tile share calls: a triangle's constants
// take one of 16 table slots, reused round robin (fewer than 16 lanes are ever
// pending, so a live slot is never overwritten).
template <int M> struct PendingLanes {
    static constexpr int kCapacity = 2 * kLanes;
    static constexpr int kSlots = 16;
    using Constants = TriangleConstants<M>;
    // Each pixel and its slot in one word (see kYShift), so that a block's append
    // compresses and stores five lane vectors instead of seven. Alternated medians, 1
    // thread: B1 4.32 -> 4.25 ms, B2 F=64 3.15 -> 3.09.
    int word[kCapacity];
    float z[kCapacity], l0[kCapacity], l1[kCapacity], l2[kCapacity];
    alignas(64) float table[Constants::kCount][kSlots];  // table[constant][slot]
    int count = 0;
    int nextSlot = 0;
    int currentSlot = -1;  // the slot of the triangle being rasterised, once it has one
    // The first lane block's pixel of the tile: pixels are kept relative to it.
    int originX, originY;

    // A pixel word: x and y from the origin (each below 256, a tile's size at most, plus
    // the lane block's alignment), then the slot.
    static constexpr int kYShift = 8, kSlotShift = 16;
    static_assert(kLargeTileSize + kLaneBlockW <= (1 << kYShift) && kSlots <= (1 << (31 - kSlotShift)));
    static constexpr I8 kLaneWordOffset = kLaneDxI | (kLaneDyI << kYShift);

    explicit PendingLanes(const ScreenRect& tile)
        : originX(tile.x0 & ~(kLaneBlockW - 1)), originY(tile.y0 & ~(kLaneBlockH - 1)) {}

    // A new triangle: its constants go to a slot when its first pixels are added.
    void beginTriangle() { currentSlot = -1; }
    // Whether lanes of an earlier triangle wait: they must be written before the current
    // triangle writes any pixel directly (it may cover the same pixel, nearer).
    bool holdsEarlierTriangles() const {
        return count > 0 && (currentSlot < 0 || (word[0] >> kSlotShift) != currentSlot);
    }

    // Gives triangle `t`'s constants the next slot, before its first pixels are added.
    void takeSlot(const SetupTriangle<M>& t) {
        currentSlot = nextSlot;
        nextSlot = (nextSlot + 1) % kSlots;
        float* column = &table[0][0] + currentSlot;
        auto put = [&](int constant, float v) { column[constant * kSlots] = v; };
        for (int i = 0; i < 3; ++i) put(Constants::kInvW + i, t.invW[i]);
        put(Constants::kWScale, t.wScale);
        for (int m = 0; m < M; ++m) {
            put(Constants::kA0 + m, t.a0[m]);
            put(Constants::kDa1 + m, t.da1[m]);
            put(Constants::kDa2 + m, t.da2[m]);
        }
    }
    // Returns the slot taken for a triangle that added no pixel: a slot is reused only
    // after 16 triangles that did, which keeps every slot with pending lanes alive.
    void giveBackSlotUnless(bool used) {
        nextSlot = used ? nextSlot : currentSlot;
        currentSlot = used ? currentSlot : -1;
    }

    // Appends the lanes set in `bits` of the lane block at (x, y), in lane order, as
    // pixels of triangle `t`.
    void add(const SetupTriangle<M>& t, unsigned bits, int x, int y, const F8& depth, const F8& w0, const F8& w1,
             const F8& w2) {
        if (currentSlot < 0) takeSlot(t);
        append(bits, x, y, depth, w0, w1, w2);
    }
    // add() for a triangle that holds its slot already; `bits` may be 0.
    void append(unsigned bits, int x, int y, const F8& depth, const F8& w0, const F8& w1, const F8& w2) {
        assert(x >= originX && y >= originY && x + kLaneBlockW - originX <= (1 << kYShift) &&
               y + kLaneBlockH - originY <= (1 << kYShift) && currentSlot >= 0);
        const I8 words =
            (I8{} + ((x - originX) | (y - originY) << kYShift | currentSlot << kSlotShift)) + kLaneWordOffset;
#if defined(__AVX512F__) && defined(__AVX512VL__)
        // Compressed in registers, stored whole: the lanes past the appended ones are
        // scratch that a later add or flush overwrites (compressing straight to memory
        // is microcoded and slow on Zen 4).
        const __mmask8 k = __mmask8(bits);
        const int at = count;  // a local: the int stores below could alias the member
        auto put = [&](float* to, const F8& v) {
            _mm256_storeu_ps(to + at, _mm256_maskz_compress_ps(k, reinterpret_cast<__m256>(v)));
        };
        auto putInt = [&](int* to, const I8& v) {
            _mm256_storeu_si256(reinterpret_cast<__m256i*>(to + at),
                                _mm256_maskz_compress_epi32(k, reinterpret_cast<__m256i>(v)));
        };
        putInt(word, words);
        put(z, depth), put(l0, w0), put(l1, w1), put(l2, w2);
        count = at + __builtin_popcount(bits);
#else
        for (unsigned rest = bits; rest != 0; rest &= rest - 1) {
            const int i = __builtin_ctz(rest);
            word[count] = words[i], z[count] = depth[i];
            l0[count] = w0[i], l1[count] = w1[i], l2[count] = w2[i];
            ++count;
        }
#endif
    }
    // Idle lanes of the last call shade a copy of the first pixel: real values, so no
    // lane computes on garbage (denormal or NaN slow paths); they are not written.
    void padFromFirst() {
        for (int i = count; i < kLanes; ++i)
            word[i] = word[0], z[i] = z[0], l0[i] = l0[0], l1[i] = l1[0], l2[i] = l2[0];
    }
    // After a call took the first eight: the rest (fewer than eight) move to the front.
    // The second call's whole room is copied, one vector per array (lanes past the count
    // are scratch): a copy of the count's length was a call into libc per array (1.6%
    // of B1).
    void dropFirstCall() {
        static_assert(kCapacity == 2 * kLanes);
        count -= kLanes;
        std::memcpy(word, word + kLanes, kLanes * sizeof(int));
        for (float* v : {z, l0, l1, l2}) std::memcpy(v, v + kLanes, kLanes * sizeof(float));
    }
    // The first eight lanes' pixels and slots, out of their words.
    struct PixelLanes {
        I8 x, y, slot;
    };
    PixelLanes firstPixels() const {
        const I8 w = lanes<I8>(word), coordinate = I8{} + ((1 << kYShift) - 1);
        return {(w & coordinate) + originX, ((w >> kYShift) & coordinate) + originY, w >> kSlotShift};
    }
    template <class V> static V lanes(const void* from) {
        V r;
        std::memcpy(&r, from, sizeof(r));
        return r;
    }
    // One constant for the first eight lanes, each from its own triangle's slot.
    F8 constant(int index, const I8& slots) const {
        const float* column = &table[index][0];
#if defined(__AVX512F__) && defined(__AVX512VL__)
        // One permute across the two registers of the 16 slots (bit 3 picks the register).
        return reinterpret_cast<F8>(_mm256_permutex2var_ps(_mm256_load_ps(column),
                                                           reinterpret_cast<__m256i>(slots),
                                                           _mm256_load_ps(column + kLanes)));
#elif defined(__AVX2__)
        const __m256i index8 = reinterpret_cast<__m256i>(slots);
        const __m256 low = _mm256_permutevar8x32_ps(_mm256_load_ps(column), index8);
        const __m256 high = _mm256_permutevar8x32_ps(_mm256_load_ps(column + kLanes), index8);
        const __m256 fromHigh = _mm256_castsi256_ps(_mm256_cmpgt_epi32(index8, _mm256_set1_epi32(kLanes - 1)));
        return reinterpret_cast<F8>(_mm256_blendv_ps(low, high, fromHigh));
#else
        F8 r;
        for (int i = 0; i < kLanes; ++i) r[i] = column[slots[i]];
        return r;
#endif
    }
};

// The constants of the pending lanes' own triangles, for the first eight lanes.
template <int M> struct PendingConstants {
    using Constants = TriangleConstants<M>;
    const PendingLanes<M>& p;
    I8 slots;
    F8 invW(int i) const { return p.constant(Constants::kInvW + i, slots); }
    F8 wScale() const { return p.constant(Constants::kWScale, slots); }
    F8 a0(int m) const { return p.constant(Constants::kA0 + m, slots); }
    F8 da1(int m) const { return p.constant(Constants::kDa1 + m, slots); }
    F8 da2(int m) const { return p.constant(Constants::kDa2 + m, slots); }
};

// The pixel stage on eight lanes given each lane's pixel, depth, edge weights and
// triangle constants, then the output merger into that pixel (a lane whose bit is
// clear is shaded but not written; set lanes are written in lane order). Each lane's
// arithmetic reads only that lane, so a pixel's result does not depend on which lane
// or call carries it. `block` is set when the lanes are the 4x2 lane block with that
// top-left pixel, whose texels opaque blending then writes as a block.
template <class Out, class PS, class Constants>
[[gnu::always_inline]] inline void shadeAndWrite(const TileJob& job, const PS& ps, const Constants& tc, const I8& px,
                                                 const I8& py, const F8& z, const F8& l0, const F8& l1, const F8& l2,
                                                 unsigned bits, std::optional<Pixel> block) {
    constexpr int M = VaryingTraits<Out>::kInterpolated;
    const F8 p0 = l0 * tc.invW(0), p1 = l1 * tc.invW(1), p2 = l2 * tc.invW(2);
    const F8 w = splatF(1.0f) / ((p0 + p1) + p2);
    const F8 q1 = p1 * w, q2 = p2 * w;
    using Traits = VaryingTraits<Out>;
    // Written in place, lane vector by lane vector (varyings.hpp asserts the
    // record is kFloats FloatV with no padding): building an array and copying
    // it into the record made the copy's wide loads wait on the narrower stores.
    typename Traits::template As<FloatV> in;
    FloatV* values = reinterpret_cast<FloatV*>(&in);
    values[0] = toFloatV(__builtin_convertvector(px, F8) + 0.5f);
    values[1] = toFloatV(__builtin_convertvector(py, F8) + 0.5f);
    values[2] = toFloatV(z);
    values[3] = toFloatV(w * tc.wScale());
    for (int m = 0; m < M; ++m) values[4 + m] = toFloatV((tc.a0(m) + tc.da1(m) * q1) + tc.da2(m) * q2);
    const Vec4<FloatV> c = ps(in);
    // Lanes to plain arrays once, then pixels: reading simd lanes one at a
    // time costs a round trip through memory each.
    float r[kLanes], g[kLanes], b[kLanes], a[kLanes];
    c.x.copy_to(r, stdx::element_aligned);
    c.y.copy_to(g, stdx::element_aligned);
    c.z.copy_to(b, stdx::element_aligned);
    c.w.copy_to(a, stdx::element_aligned);
    const ColorView& color = job.color;
    const BlendState& blend = job.state->blend;
    if (block && blend.mode == BlendMode::Opaque && block->x + kLaneBlockW <= color.width &&
        block->y + kLaneBlockH <= color.height) {
        writeOpaqueLaneBlock(color.at(block->x, block->y), color.at(block->x, block->y + 1), r, g, b, a, bits,
                             blend.writeMask);
        return;
    }
    if (blend.mode == BlendMode::Opaque) {
        writeOpaqueLanes(r, g, b, a, bits, blend.writeMask, [&](int i) { return color.at(px[i], py[i]); });
        return;
    }
    for (unsigned rest = bits; rest != 0; rest &= rest - 1) {
        const int i = __builtin_ctz(rest);
        color.write(blend, Rgba{r[i], g[i], b[i], a[i]}, px[i], py[i]);
    }
}

// The calls of the pixel stage below (and colourSmallTriangleUnderDepthInTile's) are
// flattened, so that the stage is inlined into them: called out of line, its input
// record went through the stack and its colour came back through memory, each a store
// the next load waited on.

// One lane block of one triangle, `bits` its lanes to write; (x, y) its top-left pixel.
// Alternated medians, B2 F=1 (its large triangles all take this call) at 2 threads
// 0.169 -> 0.150 ms; B4 and B5 unchanged within their noise (0.99x-1.00x).
template <class Out, class PS, int M>
[[gnu::noinline]] TS_FLATTEN void shadeLaneBlockOfTriangle(const TileJob& job, const PS& ps, const SetupTriangle<M>& t,
                                                           int x, int y, const F8& z, const F8& l0, const F8& l1,
                                                           const F8& l2, unsigned bits) {
    shadeAndWrite<Out>(job, ps, SplatConstants<M>{t}, x + kLaneDxI, y + kLaneDyI, z, l0, l1, l2, bits, Pixel{x, y});
}

// The first `n` pending lanes through the pixel stage and the output merger.
// Alternated medians at 2 threads: B2 F=16 0.599 -> 0.558 ms, B1 2.21 -> 2.15, B5
// 21.07 -> 20.73 (B4 12.63 -> 12.74, within its noise).
template <class Out, class PS, int M>
TS_FLATTEN void shadePendingLanes(const PendingLanes<M>& pending, int n, const TileJob& job, const PS& ps) {
    using P = PendingLanes<M>;
    const typename P::PixelLanes pixels = pending.firstPixels();
    shadeAndWrite<Out>(job, ps, PendingConstants<M>{pending, pixels.slot}, pixels.x, pixels.y,
                       P::template lanes<F8>(pending.z), P::template lanes<F8>(pending.l0),
                       P::template lanes<F8>(pending.l1), P::template lanes<F8>(pending.l2), (1u << n) - 1u, std::nullopt);
}

}  // namespace detail

// What the tile loop keeps across the triangles of one tile for rasteriseTriangleInTile:
// the pixels waiting for a pixel-stage call.
template <int M> using PendingPixels = detail::PendingLanes<M>;

// Writes every pixel still pending in `pending`: the tile loop calls it after a tile's
// last triangle, and the rasteriser before a triangle writes a pixel directly.
template <class Out, class PS, int M>
void flushPendingLanes(PendingPixels<M>& pending, const TileJob& job, const PS& ps) {
    if (pending.count == 0) return;
    pending.padFromFirst();
    detail::shadePendingLanes<Out>(pending, pending.count, job, ps);
    pending.count = 0;
}

namespace detail {

// A colour draw that packs its partly covered blocks (rasteriseTriangleInTile's
// packPartialBlocks) and tests and writes depth: the lanes that pass join `pending`,
// shaded eight at a time, as pendCoveredLanes does there.
template <class Out, class PS, DepthFunc Func, int M>
[[gnu::noinline]] bool pendSmallTriangleInTile(const SetupTriangle<M>& t, const TileJob& job, const PS& ps,
                                               PendingLanes<M>& pending, DrawStats& stats) {
    SmallWindow w;
    if (!w.fit(t, job.rect)) return false;
    const F8 rcp = splatF(t.rcpArea);
    const Viewport& vp = job.state->viewport;
    unsigned shaded = 0, lanesPending = 0;
    pending.takeSlot(t);
    stats.pixelsCovered += walkSmallWindow<Func>(
        w.edges, t, w.bx0, w.by0, w.x1, w.y1, job.depth, vp.minDepth, vp.maxDepth,
        [&](int x, int y, const I8& pass, const F8& z, const I8& e1, const F8& l1, const F8& l2)
            __attribute__((always_inline)) {
                const unsigned bits = laneBits(pass);
                shaded += unsigned(__builtin_popcount(bits));
                lanesPending |= bits;
                pending.append(bits, x, y, z, __builtin_convertvector(e1, F8) * rcp, l1, l2);
                if (pending.count >= kLanes) {
                    shadePendingLanes<Out>(pending, kLanes, job, ps);
                    pending.dropFirstCall();
                }
            });
    stats.pixelsShaded += shaded;
    pending.giveBackSlotUnless(lanesPending != 0);
    return true;
}

// A colour draw without varyings (so it does not pack) that tests depth and does not
// write it, opaque blending (the sphere's tint in B5's shadow maps: RGB only, behind
// the opaque casters' depth): each lane block's passing lanes shaded and written at
// once, as shadeCoveredLanes does, with one branch a block (did any lane pass) instead
// of the general walk's two. Each shadow map pass of B5 at 1 thread, alternated
// medians: 10.53 -> 9.64 ms and 10.02 -> 9.12. Shading every block, passed or not,
// without that branch: the same. Flattened, as the other calls of the pixel stage
// are: each shadow map pass of B5 at 1 thread 7.99 -> 7.75 and 7.38 -> 7.22 ms.
template <class Out, class PS, DepthFunc Func, int M>
[[gnu::noinline]] TS_FLATTEN bool colourSmallTriangleUnderDepthInTile(const SetupTriangle<M>& t, const TileJob& job,
                                                                      const PS& ps, DrawStats& stats) {
    SmallWindow w;
    if (!w.fit(t, job.rect)) return false;
    const F8 rcp = splatF(t.rcpArea);
    const SplatConstants<M> constants{t};
    const Viewport& vp = job.state->viewport;
    unsigned shaded = 0;
    stats.pixelsCovered += walkSmallWindow<Func, false>(
        w.edges, t, w.bx0, w.by0, w.x1, w.y1, job.depth, vp.minDepth, vp.maxDepth,
        [&](int x, int y, const I8& pass, const F8& z, const I8& e1, const F8& l1, const F8& l2)
            __attribute__((always_inline)) {
                const unsigned bits = laneBits(pass);
                shaded += unsigned(__builtin_popcount(bits));
                if (bits)
                    shadeAndWrite<Out>(job, ps, constants, x + kLaneDxI, y + kLaneDyI, z,
                                       __builtin_convertvector(e1, F8) * rcp, l1, l2, bits, Pixel{x, y});
            });
    stats.pixelsShaded += shaded;
    return true;
}

// One fragment of the traced pixel: its shader input and output re-evaluated on the
// scalar path (bit-identical to the SIMD lane), with the depth test's outcome.
template <class Out, int M, class PS>
void recordFragment(PixelTrace& trace, const SetupTriangle<M>& t, const PS& ps, float e0, float e1, float e2,
                    float minDepth, float maxDepth, float storedDepth, bool passed, const Rgba& before,
                    const Rgba& after) {
    const auto ip = interpolateScalar<M>(t, e0, e1, e2, minDepth, maxDepth);
    const Out in = pixelInputScalar<Out, M>(t, ip, float(trace.x) + 0.5f, float(trace.y) + 0.5f);
    FragmentRecord r;
    r.pass = trace.pass;
    r.primitiveId = t.primitiveId;
    r.inputs.resize(VaryingTraits<Out>::kFloats);
    VaryingTraits<Out>::toArray(in, r.inputs.data());
    r.output = toRgba(ps(in));
    r.depth = ip.depth;
    r.storedDepth = storedDepth;
    r.depthPassed = passed;
    r.before = before;
    r.after = after;
    trace.fragments.push_back(std::move(r));
}

}  // namespace detail

// Whether a draw's partly covered lane blocks join the pending pixels, shaded eight at
// a time (rasteriseTriangleInTile says why): a colour draw on the SIMD path, without
// pixel history, whose pixel stage has varyings.
template <int M> inline bool packsPartialBlocks(bool hasColor, const PipelineState& st) {
    return hasColor && !st.trace && st.path == ShadePath::Simd && M > 0;
}

// Which walk of its own a draw's small triangles take, tried before
// rasteriseTriangleInTile (detail::SmallWindow), and with which depth test.
struct SmallTriangleWalk {
    enum Kind { None, DepthOnly, Pending, ColourUnderDepth } kind = None;
    bool lessEqual = false;

    // M: the draw's interpolated varyings.
    template <int M> static SmallTriangleWalk of(const Targets& targets, const PipelineState& st) {
        const bool tested = targets.depth && st.depth.func != DepthFunc::Always;
        const bool lessEqual = st.depth.func == DepthFunc::LessEqual;
        if (!tested || st.trace) return {};
        if (!targets.hasColor()) return {st.depth.write ? DepthOnly : None, lessEqual};
        if (packsPartialBlocks<M>(true, st)) return {st.depth.write ? Pending : None, lessEqual};
        if (M > 0 || st.path != ShadePath::Simd) return {};
        return {!st.depth.write && st.blend.mode == BlendMode::Opaque ? ColourUnderDepth : None, lessEqual};
    }

    // The walk for triangle t in the tile; false when it is not one for the walk (then
    // nothing has been done) or the draw has none.
    template <class Out, class PS, int M>
    [[gnu::always_inline]] bool run(const SetupTriangle<M>& t, const TileJob& job, const PS& ps,
                                    detail::PendingLanes<M>& pending, DrawStats& stats) const {
        using detail::depthOnlySmallTriangleInTile, detail::pendSmallTriangleInTile,
            detail::colourSmallTriangleUnderDepthInTile;
        constexpr DepthFunc Less = DepthFunc::Less, LessEqual = DepthFunc::LessEqual;
        switch (kind) {
            case None: return false;
            case DepthOnly:
                return lessEqual ? depthOnlySmallTriangleInTile<LessEqual>(t, job, stats)
                                 : depthOnlySmallTriangleInTile<Less>(t, job, stats);
            case Pending:
                if constexpr (M > 0)
                    return lessEqual ? pendSmallTriangleInTile<Out, PS, LessEqual>(t, job, ps, pending, stats)
                                     : pendSmallTriangleInTile<Out, PS, Less>(t, job, ps, pending, stats);
                return false;
            case ColourUnderDepth:
                if constexpr (M == 0)
                    return lessEqual ? colourSmallTriangleUnderDepthInTile<Out, PS, LessEqual>(t, job, ps, stats)
                                     : colourSmallTriangleUnderDepthInTile<Out, PS, Less>(t, job, ps, stats);
                return false;
        }
        return false;
    }
};

// `Out` is the stage output record (V<float>), PS the pixel functor.
template <class Out, class PS, int M>
void rasteriseTriangleInTile(const SetupTriangle<M>& t, const TileJob& job, const PS& ps, DrawStats& stats,
                             PendingPixels<M>& pending) {
    using namespace detail;
    const int x0 = std::max(t.minX, job.rect.x0), x1 = std::min(t.maxX + 1, job.rect.x1);
    const int y0 = std::max(t.minY, job.rect.y0), y1 = std::min(t.maxY + 1, job.rect.y1);
    if (x0 >= x1 || y0 >= y1) return;

    const ColorView& color = job.color;
    const DepthView& depth = job.depth;
    const PipelineState& st = *job.state;
    const bool depthTest = depth && st.depth.func != DepthFunc::Always;
    const bool depthWrite = depth && st.depth.write;
    const float minDepth = st.viewport.minDepth, maxDepth = st.viewport.maxDepth;

    D8 laneOffset[3];  // each edge's change from a lane block's first lane to each lane, for the 8x8 walk
    // The edges as the doubles the walks below evaluate them in, converted once rather
    // than in every block (exact: every value is an integer below 2^53).
    struct EdgeDoubles {
        double A[3], B[3], C[3], threshold[3];
    } edge;
    for (int k = 0; k < 3; ++k)
        edge.A[k] = t.A[k], edge.B[k] = t.B[k], edge.C[k] = double(t.C[k]), edge.threshold[k] = t.threshold[k];
    const F8 rcp = splatF(t.rcpArea);

    // The lanes of the 4x2 block at (x, y) inside the tile's rectangle (the tile cut
    // by the scissor). The triangle's own pixel box needs no mask: no sample outside
    // it is inside all three edges.
    const ScreenRect& tile = job.rect;
    auto rectMask = [&](int x, int y) __attribute__((always_inline)) {
        if (x >= tile.x0 && x + kLaneBlockW <= tile.x1 && y >= tile.y0 && y + kLaneBlockH <= tile.y1)
            return I8{} - 1;
        const I8 lx = x + kLaneDxI, ly = y + kLaneDyI;
        return (lx >= tile.x0) & (lx < tile.x1) & (ly >= tile.y0) & (ly < tile.y1);
    };

    // Small triangles cover a few pixels of each lane block they touch (1.9 of 8 on
    // average in the bunny scene), so shading each block on its own would run the pixel
    // stage mostly on idle lanes. Partly covered blocks instead hand their surviving
    // pixels to `pending` until eight fill one call, across the triangles of the tile.
    // Exact: no pixel stage of ours reads across lanes (no derivatives), the depth test
    // has already seen every earlier pixel, and pending pixels are written in the order
    // they were added, each before any pixel a later triangle writes directly. Pixel
    // history keeps the block-at-a-time order, because it reads the colour right after
    // each block's write. A pixel stage without varyings (M = 0: the sphere's tint in
    // B5's shadow maps) costs less than the packing, whose pixels are each written on
    // their own: unpacked, those passes at 1 thread 11.5 -> 10.8 and 10.9 -> 10.3 ms.
    const bool packPartialBlocks = packsPartialBlocks<M>(bool(color), st);
    pending.beginTriangle();

    // Every lane-block path below takes its depth from `plane`, as the walks of their
    // own do, so that the depth each one tests is the same expression as
    // interpolateScalar's.
    const DepthPlane plane(t, minDepth, maxDepth);
    // The depth test of the lanes in `mask` at the 4x2 block at (x, y), then the write of
    // those that pass; returns them. All eight pixels are loaded and stored whenever they
    // exist: a lane block never straddles two tiles (both are aligned to the target's
    // origin), so pixels outside the triangle's box or the scissor are still this task's,
    // and storing back what was loaded leaves them as they were. Eight scalar loads into
    // a vector would stall on store forwarding, and small triangles rarely fill a block.
    // `knownWhole`, a constant at each call, says the caller has checked that they exist.
    auto testAndWriteDepth = [&](int x, int y, I8 mask, const F8& z, bool knownWhole)
                                 __attribute__((always_inline)) {
        float* row0 = depth.at(x, y);
        float* row1 = knownWhole || y + 1 < depth.height ? depth.at(x, y + 1) : row0;
        const bool wholeBlock = knownWhole || (x + kLaneBlockW <= depth.width && y + kLaneBlockH <= depth.height);
        const F8 stored = loadBlock(row0, row1, wholeBlock, mask);
        if (depthTest)
            mask &= st.depth.func == DepthFunc::Less ? passesDepthTest<DepthFunc::Less>(z, stored)
                                                     : passesDepthTest<DepthFunc::LessEqual>(z, stored);
        if (depthWrite) storeBlock(row0, row1, wholeBlock, mask, mask ? z : stored);
        return mask;
    };

    // The 4x2 lane block at (x, y) given the lanes it covers and float(E) of its three
    // edges (the one rounding of the exact integer that the scalar path makes too):
    // interpolation, the depth test, the pixel stage and the output merger.
    auto shadeCoveredLanes = [&](int x, int y, I8 mask, const F8& f0, const F8& f1, const F8& f2)
                                 __attribute__((always_inline)) {
        const F8 l0 = f1 * rcp, l1 = f2 * rcp, l2 = f0 * rcp;
        const F8 z = plane.at(l1, l2);

        stats.pixelsCovered += unsigned(__builtin_popcount(laneBits(mask)));
        // Pixel history: remember the traced pixel's lane and what it held before.
        int traceLane = -1;
        float traceStored = 1.0f;
        Rgba traceBefore{};
        if (st.trace) {
            const int dx = st.trace->x - x, dy = st.trace->y - y;
            if (dx >= 0 && dx < kLaneBlockW && dy >= 0 && dy < kLaneBlockH && mask[dx + kLaneBlockW * dy]) {
                traceLane = dx + kLaneBlockW * dy;
                if (depth) traceStored = *depth.at(st.trace->x, st.trace->y);
                if (color) traceBefore = color.stored(st.trace->x, st.trace->y);
            }
        }
        if (depthTest || depthWrite) {
            mask = testAndWriteDepth(x, y, mask, z, false);
            if (traceLane >= 0 && !mask[traceLane])
                recordFragment<Out, M>(*st.trace, t, ps, f0[traceLane], f1[traceLane], f2[traceLane], minDepth,
                                       maxDepth, traceStored, false, traceBefore, traceBefore);
            if (!anyLane(mask)) return;
        }
        if (!color) {
            if (traceLane >= 0 && mask[traceLane])
                recordFragment<Out, M>(*st.trace, t, ps, f0[traceLane], f1[traceLane], f2[traceLane], minDepth,
                                       maxDepth, traceStored, true, traceBefore, traceBefore);
            return;
        }
        const unsigned bits = laneBits(mask);
        stats.pixelsShaded += unsigned(__builtin_popcount(bits));

        if (st.path == ShadePath::Simd) {
            if (packPartialBlocks && bits != kAllLanes) {
                pending.add(t, bits, x, y, z, l0, l1, l2);
                if (pending.count >= kLanes) {
                    shadePendingLanes<Out>(pending, kLanes, job, ps);
                    pending.dropFirstCall();
                }
            } else {
                if (pending.holdsEarlierTriangles()) flushPendingLanes<Out>(pending, job, ps);
                shadeLaneBlockOfTriangle<Out>(job, ps, t, x, y, z, l0, l1, l2, bits);
            }
        } else {
            for (int i = 0; i < kLanes; ++i) {
                if (!((bits >> i) & 1u)) continue;
                const int lx = x + laneDx(i), ly = y + laneDy(i);
                const auto ip = interpolateScalar<M>(t, f0[i], f1[i], f2[i], minDepth, maxDepth);
                const Out in = pixelInputScalar<Out, M>(t, ip, float(lx) + 0.5f, float(ly) + 0.5f);
                color.write(st.blend, toRgba(ps(in)), lx, ly);
            }
        }
        if (traceLane >= 0 && mask[traceLane])
            recordFragment<Out, M>(*st.trace, t, ps, f0[traceLane], f1[traceLane], f2[traceLane], minDepth, maxDepth,
                                   traceStored, true, traceBefore, color.stored(st.trace->x, st.trace->y));
    };

    // One lane block of a larger triangle, its edges in doubles; `inside` when its 8x8
    // block is known to be inside all three edges.
    auto shadeLaneBlock = [&](int x, int y, bool inside) __attribute__((always_inline)) {
        I8 mask = rectMask(x, y);
        const double spx = double(pixelCentreFixed(x)), spy = double(pixelCentreFixed(y));
        // Three named values rather than an array the compiler may keep in memory: a
        // 64-byte store and reload per edge cost more than the edge arithmetic.
        auto edgeAt = [&](int k) __attribute__((always_inline)) {
            return ((edge.C[k] + edge.A[k] * spx) + edge.B[k] * spy) + laneOffset[k];
        };
        const D8 e[3] = {edgeAt(0), edgeAt(1), edgeAt(2)};
        if (!inside) {
            const L8 in = (e[0] >= edge.threshold[0]) & (e[1] >= edge.threshold[1]) & (e[2] >= edge.threshold[2]);
            mask &= __builtin_convertvector(in, I8);
            if (!anyLane(mask)) return;
        }
        shadeCoveredLanes(x, y, mask, __builtin_convertvector(e[0], F8), __builtin_convertvector(e[1], F8),
                          __builtin_convertvector(e[2], F8));
    };

    const bool depthOnly = !color && !st.trace && (depthTest || depthWrite);

    // shadeCoveredLanes without the tests for shading and tracing, for the small
    // triangles of a shadow map: `mask` is the lanes covered, f0 and f2 the float
    // images of edges 0 and 2.
    auto depthOnlyCoveredLanes = [&](int x, int y, I8 mask, const F8& f0, const F8& f2)
                                     __attribute__((always_inline)) {
        stats.pixelsCovered += unsigned(__builtin_popcount(laneBits(mask)));
        testAndWriteDepth(x, y, mask, plane.at(f2 * rcp, f0 * rcp), false);
    };

    // shadeCoveredLanes for the small triangles of a draw whose partly covered blocks go
    // to `pending`, without a branch on coverage or on the depth test: every block of the
    // window joins `pending`, the lanes that pass (none, often) appended. Its triangle
    // holds a slot already. Whole blocks join too, rather than being written directly
    // after a flush of the earlier triangles' pixels: the pixels and their order are the
    // same.
    unsigned lanesPending = 0;
    auto pendCoveredLanes = [&](int x, int y, I8 mask, const F8& f0, const F8& f1, const F8& f2)
                                __attribute__((always_inline)) {
        stats.pixelsCovered += unsigned(__builtin_popcount(laneBits(mask)));
        const F8 l0 = f1 * rcp, l1 = f2 * rcp, l2 = f0 * rcp;
        const F8 z = plane.at(l1, l2);
        if (depthTest || depthWrite) mask = testAndWriteDepth(x, y, mask, z, true);
        const unsigned bits = laneBits(mask);
        stats.pixelsShaded += unsigned(__builtin_popcount(bits));
        lanesPending |= bits;
        pending.append(bits, x, y, z, l0, l1, l2);
        if (pending.count >= kLanes) {
            shadePendingLanes<Out>(pending, kLanes, job, ps);
            pending.dropFirstCall();
        }
    };

    // Small triangles (most of a dense mesh) go straight to lane blocks, their edges in
    // int32 (exact within SmallTriangleEdges' bound); every other triangle, and a small
    // window of one whose edges are too long for int32, is walked in 8x8 blocks that
    // are rejected or accepted whole. One general walk of each kind keeps the code the
    // compiler inlines per pixel stage to two copies; the common cases of both (a
    // window inside the tile, which the tile loop hands to SmallTriangleWalk first, and
    // a whole depth-only block, depth tested and written) take walks of their own
    // instead. A window of up to 32 pixels a side counts
    // as small (SmallTriangleEdges' bound holds for any window in the triangle's box):
    // the sphere's triangles in B5's 2048^2 shadow maps, 20 to 30 pixels across, left
    // the doubles of the 8x8 walk (B5 at 1 thread 56.2 -> 54.5 ms, 2 threads 29.7 ->
    // 29.1; B1 and B2 the same).
    if (SmallTriangleEdges se; x1 - x0 <= kSmallWindow && y1 - y0 <= kSmallWindow &&
                               se.fit(t, x0 & ~(kLaneBlockW - 1), y0 & ~(kLaneBlockH - 1))) {
        // Whether a lane block of a small triangle is covered is a coin toss the branch
        // predictor loses, and a misprediction costs more than a depth-only block's
        // arithmetic. So a depth-only draw takes every block of the window through
        // depthOnlyCoveredLanes: an uncovered one stores back the depth it loaded.
        // Only when every lane block of the window exists in the target, so that depth
        // is loaded and stored as whole blocks. (Shadow passes of B4, 1 thread: 19.1 ->
        // 17.2 and 21.1 -> 18.8 ms.) A colour draw that packs its partial blocks does
        // the same through pendCoveredLanes, which also has no branch on the depth test
        // (removing only the coverage branch gained nothing: that one followed).
        const int targetW = depth ? depth.width : color.width, targetH = depth ? depth.height : color.height;
        const bool everyBlockExists = ((x1 - 1) | (kLaneBlockW - 1)) < targetW &&
                                      ((y1 - 1) | (kLaneBlockH - 1)) < targetH;
        const bool blockEvenIfUncovered = (depthOnly || packPartialBlocks) && everyBlockExists;
        // A window whose lane blocks all lie inside the tile's rectangle, in a draw with a
        // walk of its own (SmallTriangleWalk), has gone to that walk before this function.
        // The loop below is for the rest: windows at the tile's or the target's edges,
        // and draws without such a walk (the scalar path, no depth test, pixel history,
        // a colour draw without varyings that writes depth).
        if (blockEvenIfUncovered && !depthOnly) pending.takeSlot(t);
        I8 rowStart[3] = {se.origin[0], se.origin[1], se.origin[2]};
        for (int y = y0 & ~(kLaneBlockH - 1); y < y1; y += kLaneBlockH) {
            I8 e0 = rowStart[0], e1 = rowStart[1], e2 = rowStart[2];
            for (int x = x0 & ~(kLaneBlockW - 1); x < x1; x += kLaneBlockW) {
                const I8 mask =
                    rectMask(x, y) & (e0 >= se.threshold[0]) & (e1 >= se.threshold[1]) & (e2 >= se.threshold[2]);
                const F8 f0 = __builtin_convertvector(e0, F8), f2 = __builtin_convertvector(e2, F8);
                if (blockEvenIfUncovered) {
                    if (depthOnly) depthOnlyCoveredLanes(x, y, mask, f0, f2);
                    else pendCoveredLanes(x, y, mask, f0, __builtin_convertvector(e1, F8), f2);
                } else if (anyLane(mask)) {
                    if (depthOnly) depthOnlyCoveredLanes(x, y, mask, f0, f2);
                    else shadeCoveredLanes(x, y, mask, f0, __builtin_convertvector(e1, F8), f2);
                }
                e0 += se.stepX[0], e1 += se.stepX[1], e2 += se.stepX[2];
            }
            for (int k = 0; k < 3; ++k) rowStart[k] += se.stepY[k];
        }
        if (blockEvenIfUncovered && !depthOnly) pending.giveBackSlotUnless(lanesPending != 0);
        return;
    }
    // Not before the small path returns: nine 512-bit operations per triangle that path
    // does not read (2.4% of the shadow maps' depth-only rasteriser).
    for (int k = 0; k < 3; ++k) laneOffset[k] = edge.A[k] * kLaneDxFixed + edge.B[k] * kLaneDyFixed;  // exact
    // Extremes of an edge over a block's 8x8 sample grid relative to its first sample.
    constexpr double kSpan = double((kBlockSize - 1) * kSubpixelOne);
    double blockMin[3], blockMax[3];
    for (int k = 0; k < 3; ++k) {
        blockMin[k] = std::min(0.0, edge.A[k]) * kSpan + std::min(0.0, edge.B[k]) * kSpan;
        blockMax[k] = std::max(0.0, edge.A[k]) * kSpan + std::max(0.0, edge.B[k]) * kSpan;
    }
    const int bx0 = x0 & ~(kBlockSize - 1), by0 = y0 & ~(kBlockSize - 1);
    for (int by = by0; by < y1; by += kBlockSize) {
        for (int bx = bx0; bx < x1; bx += kBlockSize) {
            const double px = double(pixelCentreFixed(bx)), py = double(pixelCentreFixed(by));
            bool reject = false, inside = true;
            for (int k = 0; k < 3; ++k) {
                const double e = (edge.C[k] + edge.A[k] * px) + edge.B[k] * py - edge.threshold[k];
                if (e + blockMax[k] < 0.0) reject = true;
                if (e + blockMin[k] < 0.0) inside = false;
            }
            if (reject) continue;
            if (depthOnly && depthTest && depthWrite && inside && bx >= x0 && bx + kBlockSize <= x1 && by >= y0 &&
                by + kBlockSize <= y1) {
                if (st.depth.func == DepthFunc::LessEqual)
                    depthOnlyInsideBlock<DepthFunc::LessEqual>(t, bx, by, depth, minDepth, maxDepth);
                else
                    depthOnlyInsideBlock<DepthFunc::Less>(t, bx, by, depth, minDepth, maxDepth);
                stats.pixelsCovered += unsigned(kBlockSize * kBlockSize);
                continue;
            }
            for (int sy = 0; sy < kBlockSize; sy += kLaneBlockH) {
                const int y = by + sy;
                if (y + kLaneBlockH <= y0 || y >= y1) continue;
                for (int sx = 0; sx < kBlockSize; sx += kLaneBlockW) {
                    const int x = bx + sx;
                    if (x + kLaneBlockW <= x0 || x >= x1) continue;
                    shadeLaneBlock(x, y, inside);
                }
            }
        }
    }
}

}  // namespace ts
