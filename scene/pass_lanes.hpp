// Passes that share no buffer, drawn at once. Each needs a Pipeline of its own (a
// pipeline keeps one draw's scratch at a time); the first uses the caller's and the
// others borrow the lanes kept here, so a steady frame allocates nothing.
//
// Why at once rather than one after another, each pass split over the threads: a
// draw's parallel loops end in joins, and a shadow map's end with the threads' shares
// uneven. Two passes in flight fill those gaps with each other's work (B5 at 2
// threads: the shadow maps and the sphere's colours 14.2 -> 11.7 ms together).
#pragma once

#include <cstddef>
#include <vector>

#include <tbb/task_arena.h>

#include "raster/parallel.hpp"
#include "raster/pipeline.hpp"

namespace ts {

class PassLanes {
public:
    // pass(k, pipeline) for every k in [0, count), at once: k = 0 through `first`,
    // the others through this object's pipelines, which take first's knobs. A copy
    // starts with pipelines of its own. In order through `first` when inOrder(first).
    template <class Pass> void run(Pipeline& first, size_t count, const Pass& pass) {
        if (count == 1 || inOrder(first)) {
            for (size_t k = 0; k < count; ++k) pass(k, first);
            return;
        }
        if (lanes_.size() < count - 1) lanes_.resize(count - 1);
        for (Pipeline& lane : lanes_) lane.setKnobs(first.knobs());
        parallelFor(size_t(0), count, [&](size_t k) { pass(k, k == 0 ? first : lanes_[k - 1]); });
    }

    // Passes run one after another when a pixel trace is bound (its records name one
    // pass at a time) or the calling task's arena has one thread (nothing could
    // overlap, and a debugger then steps through them in order).
    static bool inOrder(const Pipeline& first) {
        return first.trace() != nullptr || tbb::this_task_arena::max_concurrency() == 1;
    }

private:
    std::vector<Pipeline> lanes_;
};

}  // namespace ts
