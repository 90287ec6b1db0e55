// Blend shader: the seed's "blends two textures with refraction". Where the magic
// sphere is visible (its depth in front of the scene's), the scene behind is read
// at an offset given by the sphere's view-space normal (refraction) and blended
// with the sphere's colour; elsewhere the scene passes through unchanged.
// Inputs keep depth in alpha; the output keeps the nearer depth for depth of field.
// operator() is the per-pixel shader (the scalar path, traces); drawTarget() is the
// whole-pass kernel drawFullscreen takes when it can, with the same bits.
#pragma once

#include <algorithm>

#include <glm/glm.hpp>

#include "raster/fullscreen.hpp"
#include "raster/lanes.hpp"
#include "raster/output_merger.hpp"
#include "raster/parallel.hpp"
#include "raster/sampler.hpp"
#include "raster/texel_lanes.hpp"

namespace ts {

struct BlendShader {
    Texture2D scene;          // rgb lit scene, a = view depth
    Texture2D sphereColour;   // rgb tint, a = view depth (cleared to a huge depth)
    Texture2D sphereNormals;  // rgb = world normal * 0.5 + 0.5
    glm::mat3 worldToView{1.0f};
    float refraction = 0.04f;     // uv offset per unit of view-space normal xy
    float sphereOpacity = 0.45f;  // how much of the sphere's colour shows over the scene
    Sampler bilinear = Sampler::make(Filter::Bilinear, AddressMode::Clamp);
    // Where sphereColour's texels may differ from sphereBackground. Whoever narrows it
    // promises that every texel outside holds sphereBackground's bits (the frame passes
    // the sphere's colour pass's DrawStats::drawn: outside it, that pass's load clear
    // left its background), and the pass kernel then takes their alpha from here
    // instead of reading it: most of the frame is far from the sphere. The shader
    // itself reads every texel; by the promise, the same values. Default: everywhere.
    ScreenRect sphereDrawn = kEveryPixel;
    Rgba sphereBackground{0.0f, 0.0f, 0.0f, 1.0f};

    template <class L> TS_FLATTEN Vec4<L> operator()(const ScreenVaryings<L>& in) const {
        return shade(in.svPosition, loadAt(scene, in.svPosition), loadAt(sphereColour, in.svPosition),
                     loadAt(sphereNormals, in.svPosition));
    }

    // The shader after its three loads: s, c, nEncoded are the texels under `pos`.
    template <class L>
    Vec4<L> shade(const Vec4<L>& pos, const Vec4<L>& s, const Vec4<L>& c, const Vec4<L>& nEncoded) const {
        const Mask<L> visible = c.w < s.w;

        const Vec3<L> nWorld{nEncoded.x * L(2.0f) - L(1.0f), nEncoded.y * L(2.0f) - L(1.0f),
                             nEncoded.z * L(2.0f) - L(1.0f)};
        const glm::mat3& m = worldToView;  // column-major: m[col][row]
        const L nvx = (L(m[0][0]) * nWorld.x + L(m[1][0]) * nWorld.y) + L(m[2][0]) * nWorld.z;
        const L nvy = (L(m[0][1]) * nWorld.x + L(m[1][1]) * nWorld.y) + L(m[2][1]) * nWorld.z;
        // Screen v runs down while view y runs up.
        const Vec2<L> uv{pos.x * L(1.0f / float(scene.width())) + nvx * L(refraction),
                         pos.y * L(1.0f / float(scene.height())) - nvy * L(refraction)};
        // A normal facing the camera has no offset: read the texel itself, exactly.
        const Mask<L> noOffset = (nvx == L(0.0f)) && (nvy == L(0.0f));
        const Vec4<L> behind = select(noOffset, s, sample(scene, bilinear, uv));
        const L k(sphereOpacity);
        const Vec4<L> blended{lerp(behind.x, c.x, k), lerp(behind.y, c.y, k), lerp(behind.z, c.z, k), c.w};
        return select(visible, blended, s);
    }

    // The whole pass into `out` (every pixel, opaque), the bits drawing operator()
    // over `out` gives: each pixel reads its three texels directly (loadAt's index),
    // a hidden sphere pixel (c.w >= s.w, the shader's select keeps s) is a copy, a
    // visible one is shade<float>, which the SIMD shader equals lane by lane. False,
    // writing nothing, unless all three inputs are float RGBA.
    bool drawTarget(ColorTarget& out) const {
        for (const Texture2D* t : {&scene, &sphereColour, &sphereNormals})
            if (t->empty() || t->format() != TexelFormat::Rgba32Float) return false;
        if (out.width() == 0 || out.height() == 0) return false;
        const int bands = (out.height() + kPassBand - 1) / kPassBand;
        parallelFor(0, bands, [&](int band) {
            const int y0 = band * kPassBand, y1 = std::min(out.height(), y0 + kPassBand);
            for (int y = y0; y < y1; ++y) shadeRow(out, y);
        });
        return true;
    }

private:
    // Pixels x..x+7 of the row at centre py, under the texels s, c and n, through
    // shade<FloatV>: shade<float> lane by lane, a hidden lane's value s. The sphere's
    // pixels (about 55,000 in B5's frame) were shaded one at a time, half of the pass.
    Vec4<FloatV> shadeEight(int x, float py, const Vec4<FloatV>& s, const Vec4<FloatV>& c,
                            const Vec4<FloatV>& n) const {
        // float(x + i) + 0.5f is pixelCentre(x + i): x + i is below 2^24, exact.
        const FloatV px = stdx::static_simd_cast<FloatV>(IntV(x) + laneIndices()) + FloatV(0.5f);
        return shade(Vec4<FloatV>{px, FloatV(py), FloatV(0.0f), FloatV(1.0f)}, s, c, n);
    }

