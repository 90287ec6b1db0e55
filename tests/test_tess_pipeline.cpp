// Tests for tessellated draws (raster/tess_pipeline.hpp) and the magic sphere
// (stages/magic_sphere_stages.hpp, scene/magic_sphere.hpp): vertex -> hull ->
// tessellator -> domain -> raster. Analytic checks against the true sphere in double
// (radius, chord error, silhouette coverage, normals), bit-exact watertightness,
// the extremes of the factors and of the geometry, and determinism.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cfloat>
#include <cmath>
#include <cstring>
#include <limits>
#include <map>
#include <random>
#include <tuple>
#include <vector>

#include <glm/glm.hpp>

#include "raster/tess_pipeline.hpp"
#include "scene/magic_sphere.hpp"
#include "stages/tess_colour_shader.hpp"
#include "stages/tess_normal_shader.hpp"
#include "tests/test_support.hpp"

using namespace ts;

namespace {

constexpr Partitioning kModes[] = {Partitioning::Integer, Partitioning::Pow2, Partitioning::FractionalOdd,
                                   Partitioning::FractionalEven};
const float kInf = std::numeric_limits<float>::infinity();
const float kNaN = std::numeric_limits<float>::quiet_NaN();

glm::dvec3 toD(const Vec3<float>& v) { return {v.x, v.y, v.z}; }

std::vector<SphereControlPoint> cubeControlPoints() {
    std::vector<SphereControlPoint> cps;
    for (const glm::vec3& p : MagicSphere::cubePatches()) cps.push_back(MagicSphereVS{}(p));
    return cps;
}

// One face: the tessellator's output and the domain stage's surface at each point,
// computed exactly as drawPatches does (same functions, same order).
struct FaceSurface {
    TessellatedPatch tess;
    std::vector<MagicSphereDS::Surface> surface;
    std::vector<MagicSphereVaryings<float>> out;
};

// The cube's patches with its 8 corners moved at random (each corner keeps one value
// for the three faces that share it): corners that are not small dyadic numbers, so
// that a*(1-t) + b*t rounds and only a symmetric formula stays watertight.
std::vector<SphereControlPoint> perturbedControlPoints(unsigned seed) {
    std::mt19937 rng(seed);
    std::uniform_real_distribution<float> jitter(0.55f, 1.45f);
    std::map<std::tuple<float, float, float>, Vec3<float>> moved;
    std::vector<SphereControlPoint> cps;
    for (const glm::vec3& p : MagicSphere::cubePatches()) {
        auto [it, fresh] = moved.try_emplace({p.x, p.y, p.z}, Vec3<float>{});
        if (fresh) it->second = {p.x * jitter(rng), p.y * jitter(rng), p.z * jitter(rng)};
        cps.push_back({it->second});
    }
    return cps;
}

std::vector<FaceSurface> tessellateSphere(const MagicSphere& sphere, float factor, Partitioning mode,
                                          const glm::mat4& viewProjection = glm::mat4(1.0f),
                                          const std::vector<SphereControlPoint>& cps = cubeControlPoints()) {
    const MagicSphereDS ds = sphere.domainStage(viewProjection);
    const MagicSphereHull hs{factor};
    std::vector<FaceSurface> faces(6);
    for (size_t f = 0; f < 6; ++f) {
        const std::span<const SphereControlPoint> patch(cps.data() + 4 * f, 4);
        const QuadTessFactors factors = hs.patchConstant(patch, patch);
        if (!tessellateQuad(factors, mode, MagicSphereHull::kOutputTopology, faces[f].tess)) continue;
        for (const DomainPoint& d : faces[f].tess.points) {
            faces[f].surface.push_back(ds.surface(patch, d));
            faces[f].out.push_back(ds(patch, factors, d));
        }
    }
    return faces;
}

// Closest point of triangle abc to p (Voronoi regions of the vertices, the edges, the
// face), in double: the deepest point of a flat triangle below the sphere.
glm::dvec3 closestOnTriangle(const glm::dvec3& p, const glm::dvec3& a, const glm::dvec3& b, const glm::dvec3& c) {
    const glm::dvec3 ab = b - a, ac = c - a, ap = p - a;
    const double d1 = glm::dot(ab, ap), d2 = glm::dot(ac, ap);
    if (d1 <= 0 && d2 <= 0) return a;
    const glm::dvec3 bp = p - b;
    const double d3 = glm::dot(ab, bp), d4 = glm::dot(ac, bp);
    if (d3 >= 0 && d4 <= d3) return b;
    const double vc = d1 * d4 - d3 * d2;
    if (vc <= 0 && d1 >= 0 && d3 <= 0) return a + ab * (d1 / (d1 - d3));
    const glm::dvec3 cp = p - c;
    const double d5 = glm::dot(ab, cp), d6 = glm::dot(ac, cp);
    if (d6 >= 0 && d5 <= d6) return c;
    const double vb = d5 * d2 - d1 * d6;
    if (vb <= 0 && d2 >= 0 && d6 <= 0) return a + ac * (d2 / (d2 - d6));
    const double va = d3 * d6 - d5 * d4;
    if (va <= 0 && d4 - d3 >= 0 && d5 - d6 >= 0) return b + (c - b) * ((d4 - d3) / ((d4 - d3) + (d5 - d6)));
    const double denom = 1.0 / (va + vb + vc);
    return a + ab * (vb * denom) + ac * (vc * denom);
}

double chordAngle(const glm::dvec3& a, const glm::dvec3& b, const glm::dvec3& centre) {
    const glm::dvec3 da = glm::normalize(a - centre), db = glm::normalize(b - centre);
    return 2.0 * std::asin(std::min(1.0, glm::length(da - db) / 2.0));
}

struct ChordError {
    double maxAngle = 0;          // largest angle a triangle edge subtends at the centre
    double maxEdgeSagitta = 0;    // largest r - |midpoint - c| over edges
    double maxTriangleDepth = 0;  // largest r - min |p - c| over triangles (exact)
    double maxOutside = 0;        // largest |vertex - c| - r
};

// The radial error of the tessellated sphere against the true one, in double, and a
// check of every edge and triangle against its own chord bound (see the test).
ChordError chordError(const std::vector<FaceSurface>& faces, const glm::dvec3& c, double r) {
    ChordError e;
    const double tol = 1e-6 * r;  // float positions: a few ulp of r, far below this
    for (const FaceSurface& face : faces)
        for (size_t t = 0; t < face.tess.indices.size(); t += 3) {
            const glm::dvec3 p[3] = {toD(face.surface[face.tess.indices[t]].position),
                                     toD(face.surface[face.tess.indices[t + 1]].position),
                                     toD(face.surface[face.tess.indices[t + 2]].position)};
            double longest = 0;
            for (int i = 0; i < 3; ++i) {
                const glm::dvec3 &a = p[i], &b = p[(i + 1) % 3];
                const double theta = chordAngle(a, b, c);
                const double sagitta = r - glm::length((a + b) * 0.5 - c);
                // A chord subtending theta has its midpoint at r cos(theta/2).
                REQUIRE(std::abs(sagitta - r * (1.0 - std::cos(theta / 2.0))) <= tol);
                e.maxAngle = std::max(e.maxAngle, theta);
                e.maxEdgeSagitta = std::max(e.maxEdgeSagitta, sagitta);
                e.maxOutside = std::max(e.maxOutside, glm::length(a - c) - r);
                longest = std::max(longest, glm::length(a - b));
            }
            const double depth = r - glm::length(closestOnTriangle(c, p[0], p[1], p[2]) - c);
            // Deepest point of an inscribed triangle with longest edge l:
            // r^2 - min|p - c|^2 <= l^2 / 3 (derivation in the test case).
            REQUIRE(depth <= r - std::sqrt(r * r - longest * longest / 3.0) + tol);
            e.maxTriangleDepth = std::max(e.maxTriangleDepth, depth);
        }
    return e;
}

struct Frame {
    ColorTarget color;
    DepthTarget depth;
    DrawStats stats;
    TessStats tess;
};

Frame renderScene(const MagicSphereScene& scene, float factor, SphereView view, int width = 640, int height = 360,
                  int threads = 2, ShadePath path = ShadePath::Simd) {
    Frame f{ColorTarget(width, height), DepthTarget(width, height), {}, {}};
    MagicSphereScene keepingDepth = scene;  // the checks read the depth too
    keepingDepth.storeDepth = DepthStore::Keep;
    test::withThreads(threads, [&] {
        Pipeline pipeline;
        f.stats = keepingDepth.render(pipeline, f.color, f.depth, factor, view, path, &f.tess);
    });
    return f;
}

bool allFinite(const Frame& f) {
    for (const Rgba& p : f.color.texels())
        if (!std::isfinite(p.r) || !std::isfinite(p.g) || !std::isfinite(p.b) || !std::isfinite(p.a)) return false;
    for (float d : f.depth.values())
        if (!std::isfinite(d)) return false;
    return true;
}

bool untouched(const Frame& f) {
    for (const Rgba& p : f.color.texels())
        if (!(p == Rgba{0, 0, 0, 1})) return false;
    for (float d : f.depth.values())
        if (d != 1.0f) return false;
    return true;
}

// The camera's ray through pixel centre (x + 0.5, y + 0.5), in double.
struct Rays {
    glm::dvec3 eye, forward, right, up;
    double tanHalf, aspect;
    int width, height;
    Rays(const Camera& cam, int w, int h) : width(w), height(h) {
        eye = glm::dvec3(cam.eye);
        forward = glm::normalize(glm::dvec3(cam.target) - eye);
        right = glm::normalize(glm::cross(forward, glm::dvec3(cam.up)));
        up = glm::cross(right, forward);
        tanHalf = std::tan(glm::radians(double(cam.fovYDegrees)) / 2.0);
        aspect = double(w) / double(h);
    }
    glm::dvec3 direction(int x, int y) const {
        const double nx = (x + 0.5) / width * 2.0 - 1.0, ny = 1.0 - (y + 0.5) / height * 2.0;
        return glm::normalize(forward + right * (nx * tanHalf * aspect) + up * (ny * tanHalf));
    }
    // A pixel step moves the ray's point on the plane at distance 1 by this much; the
    // angle between two rays is at most their distance on that plane (the plane lies
    // outside the unit sphere of directions, so projecting onto it only shrinks).
    double tanPerPixel() const { return 2.0 * tanHalf / height; }
};

}  // namespace

