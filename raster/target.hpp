// Render targets: what the output merger writes and later passes sample.
// A ColorTarget holds float RGBA per pixel (the seed's buffers keep depth in alpha);
// an Rgba8Target holds R8G8B8A8_UNORM (SCENES.md B1's colour target); a DepthTarget
// holds one float per pixel (D32F). All are row-major, top row first, any size; the
// tile loop addresses them by pixel, so no size needs to be a multiple of the tile.
#pragma once

#include <algorithm>
#include <atomic>
#include <cassert>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <optional>
#include <span>
#include <vector>

#ifdef __AVX2__
#include <immintrin.h>
#endif

#include "raster/depth_planes.hpp"

namespace ts {

// `value` in [first, last). Written as 64-byte blocks copied from one filled block
// because GCC at -O2 leaves std::fill (and vector::assign) of a run of unknown length
// scalar: one 4-byte store per depth value, which was 60% of the depth-only tile
// loop's own samples in B5 (the load clear of every shadow-map tile). A
// constant-size memcpy becomes one vector store. The bytes are the value's either way.
template <class Value> void fillSpan(Value* first, Value* last, const Value& value) {
    constexpr std::ptrdiff_t kBlockValues = 64 / sizeof(Value);
    static_assert(kBlockValues > 0 && 64 % sizeof(Value) == 0, "a block holds whole values");
    Value block[kBlockValues];
    std::fill_n(block, kBlockValues, value);
    for (; last - first >= kBlockValues; first += kBlockValues) std::memcpy(first, block, sizeof block);
    std::fill(first, last, value);
}

// Which tiles of a target are known to hold the value its last load clear wrote
// there, because no write has reached them since: a draw clearing to that value again
// can leave them as they are. A frame's background, which no triangle touches frame
// after frame, is then cleared once instead of every frame (SCENES.md B2: 86% of the
// 1280x720 target, 14% of its samples at 1 thread). The bytes are the same either way.
//
// Who keeps it: the tile loop (pipeline.hpp), between beginDraw and the end of the
// draw, marks the tiles it clears and forgets those its triangles touch. Every other
// way of writing a target (its non-const at() and row(), clear(), resize()) forgets
// everything; pointers into the pixels are good until the next draw.
template <class Value> class KnownClearTiles {
public:
    KnownClearTiles() = default;
    KnownClearTiles(const KnownClearTiles& other) { *this = other; }
    KnownClearTiles& operator=(const KnownClearTiles& other) {
        current_.store(other.current_.load(std::memory_order_relaxed), std::memory_order_relaxed);
        tileSize_ = other.tileSize_;
        value_ = other.value_;
        known_ = other.known_;
        return *this;
    }

    // Safe from many tasks at once (a full-screen pass takes rows in parallel): after
    // the first, a call only reads the flag.
    void forget() {
        if (current_.load(std::memory_order_relaxed)) current_.store(false, std::memory_order_relaxed);
    }

    // For the tile loop, before its tasks: one flag per tile of a grid of `tileCount`
    // tiles of `tileSize` pixels covering the target, 1 where the tile holds the value
    // of `clear`. Without `clear` (a draw that does not clear this target in memory),
    // the flags of the last clear's value, which only the draw's writes can lower.
    std::span<std::uint8_t> beginDraw(int tileSize, std::size_t tileCount, const std::optional<Value>& clear) {
        if (!current_.load(std::memory_order_relaxed) || tileSize_ != tileSize || known_.size() != tileCount) {
            known_.assign(tileCount, 0);  // allocates only when the grid changes
            tileSize_ = tileSize;
            current_.store(true, std::memory_order_relaxed);
        }
        if (clear && std::memcmp(&*clear, &value_, sizeof(Value)) != 0) {  // bits: +0 is not -0
            std::fill(known_.begin(), known_.end(), std::uint8_t(0));
            value_ = *clear;
        }
        return known_;
    }

private:
    std::atomic<bool> current_{false};
    int tileSize_ = 0;
    Value value_{};
    std::vector<std::uint8_t> known_;
};

struct Rgba {
    float r = 0, g = 0, b = 0, a = 0;
    friend bool operator==(const Rgba&, const Rgba&) = default;
};

class ColorTarget {
public:
    ColorTarget() = default;
    ColorTarget(int width, int height) { resize(width, height); }

    void resize(int width, int height) {
        knownClear_.forget();
        width_ = width;
        height_ = height;
        texels_.assign(size_t(width) * size_t(height), Rgba{});
    }
    void clear(Rgba value) {
        knownClear_.forget();
        fillSpan(texels_.data(), texels_.data() + texels_.size(), value);
    }

