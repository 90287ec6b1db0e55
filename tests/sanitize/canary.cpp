// tileshade_sanitizer_canary: one deliberate fault per mode, so .ci/sanitize.sh can
// show that each sanitizer build catches what it is there to catch, with the options
// and suppressions CI uses. A sanitizer run that reports nothing proves little unless
// the same run would have reported a real fault.
//
//   tileshade_sanitizer_canary heap-overflow | signed-overflow | leak | race
//
// `race` is a plain data race between tasks of one ts::parallelFor (raster/parallel.hpp):
// the fork and join edges that wrapper states to ThreadSanitizer, and any suppression
// of TBB-internal frames, must leave such races visible. Exits 0 when the fault went
// unnoticed (the sanitizer under test is not working), 77 when `race` could not run
// its tasks on two threads (nothing shown either way).
#include <atomic>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <thread>

#include <tbb/task_arena.h>

#include "raster/parallel.hpp"

namespace {

// Keep the optimiser from proving the faults away.
volatile int gSink = 0;
volatile int gCount = 8;

int heapOverflow() {
    // A size known only at run time, so UBSan's object-size check cannot see the
    // bound and the fault is ASan's to find.
    const int n = gCount;
    int* p = new int[size_t(n)];
    for (int i = 0; i < n; ++i) p[i] = i;
    gSink = p[n + gSink];  // one past the end
    delete[] p;
    return 0;
}

int signedOverflow() {
    volatile int big = 2147483647;
    gSink = big + 1;
    return 0;
}

int leak() {
    int* p = new int[1000];
    p[0] = 1;
    gSink = p[0];
    p = nullptr;  // the only pointer to the block is gone
    return 0;
}

int race() {
    int shared = 0;                  // written by every task, unsynchronised
    std::atomic<int> onWorker{0};    // relaxed: no happens-before edge
    const std::thread::id caller = std::this_thread::get_id();
    tbb::task_arena arena(2);
    arena.execute([&] {
        ts::parallelFor(0, 64, [&](int) {
            if (std::this_thread::get_id() != caller) onWorker.fetch_add(1, std::memory_order_relaxed);
            std::this_thread::sleep_for(std::chrono::milliseconds(2));  // time for the other thread to steal
            shared = shared + 1;
        });
    });
    gSink = shared;
    if (onWorker.load(std::memory_order_relaxed) == 0) {
        std::fprintf(stderr, "tileshade_sanitizer_canary: every task ran on one thread; no race to show\n");
        return 77;
    }
    return 0;
}

}  // namespace

int main(int argc, char** argv) {
    const char* mode = argc == 2 ? argv[1] : "";
    int rc = -1;
    if (!std::strcmp(mode, "heap-overflow")) rc = heapOverflow();
    if (!std::strcmp(mode, "signed-overflow")) rc = signedOverflow();
    if (!std::strcmp(mode, "leak")) rc = leak();
    if (!std::strcmp(mode, "race")) rc = race();
    if (rc < 0) {
        std::fprintf(stderr, "usage: tileshade_sanitizer_canary heap-overflow | signed-overflow | leak | race\n");
        return 2;
    }
    if (rc == 0) std::printf("tileshade_sanitizer_canary %s: the fault went unnoticed\n", mode);
    return rc;
}
