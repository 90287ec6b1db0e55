// Line (and point) rasterisation: D3D11's aliased-line rule, tiled and parallel.
// Sits beside the triangle path, after the vertex or geometry stage: clip-space
// line lists -> clip (near, far, guard band) -> snap to 16.8 -> bin -> tiles -> the
// output merger. Contract: a pixel is lit exactly when the snapped segment exits its
// diamond (rules below); the image is bit-identical for any thread count.
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <span>
#include <vector>

#include <tbb/blocked_range.h>

#include "raster/parallel.hpp"

#include "raster/bin.hpp"
#include "raster/check.hpp"
#include "raster/clears.hpp"
#include "raster/clip.hpp"
#include "raster/fixed_point.hpp"
#include "raster/output_merger.hpp"
#include "raster/scratch.hpp"
#include "raster/setup.hpp"
#include "raster/state.hpp"
#include "raster/target.hpp"
#include "raster/varyings.hpp"

namespace ts {

// ---- The rule ------------------------------------------------------------------------
// D3D11.3 functional spec 3.4, rasterization rules: aliased lines (the same text is
// in the SDK's "Rasterization Rules" page). Every pixel centre c has a diamond
// |x - cx| + |y - cy| < 1/2. A line is x-major when -1 <= slope <= 1 (|dy| <= |dx|),
// else y-major. The diamond's boundary is split between neighbours:
//   x-major: includes the lower-left and lower-right edges and the bottom corner;
//            excludes the upper edges, the top, left and right corners.
//   y-major: the same, and also includes the right corner.
// (Lower = larger y: screen y points down.) A line covers a pixel when, travelling
// from its start to its end, it exits that pixel's diamond. Hence the endpoint rules:
//   - the start inside a diamond: that pixel is drawn (the line leaves it);
//   - the end inside a diamond: that pixel is not drawn (the line never leaves);
//   - start and end in one diamond: nothing is drawn;
//   - a line that only touches an included boundary point (passing through a bottom
//     corner, along a lower edge) enters and leaves, so it covers the pixel; one that
//     touches only excluded boundary never enters. These are the tie-breaks: a
//     horizontal line on a pixel row boundary lights the row above it, a vertical
//     line on a column boundary lights the column to its left, once each.
// Lines are half-open: the pixel whose diamond holds a vertex shared by two lines of a
// strip is lit by the second line only.
//
// Writing "exits" exactly: the segment S meets the diamond region D (a convex set)
// in a parameter interval; the line exits D iff that interval is non-empty and the
// end point P1 is not in D. Both halves are integer tests on the snapped endpoints.
//
// Points (D3D11 point rule): a 1x1 square centred on the snapped point, rasterised as
// two triangles with the top-left rule, i.e. exactly the pixel whose centre lies in
// [x - 1/2, x + 1/2) x [y - 1/2, y + 1/2).
//
// ---- Interpolation (the reference computes the same, in this order, in float) --------
// For a lit pixel (px, py): the major coordinate m (x for x-major, y for y-major) of
// its centre gives the position along the line,
//   t = clamp(float(m_c - m0) / float(m1 - m0), 0, 1)      (fixed-point integers, exact)
//   depth = z0 + dz * t, clamped to the viewport's depth range (linear in screen space)
//   p0 = (1 - t) * invW0,  p1 = t * invW1,  w = 1 / (p0 + p1),  q = p1 * w
//   a = a0 + da * q                                        (perspective-correct)
// and svPosition = (px + 0.5, py + 0.5, depth, w), as for triangles.
//
// ---- Numbers -------------------------------------------------------------------------
// Snapped coordinates stay inside the guard band (|X| <= 2^22 subpixels after
// clipping), so |dx|, |dy| <= 2^23 and every product below is under 2^47: exact in
// int64. The diamond's half-diagonal is kSubpixelHalf = 128 subpixels.

inline constexpr int kChunkLines = 1024;

struct LineStats {
    DrawStats draw;                 // the shared counters (clipping, tiles, pixels)
    uint64_t linesIn = 0;           // or points, for drawPoints
    uint64_t linesRasterised = 0;   // reached binning
    uint64_t culledZeroLength = 0;  // both ends snapped to one point: it can exit nothing

