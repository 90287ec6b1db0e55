// The magic sphere's vertex, hull and domain stages: a cube of six quad patches that
// the domain stage pushes out onto a sphere, so it "starts its life as a cube, morphing
// into a sphere as the tessellation factor is increased". The tess colour and tess
// normal shaders share these stages and differ only in their pixel stage.
// Contract: every domain point lands on the sphere (|p - centre| = radius to a few
// ulp); points on an edge two faces share are bit-identical from both faces.
#pragma once

#include <cstdint>
#include <span>

#include <glm/glm.hpp>

#include "raster/lanes.hpp"
#include "raster/tess_pipeline.hpp"
#include "raster/tessellator.hpp"

namespace ts {

// A patch's control point: a corner of its cube face, in object space. A face's four
// corners come in row order of the quad domain: (u,v) = (0,0), (1,0), (0,1), (1,1).
struct SphereControlPoint {
    Vec3<float> position;
};

template <class L> struct MagicSphereVaryings {
    Vec4<L> svPosition;
    Vec3<L> normal;  // world space, unit length at the domain points
};

// Pass-through: the cube is modelled in the space where the domain stage normalises,
// so there is nothing to transform before tessellation.
struct MagicSphereVS {
    SphereControlPoint operator()(const glm::vec3& corner) const { return {{corner.x, corner.y, corner.z}}; }
};

// Every edge and inside factor is the uniform tessFactor. Partitioning is a template
// parameter because D3D11 fixes it when the hull shader is compiled; integer is the
// one SCENES.md uses.
template <Partitioning P = Partitioning::Integer> struct MagicSphereHullT {
    static constexpr TessDomain kDomain = TessDomain::Quad;
    static constexpr Partitioning kPartitioning = P;
    // Faces are laid out with du x dv pointing outward (see MagicSphere::cubePatches),
    // and TriangleCW is a positive du x dv winding (tessellator.hpp): the triangles
    // wind counter-clockwise seen from outside, like every mesh of the scene.
    static constexpr OutputTopology kOutputTopology = OutputTopology::TriangleCW;
    static constexpr int kOutputControlPoints = 4;

    float tessFactor = 1.0f;

    SphereControlPoint controlPoint(std::span<const SphereControlPoint> inputPatch, uint32_t id) const {
        return inputPatch[id];
    }
    QuadTessFactors patchConstant(std::span<const SphereControlPoint>, std::span<const SphereControlPoint>) const {
        const float f = tessFactor;
        return {{f, f, f, f}, {f, f}};
    }
};
using MagicSphereHull = MagicSphereHullT<>;

// The morph: the bilinear point on the cube face, pushed out along its direction from
// the centre to the sphere. A point's direction is all that matters, so the cube's
// size is irrelevant; the shape at factor 1 is the cube whose corners lie on the
// sphere (half-size radius / sqrt(3)), and larger factors add points on the sphere
// between them. The normal of the sphere at a point is that same direction.
struct MagicSphereDS {
    glm::mat4 viewProjection{1.0f};
    glm::vec3 centre{0.0f};
    float radius = 1.0f;

    struct Surface {
        Vec3<float> position;  // world space, on the sphere
        Vec3<float> normal;    // unit, outward
    };

    // Watertightness: on an edge one of u, v is exactly 0 or 1, so the other edge of
    // the bilinear lerp gets weight 0 (p * 0 adds a zero) or the corner weight 1, and
    // the point is exactly a * (1 - t) + b * t for the edge's corners a, b. The
    // neighbouring face runs the edge with s = 1 - t (exact: t is a multiple of 2^-16)
    // and computes b * (1 - s) + a * s: the same two products, added in the other
    // order, which IEEE addition does not notice. Everything after is a function of
    // that point. Needs -ffp-contract=off (a fused a*(1-t)+b*t would round differently
    // on the two sides) and corners with no -0 coordinate (p + 0 == p for every other p).
    Surface surface(std::span<const SphereControlPoint> patch, const DomainPoint& d) const {
        const float u = d.u, v = d.v;
        const float su = 1.0f - u, sv = 1.0f - v;
        const Vec3<float> alongV0 = patch[0].position * su + patch[1].position * u;
        const Vec3<float> alongV1 = patch[2].position * su + patch[3].position * u;
        const Vec3<float> onFace = alongV0 * sv + alongV1 * v;
        const Vec3<float> n = normalize(onFace);
        return {n * radius + Vec3<float>{centre.x, centre.y, centre.z}, n};
    }

    TS_FLATTEN MagicSphereVaryings<float> operator()(std::span<const SphereControlPoint> patch, const QuadTessFactors&,
                                          const DomainPoint& d) const {
        const Surface s = surface(patch, d);
        const glm::vec4 clip = viewProjection * glm::vec4(s.position.x, s.position.y, s.position.z, 1.0f);
        return {{clip.x, clip.y, clip.z, clip.w}, s.normal};
    }
};

// What the sphere's colour passes interpolate: TessColourPS reads only svPosition.
// D3D11 interpolates what the pixel shader's input signature declares; here the
// domain stage's record is that signature, so a pass whose pixel stage ignores the
// normal gets this narrower record and does not pay for three unread varyings.
template <class L> struct MagicSpherePositionVaryings {
    Vec4<L> svPosition;
};

struct MagicSpherePositionDS {
    MagicSphereDS surface;  // the same points, bit for bit

    TS_FLATTEN MagicSpherePositionVaryings<float> operator()(std::span<const SphereControlPoint> patch,
                                                  const QuadTessFactors& factors, const DomainPoint& d) const {
        return {surface(patch, factors, d).svPosition};
    }
};

}  // namespace ts
