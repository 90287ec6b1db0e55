// tileshade_soak: many frames of the seed's whole frame graph along seeded random
// camera paths and views, each rendered on 1 and on 2 threads (tbb::task_arena) and
// compared bit for bit, buffer by buffer; memory must stay flat.
//
//   tileshade_soak [--frames N] [--replay M] [--size WxH] [--seed S] [--shadow-map PX] [--growth-mb MB]
//                  [--inject-growth-kb K]
//
// Defaults: 1000 frames of 160x90 with 512x512 shadow maps (the scene's 2048 spends
// most of a small frame clearing and filling them, through the same code), seed 1,
// then the first 100 of those frames again.
//
// Frames 0..9 visit every view and option once (every view, normals on and off, the
// largest tessellation factor, the scalar path, exact blur taps). The peak RSS still
// rises now and then after them: scratch buffers keep their capacity, so a frame
// that bins more than any before raises the high-water mark, a record that gets
// rarer as frames go on. That is not growth. Growth is memory that goes up with the
// number of frames drawn, so the check replays frames already drawn: after N frames
// every buffer has held each of them, and the replay of the first M must raise
// neither the peak RSS nor the heap in use at the end of a frame (glibc's mallinfo2)
// by more than --growth-mb (default 2). Leaks are for LeakSanitizer (.ci/sanitize.sh
// runs this in the ASan build, where RSS and mallinfo mean nothing). Exits 1 on the
// first frame that differs between the thread counts, or on growth; 2 on a bad
// argument. --inject-growth-kb keeps K KB more after every frame, so a test can see
// the check fail (tests/CMakeLists.txt: soak_detects_growth).
#include <malloc.h>
#include <sys/resource.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <random>
#include <string>
#include <vector>

#include <tbb/task_arena.h>

#include "raster/fixed_point.hpp"
#include "scene/frame.hpp"

namespace {

struct Options {
    int frames = 1000;
    int replay = 100;
    int width = 160, height = 90;
    unsigned seed = 1;
    int shadowMap = 512;  // MainSceneOptions' default is 2048: 16 times the clearing, same code
    double growthMb = 2.0;
    int injectGrowthKb = 0;
};

[[noreturn]] void usage(const std::string& problem) {
    std::fprintf(stderr, "tileshade_soak: %s\n", problem.c_str());
    std::fprintf(stderr,
                 "usage: tileshade_soak [--frames N] [--replay M] [--size WxH] [--seed S] [--shadow-map PX] [--growth-mb MB]\n"
                 "                      [--inject-growth-kb K]\n");
    std::exit(2);
}

long parseInt(const char* text, const char* flag, long lo, long hi) {
    char* end = nullptr;
    const long v = std::strtol(text, &end, 10);
    if (end == text || *end != '\0' || v < lo || v > hi)
        usage(std::string(flag) + " '" + text + "': expected an integer " + std::to_string(lo) + ".." +
              std::to_string(hi));
    return v;
}

Options parse(int argc, char** argv) {
    Options o;
    for (int i = 1; i < argc; ++i) {
        const std::string flag = argv[i];
        if (i + 1 >= argc) usage(flag + ": missing value");
        const char* value = argv[++i];
        if (flag == "--frames") {
            o.frames = int(parseInt(value, "--frames", 1, 10000000));
        } else if (flag == "--replay") {
            o.replay = int(parseInt(value, "--replay", 0, 10000000));
        } else if (flag == "--size") {
            const char* x = std::strchr(value, 'x');
            if (!x) usage(std::string("--size '") + value + "': expected WIDTHxHEIGHT");
            o.width = int(parseInt(std::string(value, x).c_str(), "--size", 1, ts::kMaxTargetSize));
            o.height = int(parseInt(x + 1, "--size", 1, ts::kMaxTargetSize));
        } else if (flag == "--seed") {
            o.seed = unsigned(parseInt(value, "--seed", 0, 0xffffffffL));
        } else if (flag == "--shadow-map") {
            o.shadowMap = int(parseInt(value, "--shadow-map", 1, ts::kMaxTargetSize));
        } else if (flag == "--growth-mb") {
            o.growthMb = double(parseInt(value, "--growth-mb", 0, 1 << 20));
        } else if (flag == "--inject-growth-kb") {
            o.injectGrowthKb = int(parseInt(value, "--inject-growth-kb", 0, 1 << 20));
        } else {
            usage("unknown option '" + flag + "'");
        }
    }
    return o;
}

// Resident now (not the peak): the second field of /proc/self/statm, in pages.
double currentRssMb() {
    std::FILE* f = std::fopen("/proc/self/statm", "r");
    if (!f) return 0.0;
    unsigned long size = 0, resident = 0;
    const int got = std::fscanf(f, "%lu %lu", &size, &resident);
    std::fclose(f);
    return got == 2 ? double(resident) * double(sysconf(_SC_PAGESIZE)) / (1024.0 * 1024.0) : 0.0;
}

// Bytes malloc has handed out and not had back, all arenas and mmapped blocks.
double heapInUseMb() {
    const struct mallinfo2 m = mallinfo2();
    return double(m.uordblks + m.hblkhd) / (1024.0 * 1024.0);
}

double peakRssMb() {
    rusage usage{};
    getrusage(RUSAGE_SELF, &usage);
    return double(usage.ru_maxrss) / 1024.0;  // Linux reports kilobytes
}

const char* viewName(ts::FrameView v) {
    switch (v) {
        case ts::FrameView::Final: return "final";
        case ts::FrameView::Lighting: return "lighting";
        case ts::FrameView::Tessellation: return "tessellation";
        case ts::FrameView::Bonus: return "bonus";
    }
    return "?";
}

// One frame's choices: where both cameras look from, and the frame settings.
struct FrameChoice {
    ts::FrameSettings settings;
    glm::vec3 eye, target;
};

// A seeded random walk: an orbit whose radius, height and speed drift, with jitter,
// the target wandering near the model; now and then a jump (a cut) to a new place.
class CameraPath {
public:
    explicit CameraPath(unsigned seed) : rng_(seed) {}

