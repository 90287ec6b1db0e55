// Binning: setup fills per-tile lists, the tile loop consumes them.
// Triangles are set up in fixed-size chunks of consecutive primitives, one task a
// chunk; each chunk sorts its own triangles into per-tile lists (counting sort, in
// submission order). A tile then walks the chunks in order, so every tile sees its
// triangles in submission order whatever the thread count, without locks.
#pragma once

#include <algorithm>
#include <climits>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "raster/setup.hpp"

namespace ts {

// A draw's tiles are kTileSize pixels a side, or kLargeTileSize for a draw into
// targets that all live in memory and that has many tiles (Pipeline::tileSizeFor).
// The tile buffers of raster/tile_raster.hpp hold kTileSize x kTileSize texels.
inline constexpr int kTileSize = 64;
inline constexpr int kLargeTileSize = 128;
// Triangles per chunk. Fewer, larger chunks mean fewer lists for a tile to walk and
// less per-chunk binning over the grid, while the bunny's 69,666 triangles still make 35
// chunks for two threads. Alternated medians at 2 threads, 512 -> 2048: B1 3.65 ->
// 3.51 ms, B4 29.5 -> 28.3 (its shadow maps 7.5 -> 7.2 and 8.3 -> 8.0), B2 unchanged;
// 4096 gained nothing more.
inline constexpr int kChunkTriangles = 2048;
static_assert((kTileSize & (kTileSize - 1)) == 0 && (kLargeTileSize & (kLargeTileSize - 1)) == 0);

// Prefetch hints for the cache lines of one object, each line it touches (stepping 64
// bytes from its first byte missed the last line of an object that did not start on
// one). No value depends on them.
enum class PrefetchFor { Reading = 0, Writing = 1 };
inline constexpr uintptr_t kCacheLine = 64;
template <PrefetchFor Intent, class T> inline void prefetchObject(const T* p) {
    const uintptr_t first = reinterpret_cast<uintptr_t>(p) & ~(kCacheLine - 1);
    const uintptr_t last = reinterpret_cast<uintptr_t>(p) + sizeof(T) - 1;
    for (uintptr_t line = first; line <= last; line += kCacheLine)
        __builtin_prefetch(reinterpret_cast<const void*>(line), int(Intent));
}

struct TileGrid {
    int tilesX = 0, tilesY = 0;
    int size = kTileSize;                          // pixels per side of a tile, a power of two
    int shift = __builtin_ctz(unsigned(kTileSize));  // log2(size): binning shifts instead of dividing
    ScreenRect scissor{};

