// Render targets: what the output merger writes and later passes sample.
// A ColorTarget holds float RGBA per pixel (the seed's buffers keep depth in alpha);
// a DepthTarget holds one float per pixel (D32F). Both are row-major, top row first,
// any size; the tile loop addresses them by pixel, so no size needs to be a
// multiple of the tile.
#pragma once

#include <algorithm>
#include <cstddef>
#include <cstring>
#include <vector>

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

struct Rgba {
    float r = 0, g = 0, b = 0, a = 0;
    friend bool operator==(const Rgba&, const Rgba&) = default;
};

class ColorTarget {
public:
    ColorTarget() = default;
    ColorTarget(int width, int height) { resize(width, height); }

    void resize(int width, int height) {
        width_ = width;
        height_ = height;
        texels_.assign(size_t(width) * size_t(height), Rgba{});
    }
    void clear(Rgba value) { fillSpan(texels_.data(), texels_.data() + texels_.size(), value); }

    int width() const { return width_; }
    int height() const { return height_; }
    Rgba& at(int x, int y) { return texels_[size_t(y) * size_t(width_) + size_t(x)]; }
    const Rgba& at(int x, int y) const { return texels_[size_t(y) * size_t(width_) + size_t(x)]; }
    Rgba* row(int y) { return texels_.data() + size_t(y) * size_t(width_); }
    const Rgba* row(int y) const { return texels_.data() + size_t(y) * size_t(width_); }
    const std::vector<Rgba>& texels() const { return texels_; }

private:
    int width_ = 0, height_ = 0;
    std::vector<Rgba> texels_;
};

class DepthTarget {
public:
    DepthTarget() = default;
    DepthTarget(int width, int height) { resize(width, height); }

    void resize(int width, int height) {
        width_ = width;
        height_ = height;
        depth_.assign(size_t(width) * size_t(height), 1.0f);
    }
    void clear(float value) { fillSpan(depth_.data(), depth_.data() + depth_.size(), value); }

    int width() const { return width_; }
    int height() const { return height_; }
    float& at(int x, int y) { return depth_[size_t(y) * size_t(width_) + size_t(x)]; }
    float at(int x, int y) const { return depth_[size_t(y) * size_t(width_) + size_t(x)]; }
    float* row(int y) { return depth_.data() + size_t(y) * size_t(width_); }
    const std::vector<float>& values() const { return depth_; }

private:
    int width_ = 0, height_ = 0;
    std::vector<float> depth_;
};

}  // namespace ts
