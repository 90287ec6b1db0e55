// Light shader: ambient plus Lambert diffuse from point lights, no shadows.
// The framework's basic lit shader, and SCENES.md B1's pixel stage. The shadow
// shaders extend it; this one stays the plain case a reader can check by hand.
#pragma once

#include <array>

#include <glm/glm.hpp>

#include "raster/lanes.hpp"
#include "stages/vertex_formats.hpp"

namespace ts {

template <class L> struct LightVaryings {
    Vec4<L> svPosition;
    Vec3<L> worldPosition;
    Vec3<L> normal;  // world space, not normalised (the pixel stage does)
};

struct LightShaderVS {
    glm::mat4 world{1.0f};
    glm::mat4 viewProjection{1.0f};
    glm::mat3 normalMatrix{1.0f};  // inverse transpose of world's upper 3x3

    TS_FLATTEN LightVaryings<float> operator()(const MeshVertex& v) const {
        const glm::vec4 worldPos = world * glm::vec4(v.position, 1.0f);
        return {toVec4(viewProjection * worldPos), toVec3(glm::vec3(worldPos)), toVec3(normalMatrix * v.normal)};
    }
};

struct SimplePointLight {
    glm::vec3 position{0.0f};
    glm::vec3 colour{1.0f};
};

struct LightShaderPS {
    static constexpr int kMaxLights = 8;
    std::array<SimplePointLight, kMaxLights> lights{};
    int lightCount = 0;
    float ambient = 0.1f;
    glm::vec3 albedo{1.0f};

    template <class L> TS_FLATTEN Vec4<L> operator()(const LightVaryings<L>& in) const {
        const Vec3<L> n = normalize(in.normal);
        Vec3<L> sum = splat<L>(ambient, ambient, ambient);
        for (int i = 0; i < lightCount; ++i) {
            const auto& light = lights[size_t(i)];
            const Vec3<L> toLight = normalize(splat<L>(light.position.x, light.position.y, light.position.z) -
                                              in.worldPosition);
            const L lambert = vmax(dot(n, toLight), L(0.0f));
            sum = sum + splat<L>(light.colour.x, light.colour.y, light.colour.z) * lambert;
        }
        const Vec3<L> c = sum * splat<L>(albedo.x, albedo.y, albedo.z);
        return {c.x, c.y, c.z, L(1.0f)};
    }
};

}  // namespace ts