    FrameChoice next(int frame, const Options& o) {
        std::uniform_real_distribution<float> u(0.0f, 1.0f);
        if (frame == 0 || u(rng_) < 0.02f) {  // a cut
            angle_ = u(rng_) * 6.2831853f;
            radius_ = 0.4f + u(rng_) * 12.0f;
            height_ = -0.3f + u(rng_) * 4.0f;
            speed_ = (u(rng_) - 0.5f) * 0.2f;
        }
        angle_ += speed_ + (u(rng_) - 0.5f) * 0.02f;
        radius_ = std::clamp(radius_ + (u(rng_) - 0.5f) * 0.2f, 0.3f, 20.0f);
        height_ = std::clamp(height_ + (u(rng_) - 0.5f) * 0.1f, -0.5f, 6.0f);

        FrameChoice c;
        c.eye = {radius_ * std::sin(angle_), height_, radius_ * std::cos(angle_)};
        c.target = {(u(rng_) - 0.5f) * 0.4f, (u(rng_) - 0.5f) * 0.4f, (u(rng_) - 0.5f) * 0.4f};
        c.settings.width = o.width;
        c.settings.height = o.height;
        if (frame < 10) {
            // Before the early memory measurement: every view and option, and the final
            // view with the normals overlay (the most memory: up to every edge of the
            // model binned into one tile) from near, middle and far.
            static const float kRadius[10] = {0.3f, 1.2f, 1.6f, 5.0f, 12.0f, 20.0f, 1.5f, 2.0f, 3.0f, 2.0f};
            static const float kHeight[10] = {0.1f, 0.1f, 1.0f, 2.5f, 2.5f, 6.0f, 0.5f, -0.5f, 1.0f, 0.5f};
            static const ts::FrameView kViews[10] = {
                ts::FrameView::Final, ts::FrameView::Final,    ts::FrameView::Final,        ts::FrameView::Final,
                ts::FrameView::Final, ts::FrameView::Final,    ts::FrameView::Lighting,     ts::FrameView::Tessellation,
                ts::FrameView::Bonus, ts::FrameView::Final};
            c.eye = {kRadius[frame] * std::sin(float(frame)), kHeight[frame], kRadius[frame] * std::cos(float(frame))};
            c.target = glm::vec3(0.0f);
            c.settings.view = kViews[frame];
            c.settings.showNormals = frame != 9;
            c.settings.tessFactor = frame % 2 ? 64.0f : 1.0f + float(frame) * 6.5f;
            c.settings.path = frame == 8 || frame == 9 ? ts::ShadePath::Scalar : ts::ShadePath::Simd;
            c.settings.blurTaps = frame >= 7 ? ts::BlurTaps::Exact : ts::BlurTaps::Bilinear;
            return c;
        }
        const float pick = u(rng_);
        c.settings.view = pick < 0.55f   ? ts::FrameView::Final
                          : pick < 0.7f  ? ts::FrameView::Lighting
                          : pick < 0.85f ? ts::FrameView::Tessellation
                                         : ts::FrameView::Bonus;
        // Integer and fractional factors across the whole range, the ends included.
        const float t = u(rng_);
        c.settings.tessFactor = t < 0.1f ? 1.0f : t < 0.2f ? 64.0f : 1.0f + u(rng_) * 63.0f;
        c.settings.showNormals = u(rng_) < 0.3f;
        c.settings.path = u(rng_) < 0.05f ? ts::ShadePath::Scalar : ts::ShadePath::Simd;
        c.settings.blurTaps = u(rng_) < 0.2f ? ts::BlurTaps::Exact : ts::BlurTaps::Bilinear;
        return c;
    }

private:
    std::mt19937 rng_;
    float angle_ = 0, radius_ = 3, height_ = 0.5f, speed_ = 0.01f;
};

// One frame graph with its own pipeline and arena: nothing shared between the two.
struct Renderer {
    tbb::task_arena arena;
    ts::MainFrame frame;
    ts::Pipeline pipeline;

