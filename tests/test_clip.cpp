// The homogeneous clipper against analytic plane intersections. The reference
// rasteriser shares this clipper, so it is checked here on its own.
#include <catch2/catch.hpp>

#include <cfloat>
#include <cmath>
#include <iterator>
#include <limits>
#include <random>

#include "raster/clip.hpp"

using namespace ts;

TEST_CASE("clipped vertices lie on the plane and on the original edges", "[raster][clip]") {
    std::mt19937 rng(5);
    std::uniform_real_distribution<float> d(-3.0f, 3.0f), wd(-1.0f, 3.0f);
    const ClipPlanes planes = ClipPlanes::forViewport(0, 0, 640, 480);
    for (int trial = 0; trial < 2000; ++trial) {
        ClipPolygon<5> poly;  // position + one attribute that equals x, so interpolation is checkable
        poly.count = 3;
        for (int i = 0; i < 3; ++i) {
            const float w = wd(rng);
            poly.v[size_t(i)] = {d(rng), d(rng), d(rng), w, 0.0f};
            poly.v[size_t(i)][4] = poly.v[size_t(i)][0];
        }
        const ClipPolygon<5> original = poly;
        uint32_t all = 0;
        for (int i = 0; i < 3; ++i) all |= planes.outcode(poly.v[size_t(i)].data());
        clipPolygon(poly, planes, all);
        REQUIRE(poly.count <= ClipPolygon<5>::kMaxVertices);
        for (int i = 0; i < poly.count; ++i) {
            const auto& v = poly.v[size_t(i)];
            for (int p = 0; p < 7; ++p) {
                if (!(all & (1u << p))) continue;
                // Inside every clipped plane, up to float rounding of the intersection.
                CHECK(planes.distance(p, v.data()) >= -1e-5f * (1.0f + std::fabs(v[3]) + std::fabs(v[0])));
            }
            CHECK(v[4] == Approx(v[0]).margin(1e-5));  // attributes interpolate with the position
        }
        if (all == 0) {  // untouched when nothing crosses
            REQUIRE(poly.count == 3);
            for (int i = 0; i < 3; ++i) CHECK(poly.v[size_t(i)] == original.v[size_t(i)]);
        }
    }
}

TEST_CASE("the vector outcode equals the plane-by-plane one, on and off the planes", "[raster][clip]") {
    // outcode() computes the seven distances in one vector; outcodeByPlane() one plane
    // at a time, as the reference rasterisers do. Positions on the planes, at w =
    // kMinClipW, signed zeros, infinities and NaN (0 * Inf in a plane's zero terms)
    // must set the same bits.
    const ClipPlanes planes = ClipPlanes::forViewport(3, -7, 640, 480);
    const float inf = std::numeric_limits<float>::infinity(), nan = std::numeric_limits<float>::quiet_NaN();
    const float special[] = {0.0f, -0.0f, 1.0f, -1.0f, kMinClipW, -kMinClipW, 0.5f * kMinClipW, 1e30f, -1e30f,
                             inf, -inf, nan, FLT_MIN, FLT_MAX, -FLT_MAX};
    std::mt19937 rng(12);
    std::uniform_real_distribution<float> d(-60.0f, 60.0f);
    std::uniform_int_distribution<int> pick(0, int(std::size(special)) - 1), coin(0, 3);
    int outsideSome = 0;
    for (int trial = 0; trial < 20000; ++trial) {
        std::array<float, 4> v{};
        for (float& c : v) c = coin(rng) == 0 ? special[pick(rng)] : d(rng);
        if (coin(rng) == 0) {  // exactly on a side plane: x = xMax * w, from the plane's own coefficients
            const auto& q = planes.plane[3];
            v[0] = q[3] * v[3];
        }
        CAPTURE(v[0], v[1], v[2], v[3]);
        const uint32_t code = planes.outcode(v.data());
        REQUIRE(code == planes.outcodeByPlane(v.data()));
        outsideSome += code != 0;
    }
    CHECK(outsideSome > 1000);  // both kinds of vertex were drawn
    CHECK(outsideSome < 19000);
}

TEST_CASE("a clipped edge shared by two triangles gives the same point from both", "[raster][clip]") {
    const ClipPlanes planes = ClipPlanes::forViewport(0, 0, 100, 100);
    std::mt19937 rng(9);
    std::uniform_real_distribution<float> d(-2.0f, 2.0f);
    for (int trial = 0; trial < 500; ++trial) {
        const std::array<float, 4> a = {d(rng), d(rng), 0.5f, 1.0f}, b = {d(rng), d(rng), -0.7f, 1.0f};
        const std::array<float, 4> c1 = {d(rng), d(rng), 0.3f, 1.0f}, c2 = {d(rng), d(rng), 0.6f, 1.0f};
        ClipPolygon<4> t1, t2;
        t1.count = t2.count = 3;
        t1.v = {a, b, c1};
        t2.v = {b, a, c2};  // the shared edge in the opposite direction
        clipPolygon(t1, planes, 1u);
        clipPolygon(t2, planes, 1u);
        // The point where a-b meets z = 0 appears in both.
        bool found = false;
        for (int i = 0; i < t1.count; ++i)
            for (int j = 0; j < t2.count; ++j)
                if (t1.v[size_t(i)][2] == 0.0f && t1.v[size_t(i)] == t2.v[size_t(j)]) found = true;
        CHECK(found);
    }
}
