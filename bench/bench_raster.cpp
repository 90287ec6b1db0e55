// Rasteriser throughput: SCENES.md B1 (the bunny) and a sweep of triangle sizes,
// each at 1 and 2 threads. Google Benchmark: --benchmark_format=json for machine-
// readable output, --benchmark_repetitions=N for medians. Times are not asserted.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <filesystem>
#include <random>

#include <tbb/task_arena.h>

#include "raster/pipeline.hpp"
#include "scene/bunny_scene.hpp"

namespace {

using namespace ts;

const BunnyScene& bunnyScene() {
    static const BunnyScene scene(loadObj(std::filesystem::path(TILESHADE_ASSET_DIR) / "bunny.obj"));
    return scene;
}

// B1: clear, bunny, ambient + two Lamberts, D32F LESS, RGBA8 UNORM, 1280x720.
void B1_RasterBunny(benchmark::State& state) {
    const int threads = int(state.range(0));
    const auto path = state.range(1) ? ShadePath::Scalar : ShadePath::Simd;
    const BunnyScene& scene = bunnyScene();
    Rgba8Target color(1280, 720);
    DepthTarget depth(1280, 720);
    Pipeline pipeline;
    tbb::task_arena arena(threads);
    DrawStats stats;
    for (auto _ : state) arena.execute([&] { stats = scene.render(pipeline, color, depth, path); });
    state.counters["triangles/s"] =
        benchmark::Counter(double(stats.trianglesIn), benchmark::Counter::kIsIterationInvariantRate);
    state.counters["pixels_shaded"] = double(stats.pixelsShaded);
}
BENCHMARK(B1_RasterBunny)
    ->ArgsProduct({{1, 2}, {0, 1}})
    ->ArgNames({"threads", "scalar"})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

template <class L> struct SweepVaryings {
    Vec4<L> svPosition;
    Vec3<L> colour;
};
struct SweepPS {
    template <class L> Vec4<L> operator()(const SweepVaryings<L>& in) const {
        return {in.colour.x, in.colour.y, in.colour.z, L(1.0f)};
    }
};

// Random right-ish triangles of a given leg length (pixels) over a 1280x720 target,
// about 2 Mpix of coverage per draw whatever the size.
void TriangleSizeSweep(benchmark::State& state) {
    const int size = int(state.range(0)), threads = int(state.range(1));
    const int w = 1280, h = 720;
    const size_t count = std::clamp<size_t>(size_t(4.0e6 / (double(size) * double(size))), 64, 1000000);
    std::mt19937 rng(1);
    std::uniform_real_distribution<float> u(0.0f, 1.0f);
    std::vector<SweepVaryings<float>> v;
    for (size_t i = 0; i < count; ++i) {
        const float x = u(rng) * float(w - size), y = u(rng) * float(h - size), z = u(rng);
        auto at = [&](float px, float py) {
            return SweepVaryings<float>{{px / (w / 2.0f) - 1.0f, 1.0f - py / (h / 2.0f), z, 1.0f}, {u(rng), u(rng), u(rng)}};
        };
        v.push_back(at(x, y));
        v.push_back(at(x + float(size), y));
        v.push_back(at(x, y + float(size)));
    }
    ColorTarget color(w, h);
    DepthTarget depth(w, h);
    Pipeline pipeline;
    PipelineState ps;
    ps.raster.cull = CullMode::None;
    tbb::task_arena arena(threads);
    DrawStats stats;
    for (auto _ : state) {
        depth.clear(1.0f);
        arena.execute([&] {
            stats = pipeline.drawTransformed<SweepVaryings<float>>({&color, &depth}, ps, v, {}, SweepPS{});
        });
    }
    state.counters["Mtris/s"] = benchmark::Counter(double(count) / 1e6, benchmark::Counter::kIsIterationInvariantRate);
    state.counters["Mpix/s"] =
        benchmark::Counter(double(stats.pixelsCovered) / 1e6, benchmark::Counter::kIsIterationInvariantRate);
}
BENCHMARK(TriangleSizeSweep)
    ->ArgsProduct({{1, 2, 4, 8, 16, 32, 64, 128, 256}, {1, 2}})
    ->ArgNames({"size_px", "threads"})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
