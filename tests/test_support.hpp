// Helpers shared by the tests: varying records, pixel functors, target comparison,
// running a body on a fixed number of threads.
#pragma once

#include <cstdint>
#include <cstring>
#include <random>
#include <string>
#include <vector>

#include <tbb/task_arena.h>

#include "raster/lanes.hpp"
#include "raster/target.hpp"
#include "raster/texture.hpp"

namespace ts::test {

// Position plus four free varyings; the pixel functor returns them as the colour, so
// a colour target records every interpolated value bit for bit.
template <class L> struct Attr4 {
    Vec4<L> svPosition;
    Vec4<L> attr;
};

struct EchoPS {
    template <class L> Vec4<L> operator()(const Attr4<L>& in) const { return in.attr; }
};

// A w x h RGBA8 texture of random bytes, the same for the same seed.
inline Texture2D randomRgba8Texture(int w, int h, std::uint32_t seed) {
    std::mt19937 rng(seed);
    std::vector<std::uint8_t> t(4 * size_t(w) * size_t(h));
    for (auto& b : t) b = std::uint8_t(rng() >> 24);
    return Texture2D::fromRgba8(w, h, std::move(t));
}

// Bitwise equality: NaN == NaN of the same bits, -0 != +0.
inline bool sameBits(const ColorTarget& a, const ColorTarget& b) {
    return a.width() == b.width() && a.height() == b.height() &&
           std::memcmp(a.texels().data(), b.texels().data(), a.texels().size() * sizeof(Rgba)) == 0;
}
inline bool sameBits(const DepthTarget& a, const DepthTarget& b) {
    return a.width() == b.width() && a.height() == b.height() &&
           std::memcmp(a.values().data(), b.values().data(), a.values().size() * sizeof(float)) == 0;
}

// First differing pixel, for failure messages.
inline std::string firstDifference(const ColorTarget& a, const ColorTarget& b) {
    for (int y = 0; y < a.height(); ++y)
        for (int x = 0; x < a.width(); ++x)
            if (std::memcmp(&a.at(x, y), &b.at(x, y), sizeof(Rgba)) != 0) {
                const Rgba p = a.at(x, y), q = b.at(x, y);
                return "pixel (" + std::to_string(x) + "," + std::to_string(y) + "): (" + std::to_string(p.r) + "," +
                       std::to_string(p.g) + "," + std::to_string(p.b) + "," + std::to_string(p.a) + ") vs (" +
                       std::to_string(q.r) + "," + std::to_string(q.g) + "," + std::to_string(q.b) + "," +
                       std::to_string(q.a) + ")";
            }
    return "none";
}

// Triangles of all sizes (a third of them 1.5 wide in NDC, the rest 0.05) at depths in
// [0, 1], in clip space with w = 1, centred in [-1.2, 1.2]^2 so that some are clipped;
// attributes uniform in [attrLo, attrHi). The same count gives the same triangles.
inline std::vector<Attr4<float>> randomTriangles(int count, float attrLo = 0.0f, float attrHi = 1.0f) {
    std::mt19937 rng{uint32_t(count)};
    std::uniform_real_distribution<float> ndc(-1.2f, 1.2f), unit(0.0f, 1.0f), attr(attrLo, attrHi);
    std::vector<Attr4<float>> v;
    for (int t = 0; t < count; ++t) {
        const float cx = ndc(rng), cy = ndc(rng), size = t % 3 == 0 ? 1.5f : 0.05f;
        for (int i = 0; i < 3; ++i)
            v.push_back({{cx + size * (unit(rng) - 0.5f), cy + size * (unit(rng) - 0.5f), unit(rng), 1.0f},
                         {attr(rng), attr(rng), attr(rng), attr(rng)}});
    }
    return v;
}

template <class F> void withThreads(int threads, F&& body) {
    tbb::task_arena arena(threads);
    arena.execute(body);
}

}  // namespace ts::test
