// Clears of render targets: whole targets in parallel bands of rows (Pipeline::clear),
// and the load action a draw can carry instead (Targets::clearColor / clearDepth), which
// the tile loop runs one tile at a time.
//
// Why a load action: a clear on its own writes the whole target out to memory, and the
// draw after it reads those lines back in to depth-test and blend against. Cleared by
// the task that then rasterises the tile, the tile's lines are filled in that core's
// cache and reach memory once, with the draw's writes. Same values either way.
#pragma once

#include <optional>

#include <tbb/blocked_range.h>

#include "raster/parallel.hpp"
#include "raster/state.hpp"
#include "raster/target.hpp"

namespace ts {

// One task per band of rows: a full-HD RGBA32F target is 33 MB, and one core's
// bandwidth is not enough to clear it quickly.
template <class Target, class Value> void clearRowsInParallel(Target& target, Value value) {
    parallelFor(tbb::blocked_range<int>(0, target.height(), 16), [&](const auto& r) {
        for (int y = r.begin(); y != r.end(); ++y) fillSpan(target.row(y), target.row(y) + target.width(), value);
    });
}

// The pixels of `rect` set to `value`.
template <class Target, class Value> void fillRect(Target& target, const ScreenRect& rect, Value value) {
    for (int y = rect.y0; y < rect.y1; ++y) fillSpan(target.row(y) + rect.x0, target.row(y) + rect.x1, value);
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

// The load actions of one tile in the targets' memory, `rect` being the tile (the
// tiles must cover the targets).
inline void runLoadClears(const Targets& targets, const ScreenRect& rect) {
    if (targets.clearColor && targets.color) fillRect(*targets.color, rect, *targets.clearColor);
    if (targets.clearColor && targets.colorRgba8) fillRect(*targets.colorRgba8, rect, toUnorm8(*targets.clearColor));
    if (targets.clearDepth) fillRect(*targets.depth, rect, *targets.clearDepth);
}

}  // namespace ts
