// The speed-for-accuracy knobs as benchmarks: SCENES.md B5 (the whole chain, 1280x720,
// 2 threads) once with every knob exact and once per knob variant of `tileshade study`
// (app/study.cpp, the same list), each pass's time as a counter. The study adds the
// error of each variant; this is the repeatable timing, with Google Benchmark's
// repetitions and JSON:
//   build/release/bench/bench_knobs --benchmark_repetitions=5 --benchmark_format=json
#include <benchmark/benchmark.h>

#include <string>

#include "app/study.hpp"
#include "bench/frame_timing.hpp"

namespace {

using namespace ts;

void renderFrames(benchmark::State& state, const FrameSettings& settings) {
    bench::timeFramePasses(state, settings, 2);
}

const int registered = [] {
    const FrameSettings reference = app::referenceSettings(1280, 720);
    benchmark::RegisterBenchmark("Knob/exact", [reference](benchmark::State& s) { renderFrames(s, reference); })
        ->Unit(benchmark::kMillisecond)
        ->UseRealTime();
    for (const app::KnobVariant& v : app::knobVariants()) {
        FrameSettings settings = reference;
        v.apply(settings);
        benchmark::RegisterBenchmark(("Knob/" + v.knob + "=" + v.value).c_str(),
                                     [settings](benchmark::State& s) { renderFrames(s, settings); })
            ->Unit(benchmark::kMillisecond)
            ->UseRealTime();
    }
    return 0;
}();

}  // namespace

BENCHMARK_MAIN();
