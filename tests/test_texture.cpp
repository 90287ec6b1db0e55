// Tests for textures, samplers, image files and the procedural floor ("[texture]").
// The sampler is checked against a double-precision reference of the same D3D11
// formula with a derived error bound, the FloatV path against the float path bit for
// bit, and the file round trips for exactness; errors must name the offending path.
#include <catch2/catch.hpp>

#include <unistd.h>

#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include "raster/lanes.hpp"
#include "raster/sampler.hpp"
#include "raster/target.hpp"
#include "raster/texture.hpp"
#include "scene/errors.hpp"
#include "scene/floor_textures.hpp"
#include "scene/image_io.hpp"
#include "tests/test_support.hpp"

using namespace ts;
namespace fs = std::filesystem;

namespace {

// Uniform float in [lo, hi) from 24 random bits: independent of the library's
// distribution implementations, so the inputs are the same everywhere.
float uniform(std::mt19937& rng, float lo, float hi) {
    return lo + (hi - lo) * (float(rng() >> 8) * 0x1p-24f);
}

std::uint32_t bits(float f) { return std::bit_cast<std::uint32_t>(f); }

bool sameBits(const Rgba& a, const Rgba& b) {
    return bits(a.r) == bits(b.r) && bits(a.g) == bits(b.g) && bits(a.b) == bits(b.b) && bits(a.a) == bits(b.a);
}
Rgba toRgba(const Vec4<float>& v) { return {v.x, v.y, v.z, v.w}; }

Texture2D randomFloatTexture(int w, int h, std::uint32_t seed) {
    std::mt19937 rng(seed);
    std::vector<Rgba> t(size_t(w) * size_t(h));
    for (Rgba& c : t) c = {uniform(rng, 0, 1), uniform(rng, 0, 1), uniform(rng, 0, 1), uniform(rng, 0, 1)};
    return Texture2D::fromFloat(w, h, std::move(t));
}

// ---- the reference: the same formula in double, integers for addressing ----------

long long refAddress(long long i, int n, AddressMode m) {
    switch (m) {
    case AddressMode::Wrap: return ((i % n) + n) % n;
    case AddressMode::Clamp: return i < 0 ? 0 : (i >= n ? n - 1 : i);
    case AddressMode::Border: return (i >= 0 && i < n) ? i : -1;
    }
    return 0;
}

std::array<double, 4> refTap(const Texture2D& t, const Sampler& s, long long x, long long y) {
    const long long ax = refAddress(x, t.width(), s.addressU), ay = refAddress(y, t.height(), s.addressV);
    const Rgba c = (ax < 0 || ay < 0) ? s.border : t.fetch(int(ax), int(ay));
    return {c.r, c.g, c.b, c.a};
}

std::array<double, 4> refBilinear(const Texture2D& t, const Sampler& s, float u, float v) {
    // Exact: a 24-bit u times an integer W < 2^14 fits a double's 53 bits.
    const double x = double(u) * t.width() - 0.5, y = double(v) * t.height() - 0.5;
    const double x0 = std::floor(x), y0 = std::floor(y);
    const double fx = x - x0, fy = y - y0;
    const auto a = refTap(t, s, (long long)x0, (long long)y0), b = refTap(t, s, (long long)x0 + 1, (long long)y0);
    const auto c = refTap(t, s, (long long)x0, (long long)y0 + 1), d = refTap(t, s, (long long)x0 + 1, (long long)y0 + 1);
    std::array<double, 4> r{};
    for (int k = 0; k < 4; ++k)
        r[size_t(k)] = (a[size_t(k)] * (1 - fx) + b[size_t(k)] * fx) * (1 - fy) + (c[size_t(k)] * (1 - fx) + d[size_t(k)] * fx) * fy;
    return r;
}

// Half an ulp of the largest float magnitude strictly below m (m > 1): the worst
// rounding error of u * W when |u * W| < m.
double halfUlpBelow(double m) { return std::ldexp(1.0, std::ilogb(std::nextafter(m, 0.0)) - 24); }

// Per-test scratch directory, removed afterwards.
struct ScratchDir {
    fs::path dir;
    explicit ScratchDir(const std::string& name) {
        dir = fs::temp_directory_path() / ("tileshade_" + name + "_" + std::to_string(::getpid()));
        fs::remove_all(dir);
        fs::create_directories(dir);
    }
    ~ScratchDir() {
        std::error_code ec;
        fs::remove_all(dir, ec);
    }
    fs::path operator/(const std::string& f) const { return dir / f; }
};

void writeBytes(const fs::path& p, const std::vector<char>& bytes) {
    std::ofstream out(p, std::ios::binary);
    out.write(bytes.data(), std::streamsize(bytes.size()));
}
std::vector<char> readBytes(const fs::path& p) {
    std::ifstream in(p, std::ios::binary);
    return std::vector<char>(std::istreambuf_iterator<char>(in), {});
}

// Requires `fn` to throw InputError whose message contains the path and `what`.
template <class Fn> void requireInputError(Fn&& fn, const fs::path& path, const std::string& what) {
    try {
        fn();
        FAIL("no InputError for " << path);
    } catch (const InputError& e) {
        const std::string msg = e.what();
        INFO(msg);
        CHECK(msg.find(path.string()) != std::string::npos);
        CHECK(msg.find(what) != std::string::npos);
    }
}

const AddressMode kModes[] = {AddressMode::Wrap, AddressMode::Clamp, AddressMode::Border};

}  // namespace

