// Blur shader: the seed's "modified box blur shader using sub pixel sampling".
// Renders a source into a target `ratio` times smaller; each output pixel is the
// mean of the footprint x footprint source texels centred on it. Bilinear taps
// (the seed's trick, the default) sample at the shared corner of each 2x2 texel
// block, so one fetch averages four texels: 16 fetches for an 8x8 box. Exact taps
// read all 64 texels; both are the same box in real arithmetic (SCENES.md B3).
//
// Two ways to run it, the same bits: operator() is the per-pixel shader (the scalar
// path, gdb, pixel history); drawTarget() is the whole-pass kernel drawFullscreen
// takes when it can. The kernel evaluates every tap with the sampler's formula
// (raster/sampler.hpp) but only once: a bilinear tap depends on its column and its
// row alone, and neighbouring output pixels share taps (ratio 2: output x's taps
// are tap columns x .. x+3), so one row of taps is computed per tap row and summed
// by the four output rows that use it, in the shader's order.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <vector>

#include "raster/check.hpp"
#include "raster/fullscreen.hpp"
#include "raster/lanes.hpp"
#include "raster/parallel.hpp"
#include "raster/sampler.hpp"

namespace ts {

enum class BlurTaps { Bilinear, Exact };

namespace detail {
// Two RGBA texels side by side in one 8-float vector: the kernel's unit of work is
// a pair of output pixels, all four channels, with the shader's operations.
using Rgba2 = float __attribute__((vector_size(8 * sizeof(float))));
using Rgba1 = float __attribute__((vector_size(4 * sizeof(float))));
inline Rgba2 loadPair(const Rgba* a, const Rgba* b) {
    Rgba1 lo, hi;
    std::memcpy(&lo, a, sizeof(Rgba));
    std::memcpy(&hi, b, sizeof(Rgba));
    return __builtin_shufflevector(lo, hi, 0, 1, 2, 3, 4, 5, 6, 7);
}
inline Rgba2 loadTwo(const Rgba* a) {
    Rgba2 v;
    std::memcpy(&v, a, sizeof(v));
    return v;
}
inline Rgba2 splatPair(float lo, float hi) { return Rgba2{lo, lo, lo, lo, hi, hi, hi, hi}; }
// Stores the pair, or only its first pixel at the right edge of an odd width.
inline void storePair(Rgba* dst, const Rgba2& v, bool both) {
    std::memcpy(static_cast<void*>(dst), &v, both ? sizeof(v) : sizeof(Rgba));
}
// The output merger's one-NaN rule (raster/output_merger.hpp), two pixels at once.
inline void storeOutputPair(Rgba* dst, const Rgba2& v, bool both) {
    const float q = std::numeric_limits<float>::quiet_NaN();
    const Rgba2 nan = {q, q, q, q, q, q, q, q};
    storePair(dst, v == v ? v : nan, both);
}
// Output rows per task. A band computes its own tap rows, so the n - 1 it shares
// with the next band are computed twice: 3/16 extra at the default 8x8 box, and the
// band's 19 tap rows (~200 KB at 1280 wide) stay in L2 while four output rows each
// read them.
inline constexpr int kBlurBand = 16;
}  // namespace detail

struct BlurShader {
    Texture2D source;
    int ratio = 2;       // output pixel = ratio x ratio source texels
    int footprint = 8;   // box side in source texels: even, so 2x2 blocks tile it
    BlurTaps taps = BlurTaps::Bilinear;
    // Clamp: the box at a border repeats the edge texels (the seed's sampler).
    Sampler bilinear = Sampler::make(Filter::Bilinear, AddressMode::Clamp);

    BlurShader(Texture2D src, int downscale, int box, BlurTaps mode)
        : source(src), ratio(downscale), footprint(box), taps(mode) {
        TS_CHECK(ratio >= 1 && footprint >= 2 && footprint % 2 == 0, "blur ratio " << ratio << " footprint " << footprint);
        // Bilinear taps land on texel corners only if the footprint's left edge is an
        // integer: centre (o + 0.5) * ratio minus footprint / 2 must be whole.
        TS_CHECK(taps == BlurTaps::Exact || ratio % 2 == 0, "bilinear blur taps need an even ratio, got " << ratio);
    }

    template <class L> TS_FLATTEN Vec4<L> operator()(const ScreenVaryings<L>& in) const {
        const float invW = 1.0f / float(source.width()), invH = 1.0f / float(source.height());
        // Footprint centre in source texel coordinates (texel i spans [i, i+1]).
        const L cx = in.svPosition.x * L(float(ratio)), cy = in.svPosition.y * L(float(ratio));
        const float half = 0.5f * float(footprint);
        Vec4<L> sum{L(0.0f), L(0.0f), L(0.0f), L(0.0f)};
        if (taps == BlurTaps::Bilinear) {
            // Block j starts at texel cx - half + 2j; its shared corner is one further on.
            const int n = footprint / 2;
            for (int j = 0; j < n; ++j)
                for (int i = 0; i < n; ++i) {
                    const Vec2<L> uv{(cx + L(2.0f * float(i) + 1.0f - half)) * L(invW),
                                     (cy + L(2.0f * float(j) + 1.0f - half)) * L(invH)};
                    sum = sum + sample(source, bilinear, uv);
                }
            return sum * L(1.0f / float(n * n));
        }
        for (int j = 0; j < footprint; ++j)
            for (int i = 0; i < footprint; ++i) {
                const Vec4<L> pos{cx + L(float(i) + 0.5f - half), cy + L(float(j) + 0.5f - half), L(0.0f), L(0.0f)};
                sum = sum + loadAt(source, pos);
            }
        return sum * L(1.0f / float(footprint * footprint));
    }

