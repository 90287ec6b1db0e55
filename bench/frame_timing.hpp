// The loop of the whole-frame benchmarks (bench_frame, bench_knobs): one warm-up render
// that sizes every buffer, then the timed renders on `threads` workers, each pass's
// mean time reported as a counter.
#pragma once

#include <map>
#include <string>

#include <benchmark/benchmark.h>
#include <tbb/task_arena.h>

#include "scene/frame.hpp"

namespace ts::bench {

inline void timeFramePasses(benchmark::State& state, const FrameSettings& settings, int threads) {
    MainFrame frame;
    Pipeline pipeline;
    tbb::task_arena arena(threads);
    arena.execute([&] { frame.render(pipeline, settings); });  // warm-up: allocates the 2048^2 maps
    std::map<std::string, double> passMs;
    for (auto _ : state)
        arena.execute([&] {
            for (const PassTiming& t : frame.render(pipeline, settings)) passMs[t.name] += t.milliseconds;
        });
    for (const auto& [name, ms] : passMs)
        state.counters[name + " ms"] = benchmark::Counter(ms / double(state.iterations()));
}

}  // namespace ts::bench