// ---- textures ---------------------------------------------------------------------

TEST_CASE("RGBA8 texels fetch as exactly k / 255", "[texture]") {
    std::vector<std::uint8_t> bytes(4 * 256);
    for (int k = 0; k < 256; ++k)
        for (int c = 0; c < 4; ++c) bytes[size_t(4 * k + c)] = std::uint8_t((k + 64 * c) % 256);
    const Texture2D t = Texture2D::fromRgba8(256, 1, bytes);
    REQUIRE(t.format() == TexelFormat::Rgba8Unorm);
    volatile float d = 255.0f;  // a run-time division, to compare the folded table against
    for (int k = 0; k < 256; ++k) {
        const Rgba c = t.fetch(k, 0);
        CHECK(bits(c.r) == bits(float(k) / d));
        CHECK(bits(c.g) == bits(float((k + 64) % 256) / d));
        CHECK(bits(c.a) == bits(float((k + 192) % 256) / d));
        // Point sampling at the texel centre returns the same value.
        const Vec4<float> s = sample(t, Sampler::make(Filter::Point, AddressMode::Clamp), Vec2<float>{(k + 0.5f) / 256.0f, 0.5f});
        CHECK(bits(s.x) == bits(float(k) / d));
    }
    CHECK(t.fetch(255, 0).r == 1.0f);
    CHECK(t.fetch(0, 0).r == 0.0f);
}

TEST_CASE("a texture views a ColorTarget without copying", "[texture]") {
    ColorTarget target(3, 2);
    const Texture2D view = Texture2D::viewOf(target);
    CHECK(view.floatTexels() == target.texels().data());
    target.at(2, 1) = {0.25f, 0.5f, 0.75f, 0.125f};
    CHECK(view.fetch(2, 1) == Rgba{0.25f, 0.5f, 0.75f, 0.125f});
    CHECK(view.width() == 3);
    CHECK(view.height() == 2);
}

TEST_CASE("texture construction rejects bad sizes", "[texture]") {
    CHECK_THROWS_AS(Texture2D::fromFloat(0, 1, {}), std::invalid_argument);
    CHECK_THROWS_AS(Texture2D::fromFloat(2, 2, std::vector<Rgba>(3)), std::invalid_argument);
    CHECK_THROWS_AS(Texture2D::fromRgba8(1, 1, std::vector<std::uint8_t>(3)), std::invalid_argument);
    CHECK_THROWS_AS(Texture2D::fromRgba8(-1, 5, {}), std::invalid_argument);
    CHECK_NOTHROW(Texture2D::fromFloat(1, 1, std::vector<Rgba>(1)));
}

// ---- sampling ----------------------------------------------------------------------