    Renderer(int threads, const ts::MainSceneOptions& options) : arena(threads), frame(options) {}

    void render(const FrameChoice& c) {
        frame.scene.camera.eye = c.eye;
        frame.scene.camera.target = c.target;
        frame.bonus.camera.eye = c.eye;
        frame.bonus.camera.target = c.target;
        arena.execute([&] { frame.render(pipeline, c.settings); });
    }
};

bool sameBits(const ts::ColorTarget& a, const ts::ColorTarget& b) {
    return a.width() == b.width() && a.height() == b.height() &&
           std::memcmp(a.texels().data(), b.texels().data(), a.texels().size() * sizeof(ts::Rgba)) == 0;
}

}  // namespace

int main(int argc, char** argv) {
    Options o = parse(argc, argv);
    o.replay = std::min(o.replay, o.frames);
    ts::MainSceneOptions sceneOptions;
    sceneOptions.shadowMapSize = o.shadowMap;
    Renderer one(1, sceneOptions), two(2, sceneOptions);
    CameraPath path(o.seed);
    std::vector<FrameChoice> choices;
    for (int f = 0; f < o.frames; ++f) choices.push_back(path.next(f, o));

    std::printf("tileshade_soak: %d frames at %dx%d, seed %u, shadow maps %dx%d, 1 vs 2 threads; then frames 0..%d again\n",
                o.frames, o.width, o.height, o.seed, o.shadowMap, o.shadowMap, o.replay - 1);
    const int warmUp = std::min(10, o.frames);
    double early = 0.0, lastPeak = 0.0, peakAfterFrames = 0.0, heapMaxFrames = 0.0, heapMaxReplay = 0.0;
    double residentMin = 1e30, residentMax = 0.0;
    int views[4] = {0, 0, 0, 0};
    std::vector<std::vector<char>> injected;  // --inject-growth-kb: touched, so resident
    for (int f = 0; f < o.frames + o.replay; ++f) {
        if (o.injectGrowthKb > 0) injected.emplace_back(size_t(o.injectGrowthKb) * 1024, char(1));
        const bool replaying = f >= o.frames;
        const FrameChoice& c = choices[size_t(replaying ? f - o.frames : f)];
        one.render(c);
        two.render(c);
        if (!replaying) ++views[int(c.settings.view)];
        const std::vector<ts::NamedBuffer> a = one.frame.buffers(), b = two.frame.buffers();
        bool same = a.size() == b.size();
        std::string differing;
        for (size_t i = 0; same && i < a.size(); ++i)
            if (!sameBits(*a[i].target, *b[i].target)) {
                same = false;
                differing = a[i].name;
            }
        if (!same) {
            std::printf("FAIL frame %d: buffer '%s' differs between 1 and 2 threads (view %s, tess %.9g, normals %d, "
                        "eye %.9g,%.9g,%.9g target %.9g,%.9g,%.9g)\n",
                        f, differing.c_str(), viewName(c.settings.view), double(c.settings.tessFactor),
                        int(c.settings.showNormals), double(c.eye.x), double(c.eye.y), double(c.eye.z),
                        double(c.target.x), double(c.target.y), double(c.target.z));
            return 1;
        }
        const double peak = peakRssMb(), resident = currentRssMb();
        if (f >= warmUp) {
            residentMin = std::min(residentMin, resident);
            residentMax = std::max(residentMax, resident);
        }
        // Name the frames that raise the peak after the warm-up: where the high-water mark is.
        if (f >= warmUp && peak > lastPeak + 1.0)
            std::printf("  frame %d raised the peak RSS by %.1f MB: view %s, tess %.9g, normals %d, eye %.9g,%.9g,%.9g%s\n",
                        f, peak - lastPeak, viewName(c.settings.view), double(c.settings.tessFactor),
                        int(c.settings.showNormals), double(c.eye.x), double(c.eye.y), double(c.eye.z),
                        replaying ? " (replay)" : "");
        lastPeak = peak;
        if (f + 1 == warmUp) {
            early = peak;
            std::printf("peak RSS after frame %d: %.1f MB (resident now %.1f MB, heap in use %.1f MB)\n", f + 1, early,
                        resident, heapInUseMb());
        }
        // The heap at the end of a frame varies with what the frame drew; growth shows as
        // the replay's largest exceeding the largest of the frames it repeats.
        if (replaying) heapMaxReplay = std::max(heapMaxReplay, heapInUseMb());
        else if (f >= warmUp) heapMaxFrames = std::max(heapMaxFrames, heapInUseMb());
        if ((f + 1) % 100 == 0 || f + 1 == o.frames)
            std::printf("  frame %d: peak RSS %.1f MB, resident %.1f MB, heap in use %.1f MB\n", f + 1, peak, resident,
                        heapInUseMb());
        if (f + 1 == o.frames) peakAfterFrames = peak;
        std::fflush(stdout);
    }
    const double end = peakRssMb();
    std::printf("peak RSS: %.1f MB after frame %d, %.1f MB after frame %d (%+.1f MB), %.1f MB after the replay of %d "
                "(%+.1f MB)\n",
                early, warmUp, peakAfterFrames, o.frames, peakAfterFrames - early, end, o.replay,
                end - peakAfterFrames);
    std::printf("resident at the end of frames %d..%d: %.1f..%.1f MB; heap in use at the end of a frame: at most "
                "%.1f MB in frames %d..%d, %.1f MB in the replay\n",
                warmUp + 1, o.frames + o.replay, residentMin, residentMax, heapMaxFrames, warmUp + 1, o.frames,
                heapMaxReplay);
    std::printf("views: final %d, lighting %d, tessellation %d, bonus %d; every frame bit-identical on 1 and 2 threads\n",
                views[0], views[1], views[2], views[3]);
    if (o.replay > 0 && end - peakAfterFrames > o.growthMb) {
        std::printf("FAIL the replay raised the peak RSS by %.1f MB (limit %.1f MB)\n", end - peakAfterFrames, o.growthMb);
        return 1;
    }
    if (o.replay > 0 && heapMaxReplay - heapMaxFrames > o.growthMb) {
        std::printf("FAIL the heap in use grew by %.1f MB in the replay (limit %.1f MB)\n", heapMaxReplay - heapMaxFrames,
                    o.growthMb);
        return 1;
    }
    return 0;
}