    static TileGrid over(const ScreenRect& scissor, int size = kTileSize) {
        TileGrid g;
        g.scissor = scissor;
        g.size = size;
        g.shift = __builtin_ctz(unsigned(size));
        g.tilesX = (scissor.x1 + size - 1) / size;
        g.tilesY = (scissor.y1 + size - 1) / size;
        return g;
    }
    int count() const { return tilesX * tilesY; }
    // The tile column or row of a pixel column or row (>= 0).
    int tileOf(int pixel) const { return pixel >> shift; }
    ScreenRect rect(int tile) const { return rectAt(tile % tilesX, tile / tilesX); }
    ScreenRect rectAt(int tx, int ty) const {
        return ScreenRect{tx * size, ty * size, (tx + 1) * size, (ty + 1) * size}.intersected(scissor);
    }
};

// Does any sample of the tile's pixel rectangle lie on the inside of all three edges?
// Conservative: a false "yes" only costs the tile loop a rejected block.
template <int M> bool triangleMayTouch(const SetupTriangle<M>& t, const ScreenRect& r) {
    const int64_t x0 = pixelCentreFixed(r.x0), x1 = pixelCentreFixed(r.x1 - 1);
    const int64_t y0 = pixelCentreFixed(r.y0), y1 = pixelCentreFixed(r.y1 - 1);
    for (int k = 0; k < 3; ++k) {
        const int64_t ex = t.A[k] > 0 ? x1 : x0, ey = t.B[k] > 0 ? y1 : y0;
        if (t.C[k] + t.A[k] * ex + t.B[k] * ey < t.threshold[k]) return false;  // exact: below 2^48
    }
    return true;
}

// One chunk's set-up triangles and their per-tile lists.
template <int M> struct Chunk {
    // Setup writes each triangle straight into a new last slot (no copy of a ~200-byte
    // record) and gives the slot back when the triangle is culled. The first `count`
    // slots are this draw's; the vector only grows, so that a slot is not
    // value-initialised (zeroed) before setup writes it (emplace_back did: four
    // 64-byte stores per triangle, culled ones too, a third of emitTriangle in B1).
    std::vector<SetupTriangle<M>> triangles;
    uint32_t count = 0;
    std::vector<uint32_t> tileStart;  // tileStart[t]..tileStart[t+1] index into tileTriangles
    std::vector<uint32_t> tileTriangles;
    std::vector<uint32_t> cursor;   // bin()'s write positions, kept to reuse its memory
    std::vector<int32_t> onlyTile;  // bin()'s per-triangle tile when its box lies in one
    std::vector<uint32_t> touched;  // bin()'s per-triangle tiles it may touch otherwise (see forEachTile)
    // bin()'s union of the triangles' pixel bounds (DrawStats::written), taken where
    // bin() reads those bounds anyway rather than on setup's per-triangle path.
    ScreenRect bounds;

    void clear() { count = 0; }
    SetupTriangle<M>& newSlot() {
        // The slots were last read by the previous draw's tile loop, often on the other
        // core, and a store to a line another core holds waits for that copy to be
        // invalidated; the hardware prefetcher does not run ahead of stores. Claiming
        // the lines of the slot kWriteAhead triangles on overlaps those waits. The
        // bunny's depth-only draw into a 2048^2 map, repeated, 2 threads: setup and
        // binning 3.70 -> 2.65 ms (their summed task time 7.0 -> 5.0 ms; 4.3 ms on 1
        // thread). In B4, where other passes come between, the frame gains 1.5%.
        constexpr size_t kWriteAhead = 4;
        if (count == triangles.size()) triangles.resize(std::max<size_t>(2 * triangles.size(), kChunkTriangles));
        if (count + kWriteAhead < triangles.size())
            prefetchObject<PrefetchFor::Writing>(triangles.data() + count + kWriteAhead);
        return triangles[count++];
    }
    void dropSlot() { --count; }

    void bin(const TileGrid& grid) {
        tileStart.assign(size_t(grid.count()) + 1, 0);
        // fn(tile) for each tile of the triangle's box that it may touch. The first pass
        // keeps which those were, one bit per tile of a box of up to 32 tiles, for the
        // second (`touched`): the tests were 40% of bin()'s samples in B1, half of them
        // repeated in the second pass.
        // No bits (a box of more tiles, or one whose tiles the triangle misses): the second
        // pass tests again.
        constexpr uint32_t kTestAgain = 0;
        auto forEachTile = [&](const SetupTriangle<M>& t, uint32_t known, auto&& fn) {
            const int tx0 = grid.tileOf(t.minX), tx1 = grid.tileOf(t.maxX);
            const int ty0 = grid.tileOf(t.minY), ty1 = grid.tileOf(t.maxY);
            const bool fits = (tx1 - tx0 + 1) * (ty1 - ty0 + 1) <= 32;
            uint32_t touched = 0, bit = 1;
            for (int ty = ty0; ty <= ty1; ++ty)
                for (int tx = tx0; tx <= tx1; ++tx, bit <<= 1) {
                    const bool mayTouch = known != kTestAgain ? (known & bit) != 0
                                                              : triangleMayTouch(t, grid.rectAt(tx, ty));
                    touched |= mayTouch ? bit : 0;
                    if (mayTouch) fn(ty * grid.tilesX + tx);
                }
            return fits ? touched : kTestAgain;
        };
        // Most triangles of a dense mesh lie in one tile: the first pass remembers that
        // tile for the second. Such a triangle is not tested against the tile's
        // rectangle: every sample of its pixel box lies in the tile, so the test can
        // only reject a triangle that covers no sample at all, which the tile loop
        // finds covering nothing anyway (B1: the test was 3% of the frame).
        constexpr int32_t kSeveralTiles = -1;
        const uint32_t n = count;  // a local: the stores below may alias the member
        onlyTile.resize(n);
        touched.resize(n);
        int boundX0 = INT_MAX, boundY0 = INT_MAX, boundX1 = INT_MIN, boundY1 = INT_MIN;
        for (uint32_t i = 0; i < n; ++i) {
            const SetupTriangle<M>& t = triangles[i];
            boundX0 = std::min(boundX0, t.minX);
            boundY0 = std::min(boundY0, t.minY);
            boundX1 = std::max(boundX1, t.maxX);
            boundY1 = std::max(boundY1, t.maxY);
            const int tx0 = grid.tileOf(t.minX), ty0 = grid.tileOf(t.minY);
            if (tx0 != grid.tileOf(t.maxX) || ty0 != grid.tileOf(t.maxY)) {
                onlyTile[i] = kSeveralTiles;
                touched[i] = forEachTile(t, kTestAgain, [&](int tile) { ++tileStart[size_t(tile) + 1]; });
                continue;
            }
            const int tile = ty0 * grid.tilesX + tx0;
            onlyTile[i] = tile;
            ++tileStart[size_t(tile) + 1];
        }
        bounds = n == 0 ? ScreenRect{} : ScreenRect{boundX0, boundY0, boundX1 + 1, boundY1 + 1};
        for (size_t i = 1; i < tileStart.size(); ++i) tileStart[i] += tileStart[i - 1];
        tileTriangles.resize(tileStart.back());
        cursor.assign(tileStart.begin(), tileStart.end() - 1);
        for (uint32_t i = 0; i < n; ++i) {
            if (onlyTile[i] != kSeveralTiles) tileTriangles[cursor[size_t(onlyTile[i])]++] = i;
            else forEachTile(triangles[i], touched[i], [&](int tile) { tileTriangles[cursor[size_t(tile)]++] = i; });
        }
    }
};

}  // namespace ts