// Bound, derived in sampler.hpp's terms, for texels and border in [0, 1] (range 1):
//   * u * W rounds once: |dx| <= halfUlp(max |u * W|); subtracting 0.5 is exact when
//     |u * W| >= 0.5 (both are multiples of ulp(u * W) then) and errs < 2^-26 below;
//     bilinear is 1-Lipschitz in x per unit range, so that costs halfUlp per axis.
//   * the weights (fx, 1 - fx) round by at most 2^-25 each, the six products and
//     three sums of the blend by 2^-24 relative each: together < 2^-21.
// So |err| <= halfUlp(Px) + halfUlp(Py) + 2^-21. For an 8x8 texture on uv in [0, 1)
// (P < 8, halfUlp = 2^-22) that is exactly 2^-20, the headline case below.
TEST_CASE("bilinear matches a double-precision reference", "[texture][sampler]") {
    struct Case { int w, h; float lo, hi; };
    const Case c = GENERATE(Case{8, 8, 0.0f, 1.0f}, Case{1, 1, -2.0f, 3.0f}, Case{2, 3, -2.0f, 3.0f},
                            Case{5, 7, -1.0f, 2.0f}, Case{64, 16, -1.0f, 2.0f}, Case{300, 257, -2.0f, 3.0f});
    const AddressMode mode = GENERATE(AddressMode::Wrap, AddressMode::Clamp, AddressMode::Border);
    const std::uint32_t seed = GENERATE(1u, 2u, 3u);
    const Texture2D t = randomFloatTexture(c.w, c.h, seed);
    const Sampler s = Sampler::make(Filter::Bilinear, mode, {0.3f, 0.6f, 0.9f, 1.0f});
    const double px = std::max(std::fabs(c.lo), std::fabs(c.hi)) * c.w;
    const double py = std::max(std::fabs(c.lo), std::fabs(c.hi)) * c.h;
    const double bound = halfUlpBelow(px) + halfUlpBelow(py) + 0x1p-21;
    if (c.w == 8 && c.h == 8) REQUIRE(bound == 0x1p-20);

    std::mt19937 rng(seed * 7919u);
    double worst = 0;
    for (int i = 0; i < 4000; ++i) {
        const float u = uniform(rng, c.lo, c.hi), v = uniform(rng, c.lo, c.hi);
        const Vec4<float> got = sample(t, s, Vec2<float>{u, v});
        const auto ref = refBilinear(t, s, u, v);
        const float g[4] = {got.x, got.y, got.z, got.w};
        for (int k = 0; k < 4; ++k) worst = std::max(worst, std::fabs(double(g[k]) - ref[size_t(k)]));
    }
    INFO("size " << c.w << "x" << c.h << " worst " << worst << " bound " << bound);
    CHECK(worst <= bound);
}

TEST_CASE("uv at exact texel centres returns the texel exactly", "[texture][sampler]") {
    // Power-of-two sizes: (i + 0.5) / W is exact, so x = i and fx = 0 exactly.
    const int w = GENERATE(1, 2, 16, 64), h = GENERATE(1, 4, 32);
    const Texture2D t = randomFloatTexture(w, h, 11);
    for (AddressMode m : kModes) {
        const Sampler bilinear = Sampler::make(Filter::Bilinear, m), point = Sampler::make(Filter::Point, m);
        for (int y = 0; y < h; ++y)
            for (int x = 0; x < w; ++x) {
                const Vec2<float> uv{(float(x) + 0.5f) / float(w), (float(y) + 0.5f) / float(h)};
                CHECK(sameBits(toRgba(sample(t, bilinear, uv)), t.fetch(x, y)));
                CHECK(sameBits(toRgba(sample(t, point, uv)), t.fetch(x, y)));
            }
    }
}

TEST_CASE("point sampling picks the texel whose centre is nearest", "[texture][sampler]") {
    const int w = GENERATE(1, 3, 10, 129), h = GENERATE(2, 7);
    const Texture2D t = randomFloatTexture(w, h, 5);
    std::mt19937 rng(17);
    int checked = 0;
    for (int i = 0; i < 3000; ++i) {
        const float u = uniform(rng, 0, 1), v = uniform(rng, 0, 1);
        const double x = double(u) * w, y = double(v) * h;
        // Skip samples within 1e-4 texel of a boundary, where the float rounding of
        // u * W may fall on either side; everywhere else the answer is unambiguous.
        const double fx = x - std::floor(x), fy = y - std::floor(y);
        if (fx < 1e-4 || fx > 1 - 1e-4 || fy < 1e-4 || fy > 1 - 1e-4) continue;
        // Nearest centre (k + 0.5) to x, by brute force over all texels.
        int bx = 0, by = 0;
        for (int k = 0; k < w; ++k) if (std::fabs(x - (k + 0.5)) < std::fabs(x - (bx + 0.5))) bx = k;
        for (int k = 0; k < h; ++k) if (std::fabs(y - (k + 0.5)) < std::fabs(y - (by + 0.5))) by = k;
        const Rgba got = toRgba(sample(t, Sampler::make(Filter::Point, AddressMode::Clamp), Vec2<float>{u, v}));
        CHECK(sameBits(got, t.fetch(bx, by)));
        ++checked;
    }
    CHECK(checked > 2500);
}

