// Tess normal shader: the magic sphere's pixel stage that writes the tessellated
// shape's surface normal to rgb, a normal map made each frame for the blend pass's
// refraction. Runs after the magic sphere's hull and domain stages, which compute
// the normal per domain point. Contract: rgb = n * 0.5 + 0.5 with n the interpolated
// normal renormalised (interpolation shortens it); a = the pixel's depth, so the
// blend pass can tell where the sphere is visible.
#pragma once

#include "raster/lanes.hpp"
#include "stages/magic_sphere_stages.hpp"

namespace ts {

struct TessNormalPS {
    template <class L> TS_FLATTEN Vec4<L> operator()(const MagicSphereVaryings<L>& in) const {
        const Vec3<L> n = normalize(in.normal);
        const L half(0.5f);
        return {n.x * half + half, n.y * half + half, n.z * half + half, in.svPosition.z};
    }
};

}  // namespace ts
