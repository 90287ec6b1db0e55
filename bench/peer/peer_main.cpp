// bench_peer: "why not just use llvmpipe?" SCENES.md B1..B5 rendered by tileshade and
// by Mesa's llvmpipe (EGL surfaceless, OpenGL 4.5 core, D3D clip conventions) on the
// same cores in the same run; prints both medians and the ratios as a table and
// optionally JSON, and checks that both drew the same picture (PNG files and the
// mean absolute difference). llvmpipe runs in its best configuration (issue [8/9]):
// LP_NUM_THREADS = --threads, and glibc malloc tuned so it keeps its per-frame memory.
#include <malloc.h>
#include <pthread.h>
#include <sched.h>

#include <algorithm>
#include <chrono>
#include <climits>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include <CLI/CLI.hpp>
#include <tbb/task_arena.h>

#include "alloc_count.hpp"
#include "gl_context.hpp"
#include "gl_scenes.hpp"
#include "images.hpp"
#include "peer.hpp"
#include "ts_scenes.hpp"

namespace peer {

const std::vector<SceneCase>& allCases() {
    static const std::vector<SceneCase> cases = {
        {"B1", "raster-bunny", 0.2},      {"B2F16", "tess-sphere F=16", 0.3}, {"B2F64", "tess-sphere F=64", 0.2},
        {"B3", "blur", 0.15},             {"B4", "shadow-scene", 0.1},        {"B5", "chain", 0.1},
    };
    return cases;
}

}  // namespace peer