TEST_CASE("address modes outside [0, 1], huge and negative coordinates", "[texture][sampler]") {
    // 4x4, texel (x, y) = (x, y, x + 4y, 1) / 16: every texel distinct.
    std::vector<Rgba> texels(16);
    for (int y = 0; y < 4; ++y)
        for (int x = 0; x < 4; ++x) texels[size_t(4 * y + x)] = {x / 16.0f, y / 16.0f, (x + 4 * y) / 16.0f, 1.0f};
    const Texture2D t = Texture2D::fromFloat(4, 4, texels);
    const Rgba border{0.5f, 0.25f, 0.125f, 0.0f};
    auto at = [&](Filter f, AddressMode m, float u, float v) {
        return toRgba(sample(t, Sampler::make(f, m, border), Vec2<float>{u, v}));
    };
    const float y = 0.375f;  // texel row 1, its centre: bilinear in v is exact there

    SECTION("point") {
        CHECK(at(Filter::Point, AddressMode::Wrap, 1.375f, y) == t.fetch(1, 1));
        CHECK(at(Filter::Point, AddressMode::Wrap, -0.125f, y) == t.fetch(3, 1));
        CHECK(at(Filter::Point, AddressMode::Wrap, -3.875f, y) == t.fetch(0, 1));
        CHECK(at(Filter::Point, AddressMode::Wrap, 1e7f, y) == t.fetch(0, 1));   // 1e7 = 0 mod 1
        CHECK(at(Filter::Point, AddressMode::Wrap, -1e7f, y) == t.fetch(0, 1));
        CHECK(at(Filter::Point, AddressMode::Wrap, 1e7f + 1.0f, -1e7f) == t.fetch(0, 0));
        CHECK(at(Filter::Point, AddressMode::Clamp, 1.5f, y) == t.fetch(3, 1));
        CHECK(at(Filter::Point, AddressMode::Clamp, -3.0f, y) == t.fetch(0, 1));
        CHECK(at(Filter::Point, AddressMode::Clamp, 1e7f, -1e7f) == t.fetch(3, 0));
        CHECK(at(Filter::Point, AddressMode::Border, 1.0f, y) == border);
        CHECK(at(Filter::Point, AddressMode::Border, -0.01f, y) == border);
        CHECK(at(Filter::Point, AddressMode::Border, 0.99f, y) == t.fetch(3, 1));
        CHECK(at(Filter::Point, AddressMode::Border, 1e7f, y) == border);
        CHECK(at(Filter::Point, AddressMode::Border, -1e7f, y) == border);
    }
    SECTION("bilinear") {
        // u = 0 sits halfway between the last texel (wrapped, or border) and the first.
        const Rgba t0 = t.fetch(0, 1), t3 = t.fetch(3, 1);
        const Rgba wrap0{t3.r * 0.5f + t0.r * 0.5f, t3.g * 0.5f + t0.g * 0.5f, t3.b * 0.5f + t0.b * 0.5f, 1.0f};
        CHECK(at(Filter::Bilinear, AddressMode::Wrap, 0.0f, y) == wrap0);
        CHECK(at(Filter::Bilinear, AddressMode::Wrap, 3.0f, y) == wrap0);
        CHECK(at(Filter::Bilinear, AddressMode::Wrap, -5.0f, y) == wrap0);
        const Rgba border0{border.r * 0.5f + t0.r * 0.5f, border.g * 0.5f + t0.g * 0.5f,
                           border.b * 0.5f + t0.b * 0.5f, border.a * 0.5f + t0.a * 0.5f};
        CHECK(at(Filter::Bilinear, AddressMode::Border, 0.0f, y) == border0);
        CHECK(at(Filter::Bilinear, AddressMode::Clamp, 0.0f, y) == t0);
        CHECK(at(Filter::Bilinear, AddressMode::Clamp, 1.0f, y) == t3);
        // fx = 0.5 far outside: both taps clamp to the edge (t * 0.5 + t * 0.5 = t exactly).
        CHECK(at(Filter::Bilinear, AddressMode::Clamp, 1.5f, y) == t3);
        CHECK(at(Filter::Bilinear, AddressMode::Clamp, -3.0f, y) == t0);
        CHECK(at(Filter::Bilinear, AddressMode::Border, 1.5f, y) == border);
        CHECK(at(Filter::Bilinear, AddressMode::Border, -3.0f, -3.0f) == border);
        // At 1e7 every float is an integer multiple of 1, so u * 4 - 0.5 rounds to
        // 4e7 exactly: fx = 0, the tap is texel 0 (wrap) or the edge / border.
        CHECK(at(Filter::Bilinear, AddressMode::Wrap, 1e7f, y) == t0);
        CHECK(at(Filter::Bilinear, AddressMode::Clamp, 1e7f, y) == t3);
        CHECK(at(Filter::Bilinear, AddressMode::Clamp, -1e7f, y) == t0);
        CHECK(at(Filter::Bilinear, AddressMode::Border, 1e7f, y) == border);
    }
    SECTION("extreme magnitudes stay in range and finite") {
        const float extremes[] = {1e7f, -1e7f, 3e9f, -3e9f, 1e30f, -1e30f, 3.4e38f, -3.4e38f,
                                  std::numeric_limits<float>::denorm_min(), -0.0f, 16777215.5f};
        for (Filter f : {Filter::Point, Filter::Bilinear})
            for (AddressMode m : kModes)
                for (float u : extremes)
                    for (float v : extremes) {
                        const Rgba c = at(f, m, u, v);
                        INFO("u " << u << " v " << v);
                        CHECK((c.r >= 0.0f && c.r <= 0.5f));
                        CHECK((c.b >= 0.0f && c.b <= 1.0f));
                        CHECK((c.a >= 0.0f && c.a <= 1.0f));
                    }
    }
    SECTION("NaN and infinite uv behave as 0 on that axis") {
        const float specials[] = {std::numeric_limits<float>::quiet_NaN(), -std::numeric_limits<float>::quiet_NaN(),
                                  std::numeric_limits<float>::infinity(), -std::numeric_limits<float>::infinity()};
        for (Filter f : {Filter::Point, Filter::Bilinear})
            for (AddressMode m : kModes)
                for (float s : specials) {
                    CHECK(sameBits(at(f, m, s, y), at(f, m, 0.0f, y)));
                    CHECK(sameBits(at(f, m, 0.7f, s), at(f, m, 0.7f, 0.0f)));
                    CHECK(sameBits(at(f, m, s, s), at(f, m, 0.0f, 0.0f)));
                }
    }
}

