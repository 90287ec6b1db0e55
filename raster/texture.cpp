// Texture2D construction: size checks and ownership. Fetching is inline in the
// header (it is on the per-pixel path); only the cold factories live here.
// Contract: every factory either yields a valid texture or throws std::invalid_argument.
#include "raster/texture.hpp"

#include <stdexcept>
#include <string>

namespace ts {

void Texture2D::checkExtent(int width, int height) {
    if (width < 1 || height < 1 || width > kMaxTextureExtent || height > kMaxTextureExtent)
        throw std::invalid_argument("Texture2D: size " + std::to_string(width) + "x" +
                                    std::to_string(height) + " outside [1, 2^24]");
}

Texture2D Texture2D::fromFloat(int width, int height, std::vector<Rgba> texels) {
    checkExtent(width, height);
    if (texels.size() != size_t(width) * size_t(height))
        throw std::invalid_argument("Texture2D::fromFloat: texel count does not match size");
    auto store = std::make_shared<const std::vector<Rgba>>(std::move(texels));
    Texture2D t;
    t.f32_ = store->data();
    t.owner_ = std::move(store);
    t.width_ = width;
    t.height_ = height;
    t.format_ = TexelFormat::Rgba32Float;
    return t;
}

Texture2D Texture2D::fromRgba8(int width, int height, std::vector<std::uint8_t> rgba) {
    checkExtent(width, height);
    if (rgba.size() != 4 * size_t(width) * size_t(height))
        throw std::invalid_argument("Texture2D::fromRgba8: byte count is not 4 * width * height");
    auto store = std::make_shared<const std::vector<std::uint8_t>>(std::move(rgba));
    Texture2D t;
    t.u8_ = store->data();
    t.owner_ = std::move(store);
    t.width_ = width;
    t.height_ = height;
    t.format_ = TexelFormat::Rgba8Unorm;
    return t;
}

Texture2D Texture2D::viewFloat(const Rgba* texels, int width, int height) {
    checkExtent(width, height);
    if (texels == nullptr) throw std::invalid_argument("Texture2D::viewFloat: null texels");
    Texture2D t;
    t.f32_ = texels;
    t.width_ = width;
    t.height_ = height;
    t.format_ = TexelFormat::Rgba32Float;
    return t;
}

Texture2D Texture2D::viewOf(const ColorTarget& target) {
    return viewFloat(target.texels().data(), target.width(), target.height());
}

Texture2D Texture2D::viewOf(const DepthTarget& target) {
    (void)target.values();  // asserts that every pixel is in memory
    return viewOfMemory(target);
}

Texture2D Texture2D::viewOfMemory(const DepthTarget& target) {
    checkExtent(target.width(), target.height());
    Texture2D t;
    t.r32_ = target.memory();
    t.width_ = target.width();
    t.height_ = target.height();
    t.format_ = TexelFormat::R32Float;
    return t;
}

}  // namespace ts
