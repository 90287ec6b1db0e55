// The FloatV sampler's lane fast paths (raster/texel_lanes.hpp, addressLanes and sampleBoth in
// raster/sampler.hpp, the PCF taps and the point shadow test of stages/shadow_shader.hpp)
// against the float path, bit for bit ("[sampler][lanes]"): the float sample is the
// reference, every FloatV lane must carry exactly its bits, for every texel format
// (RGBA32F, RGBA8, a depth target viewed as R32F), every filter and address mode,
// sizes 1x1 to 2048x2048, and coordinates from texel centres to NaN and FLT_MAX (which
// must fall back to the per-lane path unharmed).
#include <catch2/catch.hpp>

#include <bit>
#include <cfloat>
#include <cmath>
#include <cstdint>
#include <limits>
#include <random>
#include <utility>
#include <vector>

#include "raster/lanes.hpp"
#include "raster/sampler.hpp"
#include "raster/texel_lanes.hpp"
#include "raster/texture.hpp"
#include "stages/shadow_shader.hpp"
#include "tests/test_support.hpp"

using namespace ts;

namespace {

std::uint32_t bits(float f) { return std::bit_cast<std::uint32_t>(f); }

float uniform(std::mt19937& rng, float lo, float hi) { return lo + (hi - lo) * (float(rng() >> 8) * 0x1p-24f); }

// Texel values a render target can hold, with the awkward ones mixed in: -0, denormals,
// huge magnitudes and a quiet NaN (the blend must propagate it the same in both paths).
float texelValue(std::mt19937& rng) {
    static const float odd[] = {-0.0f, 0.0f, 1e-40f, -1e-40f, 1e30f, -1e30f, 1.0f,
                                std::numeric_limits<float>::quiet_NaN()};
    return (rng() % 16 == 0) ? odd[rng() % std::size(odd)] : uniform(rng, -2, 2);
}

Texture2D floatTexture(int w, int h, std::uint32_t seed) {
    std::mt19937 rng(seed);
    std::vector<Rgba> t(size_t(w) * size_t(h));
    for (Rgba& c : t) c = {texelValue(rng), texelValue(rng), texelValue(rng), texelValue(rng)};
    return Texture2D::fromFloat(w, h, std::move(t));
}

// A depth target of random values (the odd ones included) and its R32Float view.
struct DepthTexture {
    DepthTarget target;
    Texture2D view;
    DepthTexture(int w, int h, std::uint32_t seed) : target(w, h) {
        std::mt19937 rng(seed);
        for (int y = 0; y < h; ++y)
            for (int x = 0; x < w; ++x) target.at(x, y) = texelValue(rng);
        view = Texture2D::viewOf(target);
    }
};

// Every lane of the FloatV sample has the bits of the float sample at that lane's uv.
void checkBlock(const Texture2D& t, const Sampler& s, const float (&us)[kLanes], const float (&vs)[kLanes]) {
    const Vec2<FloatV> uv{FloatV([&](auto i) { return us[i]; }), FloatV([&](auto i) { return vs[i]; })};
    const Vec4<FloatV> got = sample(t, s, uv);
    for (int i = 0; i < kLanes; ++i) {
        const Vec4<float> want = sample(t, s, Vec2<float>{us[i], vs[i]});
        INFO("lane " << i << " u " << us[i] << " v " << vs[i] << " size " << t.width() << "x" << t.height());
        CHECK(bits(got.x[i]) == bits(want.x));
        CHECK(bits(got.y[i]) == bits(want.y));
        CHECK(bits(got.z[i]) == bits(want.z));
        CHECK(bits(got.w[i]) == bits(want.w));
    }
}

const float kNaN = std::numeric_limits<float>::quiet_NaN(), kInf = std::numeric_limits<float>::infinity();
const float kSpecials[] = {kNaN, kInf, -kInf, 1e7f, -1e7f, 1e30f, -1e30f, FLT_MAX, -FLT_MAX, 0.0f, -0.0f, 1.0f};

// A coordinate of one of the kinds the test mixes: random in [-3, 3], random in the
// wrap fast path's [-1, 2), an exact texel centre, a texel edge, or a special value.
float coordinate(std::mt19937& rng, int n, int kind) {
    switch (kind) {
    case 0: return uniform(rng, -3, 3);
    case 1: return uniform(rng, -1, 2);
    case 2: return (float(int(rng() % unsigned(3 * n)) - float(n)) + 0.5f) / float(n);
    case 3: return float(int(rng() % unsigned(3 * n + 1)) - n) / float(n);
    default: return kSpecials[rng() % std::size(kSpecials)];
    }
}

}  // namespace