    // The whole pass into `out` (every pixel, opaque): what drawing operator() over
    // `out` gives, bit for bit. False, writing nothing, when the source is not float
    // RGBA (the per-pixel path handles it).
    bool drawTarget(ColorTarget& out) const;

private:
    // One tap of one axis: the two texel indices a tap blends and their weights (g
    // for a, f for b), as sampleBilinear computes them with clamp addressing; an
    // exact tap has a == b and weight 1.
    struct AxisTap {
        int a, b;
        float g, f;
    };
    struct BandScratch {
        std::vector<AxisTap> cols, rows;
        std::vector<Rgba> taps;  // the band's rows of bilinear taps
    };
    void tapTable(std::vector<AxisTap>& t, int first, int count, int outExtent, int extent) const;
    void bilinearBand(ColorTarget& out, int oy0, int oy1, BandScratch& s) const;
    template <bool Contiguous>
    static void sumRow(Rgba* dst, int outW, const Rgba* tapRows, int P, int n, int step,
                       const detail::Rgba2& scale);
    void exactBand(ColorTarget& out, int oy0, int oy1, BandScratch& s) const;
};

// Entries first .. first + count - 1 of one axis's tap table, in the shader's float
// arithmetic. Bilinear: entry p is the tap whose 2x2 block starts at
// centre(0) - half + 2p (the coordinate is an integer, exact in float; output o's
// taps are p = o * ratio / 2 + i), then sampleBilinear's u * W - 0.5, floor,
// weights and clamp. Exact: entry o * footprint + i is loadAt's texel for output
// o's tap i: floor, clamp.
inline void BlurShader::tapTable(std::vector<AxisTap>& t, int first, int count, int outExtent, int extent) const {
    t.clear();
    const float fr = float(ratio), half = 0.5f * float(footprint), hi = float(extent - 1);
    auto clampTexel = [hi](float i) { return int(i < 0.0f ? 0.0f : (i > hi ? hi : i)); };
    if (taps == BlurTaps::Bilinear) {
        const float inv = 1.0f / float(extent), c0 = 0.5f * fr;
        for (int p = first; p < first + count; ++p) {
            const float u = (c0 + (2.0f * float(p) + 1.0f - half)) * inv;
            const float x = detail::finiteOr(u * float(extent) - 0.5f, -0.5f);
            const float x0 = std::floor(x), f = x - x0;
            t.push_back({clampTexel(x0), clampTexel(x0 + 1.0f), 1.0f - f, f});
        }
        return;
    }
    for (int o = first; o < std::min(outExtent, first + count); ++o) {
        const float c = (float(o) + 0.5f) * fr;
        for (int i = 0; i < footprint; ++i) {
            const int k = clampTexel(std::floor(c + (float(i) + 0.5f - half)));
            t.push_back({k, k, 1.0f, 0.0f});
        }
    }
}

inline bool BlurShader::drawTarget(ColorTarget& out) const {
    if (source.empty() || source.format() != TexelFormat::Rgba32Float || out.width() == 0 || out.height() == 0)
        return false;
    const int bands = (out.height() + detail::kBlurBand - 1) / detail::kBlurBand;
    parallelFor(0, bands, [&](int band) {
        // Per thread, grown once: steady-state frames allocate nothing here.
        thread_local BandScratch scratch;
        const int oy0 = band * detail::kBlurBand, oy1 = std::min(out.height(), oy0 + detail::kBlurBand);
        if (taps == BlurTaps::Bilinear) bilinearBand(out, oy0, oy1, scratch);
        else exactBand(out, oy0, oy1, scratch);
    });
    return true;
}

inline void BlurShader::bilinearBand(ColorTarget& out, int oy0, int oy1, BandScratch& s) const {
    using namespace detail;
    const int n = footprint / 2, step = ratio / 2, outW = out.width();
    // Tap columns: output x reads x * step .. + n - 1; computed in pairs (one vector),
    // with one more so that the last pixel of an odd width may load a pair too.
    const int P = ((outW - 1) * step + n + 2) & ~1;
    const int q0 = oy0 * step, qCount = (oy1 - 1) * step + n - q0;
    tapTable(s.cols, 0, P, outW, source.width());
    tapTable(s.rows, q0, qCount, out.height(), source.height());
    s.taps.resize(size_t(qCount) * size_t(P));
    const Rgba* texels = source.floatTexels();
    const size_t W = size_t(source.width());

    // Each tap once: sampleBilinear's (t00 * gx + t10 * fx) * gy + (t01 * gx + t11 * fx) * fy.
    for (int q = 0; q < qCount; ++q) {
        const AxisTap& ry = s.rows[size_t(q)];
        const Rgba* rowA = texels + size_t(ry.a) * W;
        const Rgba* rowB = texels + size_t(ry.b) * W;
        const Rgba2 gy = splatPair(ry.g, ry.g), fy = splatPair(ry.f, ry.f);
        Rgba* dst = s.taps.data() + size_t(q) * size_t(P);
        for (int p = 0; p < P; p += 2) {
            const AxisTap &c0 = s.cols[size_t(p)], &c1 = s.cols[size_t(p + 1)];
            const Rgba2 gx = splatPair(c0.g, c1.g), fx = splatPair(c0.f, c1.f);
            const Rgba2 t00 = loadPair(rowA + c0.a, rowA + c1.a), t10 = loadPair(rowA + c0.b, rowA + c1.b);
            const Rgba2 t01 = loadPair(rowB + c0.a, rowB + c1.a), t11 = loadPair(rowB + c0.b, rowB + c1.b);
            storePair(dst + p, (t00 * gx + t10 * fx) * gy + (t01 * gx + t11 * fx) * fy, true);
        }
    }

    // Each output pixel: its n x n taps added row by row, left to right, from 0, as
    // the shader adds them, then scaled.
    const Rgba2 scale = splatPair(1.0f / float(n * n), 1.0f / float(n * n));
    for (int oy = oy0; oy < oy1; ++oy)
        if (step == 1) sumRow<true>(out.row(oy), outW, s.taps.data() + size_t(oy - q0) * size_t(P), P, n, step, scale);
        else sumRow<false>(out.row(oy), outW, s.taps.data() + size_t(oy * step - q0) * size_t(P), P, n, step, scale);
}

// One output row from its n tap rows. Contiguous (ratio 2): output x's taps are
// tap columns x .. x + n - 1, so the pair (x, x + 1) at tap i is one 8-float load.
template <bool Contiguous>
inline void BlurShader::sumRow(Rgba* dst, int outW, const Rgba* tapRows, int P, int n, int step,
                                const detail::Rgba2& scale) {
    using namespace detail;
    auto pairAt = [&](const Rgba* r, int x, int i) {
        if constexpr (Contiguous) return loadTwo(r + x + i);
        else return loadPair(r + x * step + i, r + std::min(x + 1, outW - 1) * step + i);
    };
    int x = 0;
    // Four pairs at once, so four independent chains of adds overlap in the FPU.
    for (; x + 8 <= outW; x += 8) {
        Rgba2 a0 = {}, a1 = {}, a2 = {}, a3 = {};
        for (int j = 0; j < n; ++j) {
            const Rgba* r = tapRows + size_t(j) * size_t(P);
            for (int i = 0; i < n; ++i) {
                a0 = a0 + pairAt(r, x, i);
                a1 = a1 + pairAt(r, x + 2, i);
                a2 = a2 + pairAt(r, x + 4, i);
                a3 = a3 + pairAt(r, x + 6, i);
            }
        }
        storeOutputPair(dst + x, a0 * scale, true);
        storeOutputPair(dst + x + 2, a1 * scale, true);
        storeOutputPair(dst + x + 4, a2 * scale, true);
        storeOutputPair(dst + x + 6, a3 * scale, true);
    }
    for (; x < outW; x += 2) {
        Rgba2 acc = {};
        for (int j = 0; j < n; ++j)
            for (int i = 0; i < n; ++i) acc = acc + pairAt(tapRows + size_t(j) * size_t(P), x, i);
        storeOutputPair(dst + x, acc * scale, x + 1 < outW);
    }
}

inline void BlurShader::exactBand(ColorTarget& out, int oy0, int oy1, BandScratch& s) const {
    using namespace detail;
    const int f = footprint, outW = out.width();
    tapTable(s.cols, 0, outW, outW, source.width());
    tapTable(s.rows, oy0, oy1 - oy0, out.height(), source.height());
    const Rgba* texels = source.floatTexels();
    const size_t W = size_t(source.width());
    const Rgba2 scale = splatPair(1.0f / float(f * f), 1.0f / float(f * f));
    for (int oy = oy0; oy < oy1; ++oy) {
        const AxisTap* ry = s.rows.data() + size_t(oy - oy0) * size_t(f);
        Rgba* dst = out.row(oy);
        for (int x = 0; x < outW; x += 2) {
            const AxisTap* ca = s.cols.data() + size_t(x) * size_t(f);
            const AxisTap* cb = s.cols.data() + size_t(std::min(x + 1, outW - 1)) * size_t(f);
            Rgba2 acc = {};
            for (int j = 0; j < f; ++j) {
                const Rgba* r = texels + size_t(ry[j].a) * W;
                for (int i = 0; i < f; ++i) acc = acc + loadPair(r + ca[i].a, r + cb[i].a);
            }
            storeOutputPair(dst + x, acc * scale, x + 1 < outW);
        }
    }
}

}  // namespace ts
