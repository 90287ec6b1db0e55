// The main scene's lights (SCENES.md B1/B4): L0 at (3, 4, 2), colour (1, 0.9, 0.8), and
// L1 at (-3, 3, 1), colour (0.3, 0.4, 0.6), both aimed at the origin and both casting
// shadows; scene ambient 0.1. Diffuse only, no attenuation: the lights of B1, now shadowed.
#pragma once

#include <cmath>
#include <string>

#include <glm/glm.hpp>

#include "scene/errors.hpp"
#include "stages/lights.hpp"

namespace ts {

inline Light mainSceneLight(const glm::vec3& position, const glm::vec3& colour) {
    Light l;
    l.type = LightType::Point;
    l.position = position;
    l.direction = -position;  // aims at the origin (normalised where it is used)
    l.diffuse = colour;
    l.castsShadow = true;
    return l;
}

inline LightSet mainSceneLights() {
    LightSet set;
    set.add(mainSceneLight({3.0f, 4.0f, 2.0f}, {1.0f, 0.9f, 0.8f}));
    set.add(mainSceneLight({-3.0f, 3.0f, 1.0f}, {0.3f, 0.4f, 0.6f}));
    set.ambient = glm::vec3(0.1f);
    return set;
}

// The scene's check of its lights before a frame: a non-finite parameter would reach the
// pixel stage as NaN (IEEE: NaN in, NaN out, so a NaN colour is a NaN pixel), and a NaN
// position a NaN shadow matrix. Range may be +Inf (no cut-off). Throws InputError naming
// the light and the parameter (tests/test_extremes.cpp).
inline void checkLights(const LightSet& set) {
    auto finite = [](const glm::vec3& v) { return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z); };
    if (!finite(set.ambient)) throw InputError("scene ambient is not finite");
    for (int i = 0; i < set.count; ++i) {
        const Light& l = set.lights[size_t(i)];
        const std::string name = "light " + std::to_string(i) + ": ";
        if (!finite(l.position)) throw InputError(name + "position is not finite");
        if (!finite(l.direction)) throw InputError(name + "direction is not finite");
        if (!finite(l.ambient) || !finite(l.diffuse) || !finite(l.specular))
            throw InputError(name + "a colour is not finite");
        if (!(l.specularPower > 0.0f) || !std::isfinite(l.specularPower))
            throw InputError(name + "specular power must be finite and > 0");
        if (!std::isfinite(l.attenuationConstant) || !std::isfinite(l.attenuationLinear) ||
            !std::isfinite(l.attenuationQuadratic))
            throw InputError(name + "an attenuation coefficient is not finite");
        if (!(l.range >= 0.0f)) throw InputError(name + "range must be >= 0 (+Inf: no cut-off)");
    }
}

}  // namespace ts