// -------------------------------------------------------------------------------------

TEST_CASE("every sphere vertex lies at the radius", "[tess][sphere]") {
    // |p - c| in double from the float output. normalize: dot (3 roundings), sqrt,
    // 1/x and the product give |n| = 1 within 3.5 units of 2^-24; * radius adds half
    // a unit, + centre rounds each coordinate by half an ulp of |c| + r. So
    //   | |p - c| - r | <= 4 eps r + eps (max|c_i| + r),  eps = FLT_EPSILON = 2^-23.
    for (const auto& [centre, radius] : {std::pair{glm::vec3(0.0f), 1.0f}, std::pair{glm::vec3(1.6f, 0.0f, 0.6f), 0.6f},
                                         std::pair{glm::vec3(-3.0f, 2.0f, 7.0f), 100.0f}}) {
        MagicSphere sphere;
        sphere.centre = centre;
        sphere.radius = radius;
        const double maxC = std::max({std::abs(centre.x), std::abs(centre.y), std::abs(centre.z)});
        const double bound = 4.0 * FLT_EPSILON * radius + FLT_EPSILON * (maxC + radius);
        for (Partitioning mode : kModes)
            for (float factor : {1.0f, 2.0f, 3.0f, 5.0f, 7.5f, 16.0f, 33.3f, 64.0f}) {
                double worst = 0;
                for (const FaceSurface& face : tessellateSphere(sphere, factor, mode))
                    for (const auto& s : face.surface) {
                        worst = std::max(worst, std::abs(glm::length(toD(s.position) - glm::dvec3(centre)) - radius));
                        REQUIRE(std::abs(glm::length(toD(s.normal)) - 1.0) <= 4.0 * FLT_EPSILON);
                    }
                INFO("radius " << radius << " factor " << factor << " worst " << worst << " bound " << bound);
                CHECK(worst <= bound);
            }
    }
}

