// The reference rasteriser: deliberately simple and slow, for tests only.
// One triangle at a time, every pixel of its bounding box, the three edge functions
// evaluated directly in int64 at each pixel centre, the top-left rule spelled out,
// interpolation by the formula documented in raster/setup.hpp, one pixel shader
// call per covered pixel (the float instantiation). It shares nothing with the
// tiled path but the clipper (tested on its own against analytic intersections)
// and the varying record layout.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <span>
#include <vector>

#include "raster/clip.hpp"
#include "raster/lanes.hpp"
#include "raster/state.hpp"
#include "raster/target.hpp"
#include "raster/varyings.hpp"

namespace ts::ref {

struct RefState {
    CullMode cull = CullMode::Back;
    DepthFunc depthFunc = DepthFunc::Less;
    bool depthWrite = true;
    BlendMode blend = BlendMode::Opaque;
    uint8_t writeMask = kWriteAll;
};

// Per-pixel count of triangles that covered the pixel centre (before depth test).
struct Coverage {
    int width = 0, height = 0;
    std::vector<int> count;
    int at(int x, int y) const { return count[size_t(y) * size_t(width) + size_t(x)]; }
};

namespace detail {

inline int64_t snap(float v) { return int64_t(std::nearbyint(v * 256.0f)); }

struct ScreenVertex {
    int64_t x, y;  // 16.8 fixed point
    float z, invW;
    const float* values;
};

inline bool topLeft(const ScreenVertex& a, const ScreenVertex& b) {
    const int64_t dx = b.x - a.x, dy = b.y - a.y;
    return dy < 0 || (dy == 0 && dx > 0);
}

// Edge a->b at point p, positive on the inside of a clockwise (y-down) triangle.
inline int64_t edge(const ScreenVertex& a, const ScreenVertex& b, int64_t px, int64_t py) {
    return (b.x - a.x) * (py - a.y) - (b.y - a.y) * (px - a.x);
}

template <class Out, class PS>
void rasterise(const float* const tri[3], const RefState& st, int width, int height, const PS& ps, ColorTarget* color,
               DepthTarget* depth, Coverage* coverage) {
    using Traits = VaryingTraits<Out>;
    constexpr int K = Traits::kFloats;
    const float halfW = 0.5f * float(width), halfH = 0.5f * float(height);
    ScreenVertex s[3];
    for (int i = 0; i < 3; ++i) {
        const float invW = 1.0f / tri[i][3];
        s[i].x = snap((tri[i][0] * invW) * halfW + (0.0f + halfW));
        s[i].y = snap(-(tri[i][1] * invW) * halfH + (0.0f + halfH));
        s[i].z = (tri[i][2] * invW) * 1.0f + 0.0f;
        s[i].invW = invW;
        s[i].values = tri[i];
    }
    int64_t area = edge(s[0], s[1], s[2].x, s[2].y);
    if (area == 0) return;
    const bool front = area > 0;  // clockwise on screen = front (FrontCounterClockwise = false)
    if (st.cull == CullMode::Back && !front) return;
    if (st.cull == CullMode::Front && front) return;
    if (area < 0) {
        std::swap(s[1], s[2]);
        area = -area;
    }
    const float rcpArea = 1.0f / float(area);
    // setup.hpp's rule for three w beyond 2^64: all 1/w times 2^64, svPosition.w divided back.
    float wScale = 1.0f;
    if (s[0].invW < kLargeInvWThreshold && s[1].invW < kLargeInvWThreshold &&
        s[2].invW < kLargeInvWThreshold) {
        for (ScreenVertex& v : s) v.invW *= kLargeInvWFactor;
        wScale = kLargeInvWFactor;
    }
    // A conservative pixel box (one pixel of margin) keeps the test suite quick; the
    // edge tests below decide coverage.
    const int64_t minX = std::min({s[0].x, s[1].x, s[2].x}), maxX = std::max({s[0].x, s[1].x, s[2].x});
    const int64_t minY = std::min({s[0].y, s[1].y, s[2].y}), maxY = std::max({s[0].y, s[1].y, s[2].y});
    const int x0 = int(std::max<int64_t>(0, minX / 256 - 1)), x1 = int(std::min<int64_t>(width - 1, maxX / 256 + 1));
    const int y0 = int(std::max<int64_t>(0, minY / 256 - 1)), y1 = int(std::min<int64_t>(height - 1, maxY / 256 + 1));
    for (int py = y0; py <= y1; ++py) {
        for (int px = x0; px <= x1; ++px) {
            const int64_t cx = int64_t(px) * 256 + 128, cy = int64_t(py) * 256 + 128;
            const int64_t e01 = edge(s[0], s[1], cx, cy), e12 = edge(s[1], s[2], cx, cy),
                          e20 = edge(s[2], s[0], cx, cy);
            const bool in01 = e01 > 0 || (e01 == 0 && topLeft(s[0], s[1]));
            const bool in12 = e12 > 0 || (e12 == 0 && topLeft(s[1], s[2]));
            const bool in20 = e20 > 0 || (e20 == 0 && topLeft(s[2], s[0]));
            if (!(in01 && in12 && in20)) continue;
            if (coverage) ++coverage->count[size_t(py) * size_t(width) + size_t(px)];

            const float l0 = float(e12) * rcpArea, l1 = float(e20) * rcpArea, l2 = float(e01) * rcpArea;
            float z = (s[0].z + (s[1].z - s[0].z) * l1) + (s[2].z - s[0].z) * l2;
            z = std::min(std::max(z, 0.0f), 1.0f);
            if (depth) {
                float& stored = depth->at(px, py);
                const bool pass = st.depthFunc == DepthFunc::Always || (st.depthFunc == DepthFunc::Less && z < stored) ||
                                  (st.depthFunc == DepthFunc::LessEqual && z <= stored);
                if (!pass) continue;
                if (st.depthWrite) stored = z;
            }
            if (!color) continue;
            const float p0 = l0 * s[0].invW, p1 = l1 * s[1].invW, p2 = l2 * s[2].invW;
            const float w = 1.0f / ((p0 + p1) + p2);
            const float q1 = p1 * w, q2 = p2 * w;
            float values[K];
            values[0] = float(px) + 0.5f;
            values[1] = float(py) + 0.5f;
            values[2] = z;
            values[3] = w * wScale;
            for (int m = 4; m < K; ++m) {
                const float a = s[0].values[m];
                values[m] = (a + (s[1].values[m] - a) * q1) + (s[2].values[m] - a) * q2;
            }
            const Vec4<float> c = ps(Traits::template fromArray<float>(values));
            Rgba& dst = color->at(px, py);
            Rgba src{c.x, c.y, c.z, c.w};
            if (st.blend == BlendMode::Alpha) {
                const float inv = 1.0f - src.a;
                src = {src.r * src.a + dst.r * inv, src.g * src.a + dst.g * inv, src.b * src.a + dst.b * inv,
                       src.a + dst.a * inv};
            }
            // A target holds one NaN, 0x7FC00000, whatever NaN the arithmetic made.
            uint32_t bits[4];
            std::memcpy(bits, &src, sizeof bits);
            for (uint32_t& b : bits)
                if ((b & 0x7F800000u) == 0x7F800000u && (b & 0x007FFFFFu) != 0) b = 0x7FC00000u;
            std::memcpy(&src, bits, sizeof bits);
            if (st.writeMask & kWriteR) dst.r = src.r;
            if (st.writeMask & kWriteG) dst.g = src.g;
            if (st.writeMask & kWriteB) dst.b = src.b;
            if (st.writeMask & kWriteA) dst.a = src.a;
        }
    }
}

}  // namespace detail

// Draws an indexed triangle list of already-transformed vertices over the whole
// target (viewport = target, depth range [0, 1]).
template <class Out, class PS>
void draw(std::span<const Out> vertices, std::span<const uint32_t> indices, const RefState& st, const PS& ps,
          ColorTarget* color, DepthTarget* depth, Coverage* coverage = nullptr) {
    constexpr int K = VaryingTraits<Out>::kFloats;
    const int width = color ? color->width() : depth->width();
    const int height = color ? color->height() : depth->height();
    if (coverage && coverage->count.empty()) {
        coverage->width = width;
        coverage->height = height;
        coverage->count.assign(size_t(width) * size_t(height), 0);
    }
    const ClipPlanes planes = ClipPlanes::forViewport(0, 0, width, height);
    const size_t triangles = indices.empty() ? vertices.size() / 3 : indices.size() / 3;
    for (size_t t = 0; t < triangles; ++t) {
        const float* v[3];
        bool finite = true;
        for (int i = 0; i < 3; ++i) {
            const size_t idx = indices.empty() ? 3 * t + size_t(i) : indices[3 * t + size_t(i)];
            v[i] = reinterpret_cast<const float*>(&vertices[idx]);
            for (int c = 0; c < 4; ++c) finite = finite && std::isfinite(v[i][c]);
        }
        if (!finite) continue;
        const uint32_t c0 = planes.outcodeByPlane(v[0]), c1 = planes.outcodeByPlane(v[1]),
                       c2 = planes.outcodeByPlane(v[2]);
        if (c0 & c1 & c2) continue;
        ClipPolygon<K> poly;
        poly.count = 3;
        for (int i = 0; i < 3; ++i) std::memcpy(poly.v[size_t(i)].data(), v[i], sizeof(float) * K);
        if (c0 | c1 | c2) clipPolygon(poly, planes, c0 | c1 | c2);
        // As the pipeline does: a clipped polygon with a vertex that would snap outside
        // the fixed-point guard band (clipping lost its precision) is dropped whole.
        const float halfW = 0.5f * float(width), halfH = 0.5f * float(height);
        bool inBand = true;
        for (int i = 0; i < poly.count; ++i) {
            const float* p = poly.v[size_t(i)].data();
            const float invW = 1.0f / p[3];
            const float sx = (p[0] * invW) * halfW + (0.0f + halfW), sy = -(p[1] * invW) * halfH + (0.0f + halfH);
            inBand = inBand && p[3] >= kMinClipW && std::fabs(sx) <= float(kGuardBandPixels) &&
                     std::fabs(sy) <= float(kGuardBandPixels);
        }
        if (!inBand) continue;
        for (int i = 1; i + 1 < poly.count; ++i) {
            const float* tri[3] = {poly.v[0].data(), poly.v[size_t(i)].data(), poly.v[size_t(i + 1)].data()};
            detail::rasterise<Out>(tri, st, width, height, ps, color, depth, coverage);
        }
    }
}

}  // namespace ts::ref
