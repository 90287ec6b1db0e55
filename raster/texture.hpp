// Texture2D: the read-only texel array a sampler fetches from (HLSL Texture2D).
// Sits between the output merger (render targets are viewed as textures by later
// passes, without a copy) and the sampler (raster/sampler.hpp). Contract: texels are
// row-major, top row first, 1 <= width, height <= kMaxTextureExtent; fetch() takes
// in-range integer texel coordinates and returns float RGBA, RGBA8 converted as
// D3D11 UNORM -> FLOAT does (k / 255.0f, exact to the correctly rounded quotient),
// a single-float texel as D3D11 fills missing channels: (r, 0, 0, 1).
#pragma once

#include <array>
#include <cassert>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <vector>

#include "raster/target.hpp"

namespace ts {

// 2^24: below it every integer is exact in float, which the sampler's addressing
// relies on (it wraps and clamps texel indices as floats, see sampler.hpp).
// Far beyond D3D11's 16384 limit, so it only guards render-target views.
inline constexpr int kMaxTextureExtent = 1 << 24;

enum class TexelFormat : std::uint8_t {
    Rgba32Float,  // DXGI_FORMAT_R32G32B32A32_FLOAT
    Rgba8Unorm,   // DXGI_FORMAT_R8G8B8A8_UNORM (no sRGB decode: our assets are linear)
    R32Float,     // DXGI_FORMAT_R32_FLOAT: a D32F depth target read as a texture
};

namespace detail {
// k / 255.0f for k in [0, 255], folded at compile time (GCC folds float division
// correctly rounded, the same value the run-time division gives; a test checks it).
inline constexpr std::array<float, 256> kUnorm8ToFloat = [] {
    std::array<float, 256> t{};
    for (int k = 0; k < 256; ++k) t[size_t(k)] = float(k) / 255.0f;
    return t;
}();
}  // namespace detail

class Texture2D {
public:
    // An empty texture (width 0). Sampling it is a precondition violation.
    Texture2D() = default;

    // Own float texels (moved in). Throws std::invalid_argument on a bad size.
    static Texture2D fromFloat(int width, int height, std::vector<Rgba> texels);
    // Own RGBA8 texels, 4 bytes per texel in R, G, B, A order.
    static Texture2D fromRgba8(int width, int height, std::vector<std::uint8_t> rgba);
    // View a render target's texels without copying. The view is valid while the
    // target lives and is not resized; writes to the target show through it (a pass
    // must not sample the target it is drawing into, as in D3D11).
    static Texture2D viewOf(const ColorTarget& target);
    // View a depth target's values as R32Float texels (same lifetime rule). A quarter
    // of the bytes of an RGBA32F target per texel, for lookups that need only depth.
    // Every pixel must be in memory (DepthTarget::resolvePlanes).
    static Texture2D viewOf(const DepthTarget& target);
    // The same view of the target's memory as it is: in a tile that holds a plane
    // (raster/depth_planes.hpp) the texels are stale, and a reader takes the plane's.
    static Texture2D viewOfMemory(const DepthTarget& target);
    // View any external float RGBA array of width * height texels (same lifetime rule).
    static Texture2D viewFloat(const Rgba* texels, int width, int height);

    int width() const { return width_; }
    int height() const { return height_; }
    bool empty() const { return width_ == 0; }
    TexelFormat format() const { return format_; }
    // Raw storage for writers and tests: null unless the texture has that format.
    const Rgba* floatTexels() const { return f32_; }
    const std::uint8_t* rgba8Texels() const { return u8_; }
    const float* r32Texels() const { return r32_; }

    // HLSL Texture2D.Load at mip 0: x in [0, width), y in [0, height).
    Rgba fetch(int x, int y) const {
        assert(x >= 0 && x < width_ && y >= 0 && y < height_);
        const size_t i = size_t(y) * size_t(width_) + size_t(x);
        if (format_ == TexelFormat::Rgba32Float) return f32_[i];
        if (format_ == TexelFormat::R32Float) return {r32_[i], 0.0f, 0.0f, 1.0f};
        const std::uint8_t* p = u8_ + 4 * i;
        const auto& k = detail::kUnorm8ToFloat;
        return {k[p[0]], k[p[1]], k[p[2]], k[p[3]]};
    }

private:
    static void checkExtent(int width, int height);

    // Owned storage is shared and immutable, so copies of a texture are cheap and
    // thread-safe to sample from; for a view, owner_ is null.
    std::shared_ptr<const void> owner_;
    const Rgba* f32_ = nullptr;
    const std::uint8_t* u8_ = nullptr;
    const float* r32_ = nullptr;
    int width_ = 0, height_ = 0;
    TexelFormat format_ = TexelFormat::Rgba32Float;
};

}  // namespace ts