TEST_CASE("the radial error falls with F as the chord bound predicts", "[tess][sphere]") {
    // The shape is flat triangles with their vertices on the sphere. A chord whose ends
    // subtend theta at the centre has its midpoint at r cos(theta/2): sagitta
    // r (1 - cos(theta/2)). Inside a triangle it can go deeper: the triangle's plane
    // cuts the sphere in a circle of radius rho through its vertices, |p - c|^2 =
    // r^2 - rho^2 + q^2 with q the distance from the circle's centre. If the triangle
    // holds that centre (acute), q = 0 and rho <= l / sqrt(3) (the angle opposite the
    // longest edge l is >= 60 deg); else the nearest point is on the longest edge and
    // rho^2 - q^2 = (l/2)^2. Either way r - min|p - c| <= r - sqrt(r^2 - l^2/3).
    // chordError() checks both per edge and per triangle.
    //
    // A priori: with integer partitioning every edge and inside factor F gives a
    // uniform F x F grid on the face (half-size h), whose longest triangle edges are
    // cell diagonals, s = 2 sqrt(2) h / F. A segment of length s at distance >= h from
    // the centre subtends at most 2 atan(s / 2h), reached when the segment is centred
    // on the foot of the perpendicular (the face centre). So for every F
    //   theta <= 2 atan(sqrt(2) / F),  sagitta <= r (1 - 1 / sqrt(1 + 2 / F^2)),
    // and the bound is reached for odd F, whose centre cell is centred on the face
    // centre (F = 1: the face diagonal, sagitta r (1 - 1/sqrt(3)), the cube's inscribed
    // sphere). For even F a grid point sits on the face centre and the widest diagonal
    // starts there: theta = atan(2 sqrt(2) / F). Both give sagitta ~ r / F^2.
    const MagicSphere sphere;
    const glm::dvec3 c(sphere.centre);
    const double r = sphere.radius;
    auto predictedAngle = [](int factor) {
        const double f = factor;
        return factor % 2 ? 2.0 * std::atan(std::sqrt(2.0) / f) : std::atan(2.0 * std::sqrt(2.0) / f);
    };
    double previous = std::numeric_limits<double>::infinity();
    for (int factor : {1, 2, 3, 4, 5, 6, 8, 12, 15, 16, 24, 32, 48, 63, 64}) {
        const ChordError e = chordError(tessellateSphere(sphere, float(factor), Partitioning::Integer), c, r);
        const double f = factor;
        const double thetaBound = 2.0 * std::atan(std::sqrt(2.0) / f);
        const double sagittaBound = r * (1.0 - 1.0 / std::sqrt(1.0 + 2.0 / (f * f)));
        const double theta = predictedAngle(factor), sagitta = r * (1.0 - std::cos(theta / 2.0));
        INFO("F " << factor << " angle " << e.maxAngle << " predicted " << theta << " bound " << thetaBound
                  << ", sagitta " << e.maxEdgeSagitta << " predicted " << sagitta << " bound " << sagittaBound
                  << ", triangle depth " << e.maxTriangleDepth);
        // 16.16 domain coordinates: each end of a cell is rounded by <= 2^-17 of the
        // face, so a cell side of 1/F is off by <= 2^-16, relative F * 2^-16; the angle
        // scales with it and the sagitta with its square.
        const double fixedRel = f / 65536.0 + 1e-6;
        CHECK(e.maxAngle <= thetaBound * (1.0 + fixedRel));
        CHECK(e.maxEdgeSagitta <= sagittaBound * (1.0 + 2.0 * fixedRel) + 1e-6 * r);
        CHECK(e.maxAngle == Approx(theta).epsilon(fixedRel));
        CHECK(e.maxEdgeSagitta == Approx(sagitta).epsilon(2.0 * fixedRel).margin(1e-6 * r));
        CHECK(e.maxTriangleDepth < previous);
        CHECK(e.maxOutside <= 1e-6 * r);
        previous = e.maxTriangleDepth;
    }
}

