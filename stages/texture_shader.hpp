// Texture shader: a textured mesh without lighting (the seed's plain texture pass,
// also what shows a buffer on a quad in the stage views). Output = the texel as
// sampled, alpha included.
#pragma once

#include <algorithm>

#include <glm/glm.hpp>

#include "raster/fullscreen.hpp"
#include "raster/lanes.hpp"
#include "raster/output_merger.hpp"
#include "raster/parallel.hpp"
#include "raster/sampler.hpp"
#include "raster/texture.hpp"
#include "stages/vertex_formats.hpp"

namespace ts {

template <class L> struct TextureVaryings {
    Vec4<L> svPosition;
    Vec2<L> uv;
};

struct TextureShaderVS {
    glm::mat4 worldViewProjection{1.0f};

    TS_FLATTEN TextureVaryings<float> operator()(const MeshVertex& v) const {
        return {toVec4(worldViewProjection * glm::vec4(v.position, 1.0f)), {v.uv.x, v.uv.y}};
    }
};

struct TextureShaderPS {
    Texture2D texture;
    Sampler sampler = Sampler::make(Filter::Bilinear, AddressMode::Wrap);

    template <class L> TS_FLATTEN Vec4<L> operator()(const TextureVaryings<L>& in) const { return sample(texture, sampler, in.uv); }
};

// The texture shader on a quad that covers a target of the texture's own size, point
// sampled, colour written RGB only over an opaque clear: the single-buffer stage view.
// Each pixel centre's uv lands inside the texel under the pixel, so the quad shows
// each texel as it is, with alpha 1: HLSL Load at SV_Position. As a full-screen
// shader it can bring a pass kernel, a row copy. Its tests check it against the quad
// draw, bit for bit.
struct TextureLoadPS {
    Texture2D texture;

    template <class L> TS_FLATTEN Vec4<L> operator()(const ScreenVaryings<L>& in) const {
        const Vec4<L> t = loadAt(texture, in.svPosition);
        return {t.x, t.y, t.z, L(1.0f)};
    }

    // Rows of texels copied with alpha 1 (and the output merger's one NaN). False,
    // writing nothing, unless the texture is float RGBA of the target's size.
    bool drawTarget(ColorTarget& out) const {
        if (texture.empty() || texture.format() != TexelFormat::Rgba32Float || texture.width() != out.width() ||
            texture.height() != out.height())
            return false;
        const int bands = (out.height() + kPassBand - 1) / kPassBand;
        parallelFor(0, bands, [&](int band) {
            const int y0 = band * kPassBand, y1 = std::min(out.height(), y0 + kPassBand);
            for (int y = y0; y < y1; ++y) {
                copyCanonicalTexels(out.row(y), texture.floatTexels() + size_t(y) * size_t(out.width()), out.width(),
                                    /*opaque=*/true, /*streaming=*/true);
            }
#ifdef __AVX__
            _mm_sfence();  // the band's streaming stores land before its task is seen to end
#endif
        });
        return true;
    }
};

}  // namespace ts
