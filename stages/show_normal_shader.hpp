// Show-normal shader (the seed's "geometry generation"): every triangle of a model
// goes through the geometry stage, which emits its three edges as a closed line
// strip coloured by the face normal. VS -> GS (lines) -> PS; drawn over a frame.
// Colour encoding: rgb = n * 0.5 + 0.5 with n the unit world-space face normal
// (x -> red, y -> green, z -> blue; +x is (1, 0.5, 0.5)), alpha 1.
#pragma once

#include <array>
#include <cstdint>

#include <glm/glm.hpp>

#include "raster/geometry_stage.hpp"
#include "raster/lanes.hpp"
#include "stages/vertex_formats.hpp"

namespace ts {

template <class L> struct ShowNormalVsOut {
    Vec4<L> svPosition;
    Vec3<L> worldPosition;
};

template <class L> struct ShowNormalVaryings {
    Vec4<L> svPosition;
    Vec3<L> colour;
};

struct ShowNormalVS {
    glm::mat4 world{1.0f};
    glm::mat4 viewProjection{1.0f};
    // Pulls clip z towards the eye by depthBias * w (NDC depth units), so an edge
    // drawn over the frame that rendered its triangle passes LESS_EQUAL although a
    // line's depth (linear along the line at the pixel's projection) and the
    // triangle's (planar, at the pixel centre) differ in the last bits.
    float depthBias = 0.0f;

    TS_FLATTEN ShowNormalVsOut<float> operator()(const MeshVertex& v) const {
        const glm::vec4 worldPos = world * glm::vec4(v.position, 1.0f);
        glm::vec4 clip = viewProjection * worldPos;
        clip.z -= depthBias * clip.w;
        return {toVec4(clip), toVec3(glm::vec3(worldPos))};
    }
};

struct ShowNormalGS {
    using Out = ShowNormalVaryings<float>;
    static constexpr GsInput kInput = GsInput::Triangle;
    static constexpr GsTopology kOutput = GsTopology::LineStrip;
    static constexpr int kMaxVertexCount = 4;  // 3 edges as a closed strip
    // 0 draws the edges on the triangle; s in (0, 1) pulls each vertex towards the
    // centre by s, so the edges of neighbouring faces separate and each face's colour
    // can be read (a lerp of clip positions stays in the triangle's plane).
    float shrink = 0.0f;

    static Vec3<float> faceColour(const Vec3<float>& p0, const Vec3<float>& p1, const Vec3<float>& p2) {
        // Counter-clockwise seen from outside: (p1 - p0) x (p2 - p0) points out.
        const Vec3<float> n = normalize(cross(p1 - p0, p2 - p0));
        return n * 0.5f + Vec3<float>{0.5f, 0.5f, 0.5f};
    }

    void operator()(const std::array<ShowNormalVsOut<float>, 3>& in, uint32_t /*primitiveId*/,
                    GsStream<Out, kOutput>& stream) const {
        const Vec3<float> colour = faceColour(in[0].worldPosition, in[1].worldPosition, in[2].worldPosition);
        // The seed computes the triangle's centre; here it anchors `shrink`.
        const float third = 1.0f / 3.0f;
        const Vec4<float> centre = (in[0].svPosition + in[1].svPosition + in[2].svPosition) * third;
        auto emit = [&](int i) {
            const Vec4<float> p = lerp(in[size_t(i)].svPosition, centre, shrink);
            stream.append({p, colour});
        };
        emit(0);
        emit(1);
        emit(2);
        emit(0);
    }
};

struct ShowNormalPS {
    template <class L> TS_FLATTEN Vec4<L> operator()(const ShowNormalVaryings<L>& in) const {
        return {in.colour.x, in.colour.y, in.colour.z, L(1.0f)};
    }
};

}  // namespace ts
