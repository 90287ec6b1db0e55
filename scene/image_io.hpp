// Image files in and out: textures from disk (stb_image, tinyexr) and frames to disk.
// Sits at the scene/ edge: the loaders feed Texture2D to the passes, the writers take
// a finished ColorTarget. Contract: bad input throws ts::InputError naming the path
// and the problem; a writer never leaves a half-written file at the target path.
#pragma once

#include <cstdint>
#include <filesystem>

#include "raster/target.hpp"
#include "raster/texture.hpp"

namespace ts {

// D3D11's texture limit; a header claiming more is corrupt or hostile, and we refuse
// it before allocating.
inline constexpr int kMaxImageExtent = 16384;

// Any format stb_image reads (PNG, JPEG, BMP, TGA, GIF, PSD, HDR, PNM) as 4-channel
// RGBA8, plus OpenEXR (converted with floatToUnorm8). Missing alpha reads as 255.
// No sRGB decode: bytes are kept as stored.
Texture2D loadImageRgba8(const std::filesystem::path& path);

// Float RGBA: OpenEXR through tinyexr (32-bit channels bit-exact, half widened exactly),
// Radiance HDR through stb_image (linear), 16-bit PNG as k / 65535, and every 8-bit
// format as k / 255 (the UNORM rule, so no gamma is applied, unlike stbi_loadf).
Texture2D loadImageFloat(const std::filesystem::path& path);

// 8-bit RGBA PNG: each channel through floatToUnorm8; alpha is 255 unless keepAlpha
// (our targets keep depth in alpha, which an image viewer would show as holes).
void writePng(const std::filesystem::path& path, const ColorTarget& image, bool keepAlpha = false);

// Lossless 32-bit float RGBA OpenEXR (ZIP, or no compression below 16x16), alpha kept:
// the debugging dump of a target, depth included.
void writeExr(const std::filesystem::path& path, const ColorTarget& image);

}  // namespace ts