namespace {

using namespace peer;
using Clock = std::chrono::steady_clock;

// Issue [8/9]: glibc keeps what llvmpipe frees each frame instead of unmapping and
// re-faulting it: no mmap below 32 MiB, never trim, grow the heap 64 MiB at a time.
void tuneMalloc() {
    mallopt(M_MMAP_THRESHOLD, 32 << 20);
    mallopt(M_TRIM_THRESHOLD, INT_MAX);
    mallopt(M_TOP_PAD, 64 << 20);
}

struct Times {
    std::vector<double> ms;
    double median() const {
        if (ms.empty()) return 0.0;
        std::vector<double> s = ms;
        std::sort(s.begin(), s.end());
        const size_t n = s.size();
        return n % 2 ? s[n / 2] : 0.5 * (s[n / 2 - 1] + s[n / 2]);
    }
    double min() const { return ms.empty() ? 0.0 : *std::min_element(ms.begin(), ms.end()); }
    double max() const { return ms.empty() ? 0.0 : *std::max_element(ms.begin(), ms.end()); }
};

// Times `frames` frames after `warmup` untimed ones; with `allocations`, also adds the
// heap allocations the timed frames made (the steady state: warm-up frames grow
// whatever scratch memory the runner keeps).
void run(Runner& r, int warmup, int frames, Times& into, unsigned long long* allocations = nullptr) {
    for (int i = 0; i < warmup; ++i) r.frame();
    into.ms.reserve(into.ms.size() + size_t(frames));  // the bench's own memory, before counting
    if (allocations) startCountingAllocations();
    for (int i = 0; i < frames; ++i) {
        const auto t0 = Clock::now();
        r.frame();
        into.ms.push_back(std::chrono::duration<double, std::milli>(Clock::now() - t0).count());
    }
    if (allocations) *allocations += stopCountingAllocations();
}

// The first `count` CPUs this process may run on (its affinity mask), in order.
std::vector<int> allowedCpus(int count) {
    cpu_set_t set;
    CPU_ZERO(&set);
    std::vector<int> cpus;
    if (sched_getaffinity(0, sizeof set, &set) != 0) return cpus;
    for (int c = 0; c < CPU_SETSIZE && int(cpus.size()) < count; ++c)
        if (CPU_ISSET(c, &set)) cpus.push_back(c);
    return cpus;
}

// body() with the calling thread on `cpu` alone (a one-thread task_arena runs its work
// on the calling thread), then the thread's own mask again.
template <class Body> void pinnedTo(int cpu, const Body& body) {
    cpu_set_t old, one;
    pthread_getaffinity_np(pthread_self(), sizeof old, &old);
    CPU_ZERO(&one);
    CPU_SET(cpu, &one);
    pthread_setaffinity_np(pthread_self(), sizeof one, &one);
    body();
    pthread_setaffinity_np(pthread_self(), sizeof old, &old);
}

// B5 on one thread, pinned to each CPU in turn, against B5 on all of them. The two
// logical CPUs of this machine do not always run at one speed (B5 on one thread has
// measured 51.5 ms on CPU 0 and 68.6 ms on CPU 1 in the same minute), and an unpinned
// run lands on either, so the speed-up is given against the fastest CPU, beside the
// time the CPUs' own speeds allow when the work splits perfectly (1 / sum of 1 / t_i).
struct Scaling {
    std::vector<int> cpus;
    std::vector<Times> one;  // per CPU
    Times many;
    size_t fastest() const {
        size_t f = 0;
        for (size_t i = 1; i < one.size(); ++i)
            if (one[i].median() < one[f].median()) f = i;
        return f;
    }
    double fastestMs() const { return one[fastest()].median(); }
    double speedup() const { return fastestMs() / many.median(); }
    double idealMs() const {
        double rate = 0.0;
        for (const Times& t : one) rate += 1.0 / t.median();
        return 1.0 / rate;
    }
    double efficiency() const { return idealMs() / many.median(); }
};

struct Result {
    SceneCase scene;
    Times tileshade, llvmpipe;
    ImageDifference diff;
    unsigned long long tsAllocations = 0;  // over all timed tileshade frames
    std::string tsPng, glPng, diffPng;
    double allocationsPerFrame() const { return tileshade.ms.empty() ? 0.0 : double(tsAllocations) / double(tileshade.ms.size()); }
    double ratio() const { return tileshade.median() / llvmpipe.median(); }
};

std::string cpuModel() {
    std::ifstream in("/proc/cpuinfo");
    for (std::string line; std::getline(in, line);)
        if (line.rfind("model name", 0) == 0) {
            const size_t colon = line.find(':');
            if (colon != std::string::npos) return line.substr(line.find_first_not_of(" \t", colon + 1));
        }
    return "unknown";
}

std::string loadAverage() {
    std::ifstream in("/proc/loadavg");
    double a = 0, b = 0, c = 0;
    in >> a >> b >> c;
    char buf[64];
    std::snprintf(buf, sizeof buf, "%.2f %.2f %.2f", a, b, c);
    return buf;
}

std::string jsonString(const std::string& s) {
    std::string out = "\"";
    for (char c : s) {
        if (c == '"' || c == '\\') out += '\\';
        if (static_cast<unsigned char>(c) < 0x20) continue;
        out += c;
    }
    return out + "\"";
}

std::string fixed(double v, int digits) {
    char buf[64];
    std::snprintf(buf, sizeof buf, "%.*f", digits, v);
    return buf;
}

std::string jsonTimes(const Times& t) {
    std::ostringstream o;
    o << "{\"median\": " << fixed(t.median(), 4) << ", \"min\": " << fixed(t.min(), 4) << ", \"max\": " << fixed(t.max(), 4)
      << ", \"frames\": [";
    for (size_t i = 0; i < t.ms.size(); ++i) o << (i ? ", " : "") << fixed(t.ms[i], 4);
    o << "]}";
    return o.str();
}

// Per-case throughput in SCENES.md's units, for one median time.
std::string throughput(const std::string& id, double ms) {
    if (id.rfind("B2F", 0) == 0) {
        const double f = double(tessFactorOf(id));
        return "\"tris_per_s\": " + fixed(6.0 * 2.0 * f * f / (ms * 1e-3), 0);
    }
    if (id == "B3") return "\"input_mpix_per_s\": " + fixed(1280.0 * 720.0 / 1e6 / (ms * 1e-3), 1);
    return "";
}

}  // namespace

