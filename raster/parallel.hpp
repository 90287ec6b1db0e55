// The one place the pipeline forks and joins: every parallel loop of raster/ goes
// through parallelFor, which is tbb::parallel_for in every build but a TSan one.
//
// Why a TSan build differs: ThreadSanitizer only sees synchronisation in instrumented
// code, and Debian's libtbb is not instrumented.
// - Without help TSan reports every hand-off between the caller and the tasks (the
//   caller fills a buffer, the tasks read it; the tasks fill slots, the caller reads
//   them after the join) as a race. ForkJoinEdges states those two edges - fork: the
//   caller's writes happen before every task; join: every task's writes happen before
//   the caller continues - which is exactly the guarantee tbb::parallel_for documents.
//   Races between tasks of one loop (the ones worth finding) stay visible.
// - tbb::parallel_for keeps its root wait node in the caller's stack frame, and the
//   thread that finishes the loop's last task updates and reads that node after the
//   task's join edge (TBB's fold_tree, in its headers) and then wakes the caller from
//   inside the uninstrumented library. TSan never sees that ordered before the
//   caller's return, so once the caller's stack holds our data at that address it
//   reports a race. A suppression can match it only while TSan can restore the other
//   thread's stack, which after a few million accesses it cannot: CI failed on such a
//   report, TBB's atomic write against domainStage's locals. So a TSan build forks
//   through a tbb::task_group instead: its tasks touch the caller's frame only through
//   the group's wait counter, atomically, and the group's destructor reads that counter
//   with acquire in instrumented code, so TSan sees the join.
// The tasks run the same bodies on the same threads; only where the range is cut
// differs, and no loop's result may depend on that (the thread-count tests say so).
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
#include <tbb/task_group.h>
#endif

namespace ts {

#if defined(TILESHADE_TSAN)
namespace detail {

// The happens-before edges of one fork-join loop, as TSan annotations.
class ForkJoinEdges {
public:
    ForkJoinEdges() { __tsan_release(&fork_); }
    void taskBegins() const { __tsan_acquire(const_cast<char*>(&fork_)); }
    void taskEnds() const { __tsan_release(const_cast<char*>(&join_)); }
    void joined() const { __tsan_acquire(const_cast<char*>(&join_)); }

private:
    char fork_ = 0;
    char join_ = 0;
};

// Halves the range down to its grain, hands each right half to the group as a task
// and runs the piece left over here: tbb::simple_partitioner's cut, on a task_group.
// A task states the fork edge before it touches the group (its own run() calls).
template <class Range, class Body>
void runSplit(tbb::task_group& group, const ForkJoinEdges& edges, Range range, const Body& body) {
    while (range.is_divisible()) {
        Range right(range, tbb::split());
        group.run([&group, &edges, right, &body] {
            edges.taskBegins();
            runSplit(group, edges, right, body);
            edges.taskEnds();
        });
    }
    body(range);
}

}  // namespace detail
#endif

// body(subrange) for pieces of a tbb::blocked_range split down to its grain size, in
// any order, on any thread; returns when every piece has run.
template <class Value, class Body>
void parallelFor(const tbb::blocked_range<Value>& range, const Body& body) {
#if defined(TILESHADE_TSAN)
    if (range.empty()) return;
    tbb::task_group group;
    const detail::ForkJoinEdges edges;  // after the group: the fork edge covers its set-up
    detail::runSplit(group, edges, range, body);
    group.wait();
    edges.joined();
#else
    tbb::parallel_for(range, body);
#endif
}

// body(i) for every i in [first, last), in any order, on any thread.
template <class Index, class Body>
void parallelFor(Index first, Index last, const Body& body) {
#if defined(TILESHADE_TSAN)
    if (!(first < last)) return;
    // What tbb::parallel_for(first, last, body) runs: a blocked_range of grain 1.
    parallelFor(tbb::blocked_range<Index>(first, last), [&](const tbb::blocked_range<Index>& subrange) {
        for (Index i = subrange.begin(); i != subrange.end(); ++i) body(i);
    });
#else
    tbb::parallel_for(first, last, body);
#endif
}

}  // namespace ts