TEST_CASE("the FloatV path is bit-identical to the float path lane by lane", "[texture][sampler]") {
    const bool unorm = GENERATE(false, true);
    const int w = GENERATE(1, 7, 64), h = GENERATE(1, 5, 33);
    const Texture2D t = unorm ? test::randomRgba8Texture(w, h, 3) : randomFloatTexture(w, h, 3);
    const float nan = std::numeric_limits<float>::quiet_NaN(), inf = std::numeric_limits<float>::infinity();
    const float specials[] = {nan, inf, -inf, 1e7f, -1e7f, 1e30f, 0.0f, -0.0f, 1.0f, 0.5f / float(w), -0.25f};
    std::mt19937 rng(23);
    for (Filter f : {Filter::Point, Filter::Bilinear})
        for (AddressMode m : kModes) {
            const Sampler s = Sampler::make(f, m, {0.1f, 0.2f, 0.3f, 0.4f});
            for (int block = 0; block < 300; ++block) {
                float us[kLanes], vs[kLanes];
                for (int i = 0; i < kLanes; ++i) {
                    // One block in four mixes in the special values.
                    const bool special = (block % 4 == 0) && (rng() & 1u);
                    us[i] = special ? specials[rng() % std::size(specials)] : uniform(rng, -3, 4);
                    vs[i] = (block % 4 == 1) ? specials[rng() % std::size(specials)] : uniform(rng, -3, 4);
                }
                const Vec2<FloatV> uv{FloatV([&](auto i) { return us[i]; }), FloatV([&](auto i) { return vs[i]; })};
                const Vec4<FloatV> got = sample(t, s, uv);
                for (int i = 0; i < kLanes; ++i) {
                    const Rgba one = toRgba(sample(t, s, Vec2<float>{us[i], vs[i]}));
                    const Rgba lane{got.x[i], got.y[i], got.z[i], got.w[i]};
                    INFO("lane " << i << " u " << us[i] << " v " << vs[i]);
                    CHECK(sameBits(lane, one));
                }
            }
        }
}

// ---- image files ---------------------------------------------------------------------