TEST_CASE("FloatV samples equal float samples bit for bit", "[sampler][lanes]") {
    struct Size {
        int w, h;
    };
    const Size size = GENERATE(Size{1, 1}, Size{1, 9}, Size{7, 1}, Size{7, 5}, Size{64, 33}, Size{333, 2},
                               Size{2048, 2048});
    const TexelFormat format = GENERATE(TexelFormat::Rgba32Float, TexelFormat::Rgba8Unorm, TexelFormat::R32Float);
    const bool r32 = format == TexelFormat::R32Float;
    const DepthTexture depth(r32 ? size.w : 1, r32 ? size.h : 1, 11);
    const Texture2D t = format == TexelFormat::Rgba8Unorm   ? test::randomRgba8Texture(size.w, size.h, 11)
                        : format == TexelFormat::R32Float ? depth.view
                                                           : floatTexture(size.w, size.h, 11);
    REQUIRE(t.format() == format);
    const AddressMode modes[] = {AddressMode::Wrap, AddressMode::Clamp, AddressMode::Border};
    std::mt19937 rng(97);
    const int blocks = size.w * size.h > 100000 ? 60 : 200;
    for (Filter f : {Filter::Point, Filter::Bilinear})
        for (AddressMode mu : modes)
            for (AddressMode mv : modes) {
                const Sampler s{f, mu, mv, {0.1f, -0.0f, 0.3f, 0.4f}};
                for (int block = 0; block < blocks; ++block) {
                    // Most blocks use one kind of coordinate in every lane (so the lane
                    // paths run); one in five mixes kinds lane by lane (so they fall back).
                    const int kindU = int(rng() % 5), kindV = int(rng() % 5);
                    const bool mixed = block % 5 == 0;
                    float us[kLanes], vs[kLanes];
                    for (int i = 0; i < kLanes; ++i) {
                        us[i] = coordinate(rng, size.w, mixed ? int(rng() % 5) : kindU);
                        vs[i] = coordinate(rng, size.h, mixed ? int(rng() % 5) : kindV);
                    }
                    checkBlock(t, s, us, vs);
                }
            }
}