int main(int argc, char** argv) {
    tuneMalloc();

    CLI::App app{"bench_peer: SCENES.md B1..B5 on tileshade and on Mesa's llvmpipe, side by side"};
    int threads = 2, frames = 21, warmup = 3, rounds = 1;
    std::string scenesArg = "B1,B2,B3,B4,B5", jsonPath, imageDir = "peer_images";
    bool scaling = true;
    app.add_option("--threads", threads, "threads for both systems (tileshade task_arena, LP_NUM_THREADS)")
        ->check(CLI::Range(1, 64))
        ->capture_default_str();
    app.add_option("--frames", frames, "timed frames per system and round (the median is reported)")
        ->check(CLI::Range(1, 100000))
        ->capture_default_str();
    app.add_option("--warmup", warmup, "untimed frames before each timed block")->check(CLI::Range(0, 1000))->capture_default_str();
    app.add_option("--rounds", rounds, "alternating blocks per system (noise check); medians over all")
        ->check(CLI::Range(1, 100))
        ->capture_default_str();
    app.add_option("--scenes", scenesArg, "comma list of B1, B2 (= B2F16,B2F64), B2F16, B2F64, B3, B4, B5")
        ->capture_default_str();
    app.add_option("--json", jsonPath, "also write the results as JSON to this file");
    app.add_option("--images", imageDir, "write each case's two pictures and their difference as PNG here "
                                         "(empty: compare only)")
        ->capture_default_str();
    app.add_option("--scaling", scaling, "with B5 and --threads > 1: also time tileshade's B5 on 1 thread pinned "
                                         "to each CPU (alternating with --threads) and report the speed-up")
        ->capture_default_str();
    CLI11_PARSE(app, argc, argv);

    std::vector<SceneCase> selected;
    {
        std::stringstream list(scenesArg);
        for (std::string item; std::getline(list, item, ',');) {
            if (item.empty()) continue;
            bool found = false;
            for (const SceneCase& c : allCases())
                if (c.id == item || (item == "B2" && c.id.rfind("B2F", 0) == 0)) {
                    if (std::none_of(selected.begin(), selected.end(), [&](const SceneCase& s) { return s.id == c.id; }))
                        selected.push_back(c);
                    found = true;
                }
            if (!found) {
                std::cerr << "bench_peer: --scenes: unknown scene \"" << item << "\" (B1, B2, B2F16, B2F64, B3, B4, B5)\n";
                return 2;
            }
        }
        if (selected.empty()) {
            std::cerr << "bench_peer: --scenes: no scene given\n";
            return 2;
        }
    }

    try {
        if (!imageDir.empty()) std::filesystem::create_directories(imageDir);
        const std::string loadStart = loadAverage();
        GlContext gl(threads);
        tbb::task_arena arena(threads);
        SceneInputs inputs;
        std::vector<Result> results;
        for (const SceneCase& c : selected) {
            std::cerr << "bench_peer: " << c.id << " " << c.title << "..." << std::flush;
            Result r{c, {}, {}, {}, 0, {}, {}, {}};
            {
                auto ts = makeTileshadeRunner(c.id, inputs, arena);
                auto lp = makeLlvmpipeRunner(c.id, inputs);
                for (int round = 0; round < rounds; ++round) {
                    if (round % 2 == 0) {
                        run(*ts, warmup, frames, r.tileshade, &r.tsAllocations);
                        run(*lp, warmup, frames, r.llvmpipe);
                    } else {
                        run(*lp, warmup, frames, r.llvmpipe);
                        run(*ts, warmup, frames, r.tileshade, &r.tsAllocations);
                    }
                }
                const Image a = ts->image(), b = lp->image();
                r.diff = compare(a, b);
                if (!imageDir.empty()) {
                    const std::filesystem::path dir(imageDir);
                    r.tsPng = (dir / (c.id + "_tileshade.png")).string();
                    r.glPng = (dir / (c.id + "_llvmpipe.png")).string();
                    r.diffPng = (dir / (c.id + "_diff.png")).string();
                    writePng(r.tsPng, a);
                    writePng(r.glPng, b);
                    writeDiffPng(r.diffPng, a, b);
                }
            }
            std::cerr << " " << fixed(r.tileshade.median(), 2) << " / " << fixed(r.llvmpipe.median(), 2) << " ms\n";
            results.push_back(std::move(r));
        }
        // tileshade alone on B5 at 1 thread on each CPU and at --threads, alternating.
        Scaling scale;
        scale.cpus = allowedCpus(threads);
        const bool measureScaling = scaling && threads > 1 && !scale.cpus.empty() &&
                                    std::any_of(selected.begin(), selected.end(),
                                                [](const SceneCase& c) { return c.id == "B5"; });
        if (measureScaling) {
            std::cerr << "bench_peer: B5 at 1 thread on each CPU and at " << threads << " threads (tileshade)..."
                      << std::flush;
            tbb::task_arena single(1);
            auto one = makeTileshadeRunner("B5", inputs, single);
            auto many = makeTileshadeRunner("B5", inputs, arena);
            scale.one.resize(scale.cpus.size());
            for (int round = 0; round < rounds; ++round) {
                for (size_t i = 0; i < scale.cpus.size(); ++i)
                    pinnedTo(scale.cpus[i], [&] { run(*one, warmup, frames, scale.one[i]); });
                run(*many, warmup, frames, scale.many);
            }
            std::cerr << " " << fixed(scale.fastestMs(), 2) << " / " << fixed(scale.many.median(), 2) << " ms\n";
        }
        const std::string loadEnd = loadAverage();

        // ---- the table ----
        std::printf("tileshade vs Mesa llvmpipe, %d thread%s each; median of %d frame%s (%d round%s, %d warm-up)\n",
                    threads, threads == 1 ? "" : "s", frames * rounds, frames * rounds == 1 ? "" : "s", rounds,
                    rounds == 1 ? "" : "s", warmup);
        std::printf("machine: %s, %u logical CPUs; load average %s (start) %s (end)\n", cpuModel().c_str(),
                    std::thread::hardware_concurrency(), loadStart.c_str(), loadEnd.c_str());
        std::printf("peer: %s | %s | %d llvmpipe raster threads\n\n", gl.renderer.c_str(), gl.version.c_str(),
                    gl.rasterThreads);
        std::printf("%-22s %10s %19s %11s %19s %9s %7s %5s %9s %5s %8s\n", "scene", "tileshade", "(min..max)", "llvmpipe",
                    "(min..max)", "ts/lp", "target", "met", "image MAD", "max", "allocs");
        for (const Result& r : results) {
            const std::string name = r.scene.id + " " + r.scene.title;
            const std::string tsRange = "(" + fixed(r.tileshade.min(), 2) + ".." + fixed(r.tileshade.max(), 2) + ")";
            const std::string lpRange = "(" + fixed(r.llvmpipe.min(), 2) + ".." + fixed(r.llvmpipe.max(), 2) + ")";
            std::printf("%-22s %7.2f ms %19s %8.2f ms %19s %9.3f %7.2f %5s %9.3f %5d %8.1f\n", name.c_str(),
                        r.tileshade.median(), tsRange.c_str(), r.llvmpipe.median(), lpRange.c_str(), r.ratio(),
                        r.scene.target, r.ratio() <= r.scene.target ? "yes" : "no", r.diff.meanAbs, r.diff.maxAbs,
                        r.allocationsPerFrame());
        }
        if (measureScaling) {
            std::printf("\nB5 tileshade thread scaling: 1 thread");
            for (size_t i = 0; i < scale.cpus.size(); ++i)
                std::printf("%s %.2f ms (CPU %d)", i ? "," : "", scale.one[i].median(), scale.cpus[i]);
            std::printf("; %d threads %.2f ms: %.2fx over the fastest CPU (target >= 1.8x)\n", threads,
                        scale.many.median(), scale.speedup());
            std::printf("  the CPUs' own speeds allow %.2f ms (%.2fx) if the work splits perfectly: %.0f%% of that\n",
                        scale.idealMs(), scale.fastestMs() / scale.idealMs(), 100.0 * scale.efficiency());
        }
        std::printf("\nratio = tileshade median / llvmpipe median (lower is better for tileshade); image MAD = mean\n"
                    "|difference| of the final pictures' RGB on the 0..255 scale%s; allocs = tileshade's heap\n"
                    "allocations per timed frame (steady state, after the warm-up)\n",
                    imageDir.empty() ? "" : (", PNGs in " + imageDir + "/").c_str());

        // ---- JSON ----
        if (!jsonPath.empty()) {
            std::ostringstream j;
            j << "{\n  \"benchmark\": \"bench_peer\",\n  \"threads\": " << threads << ",\n  \"frames\": " << frames
              << ",\n  \"rounds\": " << rounds << ",\n  \"warmup\": " << warmup << ",\n  \"machine\": "
              << jsonString(cpuModel()) << ",\n  \"logical_cpus\": " << std::thread::hardware_concurrency()
              << ",\n  \"load_average_start\": " << jsonString(loadStart) << ",\n  \"load_average_end\": "
              << jsonString(loadEnd) << ",\n  \"gl_renderer\": " << jsonString(gl.renderer) << ",\n  \"gl_version\": "
              << jsonString(gl.version) << ",\n  \"llvmpipe_raster_threads\": " << gl.rasterThreads
              << ",\n  \"scenes\": [\n";
            for (size_t i = 0; i < results.size(); ++i) {
                const Result& r = results[i];
                const std::string tsT = throughput(r.scene.id, r.tileshade.median());
                const std::string lpT = throughput(r.scene.id, r.llvmpipe.median());
                j << "    {\"id\": " << jsonString(r.scene.id) << ", \"title\": " << jsonString(r.scene.title)
                  << ",\n     \"tileshade_ms\": " << jsonTimes(r.tileshade) << ",\n     \"llvmpipe_ms\": "
                  << jsonTimes(r.llvmpipe) << ",\n     \"ratio\": " << fixed(r.ratio(), 4)
                  << ", \"target\": " << fixed(r.scene.target, 2)
                  << ", \"meets_target\": " << (r.ratio() <= r.scene.target ? "true" : "false")
                  << ", \"tileshade_allocations_per_frame\": " << fixed(r.allocationsPerFrame(), 2);
                if (!tsT.empty()) j << ",\n     \"tileshade\": {" << tsT << "}, \"llvmpipe\": {" << lpT << "}";
                j << ",\n     \"image\": {\"mean_abs_diff\": " << fixed(r.diff.meanAbs, 4)
                  << ", \"max_abs_diff\": " << r.diff.maxAbs << ", \"fraction_over_8\": " << fixed(r.diff.fractionOver8, 6);
                if (!r.tsPng.empty())
                    j << ", \"tileshade_png\": " << jsonString(r.tsPng) << ", \"llvmpipe_png\": " << jsonString(r.glPng)
                      << ", \"diff_png\": " << jsonString(r.diffPng);
                j << "}}" << (i + 1 < results.size() ? "," : "") << "\n";
            }
            j << "  ]";
            if (measureScaling) {
                j << ",\n  \"b5_scaling\": {\"threads\": " << threads << ", \"one_thread_by_cpu\": [";
                for (size_t i = 0; i < scale.cpus.size(); ++i)
                    j << (i ? ", " : "") << "{\"cpu\": " << scale.cpus[i]
                      << ", \"ms\": " << jsonTimes(scale.one[i]) << "}";
                j << "],\n    \"one_thread_ms\": " << jsonTimes(scale.one[scale.fastest()])
                  << ", \"threads_ms\": " << jsonTimes(scale.many)
                  << ",\n    \"speedup\": " << fixed(scale.speedup(), 3)
                  << ", \"ideal_threads_ms\": " << fixed(scale.idealMs(), 3)
                  << ", \"efficiency\": " << fixed(scale.efficiency(), 3) << "}";
            }
            j << "\n}\n";
            const std::filesystem::path out(jsonPath), tmp = out.string() + ".tmp";
            {
                std::ofstream f(tmp);
                f << j.str();
                if (!f) throw std::runtime_error("cannot write " + tmp.string());
            }
            std::filesystem::rename(tmp, out);
        }
    } catch (const std::exception& e) {
        std::cerr << "\nbench_peer: " << e.what() << "\n";
        return 1;
    }
    return 0;
}
