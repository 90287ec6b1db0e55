// The magic sphere's geometric error: how far the tessellated surface (flat triangles
// whose vertices the domain stage places on the sphere) lies from the true sphere, as
// a function of the tessellation factor. The accuracy half of the tessellation trade
// that `tileshade study` plots against time.
#pragma once

#include "scene/magic_sphere.hpp"

namespace ts {

struct SphereGeometryError {
    size_t triangles = 0;
    double maxRadial = 0.0;  // largest |distance to the centre - radius| over the surface
    double rmsRadial = 0.0;  // area-weighted RMS of the same, by quadrature (see .cpp)
};

// Exactly the geometry drawPatches builds for `sphere` at `tessFactor` (same hull
// factors, tessellator and domain-stage positions), measured in double.
SphereGeometryError sphereGeometryError(const MagicSphere& sphere, float tessFactor);

}  // namespace ts
