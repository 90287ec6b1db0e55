// Counts the process's heap allocations (malloc, calloc, realloc, the aligned ones;
// operator new goes through malloc) between start and stop; see alloc_count.cpp.
#pragma once

namespace peer {
void startCountingAllocations();
unsigned long long stopCountingAllocations();  // allocations since start
}  // namespace peer