TEST_CASE("the triangles face outward with the hull's output topology", "[tess][sphere]") {
    const MagicSphere sphere;
    const glm::dvec3 c(sphere.centre);
    for (Partitioning mode : kModes)
        for (float factor : {1.0f, 4.0f, 6.5f, 64.0f})
            for (const FaceSurface& face : tessellateSphere(sphere, factor, mode))
                for (size_t t = 0; t < face.tess.indices.size(); t += 3) {
                    const glm::dvec3 a = toD(face.surface[face.tess.indices[t]].position),
                                     b = toD(face.surface[face.tess.indices[t + 1]].position),
                                     d = toD(face.surface[face.tess.indices[t + 2]].position);
                    REQUIRE(glm::dot(glm::cross(b - a, d - a), (a + b + d) / 3.0 - c) > 0.0);
                }
}

TEST_CASE("points on shared cube edges are bit-identical from both faces", "[tess][sphere][watertight]") {
    // The B5 cube (corners +-1, where any formula is exact) and randomly moved corners.
    // Key: the bits of the world position and of the clip position. A boundary point
    // seen by two faces (edge) or three (corner) must give the same key from each; a
    // one-bit difference splits it into keys seen by one face only.
    const MagicSphere sphere;
    const MagicSphereScene scene;
    const glm::mat4 vp = scene.camera.projection(16.0f / 9.0f) * scene.camera.view();
    for (unsigned seed : {0u, 1u, 2u, 3u})
        for (Partitioning mode : kModes)
            for (float factor : {1.0f, 2.0f, 5.0f, 7.25f, 16.0f, 31.9f, 64.0f}) {
                std::map<std::vector<uint32_t>, std::vector<int>> seenBy;
                size_t boundaryPoints = 0;
                const std::vector<SphereControlPoint> cps = seed ? perturbedControlPoints(seed) : cubeControlPoints();
                const auto faces = tessellateSphere(sphere, factor, mode, vp, cps);
                for (int f = 0; f < 6; ++f)
                    for (size_t i = 0; i < faces[size_t(f)].tess.points.size(); ++i) {
                        const DomainPoint& d = faces[size_t(f)].tess.points[i];
                        if (d.u != 0.0f && d.u != 1.0f && d.v != 0.0f && d.v != 1.0f) continue;
                        ++boundaryPoints;
                        float values[7];
                        std::memcpy(values, &faces[size_t(f)].surface[i].position, 3 * sizeof(float));
                        std::memcpy(values + 3, &faces[size_t(f)].out[i].svPosition, 4 * sizeof(float));
                        std::vector<uint32_t> key(7);
                        std::memcpy(key.data(), values, sizeof(values));
                        seenBy[key].push_back(f);
                    }
                // A face with n segments per edge has 4n boundary points (corners once); n is
                // the same on all 24 face edges (one factor), so 12 shared edges carry n - 1
                // interior points each.
                const size_t n = boundaryPoints / 24;
                size_t corners = 0, edgePoints = 0;
                for (const auto& [key, faceList] : seenBy) {
                    INFO("seed " << seed << " factor " << factor << ": a boundary point seen by " << faceList.size()
                                 << " face(s)");
                    REQUIRE((faceList.size() == 2 || faceList.size() == 3));
                    (faceList.size() == 3 ? corners : edgePoints) += 1;
                }
                CHECK(corners == 8);
                CHECK(edgePoints == 12 * (n - 1));
            }
}

