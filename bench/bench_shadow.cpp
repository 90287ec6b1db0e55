// SCENES.md B4, the shadow scene: two shadow passes (floor + bunny into 2048x2048
// RGBA32F + D32F per light) and the lit scene pass at 1280x720, at 1 and 2 threads.
// Wall time per frame, plus the mean times as counters (ms): shadow_passes (both maps,
// drawn at once: MainScene::renderShadowMaps), main_pass. Google Benchmark;
// --benchmark_format=json. No assertions.
#include <benchmark/benchmark.h>

#include <chrono>

#include <tbb/task_arena.h>

#include "raster/pipeline.hpp"
#include "scene/main_scene.hpp"

namespace {

using namespace ts;
using Clock = std::chrono::steady_clock;

double msSince(Clock::time_point t0) { return std::chrono::duration<double, std::milli>(Clock::now() - t0).count(); }

MainScene& scene() {
    static MainScene s;  // bunny, procedural floor maps, 2048^2 shadow maps
    return s;
}

void B4_ShadowScene(benchmark::State& state) {
    const int threads = int(state.range(0));
    const auto path = state.range(1) ? ShadePath::Scalar : ShadePath::Simd;
    MainScene& s = scene();
    ColorTarget color(1280, 720);
    DepthTarget depth(1280, 720);
    Pipeline pipeline;
    tbb::task_arena arena(threads);
    double shadows = 0.0, main = 0.0;
    DrawStats stats;
    // Warm-up frame: allocates the shadow maps and the pipeline's scratch, faults in pages.
    arena.execute([&] { s.render(pipeline, color, depth, path); });
    for (auto _ : state) {
        arena.execute([&] {
            auto t0 = Clock::now();
            stats = s.renderShadowMaps(pipeline, path);
            shadows += msSince(t0);
            t0 = Clock::now();
            stats += s.renderLitScene(pipeline, color, depth, path);
            main += msSince(t0);
        });
    }
    const double n = double(state.iterations());
    state.counters["shadow_passes_ms"] = shadows / n;
    state.counters["main_pass_ms"] = main / n;
    state.counters["pixels_shaded"] = double(stats.pixelsShaded);
}
BENCHMARK(B4_ShadowScene)
    ->ArgsProduct({{1, 2}, {0, 1}})
    ->ArgNames({"threads", "scalar"})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
