// SCENES.md B3: 1280x720 RGBA32F -> 640x360 box blur of 8x8 texels, as 16 bilinear
// taps (the seed's trick) or 64 exact taps, at 1 and 2 threads, through the pass
// kernel or (per_pixel) the rasterised shader; and a streaming copy of the same
// bytes, the memory-bandwidth yardstick for the pass.
#include <benchmark/benchmark.h>

#include <cstring>
#include <random>

#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include "raster/fullscreen.hpp"
#include "stages/blur_shader.hpp"

namespace {

using namespace ts;

const ColorTarget& blurInput() {
    static const ColorTarget img = [] {
        ColorTarget t(1280, 720);
        std::mt19937 rng(1);
        std::uniform_real_distribution<float> u(0.0f, 1.0f);
        for (int y = 0; y < 720; ++y)
            for (int x = 0; x < 1280; ++x) t.at(x, y) = {u(rng), u(rng), u(rng), u(rng)};
        return t;
    }();
    return img;
}

void B3_Blur(benchmark::State& state) {
    const int threads = int(state.range(0));
    const auto taps = state.range(1) ? BlurTaps::Exact : BlurTaps::Bilinear;
    const bool perPixel = state.range(2) != 0;  // the rasterised shader, not the pass kernel
    const ColorTarget& src = blurInput();
    ColorTarget out(640, 360);
    Pipeline pipeline;
    const BlurShader shader(Texture2D::viewOf(src), 2, 8, taps);
    tbb::task_arena arena(threads);
    for (auto _ : state)
        arena.execute([&] {
            if (perPixel) drawFullscreenPerPixel(pipeline, out, shader);
            else drawFullscreen(pipeline, out, shader);
        });
    state.counters["input_Mpix/s"] = benchmark::Counter(1280.0 * 720.0 / 1e6, benchmark::Counter::kIsIterationInvariantRate);
}
BENCHMARK(B3_Blur)
    ->ArgsProduct({{1, 2}, {0, 1}, {0, 1}})
    ->ArgNames({"threads", "exact", "per_pixel"})->Unit(benchmark::kMillisecond)->UseRealTime();

// The bytes the pass must move at least: read the input once, write the output once.
void B3_StreamingCopy(benchmark::State& state) {
    const int threads = int(state.range(0));
    const ColorTarget& src = blurInput();
    std::vector<Rgba> dst(src.texels().size());
    tbb::task_arena arena(threads);
    for (auto _ : state)
        arena.execute([&] {
            tbb::parallel_for(tbb::blocked_range<size_t>(0, dst.size(), 1 << 16), [&](const auto& r) {
                std::memcpy(dst.data() + r.begin(), src.texels().data() + r.begin(), r.size() * sizeof(Rgba));
            });
        });
    benchmark::DoNotOptimize(dst.data());
    state.counters["GB/s"] = benchmark::Counter(2.0 * double(dst.size() * sizeof(Rgba)) / 1e9,
                                                benchmark::Counter::kIsIterationInvariantRate);
}
BENCHMARK(B3_StreamingCopy)->Arg(1)->Arg(2)->ArgName("threads")->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
