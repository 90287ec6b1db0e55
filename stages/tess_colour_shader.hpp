// Tess colour shader: the magic sphere's pixel stage that writes its colour tint and
// its depth to alpha. Runs after the magic sphere's hull and domain stages
// (magic_sphere_stages.hpp); feeds the sphere colour buffer and, with an RGB write
// mask, the shadow maps (the tint the light passes through). Contract: rgb = tint
// exactly, a = the pixel's depth (svPosition.z, the value the depth test sees).
#pragma once

#include <glm/glm.hpp>

#include "raster/lanes.hpp"
#include "stages/magic_sphere_stages.hpp"

namespace ts {

struct TessColourPS {
    glm::vec3 tint{1.0f};

    template <class L> TS_FLATTEN Vec4<L> operator()(const MagicSpherePositionVaryings<L>& in) const {
        return {L(tint.x), L(tint.y), L(tint.z), in.svPosition.z};
    }
};

}  // namespace ts
