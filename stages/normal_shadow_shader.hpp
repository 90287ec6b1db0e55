// Normal shadow shader: the shadow shader with a diffuse texture and a tangent-space
// normal map (the seed's floor pass). The vertex stage carries the tangent frame to
// world space; the pixel stage rebuilds n = x T + y B + z N from the map (texel * 2 - 1)
// and lights with it exactly as ShadowShaderPS does. Frame convention (matches
// scene/floor_textures.hpp): T along +u, B along +v (down the image), N out of the surface.
#pragma once

#include <array>

#include <glm/glm.hpp>

#include "raster/lanes.hpp"
#include "raster/sampler.hpp"
#include "raster/texture.hpp"
#include "stages/lights.hpp"
#include "stages/shadow_shader.hpp"
#include "stages/vertex_formats.hpp"

namespace ts {

template <class L> struct NormalShadowVaryings {
    Vec4<L> svPosition;
    Vec3<L> worldPosition;
    Vec2<L> uv;
    Vec3<L> normal;    // world space, unnormalised
    Vec3<L> tangent;   // world space, along +u
    Vec3<L> binormal;  // world space, along +v
};

struct NormalShadowShaderVS {
    glm::mat4 world{1.0f};
    glm::mat4 viewProjection{1.0f};
    glm::mat3 normalMatrix{1.0f};  // inverse transpose of world's upper 3x3

    // The normal goes through the normal matrix; tangent and binormal are directions
    // in the surface, so they go through world's own 3x3 (for a rotation or a uniform
    // scale the two agree up to length, which the pixel stage normalises away; under
    // non-uniform scale only this keeps T and B in the surface).
    TS_FLATTEN NormalShadowVaryings<float> operator()(const MeshVertex& v) const {
        const glm::vec4 p = world * glm::vec4(v.position, 1.0f);
        const glm::mat3 w3(world);
        return {toVec4(viewProjection * p), toVec3(glm::vec3(p)), {v.uv.x, v.uv.y}, toVec3(normalMatrix * v.normal),
                toVec3(w3 * v.tangent), toVec3(w3 * v.binormal)};
    }
};

// Tangent-space normal (already decoded to [-1, 1]) to world space with the
// interpolated frame, each axis renormalised (interpolation shortens them). This is
// where the seed's "-x / -z light falls off too fast" bug would live: every axis is a
// full signed vector here, nothing is saturated or abs'd before the dot with L.
template <Arithmetic A = Arithmetic::Exact, class L>
inline Vec3<L> tangentToWorld(const Vec3<L>& nt, const Vec3<L>& t, const Vec3<L>& b, const Vec3<L>& n) {
    return normalize<A>((normalize<A>(t) * nt.x + normalize<A>(b) * nt.y) + normalize<A>(n) * nt.z);
}

struct NormalShadowShaderPS {
    LightSet lights;
    std::array<ShadowBinding, LightSet::kMaxLights> shadows{};
    float bias = kShadowBias;
    glm::vec3 eye{0.0f};
    Texture2D diffuseMap;  // albedo in rgb
    Texture2D normalMap;   // tangent-space normal * 0.5 + 0.5 in rgb
    Sampler sampler = Sampler::make(Filter::Bilinear, AddressMode::Wrap);  // knob: Point filtering
    ShadowFilter shadowFilter = ShadowFilter::Point;  // knobs: the seed's exact test
    Arithmetic arithmetic = Arithmetic::Exact;

    template <class L> TS_FLATTEN Vec4<L> operator()(const NormalShadowVaryings<L>& in) const {
        return arithmetic == Arithmetic::Exact ? shade<Arithmetic::Exact>(in) : shade<Arithmetic::Fast>(in);
    }

    template <Arithmetic A, class L> TS_FLATTEN Vec4<L> shade(const NormalShadowVaryings<L>& in) const {
        const auto [albedo, encoded] = sampleBoth(diffuseMap, normalMap, sampler, in.uv);
        const Vec3<L> nt{encoded.x * L(2.0f) - L(1.0f), encoded.y * L(2.0f) - L(1.0f),
                         encoded.z * L(2.0f) - L(1.0f)};
        const Vec3<L> n = tangentToWorld<A>(nt, in.tangent, in.binormal, in.normal);
        const Vec3<L> c = shadeWithShadows<A>(lights, shadows, bias, eye, in.worldPosition, n,
                                              Vec3<L>{albedo.x, albedo.y, albedo.z}, shadowFilter);
        return {c.x, c.y, c.z, in.svPosition.z};
    }
};

}  // namespace ts