TEST_CASE("no background pixel inside the silhouette: no cracks at any factor", "[tess][sphere][watertight]") {
    // Exact region: the tessellated surface is star-shaped about the centre (each
    // triangle is the chord of its spherical triangle, and those tile the sphere), its
    // points lie at radius >= r - e with e the exact maximal triangle depth (computed
    // above in double), so it encloses the ball of radius r - e, and it lies inside the
    // ball of radius r (+ float slack). A ray from the eye at angle beta to the centre
    // meets a ball of radius R at distance D iff beta <= asin(R / D). A pixel centre
    // whose ray is 0.5 px (in angle: 0.5 * tanPerPixel, an upper bound) inside the
    // small ball's cone must be covered, whatever the 1/256-px snapping and float
    // projection do; one 0.5 px outside the big ball's cone must not. Back faces are
    // culled, so a crack shows as a background pixel.
    const int W = 640, H = 360;
    for (MagicSphereScene scene : {MagicSphereScene::b5(), MagicSphereScene::b2()}) {
        const glm::dvec3 c(scene.sphere.centre);
        const double r = scene.sphere.radius;
        const Rays rays(scene.camera, W, H);
        const double D = glm::length(c - rays.eye);
        const double margin = 0.5 * rays.tanPerPixel();
        for (float factor : {1.0f, 2.0f, 5.0f, 16.0f, 64.0f}) {
            const double e =
                chordError(tessellateSphere(scene.sphere, factor, Partitioning::Integer), c, r).maxTriangleDepth;
            const double inner = std::asin((r - e - 1e-6 * r) / D), outer = std::asin((r + 1e-6 * r) / D);
            const Frame frame = renderScene(scene, factor, SphereView::Colour, W, H);
            int mustCover = 0, holes = 0, spill = 0;
            for (int y = 0; y < H; ++y)
                for (int x = 0; x < W; ++x) {
                    const double cosBeta = glm::dot(rays.direction(x, y), glm::normalize(c - rays.eye));
                    const double beta = std::acos(std::clamp(cosBeta, -1.0, 1.0));
                    const bool covered = frame.depth.at(x, y) < 1.0f;
                    if (beta <= inner - margin) {
                        ++mustCover;
                        holes += covered ? 0 : 1;
                    }
                    if (beta >= outer + margin) spill += covered ? 1 : 0;
                    if (covered) {
                        // The tess colour shader's contract on every covered pixel.
                        const Rgba p = frame.color.at(x, y);
                        REQUIRE(p.r == scene.sphere.tint.x);
                        REQUIRE(p.g == scene.sphere.tint.y);
                        REQUIRE(p.b == scene.sphere.tint.z);
                        REQUIRE(p.a == frame.depth.at(x, y));
                    }
                }
            INFO("F " << factor << ": " << mustCover << " pixels inside, " << holes << " holes, " << spill
                      << " outside");
            CHECK(mustCover > 1000);
            CHECK(holes == 0);
            CHECK(spill == 0);
        }
    }
}

TEST_CASE("the normal pass shows the sphere's normals", "[tess][sphere]") {
    // At F = 64 every triangle spans at most theta_max = 2 atan(sqrt(2)/64) = 2.5 deg,
    // and interpolating unit normals over it stays within theta_max of the true normal
    // at the hit point of the same ray with the true sphere, for rays well inside the
    // silhouette (beta <= 0.8 alpha: there the polyhedron's and the sphere's hit points
    // are close in direction). Alpha holds the depth.
    const int W = 640, H = 360;
    const MagicSphereScene scene = MagicSphereScene::b2();
    const Frame frame = renderScene(scene, 64.0f, SphereView::Normals, W, H);
    const Rays rays(scene.camera, W, H);
    const glm::dvec3 c(scene.sphere.centre);
    const double r = scene.sphere.radius, D = glm::length(c - rays.eye);
    const double alpha = std::asin(r / D), thetaMax = 2.0 * std::atan(std::sqrt(2.0) / 64.0);
    int checked = 0;
    double worst = 1.0;
    for (int y = 0; y < H; ++y)
        for (int x = 0; x < W; ++x) {
            const glm::dvec3 d = rays.direction(x, y);
            const glm::dvec3 toC = c - rays.eye;
            if (std::acos(glm::dot(d, glm::normalize(toC))) > 0.8 * alpha) continue;
            const double along = glm::dot(d, toC), off2 = glm::dot(toC, toC) - along * along;
            const glm::dvec3 hit = rays.eye + d * (along - std::sqrt(r * r - off2));
            const glm::dvec3 truth = glm::normalize(hit - c);
            const Rgba p = frame.color.at(x, y);
            const glm::dvec3 n(p.r * 2.0 - 1.0, p.g * 2.0 - 1.0, p.b * 2.0 - 1.0);
            worst = std::min(worst, glm::dot(glm::normalize(n), truth));
            REQUIRE(p.a == frame.depth.at(x, y));
            ++checked;
        }
    INFO("worst cos " << worst << " bound " << std::cos(thetaMax));
    CHECK(checked > 10000);
    CHECK(worst >= std::cos(thetaMax));
}

TEST_CASE("tess stats count patches, points and triangles; phases are timed", "[tess][stats]") {
    for (int factor : {1, 3, 16, 64}) {
        const Frame frame = renderScene(MagicSphereScene::b2(), float(factor), SphereView::Normals, 320, 180);
        const uint64_t f = uint64_t(factor);
        CHECK(frame.tess.patches == 6);
        CHECK(frame.tess.culledPatches == 0);
        CHECK(frame.tess.domainPoints == 6 * (f + 1) * (f + 1));
        CHECK(frame.tess.triangles == 12 * f * f);
        CHECK(frame.stats.trianglesIn == 12 * f * f);
        CHECK(frame.stats.verticesShaded == 24);
        CHECK(frame.tess.tessellatorSeconds > 0.0);
        CHECK(frame.tess.domainSeconds > 0.0);
        CHECK(frame.tess.rasterSeconds > 0.0);
        // Seen from outside, a closed convex-ish surface shows about half its faces.
        CHECK(frame.stats.culledBackFace > 0);
        CHECK(frame.stats.trianglesRasterised > 0);
    }
}

TEST_CASE("factors 0, negative and NaN cull every patch: counted, nothing drawn", "[tess][extremes]") {
    for (float factor : {0.0f, -0.0f, -1.0f, -kInf, kNaN})
        for (Partitioning mode : kModes) {
            MagicSphereScene scene;
            scene.sphere.partitioning = mode;
            const Frame frame = renderScene(scene, factor, SphereView::Colour, 320, 180);
            INFO("factor " << factor);
            CHECK(frame.tess.culledPatches == 6);
            CHECK(frame.tess.domainPoints == 0);
            CHECK(frame.tess.triangles == 0);
            CHECK(frame.stats.trianglesIn == 0);
            CHECK(untouched(frame));
        }
}

