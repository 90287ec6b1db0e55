// Lights and the lane-generic lighting terms every lit shader shares (the seed's
// LightBuffer cbuffer and its doLighting()). CPU side: Light records and the light's
// shadow projection (GLM); pixel side: Lambert, Blinn-Phong, attenuation with a range
// cut-off and one light's contribution, templates over L = float | FloatV that give
// the same bits in both builds (IEEE ops only, -ffp-contract=off, pow via vpow).
#pragma once

#include <array>
#include <cmath>
#include <limits>

#include <glm/glm.hpp>
#include <glm/gtc/matrix_transform.hpp>

#include "raster/arithmetic.hpp"
#include "raster/lanes.hpp"

namespace ts {

enum class LightType { Point, Directional };

// One light, as the seed's per-light cbuffer entry. Colours are linear RGB.
struct Light {
    LightType type = LightType::Point;
    glm::vec3 position{0.0f};             // point lights, and the shadow camera's eye
    glm::vec3 direction{0.0f, -1.0f, 0.0f};  // where the light travels (directional) or aims (shadow)
    glm::vec3 ambient{0.0f};   // added whether the fragment is lit or shadowed
    glm::vec3 diffuse{1.0f};
    glm::vec3 specular{0.0f};  // zero: no specular term at all
    float specularPower = 32.0f;  // Blinn-Phong exponent; must be > 0 (pow(0, 0) is 1)
    // Distance attenuation 1 / (c + l d + q d^2), point lights only; defaults: none.
    float attenuationConstant = 1.0f, attenuationLinear = 0.0f, attenuationQuadratic = 0.0f;
    // Beyond this distance a point light contributes nothing (ambient excepted).
    float range = std::numeric_limits<float>::infinity();
    bool castsShadow = false;
};

// The lights one draw sees, plus the scene's ambient (SCENES.md's "ambient 0.1"),
// which lights' own ambient terms add to.
struct LightSet {
    static constexpr int kMaxLights = 8;
    std::array<Light, kMaxLights> lights{};
    int count = 0;
    glm::vec3 ambient{0.0f};

    void add(const Light& l) { lights[size_t(count++)] = l; }
    // Whether any light's contribution reads the fragment's direction to the eye.
    bool anySpecular() const;
};

// SCENES.md: a shadow-casting light renders its map through a perspective camera at
// its position aimed along its direction, fovY 60, aspect 1, near 0.5, far 20.
struct ShadowProjection {
    float fovYDegrees = 60.0f;
    float nearZ = 0.5f, farZ = 20.0f;
};

inline glm::mat4 lightViewProjection(const Light& light, const ShadowProjection& p = {}) {
    // A zero direction (a light placed at its own aim point) looks straight down.
    const glm::vec3 dir = glm::length(light.direction) > 0.0f ? glm::normalize(light.direction) : glm::vec3(0, -1, 0);
    // lookAt needs an up vector not parallel to the view direction.
    const glm::vec3 up = std::fabs(dir.y) > 0.99f ? glm::vec3(0.0f, 0.0f, -1.0f) : glm::vec3(0.0f, 1.0f, 0.0f);
    const glm::mat4 view = glm::lookAtRH(light.position, light.position + dir, up);
    return glm::perspectiveRH_ZO(glm::radians(p.fovYDegrees), 1.0f, p.nearZ, p.farZ) * view;
}

// ---- pixel-side terms ---------------------------------------------------------------

template <class L> inline Vec3<L> splat3(const glm::vec3& v) { return splat<L>(v.x, v.y, v.z); }

// Lambert: saturate(N.L) with N and L unit vectors (HLSL saturate(dot(n, l))).
// Each term takes the arithmetic knob (raster/arithmetic.hpp); Exact is the default.
template <Arithmetic A = Arithmetic::Exact, class L> inline L lambert(const Vec3<L>& n, const Vec3<L>& toLight) {
    return saturate(dot<A>(n, toLight));
}

// Whether a light has a specular term at all; only then does its contribution read
// the fragment's direction to the eye.
inline bool hasSpecular(const Light& light) { return light.specular != glm::vec3(0.0f); }

inline bool LightSet::anySpecular() const {
    for (int i = 0; i < count; ++i)
        if (hasSpecular(lights[size_t(i)])) return true;
    return false;
}

// Blinn-Phong: saturate(N.H)^power with H = normalize(L + V), and zero where the
// surface faces away from the light (N.L <= 0), so no highlight shows through.
template <Arithmetic A = Arithmetic::Exact, class L>
inline L blinnPhong(const Vec3<L>& n, const Vec3<L>& toLight, const Vec3<L>& toEye, float specularPower) {
    const Vec3<L> h = normalize<A>(toLight + toEye);
    const L s = power<A>(saturate(dot<A>(n, h)), specularPower);
    return select(dot<A>(n, toLight) > L(0.0f), s, L(0.0f));
}

// 1 / (c + l d + q d^2), cut to zero beyond `range` (d == range still counts).
template <Arithmetic A = Arithmetic::Exact, class L> inline L attenuation(const L& d, const Light& light) {
    const L denom = mulAdd<A>(L(light.attenuationQuadratic), d * d,
                              mulAdd<A>(L(light.attenuationLinear), d, L(light.attenuationConstant)));
    return select(d <= L(light.range), reciprocal<A>(denom), L(0.0f));
}

// One light at a fragment, before visibility: what doLighting(light) returns.
// diffuse is already multiplied by the surface albedo, so
//   colour = sceneAmbient * albedo + sum_i (ambient_i * albedo + visible_i * tint_i * (diffuse_i + specular_i)).
template <class L> struct LightTerms {
    Vec3<L> ambient;  // ambient_i * albedo, independent of shadow
    Vec3<L> direct;   // (albedo * diffuse * N.L + specular * spec) * attenuation
};

template <Arithmetic A = Arithmetic::Exact, class L>
inline LightTerms<L> lightTerms(const Light& light, const Vec3<L>& position, const Vec3<L>& n, const Vec3<L>& toEye,
                                const Vec3<L>& albedo) {
    Vec3<L> toLight;
    L att(1.0f);
    if (light.type == LightType::Directional) {  // uniform, not a lane value
        const glm::vec3 d = -glm::normalize(light.direction);
        toLight = splat3<L>(d);
    } else {
        const Vec3<L> d = splat3<L>(light.position) - position;
        const L dist = length<A>(d);
        toLight = normalize<A>(d);
        // A light at the fragment (d = 0) has no direction: normalize gives 0, so no
        // diffuse or specular; and no attenuation either, which with c = 0 would be
        // 1/0 = Inf and 0 * Inf = NaN (tests/test_extremes.cpp).
        att = select(dist > L(0.0f), attenuation<A>(dist, light), L(0.0f));
    }
    const Vec3<L> diffuse = albedo * splat3<L>(light.diffuse) * lambert<A>(n, toLight);
    Vec3<L> direct = diffuse;
    if (hasSpecular(light))
        direct = direct + splat3<L>(light.specular) * blinnPhong<A>(n, toLight, toEye, light.specularPower);
    return {albedo * splat3<L>(light.ambient), direct * att};
}

}  // namespace ts