TEST_CASE("sampleBoth equals sample() of each texture bit for bit", "[sampler][lanes]") {
    // One size (the footprint shared, formats alike or not) and two heights (no sharing).
    struct Pair {
        Texture2D a, b;
    };
    const int which = GENERATE(0, 1, 2);
    const Pair pair = which == 0   ? Pair{test::randomRgba8Texture(64, 33, 5), test::randomRgba8Texture(64, 33, 6)}
                      : which == 1 ? Pair{test::randomRgba8Texture(64, 33, 5), floatTexture(64, 33, 6)}
                                   : Pair{test::randomRgba8Texture(64, 33, 5), test::randomRgba8Texture(64, 20, 6)};
    const AddressMode modes[] = {AddressMode::Wrap, AddressMode::Clamp, AddressMode::Border};
    std::mt19937 rng(41);
    for (Filter f : {Filter::Point, Filter::Bilinear})
        for (AddressMode mu : modes)
            for (AddressMode mv : modes) {
                const Sampler s{f, mu, mv, {0.1f, -0.0f, 0.3f, 0.4f}};
                for (int block = 0; block < 100; ++block) {
                    const int kindU = int(rng() % 5), kindV = int(rng() % 5);
                    const bool mixed = block % 5 == 0;
                    float us[kLanes], vs[kLanes];
                    for (int i = 0; i < kLanes; ++i) {
                        us[i] = coordinate(rng, 64, mixed ? int(rng() % 5) : kindU);
                        vs[i] = coordinate(rng, 33, mixed ? int(rng() % 5) : kindV);
                    }
                    const Vec2<FloatV> uv{FloatV([&](auto i) { return us[i]; }),
                                          FloatV([&](auto i) { return vs[i]; })};
                    const auto [gotA, gotB] = sampleBoth(pair.a, pair.b, s, uv);
                    for (int i = 0; i < kLanes; ++i) {
                        const Vec2<float> at{us[i], vs[i]};
                        const auto [scalarA, scalarB] = sampleBoth(pair.a, pair.b, s, at);
                        const Vec4<float> wantA = sample(pair.a, s, at), wantB = sample(pair.b, s, at);
                        INFO("pair " << which << " lane " << i << " u " << us[i] << " v " << vs[i]);
                        const Vec4<float> laneA{gotA.x[i], gotA.y[i], gotA.z[i], gotA.w[i]};
                        const Vec4<float> laneB{gotB.x[i], gotB.y[i], gotB.z[i], gotB.w[i]};
                        for (const auto& [got, want] : {std::pair{laneA, wantA}, std::pair{laneB, wantB},
                                                        std::pair{scalarA, wantA}, std::pair{scalarB, wantB}}) {
                            CHECK(bits(got.x) == bits(want.x));
                            CHECK(bits(got.y) == bits(want.y));
                            CHECK(bits(got.z) == bits(want.z));
                            CHECK(bits(got.w) == bits(want.w));
                        }
                    }
                }
            }
}

TEST_CASE("lane addressing equals addressTexel, and takes the lane path in range", "[sampler][lanes]") {
    const int n = GENERATE(1, 2, 5, 64, 2047, 2048, 1 << 24);
    const float fn = float(n);
    // Integer-valued coordinates around every boundary the lane path tests.
    const float probes[] = {-2 * fn, -fn - 1, -fn, -fn + 1, -1, -0.0f, 0, 1, fn - 1, fn, fn + 1, 2 * fn - 1,
                            2 * fn, 2 * fn + 1, 1e7f, -1e7f, 1e30f, -FLT_MAX, FLT_MAX};
    std::mt19937 rng(5);
    for (AddressMode m : {AddressMode::Wrap, AddressMode::Clamp, AddressMode::Border}) {
        for (int trial = 0; trial < 400; ++trial) {
            const bool inRange = trial % 2 == 0;
            float lanes[kLanes];
            for (float& x : lanes)
                x = inRange ? std::floor(uniform(rng, -fn, 2 * fn)) : probes[rng() % std::size(probes)];
            const FloatV i([&](auto k) { return lanes[k]; });
            IntV index;
            const bool taken = detail::addressLanes(i, n, m, index);
            bool allInWrapRange = true;
            for (float x : lanes) allInWrapRange = allInWrapRange && x >= -fn && x < 2 * fn;
            if (m == AddressMode::Clamp || (m == AddressMode::Wrap && allInWrapRange)) CHECK(taken);
            if (m == AddressMode::Border) CHECK(!taken);
            if (!taken) continue;
            for (int k = 0; k < kLanes; ++k) {
                INFO("mode " << int(m) << " n " << n << " x " << lanes[k]);
                CHECK(index[k] == detail::addressTexel(lanes[k], n, m));
            }
        }
    }
}