TEST_CASE("factors Inf, 64.0001 and 1e9 clamp to the maximum: the same image", "[tess][extremes]") {
    for (Partitioning mode : kModes) {
        MagicSphereScene scene;
        scene.sphere.partitioning = mode;
        const float maximum = mode == Partitioning::FractionalOdd ? 63.0f : 64.0f;
        const Frame reference = renderScene(scene, maximum, SphereView::Normals, 320, 180);
        for (float factor : {kInf, 64.0001f, 1e9f, FLT_MAX}) {
            const Frame frame = renderScene(scene, factor, SphereView::Normals, 320, 180);
            INFO("factor " << factor);
            CHECK(frame.tess.triangles == reference.tess.triangles);
            CHECK(test::sameBits(frame.color, reference.color));
            CHECK(test::sameBits(frame.depth, reference.depth));
        }
    }
}

namespace {

// A hull that culls one face (the one whose control points all have x > 0) through a
// NaN edge factor and tessellates the rest with F: per-patch culling in one draw.
struct CullPlusXHull {
    static constexpr TessDomain kDomain = TessDomain::Quad;
    static constexpr Partitioning kPartitioning = Partitioning::Integer;
    static constexpr OutputTopology kOutputTopology = OutputTopology::TriangleCW;
    static constexpr int kOutputControlPoints = 4;
    float tessFactor = 8.0f;
    SphereControlPoint controlPoint(std::span<const SphereControlPoint> in, uint32_t id) const { return in[id]; }
    QuadTessFactors patchConstant(std::span<const SphereControlPoint> in, std::span<const SphereControlPoint>) const {
        bool plusX = true;
        for (const auto& cp : in) plusX &= cp.position.x > 0.0f;
        const float f = tessFactor, e = plusX ? kNaN : f;
        return {{f, e, f, f}, {f, f}};
    }
};

}  // namespace

TEST_CASE("a patch culled by its own factors is counted and the others draw", "[tess][extremes]") {
    const MagicSphereScene scene = MagicSphereScene::b2();
    ColorTarget color(320, 180);
    DepthTarget depth(320, 180);
    const glm::mat4 vp = scene.viewProjection(color);
    Pipeline pipeline;
    TessStats tess;
    const DrawStats stats = drawPatches(pipeline, Targets{&color, &depth}, magicSphereState(),
                                        MagicSphere::cubePatches(), 4, MagicSphereVS{}, CullPlusXHull{},
                                        scene.sphere.domainStage(vp), TessNormalPS{}, &tess);
    CHECK(tess.patches == 6);
    CHECK(tess.culledPatches == 1);
    CHECK(tess.triangles == 5 * 2 * 64);
    CHECK(stats.trianglesIn == 5 * 2 * 64);
}

TEST_CASE("degenerate patches: all control points equal", "[tess][extremes]") {
    const MagicSphereScene scene = MagicSphereScene::b2();
    for (const glm::vec3& p : {glm::vec3(0.0f), glm::vec3(0.3f, -0.2f, 0.1f)}) {
        const std::vector<glm::vec3> cps(24, p);
        ColorTarget color(320, 180);
        DepthTarget depth(320, 180);
        color.clear({0, 0, 0, 1});
        Pipeline pipeline;
        TessStats tess;
        const DrawStats stats =
            drawPatches(pipeline, Targets{&color, &depth}, magicSphereState(), cps, 4, MagicSphereVS{},
                        MagicSphereHull{16.0f}, scene.sphere.domainStage(scene.viewProjection(color)),
                        TessNormalPS{}, &tess);
        // Every point lands on one spot (the centre for p = 0: normalize(0) is 0), so
        // every triangle has zero area.
        CHECK(tess.triangles == 6 * 2 * 256);
        CHECK(stats.trianglesRasterised == 0);
        CHECK(stats.pixelsCovered == 0);
        Frame f{std::move(color), std::move(depth), stats, tess};
        CHECK(untouched(f));
    }
    // A cube flattened onto z = 0: two faces become squares whose points all map to
    // the equator, four become segments; nothing non-finite reaches the target.
    std::vector<glm::vec3> flat = MagicSphere::cubePatches();
    for (glm::vec3& p : flat) p.z = 0.0f;
    Frame f{ColorTarget(320, 180), DepthTarget(320, 180), {}, {}};
    f.color.clear({0, 0, 0, 1});
    Pipeline pipeline;
    PipelineState state = magicSphereState();
    state.raster.cull = CullMode::None;
    f.stats = drawPatches(pipeline, Targets{&f.color, &f.depth}, state, flat, 4, MagicSphereVS{},
                          MagicSphereHull{16.0f}, scene.sphere.domainStage(scene.viewProjection(f.color)),
                          TessNormalPS{}, &f.tess);
    CHECK(allFinite(f));
}