    int width() const { return width_; }
    int height() const { return height_; }
    Rgba& at(int x, int y) {
        knownClear_.forget();
        return texels_[size_t(y) * size_t(width_) + size_t(x)];
    }
    const Rgba& at(int x, int y) const { return texels_[size_t(y) * size_t(width_) + size_t(x)]; }
    Rgba* row(int y) {
        knownClear_.forget();
        return rowInDraw(y);
    }
    const Rgba* row(int y) const { return texels_.data() + size_t(y) * size_t(width_); }
    const std::vector<Rgba>& texels() const { return texels_; }

    // The tile loop's access, which keeps knownClearTiles() itself.
    Rgba* rowInDraw(int y) { return texels_.data() + size_t(y) * size_t(width_); }
    KnownClearTiles<Rgba>& knownClearTiles() { return knownClear_; }

private:
    int width_ = 0, height_ = 0;
    std::vector<Rgba> texels_;
    KnownClearTiles<Rgba> knownClear_;
};

// D3D11 FLOAT -> UNORM8 (D3D10+ data conversion rules): NaN -> 0, saturate, then
// c * 255 + 0.5f with the fraction dropped. Written without branches (max(0, NaN) is 0:
// std::max returns its first argument unless the second is larger), so loops over
// many values vectorise; the same arithmetic either way.
inline std::uint8_t floatToUnorm8(float c) {
    const float saturated = std::min(std::max(0.0f, c), 1.0f);
    return std::uint8_t(int(saturated * 255.0f + 0.5f));  // 0.5 .. 255.5, so it fits
}
// UNORM8 -> FLOAT: k / 255, correctly rounded; floatToUnorm8 gives k back.
inline float unorm8ToFloat(std::uint8_t k) { return float(k) / 255.0f; }

struct Rgba8 {
    std::uint8_t r = 0, g = 0, b = 0, a = 0;
    friend bool operator==(const Rgba8&, const Rgba8&) = default;
};
inline Rgba8 toUnorm8(const Rgba& c) {
    return {floatToUnorm8(c.r), floatToUnorm8(c.g), floatToUnorm8(c.b), floatToUnorm8(c.a)};
}
inline Rgba fromUnorm8(const Rgba8& c) {
    return {unorm8ToFloat(c.r), unorm8ToFloat(c.g), unorm8ToFloat(c.b), unorm8ToFloat(c.a)};
}
// What a UNORM8 target holds after `c` is written to it.
inline Rgba quantisedToUnorm8(const Rgba& c) { return fromUnorm8(toUnorm8(c)); }

// R8G8B8A8_UNORM. The tile loop shades into float and converts each tile once as it
// stores it (pipeline.hpp), so the output merger has one float path for both formats.
class Rgba8Target {
public:
    Rgba8Target() = default;
    Rgba8Target(int width, int height) { resize(width, height); }

    void resize(int width, int height) {
        knownClear_.forget();
        width_ = width;
        height_ = height;
        texels_.assign(size_t(width) * size_t(height), Rgba8{});
    }
    void clear(Rgba value) {
        knownClear_.forget();
        fillSpan(texels_.data(), texels_.data() + texels_.size(), toUnorm8(value));
    }

    int width() const { return width_; }
    int height() const { return height_; }
    Rgba8& at(int x, int y) {
        knownClear_.forget();
        return texels_[size_t(y) * size_t(width_) + size_t(x)];
    }
    const Rgba8& at(int x, int y) const { return texels_[size_t(y) * size_t(width_) + size_t(x)]; }
    Rgba8* row(int y) {
        knownClear_.forget();
        return rowInDraw(y);
    }
    const Rgba8* row(int y) const { return texels_.data() + size_t(y) * size_t(width_); }
    const std::vector<Rgba8>& texels() const { return texels_; }