TEST_CASE("lane fetches equal Texture2D::fetch bit for bit", "[sampler][lanes]") {
    const int w = GENERATE(1, 3, 17, 256), h = GENERATE(1, 4, 9);
    const TexelFormat format = GENERATE(TexelFormat::Rgba32Float, TexelFormat::Rgba8Unorm, TexelFormat::R32Float);
    const DepthTexture depth(w, h, 3);
    const Texture2D t = format == TexelFormat::Rgba8Unorm   ? test::randomRgba8Texture(w, h, 3)
                        : format == TexelFormat::R32Float ? depth.view
                                                           : floatTexture(w, h, 3);
    REQUIRE(t.format() == format);
    std::mt19937 rng(8);
    for (int trial = 0; trial < 200; ++trial) {
        int at[kLanes];
        for (int& a : at) a = (trial % 3 == 0) ? (rng() & 1u ? 0 : w * h - 1) : int(rng() % unsigned(w * h));
        const Vec4<FloatV> got = detail::fetchLanes(t, IntV([&](auto k) { return at[k]; }));
        for (int k = 0; k < kLanes; ++k) {
            const Rgba want = t.fetch(at[k] % w, at[k] / w);
            INFO("texel " << at[k]);
            CHECK(bits(got.x[k]) == bits(want.r));
            CHECK(bits(got.y[k]) == bits(want.g));
            CHECK(bits(got.z[k]) == bits(want.b));
            CHECK(bits(got.w[k]) == bits(want.a));
        }
    }
}

TEST_CASE("UNORM8 to float in lanes is the table's k / 255 for every byte", "[sampler][lanes]") {
    for (int k0 = 0; k0 < 256; k0 += kLanes) {
        const FloatV got = detail::unorm8Lanes(IntV([&](auto i) { return k0 + int(i); }));
        for (int i = 0; i < kLanes; ++i) CHECK(bits(got[i]) == bits(detail::kUnorm8ToFloat[size_t(k0 + i)]));
    }
}

TEST_CASE("PCF 2x2 in lanes equals the float PCF bit for bit", "[sampler][lanes][shadows]") {
    struct Size {
        int w, h;
    };
    const Size size = GENERATE(Size{1, 1}, Size{7, 5}, Size{64, 33}, Size{2048, 2048});
    const bool unorm = GENERATE(false, true);
    const Texture2D map = unorm ? test::randomRgba8Texture(size.w, size.h, 21) : floatTexture(size.w, size.h, 21);
    std::mt19937 rng(31);
    for (int block = 0; block < 400; ++block) {
        float us[kLanes], vs[kLanes], depths[kLanes];
        const int kind = int(rng() % 5);
        for (int i = 0; i < kLanes; ++i) {
            // One block in five mixes kinds lane by lane, specials included.
            us[i] = coordinate(rng, size.w, block % 5 == 0 ? int(rng() % 5) : kind % 4);
            vs[i] = coordinate(rng, size.h, block % 5 == 0 ? int(rng() % 5) : kind % 4);
            depths[i] = rng() % 8 == 0 ? kSpecials[rng() % std::size(kSpecials)] : uniform(rng, -0.5f, 2.5f);
        }
        const float dx = float(int(rng() % 3) - 1), dy = float(int(rng() % 3) - 1);
        // pcf2x2 needs finite texel coordinates (its clamp converts to int), which
        // filteredShadow guarantees by moving lanes outside the map to uv 0.5; do the same.
        for (int i = 0; i < kLanes; ++i) {
            const float x = us[i] * float(size.w) - 0.5f + dx, y = vs[i] * float(size.h) - 0.5f + dy;
            if (!(std::fabs(x) <= FLT_MAX && std::fabs(y) <= FLT_MAX)) us[i] = vs[i] = 0.5f;
        }
        const ShadowCoord<FloatV> lanes{{FloatV([&](auto i) { return us[i]; }), FloatV([&](auto i) { return vs[i]; })},
                                        FloatV([&](auto i) { return depths[i]; }),
                                        MaskV(true)};
        const Vec3<FloatV> got = pcf2x2(map, lanes, kShadowBias, dx, dy);
        for (int i = 0; i < kLanes; ++i) {
            const ShadowCoord<float> one{{us[i], vs[i]}, depths[i], true};
            const Vec3<float> want = pcf2x2(map, one, kShadowBias, dx, dy);
            INFO("lane " << i << " u " << us[i] << " v " << vs[i] << " depth " << depths[i]);
            CHECK(bits(got.x[i]) == bits(want.x));
            CHECK(bits(got.y[i]) == bits(want.y));
            CHECK(bits(got.z[i]) == bits(want.z));
        }
    }
}