    LineStats& operator+=(const LineStats& o) {
        draw += o.draw;
        linesIn += o.linesIn;
        linesRasterised += o.linesRasterised;
        culledZeroLength += o.culledZeroLength;
        return *this;
    }
};

// A snapped line in 16.8 fixed point; y down.
struct FixedLine {
    int64_t x0, y0, x1, y1;
    bool xMajor;
};

inline FixedLine makeFixedLine(int64_t x0, int64_t y0, int64_t x1, int64_t y1) {
    return {x0, y0, x1, y1, std::llabs(y1 - y0) <= std::llabs(x1 - x0)};
}

namespace line_detail {

inline constexpr int64_t kHalf = kSubpixelHalf;

inline int64_t floorDiv(int64_t a, int64_t b) {  // b > 0
    const int64_t q = a / b;
    return (a % b != 0 && a < 0) ? q - 1 : q;
}
inline int64_t ceilDiv(int64_t a, int64_t b) { return -floorDiv(-a, b); }  // b > 0

}  // namespace line_detail

// Is the point (x, y) in the diamond region D of the centre (cx, cy) for this line's
// major axis? D = open diamond + lower edges (bottom corner included, left and
// right corners not) + for y-major lines the right corner.
inline bool inDiamond(const FixedLine& l, int64_t x, int64_t y, int64_t cx, int64_t cy) {
    const int64_t u = x - cx, v = y - cy, h = line_detail::kHalf;
    const int64_t d = std::llabs(u) + std::llabs(v);
    if (d < h) return true;
    if (d == h && v > 0) return true;
    return !l.xMajor && u == h && v == 0;
}

// Does the segment exit the diamond of the centre (cx, cy)? See "the rule" above.
// For an x-major line, |dx| * (|u| + |v|) along the line at abscissa x is
//   g(x) = |dx| |x - cx| + |n(x)|,  n(x) = (y0 - cy) dx + (x - x0) dy = v(x) * dx,
// a convex function whose slope away from cx is at least |dx| - |dy| >= 0, so over
// the segment its minimum is at xc = clamp(cx, xmin, xmax). The segment meets the
// open diamond iff g(xc) < h|dx|; if g(xc) == h|dx| it only touches the boundary,
// and the touch point nearest cx (xc) lies on an included part iff v > 0 there
// (a lower edge or the bottom corner; left/right corners have v == 0). A y-major
// line is the same with the axes swapped, except that |dx| < |dy| strictly makes
// the touch point unique and the right corner (v == 0, u > 0) is included too.
inline bool exitsDiamond(const FixedLine& l, int64_t cx, int64_t cy) {
    const int64_t h = line_detail::kHalf;
    if (inDiamond(l, l.x1, l.y1, cx, cy)) return false;  // the end is inside: never leaves
    const int64_t dx = l.x1 - l.x0, dy = l.y1 - l.y0;
    if (l.xMajor) {
        const int64_t adx = std::llabs(dx);
        const int64_t xc = std::clamp(cx, std::min(l.x0, l.x1), std::max(l.x0, l.x1));
        const int64_t n = (l.y0 - cy) * dx + (xc - l.x0) * dy;
        const int64_t g = adx * std::llabs(xc - cx) + std::llabs(n);
        if (g != h * adx) return g < h * adx;
        return dx > 0 ? n > 0 : n < 0;  // v > 0 at the touch point
    }
    const int64_t ady = std::llabs(dy);
    const int64_t yc = std::clamp(cy, std::min(l.y0, l.y1), std::max(l.y0, l.y1));
    const int64_t n = (l.x0 - cx) * dy + (yc - l.y0) * dx;  // u(yc) * dy
    const int64_t g = ady * std::llabs(yc - cy) + std::llabs(n);
    if (g != h * ady) return g < h * ady;
    if (yc != cy) return yc > cy;   // on a lower edge (incl. bottom corner) or an upper one
    return dy > 0 ? n > 0 : n < 0;  // the right corner (u > 0) only
}

// The only pixel row (x-major) or column (y-major) the infinite line can light at
// the given major-axis pixel: the line crosses the centre's major coordinate at a
// minor coordinate s*, and lights the pixel with c - 1/2 < s* <= c + 1/2 (|slope| <= 1
// puts every point of the line within |s* - c| of c in the diamond metric, and the
// bottom/right corner is the included end). Returns floor-exact ceil(s*/256) - 1.
inline int64_t minorPixelAt(const FixedLine& l, int64_t majorPixel) {
    const int64_t dMaj = l.xMajor ? l.x1 - l.x0 : l.y1 - l.y0;
    const int64_t dMin = l.xMajor ? l.y1 - l.y0 : l.x1 - l.x0;
    const int64_t maj0 = l.xMajor ? l.x0 : l.y0, min0 = l.xMajor ? l.y0 : l.x0;
    const int64_t sign = dMaj > 0 ? 1 : -1;
    const int64_t c = pixelCentreFixed(int(majorPixel));
    // s* = min0 + (c - maj0) * dMin / dMaj = num / |dMaj|
    const int64_t num = min0 * (dMaj * sign) + (c - maj0) * (dMin * sign);
    return line_detail::ceilDiv(num, int64_t(kSubpixelOne) * (dMaj * sign)) - 1;
}

// The D3D11 point rule: the pixel whose centre is in [X - 128, X + 128).
inline int64_t pointPixel(int64_t fixedCoord) { return line_detail::ceilDiv(fixedCoord, kSubpixelOne) - 1; }

// Clip a line of K-float vertices against the planes named in `planesToClip`
// (D3D11.3 spec 15.5: near and far always, x/y at a guard band). A moved end is
// interpolated from the inside end towards the outside one, like the polygon
// clipper. Returns false when the line is wholly outside one plane.
template <size_t K>
bool clipLine(std::array<float, K>& a, std::array<float, K>& b, const ClipPlanes& planes, uint32_t planesToClip) {
    for (int p = 0; p < 7; ++p) {
        if (!(planesToClip & (1u << p))) continue;
        const float da = planes.distance(p, a.data()), db = planes.distance(p, b.data());
        const bool aIn = da >= 0.0f, bIn = db >= 0.0f;
        if (!aIn && !bIn) return false;
        if (aIn && bIn) continue;
        const std::array<float, K>& in = aIn ? a : b;
        std::array<float, K>& out = aIn ? b : a;
        const float dIn = aIn ? da : db, dOut = aIn ? db : da;
        const float t = dIn / (dIn - dOut);
        for (size_t k = 0; k < K; ++k) out[k] = in[k] + (out[k] - in[k]) * t;
    }
    return true;
}

// A line after setup: snapped ends, its pixel bounds and interpolation constants.
template <int M> struct SetupLine {
    FixedLine fx;
    bool isPoint;
    int minX, minY, maxX, maxY;  // inclusive pixel bounds of possible hits, within the scissor
    uint32_t primitiveId;
    float z0, dz, invW0, invW1;
    float a0[M > 0 ? M : 1], da[M > 0 ? M : 1];
};

namespace line_detail {

struct SnappedEnd {
    int64_t x, y;
    float z, invW;
};

inline SnappedEnd snapEnd(const float* clip, const ViewportTransform& vt) {
    SnappedEnd s;
    s.invW = 1.0f / clip[3];
    const float ndcX = clip[0] * s.invW, ndcY = clip[1] * s.invW, ndcZ = clip[2] * s.invW;
    s.x = snapToFixed(ndcX * vt.halfW + vt.centreX);
    s.y = snapToFixed(-ndcY * vt.halfH + vt.centreY);
    s.z = ndcZ * vt.depthScale + vt.depthOffset;
    return s;
}

// Setup of a clipped line (two K-float vertices). False when it can light nothing.
template <int M>
bool setupLine(const float* a, const float* b, const ViewportTransform& vt, const ScreenRect& scissor,
               uint32_t primitiveId, SetupLine<M>& out, LineStats& st) {
    const SnappedEnd s0 = snapEnd(a, vt), s1 = snapEnd(b, vt);
    if (s0.x == s1.x && s0.y == s1.y) {
        ++st.culledZeroLength;
        return false;
    }
    out.fx = makeFixedLine(s0.x, s0.y, s1.x, s1.y);
    out.isPoint = false;
    // A lit pixel's closed diamond holds a point of the segment, so its centre is
    // within 1/2 pixel of the segment's box: pixels floor((min - 128) / 256) ..
    // floor((max + 128) / 256) (the rule then decides).
    const int64_t xmin = std::min(s0.x, s1.x), xmax = std::max(s0.x, s1.x);
    const int64_t ymin = std::min(s0.y, s1.y), ymax = std::max(s0.y, s1.y);
    out.minX = int(std::max<int64_t>(scissor.x0, floorDiv(xmin - kHalf, kSubpixelOne)));
    out.maxX = int(std::min<int64_t>(scissor.x1 - 1, floorDiv(xmax + kHalf, kSubpixelOne)));
    out.minY = int(std::max<int64_t>(scissor.y0, floorDiv(ymin - kHalf, kSubpixelOne)));
    out.maxY = int(std::min<int64_t>(scissor.y1 - 1, floorDiv(ymax + kHalf, kSubpixelOne)));
    if (out.minX > out.maxX || out.minY > out.maxY) return false;
    out.primitiveId = primitiveId;
    out.z0 = s0.z;
    out.dz = s1.z - s0.z;
    out.invW0 = s0.invW;
    out.invW1 = s1.invW;
    for (int m = 0; m < M; ++m) {
        out.a0[m] = a[4 + m];
        out.da[m] = b[4 + m] - a[4 + m];
    }
    return true;
}

template <int M>
bool setupPoint(const float* a, const ViewportTransform& vt, const ScreenRect& scissor, uint32_t primitiveId,
                SetupLine<M>& out) {
    const SnappedEnd s = snapEnd(a, vt);
    out.fx = {s.x, s.y, s.x, s.y, true};
    out.isPoint = true;
    const int64_t px = pointPixel(s.x), py = pointPixel(s.y);
    if (px < scissor.x0 || px >= scissor.x1 || py < scissor.y0 || py >= scissor.y1) return false;
    out.minX = out.maxX = int(px);
    out.minY = out.maxY = int(py);
    out.primitiveId = primitiveId;
    out.z0 = s.z;
    out.dz = 0.0f;
    out.invW0 = out.invW1 = s.invW;
    for (int m = 0; m < M; ++m) {
        out.a0[m] = a[4 + m];
        out.da[m] = 0.0f;
    }
    return true;
}

// Conservative: can the line light a pixel of the tile? A lit pixel's diamond lies in
// its closed pixel square, so the segment meets the tile's closed rectangle; if the
// infinite line has all four corners strictly on one side, it cannot.
template <int M> bool lineMayTouch(const SetupLine<M>& l, const ScreenRect& r) {
    if (l.maxX < r.x0 || l.minX >= r.x1 || l.maxY < r.y0 || l.minY >= r.y1) return false;
    if (l.isPoint) return true;
    const int64_t dx = l.fx.x1 - l.fx.x0, dy = l.fx.y1 - l.fx.y0;
    const int64_t xs[2] = {int64_t(r.x0) * kSubpixelOne, int64_t(r.x1) * kSubpixelOne};
    const int64_t ys[2] = {int64_t(r.y0) * kSubpixelOne, int64_t(r.y1) * kSubpixelOne};
    int positive = 0, negative = 0;
    for (int64_t x : xs)
        for (int64_t y : ys) {
            const int64_t e = dy * (x - l.fx.x0) - dx * (y - l.fx.y0);
            positive += e > 0;
            negative += e < 0;
        }
    return positive != 4 && negative != 4;
}

template <int M> struct LineChunk {
    std::vector<SetupLine<M>> lines;
    std::vector<uint32_t> tileStart;  // tileStart[t]..tileStart[t+1] index into tileLines
    std::vector<uint32_t> tileLines;

    void bin(const TileGrid& grid) {
        tileStart.assign(size_t(grid.count()) + 1, 0);
        auto forEachTile = [&](const SetupLine<M>& l, auto&& fn) {
            for (int ty = grid.tileOf(l.minY); ty <= grid.tileOf(l.maxY); ++ty)
                for (int tx = grid.tileOf(l.minX); tx <= grid.tileOf(l.maxX); ++tx) {
                    const int tile = ty * grid.tilesX + tx;
                    if (lineMayTouch(l, grid.rect(tile))) fn(tile);
                }
        };
        for (const auto& l : lines) forEachTile(l, [&](int tile) { ++tileStart[size_t(tile) + 1]; });
        for (size_t i = 1; i < tileStart.size(); ++i) tileStart[i] += tileStart[i - 1];
        tileLines.resize(tileStart.back());
        std::vector<uint32_t> cursor(tileStart.begin(), tileStart.end() - 1);
        for (uint32_t i = 0; i < lines.size(); ++i)
            forEachTile(lines[i], [&](int tile) { tileLines[cursor[size_t(tile)]++] = i; });
    }
};

// Depth test, shading and the write of one lit pixel (the formula at the top).
template <class Out, class PS, int M>
void shadeLinePixel(const SetupLine<M>& l, int px, int py, const Targets& targets, const PipelineState& st,
                    const PS& ps, DrawStats& stats) {
    using Traits = VaryingTraits<Out>;
    float t = 0.0f;
    if (!l.isPoint) {
        const int64_t c = pixelCentreFixed(l.fx.xMajor ? px : py);
        const int64_t m0 = l.fx.xMajor ? l.fx.x0 : l.fx.y0, m1 = l.fx.xMajor ? l.fx.x1 : l.fx.y1;
        t = float(c - m0) / float(m1 - m0);
        t = std::min(std::max(t, 0.0f), 1.0f);
    }
    float depth = l.z0 + l.dz * t;
    depth = std::min(std::max(depth, st.viewport.minDepth), st.viewport.maxDepth);
    ++stats.pixelsCovered;
    if (DepthTarget* dt = targets.depth) {
        float& stored = dt->at(px, py);
        if (st.depth.func != DepthFunc::Always && !depthPasses(st.depth.func, depth, stored)) return;
        if (st.depth.write) stored = depth;
    }
    if (!targets.color) return;
    ++stats.pixelsShaded;
    const float p0 = (1.0f - t) * l.invW0, p1 = t * l.invW1;
    const float w = 1.0f / (p0 + p1);
    const float q = p1 * w;
    float values[Traits::kFloats];
    values[0] = float(px) + 0.5f;
    values[1] = float(py) + 0.5f;
    values[2] = depth;
    values[3] = w;
    for (int m = 0; m < M; ++m) values[4 + m] = l.a0[m] + l.da[m] * q;
    const Vec4<float> c = ps(Traits::template fromArray<float>(values));
    writePixel(st.blend, Rgba{c.x, c.y, c.z, c.w}, targets.color->at(px, py));
}

// One line inside one tile: walk the major axis, one candidate pixel per step,
// the exact rule decides. Pixels of one line are distinct, so their order is free.
template <class Out, class PS, int M>
void rasteriseLineInTile(const SetupLine<M>& l, const ScreenRect& r, const Targets& targets, const PipelineState& st,
                         const PS& ps, DrawStats& stats) {
    const int x0 = std::max(l.minX, r.x0), x1 = std::min(l.maxX, r.x1 - 1);
    const int y0 = std::max(l.minY, r.y0), y1 = std::min(l.maxY, r.y1 - 1);
    if (x0 > x1 || y0 > y1) return;
    if (l.isPoint) {
        shadeLinePixel<Out>(l, x0, y0, targets, st, ps, stats);
        return;
    }
    const int m0 = l.fx.xMajor ? x0 : y0, m1 = l.fx.xMajor ? x1 : y1;
    const int n0 = l.fx.xMajor ? y0 : x0, n1 = l.fx.xMajor ? y1 : x1;
    for (int m = m0; m <= m1; ++m) {
        const int64_t n = minorPixelAt(l.fx, m);
        if (n < n0 || n > n1) continue;
        const int px = l.fx.xMajor ? m : int(n), py = l.fx.xMajor ? int(n) : m;
        if (!exitsDiamond(l.fx, pixelCentreFixed(px), pixelCentreFixed(py))) continue;
        shadeLinePixel<Out>(l, px, py, targets, st, ps, stats);
    }
}

}  // namespace line_detail

// Draws line lists (vertex pairs) and point lists of already-transformed vertices.
// Keeps its per-chunk bins across draws. Lines are never culled; the raster state's
// cull mode does not apply (D3D11 culls only triangles). The pixel stage runs the
// float instantiation per lit pixel whatever state.path says, so both paths agree.
class LineRasteriser {
public:
    template <class Out, class PS>
    LineStats drawLines(const Targets& targets, const PipelineState& state, std::span<const Out> vertices,
                        const PS& ps) {
        TS_CHECK(vertices.size() % 2 == 0, "line list of " << vertices.size() << " vertices is not in pairs");
        return drawPrimitives<Out, 2>(targets, state, vertices, ps);
    }

