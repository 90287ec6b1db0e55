// Depth shader: renders depth values to texture alpha (the seed's shadow-map pass).
// Drawn from a light into its RGBA float shadow map plus a D32F depth target: an
// opaque object writes rgb = 1 (white: light passes untinted) and a = svPosition.z.
// TransmissionPS is the transparent variant: drawn last, with colour write mask RGB
// only, it leaves its tint and keeps the alpha (depth) of what lies behind it.
#pragma once

#include <glm/glm.hpp>
#include <tbb/blocked_range.h>

#include "raster/check.hpp"
#include "raster/lanes.hpp"
#include "raster/parallel.hpp"
#include "raster/state.hpp"
#include "raster/target.hpp"
#include "stages/vertex_formats.hpp"

namespace ts {

template <class L> struct DepthVaryings {
    Vec4<L> svPosition;
};

struct DepthShaderVS {
    glm::mat4 worldViewProjection{1.0f};  // light's view-projection * world

    TS_FLATTEN DepthVaryings<float> operator()(const MeshVertex& v) const {
        return {toVec4(worldViewProjection * glm::vec4(v.position, 1.0f))};
    }
};

struct DepthShaderPS {
    template <class L> TS_FLATTEN Vec4<L> operator()(const DepthVaryings<L>& in) const {
        return {L(1.0f), L(1.0f), L(1.0f), in.svPosition.z};
    }
};

// The colour DepthShaderPS leaves, made from the depth it leaves. Drawn with
// depthPassState() over a colour cleared to (1, 1, 1, 1) and a depth cleared to 1, a
// pixel's colour is written exactly when its depth is (the test and write of one
// fragment), with (1, 1, 1, z) where z is the very float the depth target gets; where
// no fragment passes, both keep their clears. So afterwards colour = (1, 1, 1, depth)
// at every pixel, and a pass may draw depth only (no colour target: no shading, no
// colour clear, no scattered 16-byte writes) and make the colour from the depth: rgb
// stays the white it already is (restoreUntinted undoes a transparent caster's tint),
// and the alpha is written from the depth when something reads it.
// tests/test_shadows.cpp checks the two ways give the same bits.
inline void depthShaderAlphaFromDepth(const DepthTarget& depth, ColorTarget& colour) {
    TS_CHECK(depth.width() == colour.width() && depth.height() == colour.height(),
             "depth " << depth.width() << "x" << depth.height() << " vs colour " << colour.width() << "x" << colour.height());
    const int w = depth.width();
    parallelFor(tbb::blocked_range<int>(0, depth.height(), 8), [&](const auto& r) {
        for (int y = r.begin(); y != r.end(); ++y) {
            const float* d = depth.values().data() + size_t(y) * size_t(w);
            Rgba* c = colour.row(y);
            for (int x = 0; x < w; ++x) c[x].a = d[x];
        }
    });
}

// White rgb (light passes untinted) again inside `rect`, where transparent casters
// drew their tint; alpha is left as it is.
inline void restoreUntinted(ColorTarget& colour, const ScreenRect& rect) {
    const ScreenRect r = rect.intersected({0, 0, colour.width(), colour.height()});
    if (r.empty()) return;
    parallelFor(tbb::blocked_range<int>(r.y0, r.y1, 8), [&](const auto& rows) {
        for (int y = rows.begin(); y != rows.end(); ++y) {
            Rgba* c = colour.row(y);
            for (int x = r.x0; x < r.x1; ++x) c[x] = Rgba{1.0f, 1.0f, 1.0f, c[x].a};
        }
    });
}

// The light's filter colour for a transparent caster. Its alpha output is never
// stored (see transmissionState), so what it returns there does not matter.
struct TransmissionPS {
    glm::vec3 tint{1.0f};

    template <class L> TS_FLATTEN Vec4<L> operator()(const DepthVaryings<L>& in) const {
        return {L(tint.x), L(tint.y), L(tint.z), in.svPosition.z};
    }
};

// Opaque casters: depth test and write, all channels. Culling is off: a caster's back
// faces (a floor seen from below, a model's far side) still block light.
inline PipelineState depthPassState(ShadePath path = ShadePath::Simd) {
    PipelineState s;
    s.path = path;
    s.raster.cull = CullMode::None;
    s.raster.frontCounterClockwise = true;
    return s;
}

// Transparent casters, drawn after every opaque one: tested against the opaque depth
// (a tint hidden behind an occluder is not written), no depth write, RGB only.
inline PipelineState transmissionState(ShadePath path = ShadePath::Simd) {
    PipelineState s = depthPassState(path);
    s.depth.write = false;
    s.blend.writeMask = kWriteRGB;
    return s;
}

}  // namespace ts