namespace {

// Eight world positions for a shadow test, each axis of lane i also in p[axis][i]:
// mostly a floor-like patch in front of the light, now and then a special (NaN, Inf,
// FLT_MAX) that must neither crash the prefetch nor differ.
Vec3<FloatV> randomWorldPositions(std::mt19937& rng, float (&p)[3][kLanes]) {
    for (int i = 0; i < kLanes; ++i)
        for (auto& axis : p) axis[i] = rng() % 16 == 0 ? kSpecials[rng() % std::size(kSpecials)] : uniform(rng, -5, 5);
    return {FloatV([&](auto i) { return p[0][i]; }), FloatV([&](auto i) { return p[1][i]; }),
            FloatV([&](auto i) { return p[2][i]; })};
}

}  // namespace

TEST_CASE("the shadow test in lanes (with its texel prefetch) equals the float test", "[sampler][lanes][shadows]") {
    const int side = GENERATE(1, 37, 2048);
    Light light;
    light.position = {3.0f, 6.0f, 2.0f};
    light.direction = -light.position;
    const ShadowBinding b{floatTexture(side, side, 41), lightViewProjection(light), {}, {}};  // colour map only
    std::mt19937 rng(43);
    for (int block = 0; block < 1000; ++block) {
        float p[3][kLanes];
        const Vec3<FloatV> lanes = randomWorldPositions(rng, p);
        const ShadowSample<FloatV> got = shadowTest(b, lanes, kShadowBias);
        for (int i = 0; i < kLanes; ++i) {
            const ShadowSample<float> want = shadowTest(b, Vec3<float>{p[0][i], p[1][i], p[2][i]}, kShadowBias);
            INFO("lane " << i << " p " << p[0][i] << " " << p[1][i] << " " << p[2][i]);
            CHECK(bool(got.lit[i]) == want.lit);
            CHECK(bits(got.tint.x[i]) == bits(want.tint.x));
            CHECK(bits(got.tint.y[i]) == bits(want.tint.y));
            CHECK(bits(got.tint.z[i]) == bits(want.tint.z));
        }
    }
}

TEST_CASE("a depth view fetches (d, 0, 0, 1) from the depth target's own storage", "[sampler][lanes][texture]") {
    DepthTarget target(5, 3);
    target.at(4, 2) = 0.375f;
    target.at(0, 0) = -0.0f;
    const Texture2D view = Texture2D::viewOf(target);
    CHECK(view.format() == TexelFormat::R32Float);
    CHECK(view.r32Texels() == target.values().data());
    CHECK(view.width() == 5);
    CHECK(view.height() == 3);
    CHECK(view.fetch(4, 2) == Rgba{0.375f, 0.0f, 0.0f, 1.0f});
    CHECK(bits(view.fetch(0, 0).r) == bits(-0.0f));
    target.at(1, 1) = 0.5f;  // a view, not a copy
    CHECK(view.fetch(1, 1).r == 0.5f);
}

namespace {

// A shadow map as the scene keeps it (ShadowMap's promise): random depths, alpha = the
// depth's bits, rgb = (1, 1, 1) outside `tinted` and a random tint (some of it odd
// values, some of it white) inside.
struct PromisedMap {
    ColorTarget colour;
    DepthTarget depth;
    ScreenRect tinted;
    PromisedMap(int side, const ScreenRect& rect, std::uint32_t seed)
        : colour(side, side), depth(side, side), tinted(rect) {
        std::mt19937 rng(seed);
        for (int y = 0; y < side; ++y)
            for (int x = 0; x < side; ++x) {
                const float d = rng() % 8 == 0 ? 1.0f : uniform(rng, 0.0f, 1.0f);
                depth.at(x, y) = d;
                colour.at(x, y) = {1.0f, 1.0f, 1.0f, d};
                if (rect.contains(x, y) && rng() % 8 != 0)
                    colour.at(x, y) = {texelValue(rng), texelValue(rng), texelValue(rng), d};
            }
    }
};

}  // namespace