    // D3D11 point rule: one pixel per point; a point outside any clip plane is dropped.
    template <class Out, class PS>
    LineStats drawPoints(const Targets& targets, const PipelineState& state, std::span<const Out> vertices,
                         const PS& ps) {
        return drawPrimitives<Out, 1>(targets, state, vertices, ps);
    }

private:
    template <class Out, int N, class PS>
    LineStats drawPrimitives(const Targets& targetsIn, const PipelineState& stateIn, std::span<const Out> vertices,
                             const PS& ps) {
        using Traits = VaryingTraits<Out>;
        constexpr int K = Traits::kFloats;
        constexpr int M = Traits::kInterpolated;
        PipelineState state = stateIn;
        const ScreenRect scissor = resolveViewport(targetsIn, state.viewport);
        TS_CHECK(!targetsIn.colorRgba8, "lines and points draw into RGBA32F colour targets only");
        const Targets targets = withLoadClearsDone(targetsIn);  // lines clear up front
        if (targets.depth) targets.depth->resolvePlanes();  // before the tasks write through at()
        const TileGrid grid = TileGrid::over(scissor);
        const ClipPlanes planes = ClipPlanes::forViewport(state.viewport.x, state.viewport.y, state.viewport.width,
                                                          state.viewport.height);
        const ViewportTransform vt = ViewportTransform::of(state.viewport);
        const size_t count = vertices.size() / size_t(N);
        const size_t chunkCount = (count + kChunkLines - 1) / kChunkLines;
        auto& chunks = lineChunks<M>();
        if (chunks.size() < chunkCount) chunks.resize(chunkCount);
        std::vector<LineStats> chunkStats(chunkCount);
        const float* base = reinterpret_cast<const float*>(vertices.data());

        parallelFor(size_t(0), chunkCount, [&](size_t c) {
            line_detail::LineChunk<M>& chunk = chunks[c];
            LineStats& st = chunkStats[c];
            chunk.lines.clear();
            const size_t first = c * kChunkLines, last = std::min(count, first + kChunkLines);
            for (size_t i = first; i < last; ++i) {
                std::array<float, K> v[N];
                bool finite = true;
                for (int e = 0; e < N; ++e) {
                    std::copy(base + (i * N + size_t(e)) * K, base + (i * N + size_t(e) + 1) * K, v[e].begin());
                    for (int k = 0; k < 4; ++k) finite = finite && std::isfinite(v[e][size_t(k)]);
                }
                if (!finite) {
                    ++st.draw.droppedNonFinite;
                    continue;
                }
                uint32_t codes = 0, common = ~0u;
                for (int e = 0; e < N; ++e) {
                    const uint32_t oc = planes.outcode(v[e].data());
                    codes |= oc;
                    common &= oc;
                }
                if (common != 0) {
                    ++st.draw.clippedAway;
                    continue;
                }
                SetupLine<M> l;
                bool ok;
                if constexpr (N == 1) {
                    ok = line_detail::setupPoint<M>(v[0].data(), vt, scissor, uint32_t(i), l);
                } else {
                    if (codes != 0) {
                        ++st.draw.clipped;
                        if (!clipLine(v[0], v[1], planes, codes)) {
                            ++st.draw.clippedAway;
                            continue;
                        }
                        // As for triangles: an end that clipping moved in float can
                        // still snap outside the guard band (w spanning 1e-30..1e30
                        // gave x/w = Inf: fuzz_lines, corpus/lines/regression_w_span).
                        if (!snapsInsideGuardBand(v[0].data(), vt) || !snapsInsideGuardBand(v[1].data(), vt))
                            continue;
                    }
                    ok = line_detail::setupLine<M>(v[0].data(), v[1].data(), vt, scissor, uint32_t(i), l, st);
                }
                if (!ok) continue;
                chunk.lines.push_back(l);
                ++st.linesRasterised;
                // A lit pixel lies in the line's (or point's) pixel bounds.
                st.draw.written = st.draw.drawn = st.draw.written.united({l.minX, l.minY, l.maxX + 1, l.maxY + 1});
            }
            st.linesIn = last - first;
            chunk.bin(grid);
            st.draw.tileEntries = chunk.tileLines.size();
        });

        std::vector<DrawStats> tileStats(size_t(grid.count()));
        parallelFor(0, grid.count(), [&](int tile) {
            const ScreenRect rect = grid.rect(tile);
            for (size_t c = 0; c < chunkCount; ++c) {
                const line_detail::LineChunk<M>& chunk = chunks[c];
                for (uint32_t i = chunk.tileStart[size_t(tile)]; i < chunk.tileStart[size_t(tile) + 1]; ++i)
                    line_detail::rasteriseLineInTile<Out>(chunk.lines[chunk.tileLines[i]], rect, targets, state, ps,
                                                          tileStats[size_t(tile)]);
            }
        });

        LineStats total;
        for (const auto& s : chunkStats) total += s;
        for (const auto& s : tileStats) total.draw += s;
        if (hasLoadClears(targetsIn)) total.draw.written = wholeTarget(targetsIn);
        total.draw.varyingsPerPixel = uint64_t(M);
        total.draw.varyingsInterpolated = total.draw.pixelsShaded * uint64_t(M);
        return total;
    }

    // Bins per varying count, kept across draws so steady-state frames reuse memory.
    template <int M> std::vector<line_detail::LineChunk<M>>& lineChunks() {
        return scratch_.get<std::vector<line_detail::LineChunk<M>>>();
    }
    ScratchSlots scratch_;
};

}  // namespace ts
