// Clears of render targets: whole targets in parallel bands of rows (Pipeline::clear),
// and the load action a draw can carry instead (Targets::clearColor / clearDepth), which
// the tile loop runs one tile at a time.
//
// Why a load action: a clear on its own writes the whole target out to memory, and the
// draw after it reads those lines back in to depth-test and blend against. Cleared by
// the task that then rasterises the tile, the tile's lines are filled in that core's
// cache and reach memory once, with the draw's writes. Same values either way.
#pragma once

#include <cstdint>
#include <optional>
#include <span>
#include <type_traits>

#include <tbb/blocked_range.h>

#include "raster/bin.hpp"
#include "raster/parallel.hpp"
#include "raster/state.hpp"
#include "raster/target.hpp"

namespace ts {

// One task per band of rows: a full-HD RGBA32F target is 33 MB, and one core's
// bandwidth is not enough to clear it quickly.
template <class Target, class Value> void clearRowsInParallel(Target& target, Value value) {
    if constexpr (std::is_same_v<Target, DepthTarget>) target.dropPlanes();  // every pixel is written
    parallelFor(tbb::blocked_range<int>(0, target.height(), 16), [&](const auto& r) {
        for (int y = r.begin(); y != r.end(); ++y) fillSpan(target.row(y), target.row(y) + target.width(), value);
    });
}

// The pixels of `rect` set to `value`, from the tile loop (rowInDraw).
template <class Target, class Value> void fillRect(Target& target, const ScreenRect& rect, Value value) {
    for (int y = rect.y0; y < rect.y1; ++y)
        fillSpan(target.rowInDraw(y) + rect.x0, target.rowInDraw(y) + rect.x1, value);
}

inline bool hasLoadClears(const Targets& targets) { return targets.clearColor || targets.clearDepth; }

// Runs a draw's load actions now, on whole targets, and returns its targets without
// them: for a draw whose tiles do not cover its targets (a viewport smaller than the
// target), and for the line and geometry paths, which clear before they rasterise.
inline Targets withLoadClearsDone(const Targets& targets) {
    if (targets.clearColor && targets.color) clearRowsInParallel(*targets.color, *targets.clearColor);
    if (targets.clearColor && targets.colorRgba8) clearRowsInParallel(*targets.colorRgba8, toUnorm8(*targets.clearColor));
    if (targets.clearDepth) clearRowsInParallel(*targets.depth, *targets.clearDepth);
    Targets done = targets;
    done.clearColor.reset();
    done.clearDepth.reset();
    return done;
}

// The flags of KnownClearTiles for the targets a draw's tile loop writes in memory;
// a span is empty where none are kept (no target, or a grid that is not the target's).
struct KnownClearOfDraw {
    std::span<std::uint8_t> color, colorRgba8, depth;
};

template <class Target, class Value>
std::span<std::uint8_t> beginKnownClear(Target* target, const TileGrid& grid, const std::optional<Value>& clear) {
    if (!target) return {};
    if (grid.scissor != ScreenRect{0, 0, target->width(), target->height()}) {
        target->knownClearTiles().forget();  // a scissored grid numbers its tiles differently
        return {};
    }
    return target->knownClearTiles().beginDraw(grid.size, size_t(grid.count()), clear);
}

// The colour clear as an RGBA8 target stores it.
inline std::optional<Rgba8> rgba8ClearOf(const Targets& targets) {
    if (!targets.clearColor) return std::nullopt;
    return toUnorm8(*targets.clearColor);
}

// Before the tile loop's tasks: `inMemory` is the draw's targets with the clears that
// run in the targets' memory; `depthWritten`, whether the draw writes its depth target
// at all (not when the depth stays in the tile buffers).
inline KnownClearOfDraw beginKnownClear(const Targets& inMemory, bool depthWritten, const TileGrid& grid) {
    return {beginKnownClear(inMemory.color, grid, inMemory.clearColor),
            beginKnownClear(inMemory.colorRgba8, grid, rgba8ClearOf(inMemory)),
            beginKnownClear(depthWritten ? inMemory.depth : nullptr, grid, inMemory.clearDepth)};
}

// One target's load clear of one tile, unless the tile is known to hold the value;
// then what is known of the tile: nothing once the draw's triangles touch it.
template <class Target, class Value>
void clearTileUnlessKnown(Target* target, const std::optional<Value>& clear, std::span<std::uint8_t> known, int tile,
                          const ScreenRect& rect, bool touched) {
    const bool holdsClear = !known.empty() && known[size_t(tile)];
    if (target && clear && !holdsClear) fillRect(*target, rect, *clear);
    if (!known.empty()) known[size_t(tile)] = !touched && (holdsClear || (target && clear));
}

// The load actions of one tile in the targets' memory, `rect` being the tile (the
// tiles must cover the targets); `touched`: the draw's triangles may write the tile.
inline void runLoadClears(const Targets& inMemory, const KnownClearOfDraw& known, int tile, const ScreenRect& rect,
                          bool touched) {
    clearTileUnlessKnown(inMemory.color, inMemory.clearColor, known.color, tile, rect, touched);
    clearTileUnlessKnown(inMemory.colorRgba8, rgba8ClearOf(inMemory), known.colorRgba8, tile, rect, touched);
    clearTileUnlessKnown(inMemory.depth, inMemory.clearDepth, known.depth, tile, rect, touched);
}

}  // namespace ts
