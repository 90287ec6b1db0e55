// Whole-tile depth planes: a depth target's tiles that one triangle of a depth-only,
// clearing draw covers whole, kept as that triangle's depth function instead of in
// memory (what GPUs call depth-plane compression). A shadow map's floor alone covers
// about half of the map's tiles (127 and 121 of the 256 of B4's maps are still planes
// after the bunny's draw): written out, its depth was 16 MB of stores per map and frame,
// and the lit pass's shadow lookups read it back as cache misses.
//
// The value at a pixel is the one the tile loop's whole-block path writes there
// (tile_raster.hpp, depthOnlyInsideBlock): edges 0 and 2 as exact integers at the
// pixel centre, l1 = float(E2) * rcpArea, l2 = float(E0) * rcpArea, depth
// (z0 + dz1 * l1) + dz2 * l2 clamped to the viewport's range as x86 max/min clamp.
// The draw's depth test passed everywhere (the load clear is at or past the range),
// so the tile holds exactly that. tests/test_depth_planes.cpp checks both agree.
//
// Who keeps it: the tile loop (pipeline.hpp) records a tile's plane, and resolves it
// (writes the depths) before any later draw touches the tile; a draw that clears the
// tile drops it. Every other access to the target's pixels resolves all of them
// first (DepthTarget). The shadow lookups read planes as they are (shadow_shader.hpp).
#pragma once

#include <algorithm>
#include <cstdint>
#include <vector>

#include "raster/fixed_point.hpp"

namespace ts {

struct WholeTilePlane {
    int32_t A0 = 0, B0 = 0, A2 = 0, B2 = 0;  // edges 0 and 2 (edge 1 only weighs vertex 0)
    int64_t C0 = 0, C2 = 0;
    float rcpArea = 0.0f, z0 = 0.0f, dz1 = 0.0f, dz2 = 0.0f;
    float minDepth = 0.0f, maxDepth = 1.0f;
    float clearDepth = 1.0f;  // the draw's load clear, which every pixel's depth passed

    // The depth at pixel (x, y), bit for bit what the whole-block path wrote.
    float at(int x, int y) const {
        const int64_t px = pixelCentreFixed(x), py = pixelCentreFixed(y);
        // Exact integers below 2^47 (fixed_point.hpp); one rounding each to float, as
        // the double lanes' conversion rounds the same exact value once.
        const float e0 = float(C0 + int64_t(A0) * px + int64_t(B0) * py);
        const float e2 = float(C2 + int64_t(A2) * px + int64_t(B2) * py);
        const float l1 = e2 * rcpArea, l2 = e0 * rcpArea;
        const float z = (z0 + dz1 * l1) + dz2 * l2;
        // x86 maxps/minps: the second operand when either is NaN.
        const float above = z > minDepth ? z : minDepth;
        return above < maxDepth ? above : maxDepth;
    }
};

// The planes of one target, per tile of the grid they were recorded on. Tasks of one
// draw set and drop different tiles at once; nothing else changes them during a draw.
class WholeTilePlanes {
public:
    // Called before a draw's tile loop: true when the draw's grid is the one the planes
    // were kept on (or none are kept; then it becomes so). A false return means the
    // caller must resolve them all first.
    bool beginDraw(int tileSize, int tilesX, int tilesY) {
        if (tileSize == tileSize_ && tilesX == tilesX_ && tilesY == tilesY_) return true;
        if (any()) return false;
        tileSize_ = tileSize, tilesX_ = tilesX, tilesY_ = tilesY;
        tileShift_ = __builtin_ctz(unsigned(tileSize));  // grids' tiles are powers of two
        held_.assign(size_t(tilesX) * size_t(tilesY), 0);  // allocates only when the grid changes
        planes_.resize(held_.size());
        return true;
    }

    bool any() const { return std::any_of(held_.begin(), held_.end(), [](std::uint8_t h) { return h != 0; }); }
    bool holds(int tile) const { return held_[size_t(tile)] != 0; }
    const WholeTilePlane& plane(int tile) const { return planes_[size_t(tile)]; }
    void set(int tile, const WholeTilePlane& p) { planes_[size_t(tile)] = p, held_[size_t(tile)] = 1; }
    void drop(int tile) { held_[size_t(tile)] = 0; }
    void dropAll() { std::fill(held_.begin(), held_.end(), std::uint8_t(0)); }

    int tileSize() const { return tileSize_; }  // 0: no grid yet, no planes
    int tileShift() const { return tileShift_; }
    int tilesX() const { return tilesX_; }
    // The tile that holds pixel (x, y) of the target.
    int tileOf(int x, int y) const { return (y >> tileShift_) * tilesX_ + (x >> tileShift_); }

    // Pixel (x, y)'s depth if its tile holds a plane; else false.
    bool depthAt(int x, int y, float& depth) const {
        if (held_.empty()) return false;
        const int tile = tileOf(x, y);
        if (!holds(tile)) return false;
        depth = plane(tile).at(x, y);
        return true;
    }

    // Writes every held tile's depths into rows of `stride` floats at `pixels` and drops them.
    void resolveAll(float* pixels, std::ptrdiff_t stride, int width, int height) {
        for (int tile = 0; tile < int(held_.size()); ++tile) {
            if (!holds(tile)) continue;
            const int x0 = (tile % tilesX_) * tileSize_, y0 = (tile / tilesX_) * tileSize_;
            const int x1 = std::min(width, x0 + tileSize_), y1 = std::min(height, y0 + tileSize_);
            for (int y = y0; y < y1; ++y)
                for (int x = x0; x < x1; ++x) pixels[std::ptrdiff_t(y) * stride + x] = plane(tile).at(x, y);
            drop(tile);
        }
    }

private:
    int tileSize_ = 0, tileShift_ = 0, tilesX_ = 0, tilesY_ = 0;
    std::vector<std::uint8_t> held_;
    std::vector<WholeTilePlane> planes_;
};

}  // namespace ts