TEST_CASE("the point shadow lookup through a depth view and tint rectangle equals the colour map's",
          "[sampler][lanes][shadows]") {
    const int side = GENERATE(1, 2, 37, 2048);
    // Empty, one texel, an inner block, a block touching the far edges, the whole map.
    const int r = GENERATE(0, 1, 2, 3, 4);
    const ScreenRect rects[] = {{},
                                {side / 2, side / 3, side / 2 + 1, side / 3 + 1},
                                {side / 5, side / 4, side / 2 + 1, (3 * side) / 4 + 1},
                                {side / 3, side / 2, side, side},
                                {0, 0, side, side}};
    const PromisedMap m(side, rects[r], 71);
    const Texture2D colourOnly = Texture2D::viewOf(m.colour);
    Light light;
    light.position = {3.0f, 6.0f, 2.0f};
    light.direction = -light.position;
    const ShadowBinding reference{colourOnly, lightViewProjection(light), {}, {}};
    const ShadowBinding fast{colourOnly, lightViewProjection(light), Texture2D::viewOf(m.depth), m.tinted};
    std::mt19937 rng(73);
    auto checkTexel = [&](const ShadowTexel<float>& got, const ShadowTexel<float>& want) {
        CHECK(bits(got.depth) == bits(want.depth));
        CHECK(bits(got.tint.x) == bits(want.tint.x));
        CHECK(bits(got.tint.y) == bits(want.tint.y));
        CHECK(bits(got.tint.z) == bits(want.tint.z));
    };
    CAPTURE(side, r);
    SECTION("the texel at uv, lanes and float") {
        for (int block = 0; block < 1500; ++block) {
            const int kindU = int(rng() % 5), kindV = int(rng() % 5);
            float us[kLanes], vs[kLanes];
            for (int i = 0; i < kLanes; ++i) {
                us[i] = coordinate(rng, side, block % 5 == 0 ? int(rng() % 5) : kindU);
                vs[i] = coordinate(rng, side, block % 5 == 0 ? int(rng() % 5) : kindV);
            }
            const Vec2<FloatV> uv{FloatV([&](auto i) { return us[i]; }), FloatV([&](auto i) { return vs[i]; })};
            const ShadowTexel<FloatV> lanes = pointShadowTexel(fast, uv);
            for (int i = 0; i < kLanes; ++i) {
                INFO("lane " << i << " u " << us[i] << " v " << vs[i]);
                const ShadowTexel<float> want = pointShadowTexel(reference, Vec2<float>{us[i], vs[i]});
                checkTexel(pointShadowTexel(fast, Vec2<float>{us[i], vs[i]}), want);
                checkTexel({lanes.depth[i], {lanes.tint.x[i], lanes.tint.y[i], lanes.tint.z[i]}}, want);
            }
        }
    }
    SECTION("the shadow test at world positions, lanes and float") {
        for (int block = 0; block < 1000; ++block) {
            float p[3][kLanes];
            const Vec3<FloatV> lanes = randomWorldPositions(rng, p);
            const ShadowSample<FloatV> got = shadowTest(fast, lanes, kShadowBias);
            for (int i = 0; i < kLanes; ++i) {
                const Vec3<float> at{p[0][i], p[1][i], p[2][i]};
                const ShadowSample<float> want = shadowTest(reference, at, kShadowBias);
                const ShadowSample<float> one = shadowTest(fast, at, kShadowBias);
                INFO("lane " << i << " p " << p[0][i] << " " << p[1][i] << " " << p[2][i]);
                CHECK(bool(got.lit[i]) == want.lit);
                CHECK(one.lit == want.lit);
                CHECK(bits(got.tint.x[i]) == bits(want.tint.x));
                CHECK(bits(got.tint.y[i]) == bits(want.tint.y));
                CHECK(bits(got.tint.z[i]) == bits(want.tint.z));
                CHECK(bits(one.tint.x) == bits(want.tint.x));
                CHECK(bits(one.tint.y) == bits(want.tint.y));
                CHECK(bits(one.tint.z) == bits(want.tint.z));
            }
        }
    }
}
