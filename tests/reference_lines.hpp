// The reference line rasteriser: deliberately simple and slow, for tests only.
// One line at a time, every pixel of its bounding box, the diamond-exit rule decided
// by clipping the segment's parameter t against the closed diamond in exact rational
// arithmetic (128-bit) on the snapped endpoints; interpolation by the formula
// written in raster/line_raster.hpp. It shares only the line clipper and the
// varying layout with the tiled path, and none of its formulation of the rule.
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <span>
#include <vector>

#include "raster/clip.hpp"
#include "raster/line_raster.hpp"
#include "raster/state.hpp"
#include "raster/target.hpp"
#include "raster/varyings.hpp"

namespace ts::ref {

namespace lines {

using i128 = __int128;

// p / q with q > 0.
struct Rational {
    i128 p, q;
};
inline bool less(const Rational& a, const Rational& b) { return a.p * b.q < b.p * a.q; }

struct Snapped {
    int64_t x0, y0, x1, y1;
};

inline bool xMajorOf(const Snapped& s) {
    const int64_t dx = s.x1 - s.x0, dy = s.y1 - s.y0;
    return (dy < 0 ? -dy : dy) <= (dx < 0 ? -dx : dx);
}

// Written from the spec's words with the diamond's boundary as the closed diamond
// minus E, where E is what the spec excludes: the upper-left and upper-right edges
// with the top, left and right corners (|u| - v == h, v <= 0); for a y-major line
// the right corner (u == h, v == 0) is given back. Coordinates are (u*q, v*q) for a
// point at denominator q > 0.
inline bool inExcluded(i128 uq, i128 vq, i128 q, bool xMajor) {
    const i128 h = 128;
    const i128 absU = uq < 0 ? -uq : uq;
    if (!(vq <= 0 && absU - vq == h * q)) return false;
    if (!xMajor && uq == h * q && vq == 0) return false;
    return true;
}
inline bool inClosedDiamond(i128 uq, i128 vq, i128 q) {
    return (uq < 0 ? -uq : uq) + (vq < 0 ? -vq : vq) <= 128 * q;
}
inline bool inRegion(i128 uq, i128 vq, i128 q, bool xMajor) {
    return inClosedDiamond(uq, vq, q) && !inExcluded(uq, vq, q, xMajor);
}

// Does the segment s exit the diamond of the pixel centre (cx, cy)?
inline bool exits(const Snapped& s, int64_t cx, int64_t cy) {
    const bool xMajor = xMajorOf(s);
    const i128 dx = s.x1 - s.x0, dy = s.y1 - s.y0;
    const i128 ux0 = s.x0 - cx, vy0 = s.y0 - cy;
    // The end point inside the region: the line never leaves it.
    if (inRegion(ux0 + dx, vy0 + dy, 1, xMajor)) return false;
    // Clip t in [0, 1] against the four closed half-planes  nx*u + ny*v <= h.
    Rational lo{0, 1}, hi{1, 1};
    const int normals[4][2] = {{1, 1}, {1, -1}, {-1, 1}, {-1, -1}};
    for (const auto& n : normals) {
        const i128 a = n[0] * ux0 + n[1] * vy0, b = n[0] * dx + n[1] * dy;  // a + b t <= h
        if (b == 0) {
            if (a > 128) return false;
        } else if (b > 0) {
            const Rational t{128 - a, b};
            if (less(t, hi)) hi = t;
        } else {
            const Rational t{a - 128, -b};
            if (less(lo, t)) lo = t;
        }
    }
    if (less(hi, lo)) return false;  // misses the closed diamond
    // The segment's part in the closed diamond is [lo, hi]. It meets the region unless
    // all of it lies in E; E is two edges of a convex polygon, so a chord lies in E iff
    // its two ends and its midpoint do.
    const Rational mid{lo.p * hi.q + hi.p * lo.q, 2 * lo.q * hi.q};
    for (const Rational& t : {lo, mid, hi}) {
        const i128 uq = ux0 * t.q + dx * t.p, vq = vy0 * t.q + dy * t.p;
        if (!inExcluded(uq, vq, t.q, xMajor)) return true;
    }
    return false;
}

inline int64_t snap(float v) { return int64_t(std::nearbyint(v * 256.0f)); }
inline int64_t floorDiv256(int64_t a) { return a >= 0 ? a / 256 : -((-a + 255) / 256); }

}  // namespace lines

struct LineRefState {
    DepthFunc depthFunc = DepthFunc::Less;
    bool depthWrite = true;
    BlendState blend{};  // opaque only: the mode is ignored, the write mask honoured
};

// Line list of already-transformed vertex pairs over the whole target (viewport =
// target, depth range [0, 1]). `coverage`, if given, counts lit pixels (before depth).
template <class Out, class PS>
void drawLines(std::span<const Out> vertices, const LineRefState& st, const PS& ps, ColorTarget* color,
               DepthTarget* depth, std::vector<int>* coverage = nullptr) {
    using Traits = VaryingTraits<Out>;
    constexpr int K = Traits::kFloats;
    const int width = color ? color->width() : depth->width();
    const int height = color ? color->height() : depth->height();
    if (coverage && coverage->empty()) coverage->assign(size_t(width) * size_t(height), 0);
    const ClipPlanes planes = ClipPlanes::forViewport(0, 0, width, height);
    const float halfW = 0.5f * float(width), halfH = 0.5f * float(height);
    for (size_t i = 0; i + 1 < vertices.size(); i += 2) {
        std::array<float, K> a, b;
        std::memcpy(a.data(), &vertices[i], sizeof(float) * K);
        std::memcpy(b.data(), &vertices[i + 1], sizeof(float) * K);
        bool finite = true;
        for (int c = 0; c < 4; ++c) finite = finite && std::isfinite(a[size_t(c)]) && std::isfinite(b[size_t(c)]);
        if (!finite) continue;
        const uint32_t ca = planes.outcodeByPlane(a.data()), cb = planes.outcodeByPlane(b.data());
        if (ca & cb) continue;
        if ((ca | cb) && !clipLine(a, b, planes, ca | cb)) continue;
        // A clipped end that would snap outside the guard band drops the line (the
        // tiled path's rule; snapping such an end would convert Inf to an integer).
        auto insideGuardBand = [&](const std::array<float, K>& e) {
            const float invW = 1.0f / e[3];
            const float x = (e[0] * invW) * halfW + (0.0f + halfW), y = -(e[1] * invW) * halfH + (0.0f + halfH);
            const float g = float(kGuardBandPixels);
            return e[3] >= kMinClipW && std::fabs(x) <= g && std::fabs(y) <= g;
        };
        if ((ca | cb) && !(insideGuardBand(a) && insideGuardBand(b))) continue;

        const float invW0 = 1.0f / a[3], invW1 = 1.0f / b[3];
        lines::Snapped s;
        s.x0 = lines::snap((a[0] * invW0) * halfW + (0.0f + halfW));
        s.y0 = lines::snap(-(a[1] * invW0) * halfH + (0.0f + halfH));
        s.x1 = lines::snap((b[0] * invW1) * halfW + (0.0f + halfW));
        s.y1 = lines::snap(-(b[1] * invW1) * halfH + (0.0f + halfH));
        const float z0 = (a[2] * invW0) * 1.0f + 0.0f, z1 = (b[2] * invW1) * 1.0f + 0.0f;
        if (s.x0 == s.x1 && s.y0 == s.y1) continue;
        const bool xMajor = lines::xMajorOf(s);

        const int px0 = int(std::max<int64_t>(0, lines::floorDiv256(std::min(s.x0, s.x1)) - 1));
        const int px1 = int(std::min<int64_t>(width - 1, lines::floorDiv256(std::max(s.x0, s.x1)) + 1));
        const int py0 = int(std::max<int64_t>(0, lines::floorDiv256(std::min(s.y0, s.y1)) - 1));
        const int py1 = int(std::min<int64_t>(height - 1, lines::floorDiv256(std::max(s.y0, s.y1)) + 1));
        for (int py = py0; py <= py1; ++py)
            for (int px = px0; px <= px1; ++px) {
                const int64_t cx = int64_t(px) * 256 + 128, cy = int64_t(py) * 256 + 128;
                if (!lines::exits(s, cx, cy)) continue;
                if (coverage) ++(*coverage)[size_t(py) * size_t(width) + size_t(px)];
                const int64_t c = xMajor ? cx : cy;
                const int64_t m0 = xMajor ? s.x0 : s.y0, m1 = xMajor ? s.x1 : s.y1;
                float t = float(c - m0) / float(m1 - m0);
                t = std::min(std::max(t, 0.0f), 1.0f);
                float z = z0 + (z1 - z0) * t;
                z = std::min(std::max(z, 0.0f), 1.0f);
                if (depth) {
                    float& stored = depth->at(px, py);
                    const bool pass = st.depthFunc == DepthFunc::Always ||
                                      (st.depthFunc == DepthFunc::Less && z < stored) ||
                                      (st.depthFunc == DepthFunc::LessEqual && z <= stored);
                    if (!pass) continue;
                    if (st.depthWrite) stored = z;
                }
                if (!color) continue;
                const float p0 = (1.0f - t) * invW0, p1 = t * invW1;
                const float w = 1.0f / (p0 + p1);
                const float q = p1 * w;
                float values[K];
                values[0] = float(px) + 0.5f;
                values[1] = float(py) + 0.5f;
                values[2] = z;
                values[3] = w;
                for (int m = 4; m < K; ++m) values[m] = a[size_t(m)] + (b[size_t(m)] - a[size_t(m)]) * q;
                const Vec4<float> col = ps(Traits::template fromArray<float>(values));
                Rgba& dst = color->at(px, py);
                // A target holds one NaN, 0x7FC00000, whatever NaN the arithmetic made.
                auto oneNaN = [](float v) { return std::isnan(v) ? std::numeric_limits<float>::quiet_NaN() : v; };
                if (st.blend.writeMask & kWriteR) dst.r = oneNaN(col.x);
                if (st.blend.writeMask & kWriteG) dst.g = oneNaN(col.y);
                if (st.blend.writeMask & kWriteB) dst.b = oneNaN(col.z);
                if (st.blend.writeMask & kWriteA) dst.a = oneNaN(col.w);
            }
    }
}

}  // namespace ts::ref