TEST_CASE("patches behind the camera are clipped; no NaN reaches the target", "[tess][extremes]") {
    MagicSphereScene scene = MagicSphereScene::b2();
    const glm::vec3 forward = glm::normalize(scene.camera.target - scene.camera.eye);
    SECTION("wholly behind the eye: every triangle is clipped away") {
        scene.sphere.centre = scene.camera.eye - 3.0f * forward;
        const Frame frame = renderScene(scene, 16.0f, SphereView::Normals, 320, 180);
        CHECK(frame.stats.trianglesIn == 12 * 256);
        CHECK(frame.stats.clippedAway == frame.stats.trianglesIn);
        CHECK(frame.stats.pixelsCovered == 0);
        CHECK(untouched(frame));
    }
    SECTION("through the near plane: cut, finite, depth in alpha") {
        scene.sphere.centre = scene.camera.eye + 0.3f * forward;
        scene.sphere.radius = 0.5f;
        const Frame frame = renderScene(scene, 16.0f, SphereView::Normals, 320, 180);
        CHECK(frame.stats.clipped > 0);
        CHECK(allFinite(frame));
        for (int y = 0; y < 180; ++y)
            for (int x = 0; x < 320; ++x)
                if (frame.depth.at(x, y) < 1.0f) REQUIRE(frame.color.at(x, y).a == frame.depth.at(x, y));
    }
    SECTION("eye inside the sphere, no culling: the inside covers the whole view") {
        scene.sphere.centre = scene.camera.eye;
        Frame f{ColorTarget(320, 180), DepthTarget(320, 180), {}, {}};
        f.color.clear({0, 0, 0, 1});
        PipelineState state = magicSphereState();
        state.raster.cull = CullMode::None;
        Pipeline pipeline;
        f.stats = scene.sphere.drawNormals(pipeline, Targets{&f.color, &f.depth}, state,
                                           scene.viewProjection(f.color), 16.0f, &f.tess);
        CHECK(f.stats.clipped > 0);
        CHECK(f.stats.clippedAway > 0);
        CHECK(allFinite(f));
        CHECK(f.stats.pixelsShaded == 320u * 180u);
    }
}

TEST_CASE("tessellated frames are bit-identical on 1, 2 and 4 threads and both paths", "[tess][threads]") {
    for (Partitioning mode : {Partitioning::Integer, Partitioning::FractionalOdd})
        for (float factor : {7.3f, 16.0f, 64.0f})
            for (SphereView view : {SphereView::Colour, SphereView::Normals}) {
                MagicSphereScene scene;
                scene.sphere.partitioning = mode;
                const Frame one = renderScene(scene, factor, view, 640, 360, 1, ShadePath::Simd);
                CHECK(one.stats.pixelsShaded > 1000);
                for (int threads : {2, 4}) {
                    const Frame many = renderScene(scene, factor, view, 640, 360, threads, ShadePath::Simd);
                    INFO(threads << " threads, factor " << factor << ": "
                                 << test::firstDifference(one.color, many.color));
                    CHECK(test::sameBits(one.color, many.color));
                    CHECK(test::sameBits(one.depth, many.depth));
                    CHECK(one.stats.pixelsShaded == many.stats.pixelsShaded);
                }
                const Frame scalar = renderScene(scene, factor, view, 640, 360, 2, ShadePath::Scalar);
                INFO("scalar: " << test::firstDifference(one.color, scalar.color));
                CHECK(test::sameBits(one.color, scalar.color));
                CHECK(test::sameBits(one.depth, scalar.depth));
            }
}

TEST_CASE("repeated draws reuse scratch and give the same frame", "[tess][threads]") {
    const MagicSphereScene scene = MagicSphereScene::b5();
    Frame a{ColorTarget(320, 180), DepthTarget(320, 180), {}, {}};
    Frame b{ColorTarget(320, 180), DepthTarget(320, 180), {}, {}};
    Pipeline pipeline;
    scene.render(pipeline, a.color, a.depth, 64.0f, SphereView::Normals);
    scene.render(pipeline, b.color, b.depth, 3.0f, SphereView::Normals);  // smaller: stale tails must not leak
    scene.render(pipeline, b.color, b.depth, 64.0f, SphereView::Normals);
    CHECK(test::sameBits(a.color, b.color));
    TessScratch own;
    Frame c{ColorTarget(320, 180), DepthTarget(320, 180), {}, {}};
    c.color.clear({0, 0, 0, 1});
    c.depth.clear(1.0f);
    drawPatches(pipeline, Targets{&c.color, &c.depth}, magicSphereState(), MagicSphere::cubePatches(), 4,
                MagicSphereVS{}, MagicSphereHull{64.0f}, scene.sphere.domainStage(scene.viewProjection(c.color)),
                TessNormalPS{}, nullptr, &own);
    CHECK(test::sameBits(a.color, c.color));
}

