// Heap allocation counter for bench_peer (issue [8/9]: zero allocations per frame
// in steady state). This executable defines malloc and its siblings and forwards
// them to glibc's own entry points (__libc_malloc and friends, which glibc exports
// for exactly this), so every allocation of the process is seen: C++ new (libstdc++
// calls malloc), oneTBB's task machinery, and C code. Counting is off unless a
// measurement switches it on, so Mesa's allocations outside tileshade's frames (and
// the GL side's own) never reach the count.
#include "alloc_count.hpp"

#include <atomic>
#include <cerrno>
#include <cstddef>

extern "C" {
void* __libc_malloc(size_t);
void* __libc_calloc(size_t, size_t);
void* __libc_realloc(void*, size_t);
void* __libc_memalign(size_t, size_t);
void __libc_free(void*);
}

namespace {
std::atomic<bool> gCounting{false};
std::atomic<unsigned long long> gCount{0};

inline void note() {
    if (gCounting.load(std::memory_order_relaxed)) gCount.fetch_add(1, std::memory_order_relaxed);
}
}  // namespace

namespace peer {
void startCountingAllocations() {
    gCount.store(0);
    gCounting.store(true);
}
unsigned long long stopCountingAllocations() {
    gCounting.store(false);
    return gCount.load();
}
}  // namespace peer

extern "C" {
void* malloc(size_t n) {
    note();
    return __libc_malloc(n);
}
void* calloc(size_t count, size_t n) {
    note();
    return __libc_calloc(count, n);
}
void* realloc(void* p, size_t n) {
    note();
    return __libc_realloc(p, n);
}
void free(void* p) { __libc_free(p); }
void* memalign(size_t alignment, size_t n) {
    note();
    return __libc_memalign(alignment, n);
}
void* aligned_alloc(size_t alignment, size_t n) {
    note();
    return __libc_memalign(alignment, n);
}
int posix_memalign(void** out, size_t alignment, size_t n) {
    note();
    void* p = __libc_memalign(alignment, n);
    if (!p) return ENOMEM;
    *out = p;
    return 0;
}
}