    TS_FLATTEN void shadeRow(ColorTarget& out, int y) const {
        const float py = pixelCentre(y);
        auto rowOf = [py](const Texture2D& t) {
            return t.floatTexels() + size_t(loadIndex(py, 1.0f, t.height())) * size_t(t.width());
        };
        const Rgba *rs = rowOf(scene), *rc = rowOf(sphereColour), *rn = rowOf(sphereNormals);
        const int ws = scene.width(), wc = sphereColour.width(), wn = sphereNormals.width();
        Rgba* dst = out.row(y);
        auto shadePixel = [&](int x) {
            const float px = pixelCentre(x);
            const Rgba& s = rs[loadIndex(px, 1.0f, ws)];
            const Rgba& c = rc[loadIndex(px, 1.0f, wc)];
            if (!(c.a < s.a)) {
                dst[x] = canonicalNaN(s);
                return;
            }
            const Rgba& n = rn[loadIndex(px, 1.0f, wn)];
            const Vec4<float> o = shade(Vec4<float>{px, py, 0.0f, 1.0f}, Vec4<float>{s.r, s.g, s.b, s.a},
                                        Vec4<float>{c.r, c.g, c.b, c.a}, Vec4<float>{n.r, n.g, n.b, n.a});
            dst[x] = canonicalNaN(Rgba{o.x, o.y, o.z, o.w});
        };
        // Most of the frame is not behind the sphere: eight such pixels are one copy of
        // the scene's texels; a run with a sphere pixel in it is shaded in lanes.
        int x = 0;
        if (ws == out.width() && wc == out.width() && wn == out.width()) {
            // The frame's case, inputs of the output's size: pixel x reads texel x of
            // each row (loadIndex(x + 0.5) = x), so the eight texels are consecutive and
            // only the alphas decide (B5 blend pass at 1 thread 4.7 -> 3.1 ms, 2 threads
            // 2.3 -> 1.7). Outside sphereDrawn the sphere's alpha is sphereBackground's.
            const int sphereRow = loadIndex(py, 1.0f, sphereColour.height());
            const bool rowDrawn = sphereRow >= sphereDrawn.y0 && sphereRow < sphereDrawn.y1;
            for (; x + kLanes <= out.width(); x += kLanes) {
                bool sphereNearer = false;
                if (rowDrawn && x + kLanes > sphereDrawn.x0 && x < sphereDrawn.x1) {
                    for (int i = 0; i < kLanes; ++i) sphereNearer |= rc[x + i].a < rs[x + i].a;
                } else {
                    for (int i = 0; i < kLanes; ++i) sphereNearer |= sphereBackground.a < rs[x + i].a;
                }
                if (!sphereNearer) {
                    copyCanonicalTexels(dst + x, rs + x, kLanes);
                } else {
                    const IntV next = laneIndices();
                    storeCanonicalTexels(dst + x, shadeEight(x, py, detail::fetchFloatLanes(rs + x, next),
                                                             detail::fetchFloatLanes(rc + x, next),
                                                             detail::fetchFloatLanes(rn + x, next)));
                }
            }
        }
        for (; x + kLanes <= out.width(); x += kLanes) {
            alignas(32) int sceneAt[kLanes], sphereAt[kLanes], normalAt[kLanes];
            for (int i = 0; i < kLanes; ++i) {
                sceneAt[i] = loadIndex(pixelCentre(x + i), 1.0f, ws);
                sphereAt[i] = loadIndex(pixelCentre(x + i), 1.0f, wc);
            }
            const Vec4<FloatV> sv = detail::fetchFloatLanes(rs, IntV(sceneAt, stdx::vector_aligned));
            const Vec4<FloatV> cv = detail::fetchFloatLanes(rc, IntV(sphereAt, stdx::vector_aligned));
            if (stdx::none_of(cv.w < sv.w)) {
                storeCanonicalTexels(dst + x, sv);
            } else {
                for (int i = 0; i < kLanes; ++i) normalAt[i] = loadIndex(pixelCentre(x + i), 1.0f, wn);
                const Vec4<FloatV> nv = detail::fetchFloatLanes(rn, IntV(normalAt, stdx::vector_aligned));
                storeCanonicalTexels(dst + x, shadeEight(x, py, sv, cv, nv));
            }
        }
        for (; x < out.width(); ++x) shadePixel(x);
    }
};

}  // namespace ts