namespace {

// The tri domain through the generic API: one flat triangle given in clip space, the
// domain stage the barycentric combination u p0 + v p1 + w p2.
template <class L> struct FlatVaryings {
    Vec4<L> svPosition;
    Vec4<L> colour;
};
struct FlatPS {
    template <class L> Vec4<L> operator()(const FlatVaryings<L>& in) const { return in.colour; }
};
struct PassVS {
    Vec4<float> operator()(const Vec4<float>& p) const { return p; }
};
struct FlatTriHull {
    static constexpr TessDomain kDomain = TessDomain::Tri;
    static constexpr Partitioning kPartitioning = Partitioning::FractionalOdd;
    static constexpr OutputTopology kOutputTopology = OutputTopology::TriangleCW;
    static constexpr int kOutputControlPoints = 3;
    float tessFactor = 7.0f;
    Vec4<float> controlPoint(std::span<const Vec4<float>> in, uint32_t id) const { return in[id]; }
    // Patch constants as a struct: the factors plus a constant the domain stage reads.
    struct Constants {
        TriTessFactors factors;
        float shade;
    };
    Constants patchConstant(std::span<const Vec4<float>>, std::span<const Vec4<float>>) const {
        const float f = tessFactor;
        return {{{f, f, f}, f}, 0.75f};
    }
};
struct FlatTriDS {
    FlatVaryings<float> operator()(std::span<const Vec4<float>> p, const FlatTriHull::Constants& k,
                                   const DomainPoint& d) const {
        const Vec4<float> pos = p[0] * d.u + p[1] * d.v + p[2] * d.w;
        return {pos, {d.u, d.v, d.w, k.shade}};
    }
};

}  // namespace

TEST_CASE("the tri domain: a flat triangle patch covers what the triangle covers", "[tess][tri]") {
    const std::vector<Vec4<float>> patch = {
        {-0.8f, -0.7f, 0.5f, 1.0f}, {0.9f, -0.6f, 0.5f, 1.0f}, {-0.1f, 0.85f, 0.5f, 1.0f}};
    const int W = 200, H = 150;
    PipelineState state;
    state.raster.cull = CullMode::None;
    ColorTarget flat(W, H), tessellated(W, H);
    Pipeline pipeline;
    const std::vector<FlatVaryings<float>> one = {
        {patch[0], {1, 0, 0, 1}}, {patch[1], {1, 0, 0, 1}}, {patch[2], {1, 0, 0, 1}}};
    pipeline.drawTransformed<FlatVaryings<float>>({&flat, nullptr}, state, one, {}, FlatPS{});
    TessStats tess;
    drawPatches(pipeline, Targets{&tessellated, nullptr}, state, patch, 3, PassVS{}, FlatTriHull{}, FlatTriDS{},
                FlatPS{}, &tess);
    TessellatedPatch expected;
    tessellateTri({{7, 7, 7}, 7}, Partitioning::FractionalOdd, OutputTopology::TriangleCW, expected);
    CHECK(tess.domainPoints == expected.points.size());
    CHECK(tess.triangles == expected.indices.size() / 3);
    // Boundary points are snapped to 1/256 px on their own, so a pixel centre within
    // 1/512 px of an edge could flip; none of this triangle's is that close.
    int differ = 0, covered = 0;
    for (int y = 0; y < H; ++y)
        for (int x = 0; x < W; ++x) {
            const bool a = flat.at(x, y).a != 0.0f, b = tessellated.at(x, y).a != 0.0f;
            differ += a != b;
            covered += a;
            if (b) REQUIRE(tessellated.at(x, y).a == 0.75f);
        }
    CHECK(covered > 5000);
    CHECK(differ == 0);
}

TEST_CASE("misuse of drawPatches is a clear check failure; an empty draw is fine", "[tess][extremes]") {
    ColorTarget color(64, 64);
    Pipeline pipeline;
    const PipelineState state = magicSphereState();
    const MagicSpherePositionDS ds{};
    const std::vector<glm::vec3>& cube = MagicSphere::cubePatches();
    CHECK_THROWS_AS(drawPatches(pipeline, Targets{&color, nullptr}, state, cube, 5, MagicSphereVS{},
                                MagicSphereHull{4.0f}, ds, TessColourPS{}),
                    PipelineError);
    CHECK_THROWS_AS(drawPatches(pipeline, Targets{&color, nullptr}, state, cube, 0, MagicSphereVS{},
                                MagicSphereHull{4.0f}, ds, TessColourPS{}),
                    PipelineError);
    CHECK_THROWS_AS(drawPatches(pipeline, Targets{&color, nullptr}, state, cube, 33, MagicSphereVS{},
                                MagicSphereHull{4.0f}, ds, TessColourPS{}),
                    PipelineError);
    TessStats tess;
    const DrawStats stats = drawPatches(pipeline, Targets{&color, nullptr}, state, std::span<const glm::vec3>(), 4,
                                        MagicSphereVS{}, MagicSphereHull{4.0f}, ds, TessColourPS{}, &tess);
    CHECK(tess.patches == 0);
    CHECK(stats.trianglesIn == 0);
}

TEST_CASE("the sphere scene renders both views", "[tess][scene]") {
    ColorTarget color(320, 180);
    DepthTarget depth(320, 180);
    Pipeline pipeline;
    for (SphereView view : {SphereView::Colour, SphereView::Normals}) {
        const DrawStats stats = renderSphereScene(pipeline, color, depth, 16.0f, view, ShadePath::Simd);
        CHECK(stats.pixelsShaded > 500);
        int visible = 0;
        for (int y = 0; y < 180; ++y)
            for (int x = 0; x < 320; ++x) visible += color.at(x, y).a < 1.0f;
        CHECK(visible > 500);
        CHECK(uint64_t(visible) <= stats.pixelsShaded);
    }
}
