// SCENES.md B5: the whole chain (B4 + the magic sphere at F = 16 into both shadow
// maps, its colour and normal buffers, the refraction blend, the B3 blur and depth
// of field with fog) at 1280x720, 1 and 2 threads, with each pass's time as a
// counter (ms, mean over the iterations).
#include <benchmark/benchmark.h>

#include "bench/frame_timing.hpp"

namespace {

using namespace ts;

void B5_Chain(benchmark::State& state) {
    // 1280x720, F = 16, final view
    bench::timeFramePasses(state, FrameSettings{}, int(state.range(0)));
}
BENCHMARK(B5_Chain)->Arg(1)->Arg(2)->ArgName("threads")->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
