// Depth of field shader: blends a sharp and a blurred image by depth difference from
// the screen centre, then fog. The seed's pseudo code:
//   centerDist = scene(0.5, 0.5).w; d = abs(centerDist - scene.w) * 0.9
//   blended = saturate(lerp(scene, blur, d)); then fog * distance is subtracted.
// The inputs keep depth in alpha: D3D's [0, 1] depth when the projection's near and
// far are given (then linearised to view distance, so the blend weight and the fog
// are per world unit, as the seed's tuning implies), else linear view depth.
#pragma once

#include <algorithm>
#include <cmath>
#include <vector>

#include "raster/fullscreen.hpp"
#include "raster/lanes.hpp"
#include "raster/output_merger.hpp"
#include "raster/parallel.hpp"
#include "raster/sampler.hpp"
#include "raster/texel_lanes.hpp"

namespace ts {

struct DepthOfFieldShader {
    Texture2D sharp;    // the full-resolution scene (rgb colour, a = view depth)
    Texture2D blurred;  // the downscaled blur of it
    float focusScale = 0.9f;     // blend weight per unit of depth difference (the seed's 0.9)
    float fogPerUnit = 0.015f;   // colour subtracted per unit of view depth
    float nearZ = 0.0f, farZ = 0.0f;  // the camera's planes; farZ = 0: alpha is already linear
    Sampler bilinear = Sampler::make(Filter::Bilinear, AddressMode::Clamp);
    // Alpha 1 instead of the sharp image's depth: drawn straight into the frame's view,
    // which is opaque, as the seed's pass draws into the back buffer.
    bool opaque = false;

    // perspectiveRH_ZO: d = f/(f-n) * (1 - n/t)  =>  t = n f / (f - d (f - n)).
    template <class L> L viewDistance(const L& d) const {
        if (farZ <= 0.0f) return d;
        return L(nearZ * farZ) / (L(farZ) - d * L(farZ - nearZ));
    }

    // The focus depth is the texel under the screen centre, read exactly (the seed
    // samples uv (0.5, 0.5)), so the centre pixel itself is perfectly sharp.
    float centreDepth() const { return viewDistance(sharp.fetch(sharp.width() / 2, sharp.height() / 2).a); }

    template <class L> TS_FLATTEN Vec4<L> operator()(const ScreenVaryings<L>& in) const {
        const Vec2<L> uv{in.svPosition.x * L(1.0f / float(sharp.width())),
                         in.svPosition.y * L(1.0f / float(sharp.height()))};
        return shade(centreDepth(), loadAt(sharp, in.svPosition), sample(blurred, bilinear, uv));
    }

    // The shader after its reads: s the sharp texel under the pixel, b the blurred
    // image sampled at the pixel's uv.
    template <class L> Vec4<L> shade(float centre, const Vec4<L>& s, const Vec4<L>& b) const {
        const L depth = viewDistance(s.w);
        const L weight = vabs(L(centre) - depth) * L(focusScale);
        const Vec4<L> blended = saturate(lerp(s, b, weight));
        const L fog = L(fogPerUnit) * depth;
        return {saturate(blended.x - fog), saturate(blended.y - fog), saturate(blended.z - fog),
                opaque ? L(1.0f) : s.w};
    }

    // The whole pass into `out` (every pixel, opaque), the bits drawing operator()
    // over `out` gives. The blurred sample's coordinate maths depends on the column
    // alone for x and the row alone for y, so it is done once per column (per band)
    // and once per row, with sampleBilinear's formula and clamp; the texel blend and
    // the shade then run eight pixels at a time in lanes (shadeRow).
    // False, writing nothing, unless both inputs are float RGBA.
    bool drawTarget(ColorTarget& out) const {
        for (const Texture2D* t : {&sharp, &blurred})
            if (t->empty() || t->format() != TexelFormat::Rgba32Float) return false;
        if (out.width() == 0 || out.height() == 0) return false;
        const float centre = centreDepth();
        const int bands = (out.height() + kPassBand - 1) / kPassBand;
        parallelFor(0, bands, [&](int band) {
            thread_local Columns cols;  // grown once per thread
            cols.fill(*this, out.width());
            const int y0 = band * kPassBand, y1 = std::min(out.height(), y0 + kPassBand);
            for (int y = y0; y < y1; ++y) shadeRow(out, y, centre, cols);
        });
        return true;
    }

private:
    // One axis of a bilinear tap at coordinate u (sampleBilinear, clamp): the texels
    // a and b it blends and their weights g (for a) and f (for b).
    struct AxisTap {
        int a, b;
        float g, f;
    };
    static AxisTap axisTap(float u, int extent) {
        const float x = detail::finiteOr(u * float(extent) - 0.5f, -0.5f);
        const float x0 = std::floor(x), f = x - x0, hi = float(extent - 1);
        auto clampTexel = [hi](float i) { return int(vmin(vmax(i, 0.0f), hi)); };
        return {clampTexel(x0), clampTexel(x0 + 1.0f), 1.0f - f, f};
    }

