// The one place the pipeline forks and joins: every parallel loop of raster/ goes
// through parallelFor, a thin layer over tbb::parallel_for.
//
// Why a layer at all: ThreadSanitizer only sees synchronisation in instrumented code,
// and Debian's libtbb is not instrumented. Without help TSan reports every hand-off
// between the caller and the tasks (the caller fills a buffer, the tasks read it; the
// tasks fill slots, the caller reads them after the join) as a race. In a TSan build
// the wrapper states those two edges - fork: the caller's writes happen before every
// task; join: every task's writes happen before the caller continues - which is
// exactly the guarantee tbb::parallel_for documents. Races between tasks of one loop
// (the ones worth finding) stay visible. In other builds the annotations are empty.
#pragma once

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#if defined(__SANITIZE_THREAD__)
#define TILESHADE_TSAN 1
#elif defined(__has_feature)
#if __has_feature(thread_sanitizer)
#define TILESHADE_TSAN 1
#endif
#endif

#if defined(TILESHADE_TSAN)
#include <sanitizer/tsan_interface.h>
#endif

namespace ts {

// The happens-before edges of one fork-join loop, as TSan annotations.
class ForkJoinEdges {
public:
#if defined(TILESHADE_TSAN)
    ForkJoinEdges() { __tsan_release(&fork_); }
    void taskBegins() const { __tsan_acquire(const_cast<char*>(&fork_)); }
    void taskEnds() const { __tsan_release(const_cast<char*>(&join_)); }
    void joined() const { __tsan_acquire(const_cast<char*>(&join_)); }

private:
    char fork_ = 0;
    char join_ = 0;
#else
    void taskBegins() const {}
    void taskEnds() const {}
    void joined() const {}
#endif
};

// body(i) for every i in [first, last), in any order, on any thread.
template <class Index, class Body>
void parallelFor(Index first, Index last, const Body& body) {
    const ForkJoinEdges edges;
    tbb::parallel_for(first, last, [&](Index i) {
        edges.taskBegins();
        body(i);
        edges.taskEnds();
    });
    edges.joined();
}

// body(subrange) over a tbb::blocked_range split down to its grain size.
template <class Value, class Body>
void parallelFor(const tbb::blocked_range<Value>& range, const Body& body) {
    const ForkJoinEdges edges;
    tbb::parallel_for(range, [&](const tbb::blocked_range<Value>& subrange) {
        edges.taskBegins();
        body(subrange);
        edges.taskEnds();
    });
    edges.joined();
}

}  // namespace ts