    // The tile loop's access, which keeps knownClearTiles() itself.
    Rgba8* rowInDraw(int y) { return texels_.data() + size_t(y) * size_t(width_); }
    KnownClearTiles<Rgba8>& knownClearTiles() { return knownClear_; }

private:
    int width_ = 0, height_ = 0;
    std::vector<Rgba8> texels_;
    KnownClearTiles<Rgba8> knownClear_;
};

// out[i] = toUnorm8(in[i]) for n texels: how the tile loop stores an RGBA8 target's
// tile. With AVX2, eight texels (32 channels) at a time with the scalar arithmetic:
// max(v, 0) (maxps gives its second operand for a NaN), min 1, * 255, + 0.5, truncate;
// the values are 0..255, so the saturating packs to bytes are exact.
inline void convertToUnorm8(const Rgba* in, Rgba8* out, int n) {
    int i = 0;
#ifdef __AVX2__
    static_assert(sizeof(Rgba) == 16 && sizeof(Rgba8) == 4);
    const __m256 zero = _mm256_setzero_ps(), one = _mm256_set1_ps(1.0f);
    const __m256 scale = _mm256_set1_ps(255.0f), half = _mm256_set1_ps(0.5f);
    auto channels = [&](const float* v) {
        const __m256 saturated = _mm256_min_ps(_mm256_max_ps(_mm256_loadu_ps(v), zero), one);
        return _mm256_cvttps_epi32(_mm256_add_ps(_mm256_mul_ps(saturated, scale), half));
    };
    // The packs work within 128-bit halves: dwords end up as texels 0,2,4,6 | 1,3,5,7.
    const __m256i texelOrder = _mm256_setr_epi32(0, 4, 1, 5, 2, 6, 3, 7);
    for (; i + 8 <= n; i += 8) {
        const float* v = &in[i].r;
        const __m256i lo = _mm256_packus_epi32(channels(v), channels(v + 8));
        const __m256i hi = _mm256_packus_epi32(channels(v + 16), channels(v + 24));
        const __m256i bytes = _mm256_permutevar8x32_epi32(_mm256_packus_epi16(lo, hi), texelOrder);
        _mm256_storeu_si256(reinterpret_cast<__m256i*>(out + i), bytes);
    }
#endif
    for (; i < n; ++i) out[i] = toUnorm8(in[i]);
}

// `out` resized to `in` and holding its texels as floats (k / 255): for the image
// writers and views, which read float targets. Exact: writing `out` as 8-bit gives
// `in`'s bytes back.
inline void expandToFloat(const Rgba8Target& in, ColorTarget& out) {
    out.resize(in.width(), in.height());
    for (int y = 0; y < in.height(); ++y)
        for (int x = 0; x < in.width(); ++x) out.at(x, y) = fromUnorm8(in.at(x, y));
}

class DepthTarget {
public:
    DepthTarget() = default;
    DepthTarget(int width, int height) { resize(width, height); }

    void resize(int width, int height) {
        knownClear_.forget();
        dropPlanes();
        width_ = width;
        height_ = height;
        depth_.assign(size_t(width) * size_t(height), 1.0f);
    }
    void clear(float value) {
        knownClear_.forget();
        dropPlanes();
        fillSpan(depth_.data(), depth_.data() + depth_.size(), value);
    }

    int width() const { return width_; }
    int height() const { return height_; }
    // The non-const accessors resolve the planes first (a parallel writer resolves
    // them before its tasks start; then this only reads a flag).
    float& at(int x, int y) {
        knownClear_.forget();
        resolvePlanes();
        return depth_[size_t(y) * size_t(width_) + size_t(x)];
    }
    // The const accessors read memory only: a target whose draws may leave planes
    // (keepWholeTilePlanes) is resolved first, or read through planes().
    float at(int x, int y) const {
        assert(!mayHoldPlanes_);
        return depth_[size_t(y) * size_t(width_) + size_t(x)];
    }
    float* row(int y) {
        knownClear_.forget();
        resolvePlanes();
        return rowInDraw(y);
    }
    const std::vector<float>& values() const {
        assert(!mayHoldPlanes_);
        return depth_;
    }

    // Opt-in (a shadow map's depth): depth-only draws that clear the target may keep
    // the tiles one triangle covers whole as its plane (raster/depth_planes.hpp).
    void keepWholeTilePlanes(bool keep) {
        if (!keep) resolvePlanes();
        keepsPlanes_ = keep;
    }
    bool keepsWholeTilePlanes() const { return keepsPlanes_; }
    // Writes the planes' depths into memory: afterwards every pixel is in memory.
    void resolvePlanes() {
        if (!mayHoldPlanes_) return;
        planes_.resolveAll(depth_.data(), width_, width_, height_);
        mayHoldPlanes_ = false;
    }
    // Forgets the planes without writing them: for a writer about to fill every pixel.
    void dropPlanes() {
        planes_.dropAll();
        mayHoldPlanes_ = false;
    }
    const WholeTilePlanes& planes() const { return planes_; }
    // Memory as it is, planes or not: for views whose reader also reads planes().
    const float* memory() const { return depth_.data(); }

    // The tile loop's access, which keeps knownClearTiles() and the planes itself.
    float* rowInDraw(int y) { return depth_.data() + size_t(y) * size_t(width_); }
    KnownClearTiles<float>& knownClearTiles() { return knownClear_; }
    // The planes for a draw's tile loop on a grid of tilesX x tilesY tiles of tileSize
    // pixels over the whole target; null when the target keeps none or the grid is not
    // theirs (then they are resolved). Called before the loop's tasks.
    WholeTilePlanes* planesForDraw(int tileSize, int tilesX, int tilesY) {
        if (keepsPlanes_ && planes_.beginDraw(tileSize, tilesX, tilesY)) {
            mayHoldPlanes_ = true;
            return &planes_;
        }
        resolvePlanes();
        return nullptr;
    }

private:
    int width_ = 0, height_ = 0;
    std::vector<float> depth_;
    KnownClearTiles<float> knownClear_;
    WholeTilePlanes planes_;
    bool keepsPlanes_ = false;
    bool mayHoldPlanes_ = false;  // false: every pixel is in memory
};

}  // namespace ts