    // What a pixel reads depends on its column alone for x: the sharp texel and the
    // blurred taps with their weights, one array each, so that eight columns are
    // loaded as lanes. (Filled from scalars right before, the lanes waited on store
    // forwarding: a quarter of the kernel's samples. B5's depth of field at 1 thread
    // 5.36 -> 2.96 ms, at 2 threads 2.65 -> 1.41.)
    struct Columns {
        std::vector<int> sharpAt, tapA, tapB;
        std::vector<float> g, f;
        void fill(const DepthOfFieldShader& dof, int width) {
            for (auto* v : {&sharpAt, &tapA, &tapB}) v->resize(size_t(width));
            for (auto* v : {&g, &f}) v->resize(size_t(width));
            const float invW = 1.0f / float(dof.sharp.width());
            for (int x = 0; x < width; ++x) {
                const AxisTap t = axisTap(pixelCentre(x) * invW, dof.blurred.width());
                sharpAt[size_t(x)] = loadIndex(pixelCentre(x), 1.0f, dof.sharp.width());
                tapA[size_t(x)] = t.a, tapB[size_t(x)] = t.b, g[size_t(x)] = t.g, f[size_t(x)] = t.f;
            }
        }
    };

    // Eight pixels at a time through shade<FloatV> (which equals shade<float> lane by
    // lane), the rest of the row through shade<float>. The texels are fetched eight at
    // a time (texel_lanes.hpp), the blurred ones blended in lanes with sampleBilinear's
    // order of operations, and the results stored as whole texels (output_merger.hpp).
    TS_FLATTEN void shadeRow(ColorTarget& out, int y, float centre, const Columns& c) const {
        const float py = pixelCentre(y);
        const Rgba* rs = sharp.floatTexels() + size_t(loadIndex(py, 1.0f, sharp.height())) * size_t(sharp.width());
        const AxisTap ry = axisTap(py * (1.0f / float(sharp.height())), blurred.height());
        const Rgba* ra = blurred.floatTexels() + size_t(ry.a) * size_t(blurred.width());
        const Rgba* rb = blurred.floatTexels() + size_t(ry.b) * size_t(blurred.width());
        Rgba* dst = out.row(y);
        int x = 0;
        for (; x + kLanes <= out.width(); x += kLanes) {
            const size_t at = size_t(x);
            const IntV s(&c.sharpAt[at], stdx::element_aligned), ia(&c.tapA[at], stdx::element_aligned),
                ib(&c.tapB[at], stdx::element_aligned);
            const Vec4<FloatV> a0 = detail::fetchFloatLanes(ra, ia), a1 = detail::fetchFloatLanes(ra, ib);
            const Vec4<FloatV> b0 = detail::fetchFloatLanes(rb, ia), b1 = detail::fetchFloatLanes(rb, ib);
            const FloatV gx(&c.g[at], stdx::element_aligned), fx(&c.f[at], stdx::element_aligned), gy(ry.g),
                fy(ry.f);
            const Vec4<FloatV> b = (a0 * gx + a1 * fx) * gy + (b0 * gx + b1 * fx) * fy;
            storeCanonicalTexels(dst + x, shade(centre, detail::fetchFloatLanes(rs, s), b));
        }
        for (; x < out.width(); ++x) {
            const size_t at = size_t(x);
            const Rgba& t = rs[c.sharpAt[at]];
            const AxisTap cx{c.tapA[at], c.tapB[at], c.g[at], c.f[at]};
            // (t00 * gx + t10 * fx) * gy + (t01 * gx + t11 * fx) * fy, per channel.
            auto blend = [&](float Rgba::*ch) {
                return (ra[cx.a].*ch * cx.g + ra[cx.b].*ch * cx.f) * ry.g + (rb[cx.a].*ch * cx.g + rb[cx.b].*ch * cx.f) * ry.f;
            };
            const Vec4<float> o = shade(centre, Vec4<float>{t.r, t.g, t.b, t.a},
                                        Vec4<float>{blend(&Rgba::r), blend(&Rgba::g), blend(&Rgba::b), blend(&Rgba::a)});
            dst[x] = canonicalNaN(Rgba{o.x, o.y, o.z, o.w});
        }
    }
};

}  // namespace ts