TEST_CASE("floatToUnorm8 follows D3D11 FLOAT -> UNORM", "[texture][io]") {
    CHECK(floatToUnorm8(std::numeric_limits<float>::quiet_NaN()) == 0);
    CHECK(floatToUnorm8(-1.0f) == 0);
    CHECK(floatToUnorm8(-std::numeric_limits<float>::infinity()) == 0);
    CHECK(floatToUnorm8(2.0f) == 255);
    CHECK(floatToUnorm8(std::numeric_limits<float>::infinity()) == 255);
    CHECK(floatToUnorm8(0.5f) == 128);  // 127.5 + 0.5, truncated
    CHECK(floatToUnorm8(0.4f / 255.0f) == 0);
    CHECK(floatToUnorm8(0.6f / 255.0f) == 1);
    for (int k = 0; k < 256; ++k) CHECK(floatToUnorm8(float(k) / 255.0f) == k);
}

TEST_CASE("PNG write then load round-trips 8-bit values exactly", "[texture][io]") {
    ScratchDir scratch("png");
    const int w = GENERATE(1, 7, 33), h = GENERATE(1, 5);
    std::mt19937 rng(99);
    ColorTarget img(w, h);
    std::vector<std::uint8_t> want(4 * size_t(w) * size_t(h));
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
            std::uint8_t* k = want.data() + 4 * (size_t(y) * size_t(w) + size_t(x));
            for (int c = 0; c < 4; ++c) k[c] = std::uint8_t(rng() >> 24);
            img.at(x, y) = {k[0] / 255.0f, k[1] / 255.0f, k[2] / 255.0f, k[3] / 255.0f};
        }
    const fs::path withAlpha = scratch / "alpha.png", opaque = scratch / "opaque.png";
    writePng(withAlpha, img, /*keepAlpha=*/true);
    writePng(opaque, img);

    const Texture2D a = loadImageRgba8(withAlpha);
    REQUIRE(a.width() == w);
    REQUIRE(a.height() == h);
    REQUIRE(a.format() == TexelFormat::Rgba8Unorm);
    CHECK(std::memcmp(a.rgba8Texels(), want.data(), want.size()) == 0);

    const Texture2D o = loadImageRgba8(opaque);
    bool rgbSame = true, alpha255 = true;
    for (size_t i = 0; i < want.size(); i += 4) {
        rgbSame = rgbSame && o.rgba8Texels()[i] == want[i] && o.rgba8Texels()[i + 1] == want[i + 1] &&
                  o.rgba8Texels()[i + 2] == want[i + 2];
        alpha255 = alpha255 && o.rgba8Texels()[i + 3] == 255;
    }
    CHECK(rgbSame);
    CHECK(alpha255);

    // The float loader reads 8-bit files by the UNORM rule, no gamma.
    const Texture2D f = loadImageFloat(withAlpha);
    REQUIRE(f.format() == TexelFormat::Rgba32Float);
    CHECK(f.fetch(w - 1, h - 1) == img.at(w - 1, h - 1));
    CHECK(f.fetch(0, 0) == img.at(0, 0));

    // No temporary files are left behind.
    int files = 0;
    for (const auto& e : fs::directory_iterator(scratch.dir)) files += e.is_regular_file() ? 1 : 0;
    CHECK(files == 2);
}

TEST_CASE("EXR write then read returns bit-exact floats, alpha included", "[texture][io]") {
    ScratchDir scratch("exr");
    // Below 16x16 tinyexr stores uncompressed, above it ZIP: cover both.
    const int w = GENERATE(1, 9, 40), h = GENERATE(3, 21);
    std::mt19937 rng(4242);
    ColorTarget img(w, h);
    const float depths[] = {0.0f, 1.0f, 0.99999994f, 0.123456789f, 1e-30f, std::numeric_limits<float>::denorm_min()};
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
            const float depth = (x + y) % 3 == 0 ? depths[rng() % std::size(depths)] : uniform(rng, 0, 1);
            img.at(x, y) = {uniform(rng, -4, 4), uniform(rng, 0, 1) * 1e6f, uniform(rng, 0, 1) * 1e-6f, depth};
        }
    const fs::path p = scratch / "dump.exr";
    writeExr(p, img);
    const Texture2D back = loadImageFloat(p);
    REQUIRE(back.width() == w);
    REQUIRE(back.height() == h);
    REQUIRE(back.format() == TexelFormat::Rgba32Float);
    int mismatches = 0;
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) mismatches += sameBits(back.fetch(x, y), img.at(x, y)) ? 0 : 1;
    CHECK(mismatches == 0);
}

