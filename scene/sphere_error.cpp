#include "scene/sphere_error.hpp"

#include <algorithm>
#include <cmath>
#include <span>

namespace ts {

namespace {

glm::dvec3 toDouble(const Vec3<float>& v) { return {double(v.x), double(v.y), double(v.z)}; }

// Closest point of segment ab to p.
glm::dvec3 closestOnSegment(const glm::dvec3& p, const glm::dvec3& a, const glm::dvec3& b) {
    const glm::dvec3 ab = b - a;
    const double len2 = glm::dot(ab, ab);
    const double t = len2 > 0.0 ? std::clamp(glm::dot(p - a, ab) / len2, 0.0, 1.0) : 0.0;
    return a + ab * t;
}

// Distance from p to triangle abc: to the foot of the perpendicular if it falls inside,
// else to the nearest edge.
double distanceToTriangle(const glm::dvec3& p, const glm::dvec3& a, const glm::dvec3& b, const glm::dvec3& c) {
    const glm::dvec3 n = glm::cross(b - a, c - a);
    const double n2 = glm::dot(n, n);
    if (n2 > 0.0) {
        const glm::dvec3 foot = p - n * (glm::dot(p - a, n) / n2);
        const double wa = glm::dot(glm::cross(c - b, foot - b), n), wb = glm::dot(glm::cross(a - c, foot - c), n),
                     wc = glm::dot(glm::cross(b - a, foot - a), n);
        if (wa >= 0.0 && wb >= 0.0 && wc >= 0.0) return glm::length(p - foot);
    }
    return std::min({glm::length(p - closestOnSegment(p, a, b)), glm::length(p - closestOnSegment(p, b, c)),
                     glm::length(p - closestOnSegment(p, c, a))});
}

}  // namespace

SphereGeometryError sphereGeometryError(const MagicSphere& sphere, float tessFactor) {
    SphereGeometryError e;
    const MagicSphereDS ds = sphere.domainStage(glm::mat4(1.0f));
    const MagicSphereHull hull{tessFactor};
    const glm::dvec3 centre(sphere.centre);
    const double r = double(sphere.radius);
    const std::vector<glm::vec3>& cube = MagicSphere::cubePatches();
    // RMS by quadrature: each triangle split into kSplit^2 congruent sub-triangles, the
    // error at each one's centroid standing for it (the error is smooth and the
    // triangles small, so this converges as kSplit^-2; 8 is ample for a report).
    constexpr int kSplit = 8;
    double weightedSquares = 0.0, area = 0.0;
    TessellatedPatch tess;
    for (size_t face = 0; face + 4 <= cube.size(); face += 4) {
        SphereControlPoint patch[4];
        for (size_t i = 0; i < 4; ++i) patch[i].position = {cube[face + i].x, cube[face + i].y, cube[face + i].z};
        const std::span<const SphereControlPoint> points(patch, 4);
        if (!tessellateQuad(hull.patchConstant(points, points), sphere.partitioning,
                            MagicSphereHull::kOutputTopology, tess))
            continue;
        std::vector<glm::dvec3> positions;
        for (const DomainPoint& d : tess.points) positions.push_back(toDouble(ds.surface(points, d).position));
        for (size_t t = 0; t + 2 < tess.indices.size(); t += 3) {
            const glm::dvec3 a = positions[tess.indices[t]], b = positions[tess.indices[t + 1]],
                             c = positions[tess.indices[t + 2]];
            ++e.triangles;
            e.maxRadial = std::max(e.maxRadial, r - distanceToTriangle(centre, a, b, c));  // deepest point
            for (const glm::dvec3& v : {a, b, c}) e.maxRadial = std::max(e.maxRadial, glm::length(v - centre) - r);
            const double triangleArea = 0.5 * glm::length(glm::cross(b - a, c - a));
            const double subArea = triangleArea / double(kSplit * kSplit);
            // Sub-triangle centroids in barycentric steps of 1/kSplit: upright ones at
            // (i + 1/3, j + 1/3), inverted ones at (i + 2/3, j + 2/3).
            for (int i = 0; i < kSplit; ++i)
                for (int j = 0; i + j < kSplit; ++j)
                    for (int inverted = 0; inverted < (i + j + 1 < kSplit ? 2 : 1); ++inverted) {
                        const double o = inverted ? 2.0 / 3.0 : 1.0 / 3.0;
                        const double u = (double(i) + o) / kSplit, v = (double(j) + o) / kSplit;
                        const glm::dvec3 p = a + (b - a) * u + (c - a) * v;
                        const double d = glm::length(p - centre) - r;
                        weightedSquares += d * d * subArea;
                    }
            area += triangleArea;
        }
    }
    e.rmsRadial = area > 0.0 ? std::sqrt(weightedSquares / area) : 0.0;
    return e;
}

}  // namespace ts