TEST_CASE("unreadable image files give InputError naming the path", "[texture][io]") {
    ScratchDir scratch("bad");
    const fs::path missing = scratch / "missing.png";
    requireInputError([&] { loadImageRgba8(missing); }, missing, "no such file");
    requireInputError([&] { loadImageFloat(missing); }, missing, "no such file");

    requireInputError([&] { loadImageRgba8(scratch.dir); }, scratch.dir, "directory");

    const fs::path empty = scratch / "empty.png";
    writeBytes(empty, {});
    requireInputError([&] { loadImageRgba8(empty); }, empty, "empty");

    const fs::path garbage = scratch / "garbage.png";
    std::vector<char> noise(1000);
    std::mt19937 rng(1);
    for (char& c : noise) c = char(rng() >> 24);
    writeBytes(garbage, noise);
    requireInputError([&] { loadImageRgba8(garbage); }, garbage, "not a decodable image");
    requireInputError([&] { loadImageFloat(garbage); }, garbage, "not a decodable image");

    // A real PNG cut in half: the header parses, the pixel data runs out.
    ColorTarget img(64, 64);
    for (int y = 0; y < 64; ++y)
        for (int x = 0; x < 64; ++x) img.at(x, y) = {uniform(rng, 0, 1), uniform(rng, 0, 1), uniform(rng, 0, 1), 1};
    const fs::path good = scratch / "good.png", cut = scratch / "truncated.png";
    writePng(good, img);
    std::vector<char> bytes = readBytes(good);
    REQUIRE(bytes.size() > 100);
    bytes.resize(bytes.size() / 2);
    writeBytes(cut, bytes);
    requireInputError([&] { loadImageRgba8(cut); }, cut, "decoding failed");
    requireInputError([&] { loadImageFloat(cut); }, cut, "decoding failed");

    // A PNG header claiming 20000 x 1 is refused before any pixel is decoded.
    std::vector<char> huge(bytes.begin(), bytes.begin() + 33);  // signature + IHDR
    huge[16] = 0; huge[17] = 0; huge[18] = char(0x4e); huge[19] = char(0x20);  // width 20000, big-endian
    const fs::path absurd = scratch / "absurd.png";
    writeBytes(absurd, huge);
    requireInputError([&] { loadImageRgba8(absurd); }, absurd, "absurd dimensions");

    // A truncated EXR.
    const fs::path exr = scratch / "good.exr", cutExr = scratch / "truncated.exr";
    writeExr(exr, img);
    std::vector<char> exrBytes = readBytes(exr);
    exrBytes.resize(exrBytes.size() / 2);
    writeBytes(cutExr, exrBytes);
    requireInputError([&] { loadImageFloat(cutExr); }, cutExr, "OpenEXR");
}

TEST_CASE("writing never leaves a half-written or stray file", "[texture][io]") {
    ScratchDir scratch("write");
    ColorTarget img(4, 4);
    img.clear({0.2f, 0.4f, 0.6f, 1.0f});

    const fs::path nowhere = scratch / "no_such_dir" / "out.png";
    requireInputError([&] { writePng(nowhere, img); }, nowhere, "does not exist");
    requireInputError([&] { writeExr(nowhere.parent_path() / "out.exr", img); }, nowhere.parent_path() / "out.exr",
                      "does not exist");
    CHECK_FALSE(fs::exists(nowhere.parent_path()));

    // A failed write over an existing file leaves the old file as it was.
    const fs::path existing = scratch / "frame.png";
    writePng(existing, img);
    const std::vector<char> before = readBytes(existing);
    requireInputError([&] { writePng(existing, ColorTarget{}); }, existing, "empty");
    CHECK(readBytes(existing) == before);

    // Writing onto a directory fails cleanly too.
    requireInputError([&] { writeExr(scratch.dir, img); }, scratch.dir, "");

    // Overwriting succeeds and leaves exactly one file.
    img.clear({1.0f, 0.0f, 0.0f, 1.0f});
    writePng(existing, img);
    CHECK(loadImageRgba8(existing).rgba8Texels()[0] == 255);
    int entries = 0;
    for ([[maybe_unused]] const auto& e : fs::directory_iterator(scratch.dir)) ++entries;
    CHECK(entries == 1);
}

// ---- procedural floor ----------------------------------------------------------------

TEST_CASE("floor normal map decodes to unit normals", "[texture][floor]") {
    FloorParams p;
    p.size = 256;
    p.seed = GENERATE(1u, 77u);
    const FloorTextures f = makeFloorTextures(p);
    REQUIRE(f.normalMap.width() == 256);
    REQUIRE(f.diffuse.width() == 256);
    REQUIRE(f.normalMap.format() == TexelFormat::Rgba8Unorm);
    // Each encoded component errs by at most half a step (0.5 / 255) in [0, 1], so by
    // 1 / 255 after the * 2 - 1 decode; the length errs by at most sqrt(3) / 255.
    const double bound = std::sqrt(3.0) / 255.0;
    double worst = 0;
    int tilted = 0;
    for (int y = 0; y < p.size; ++y)
        for (int x = 0; x < p.size; ++x) {
            const Rgba c = f.normalMap.fetch(x, y);
            const double nx = c.r * 2.0 - 1, ny = c.g * 2.0 - 1, nz = c.b * 2.0 - 1;
            worst = std::max(worst, std::fabs(std::sqrt(nx * nx + ny * ny + nz * nz) - 1.0));
            tilted += nz < 0.95 ? 1 : 0;
            CHECK(c.a == 1.0f);
        }
    INFO("worst |len - 1| " << worst);
    CHECK(worst <= bound);
    CHECK(tilted > 0);  // the grooves do bend the normal
}

TEST_CASE("a flat height field gives (0, 0, 1); a ramp tilts against +u", "[texture][floor]") {
    HeightField flat{16, 8, std::vector<float>(16 * 8, 0.37f)};
    const Texture2D n = makeNormalMap(flat, 0.01f);
    for (int y = 0; y < 8; ++y)
        for (int x = 0; x < 16; ++x) {
            const std::uint8_t* b = n.rgba8Texels() + 4 * (y * 16 + x);
            CHECK((b[0] == 128 && b[1] == 128 && b[2] == 255 && b[3] == 255));
        }
    // h rising along +u: the surface faces back toward -u, so red < 128, green 128.
    HeightField ramp{32, 4, std::vector<float>(32 * 4)};
    for (int y = 0; y < 4; ++y)
        for (int x = 0; x < 32; ++x) ramp.h[size_t(y * 32 + x)] = float(x) / 32.0f;
    const Texture2D r = makeNormalMap(ramp, 0.5f);
    const std::uint8_t* mid = r.rgba8Texels() + 4 * (1 * 32 + 10);
    CHECK(mid[0] < 128);
    CHECK(mid[1] == 128);
}

TEST_CASE("floor textures are deterministic, seeded and tileable", "[texture][floor]") {
    FloorParams p;
    p.size = 128;
    const FloorTextures a = makeFloorTextures(p), b = makeFloorTextures(p);
    const size_t bytes = 4 * 128 * 128;
    CHECK(std::memcmp(a.diffuse.rgba8Texels(), b.diffuse.rgba8Texels(), bytes) == 0);
    CHECK(std::memcmp(a.normalMap.rgba8Texels(), b.normalMap.rgba8Texels(), bytes) == 0);
    p.seed = 2;
    const FloorTextures c = makeFloorTextures(p);
    CHECK(std::memcmp(a.diffuse.rgba8Texels(), c.diffuse.rgba8Texels(), bytes) != 0);

    // Tileable: the step across the wrap seam is no larger than the largest step
    // between neighbouring columns (rows) inside the texture.
    const HeightField& h = a.height;
    float interior = 0, seamX = 0, seamY = 0;
    for (int y = 0; y < h.height; ++y)
        for (int x = 0; x + 1 < h.width; ++x) interior = std::max(interior, std::fabs(h.at(x + 1, y) - h.at(x, y)));
    for (int y = 0; y < h.height; ++y) seamX = std::max(seamX, std::fabs(h.at(0, y) - h.at(h.width - 1, y)));
    for (int x = 0; x < h.width; ++x) seamY = std::max(seamY, std::fabs(h.at(x, 0) - h.at(x, h.height - 1)));
    CHECK(seamX <= interior);
    CHECK(seamY <= interior);

    FloorParams bad;
    bad.size = 0;
    CHECK_THROWS_AS(makeFloorTextures(bad), InputError);
    bad = FloorParams{};
    bad.mortarWidth = std::numeric_limits<float>::quiet_NaN();
    CHECK_THROWS_AS(makeFloorTextures(bad), InputError);
}
