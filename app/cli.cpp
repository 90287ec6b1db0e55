// tileshade's subcommands: argv -> validated FrameJob -> frames, files and reports.
// Every flag is read as text and checked here, so each message names the flag and
// the value; all checks run before the first frame, so a bad argument never leaves
// an output file behind (and image writers replace files by rename, never in place).
#include "app/cli.hpp"

#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <optional>
#include <regex>
#include <sstream>

#include <CLI/CLI.hpp>
#include <tbb/global_control.h>
#include <tbb/info.h>

#include "app/frame_job.hpp"
#include "app/study.hpp"
#include "app/trace_report.hpp"
#include "app/viewer.hpp"
#include "raster/bin.hpp"
#include "raster/fixed_point.hpp"
#include "raster/lanes.hpp"
#include "scene/errors.hpp"
#include "scene/image_io.hpp"

namespace ts::app {

namespace {

namespace fs = std::filesystem;

// ---------------------------------------------------------------------------
// Flags as typed, and their checks.

struct FrameFlags {
    std::string scene = "main", view = "final", sphereView = "colour", size = "1280x720", tess = "16",
                threads = "0", blurTaps = "bilinear";
    std::string model, floorDiffuse, floorNormal;
    std::string keys, camera, cameraPath;
    bool normals = false, scalar = false;
    // Speed-for-accuracy knobs; every default is the exact behaviour.
    std::string subpixelBits = "8", shadowFilter = "point", shadowMap = "2048", floorFilter = "bilinear",
                arithmetic = "exact", blurRatio = "2";
    bool affineVaryings = false;
};

std::string quoted(const std::string& flag, const std::string& value) { return flag + " '" + value + "'"; }

[[noreturn]] void fail(const std::string& flag, const std::string& value, const std::string& why) {
    throw InputError(quoted(flag, value) + ": " + why);
}

float parseFloat(const std::string& flag, const std::string& text, const std::string& value) {
    const char* begin = text.c_str();
    char* end = nullptr;
    errno = 0;
    const float v = std::strtof(begin, &end);
    if (text.empty() || end != begin + text.size() || std::isspace(static_cast<unsigned char>(text[0])))
        fail(flag, value, "'" + text + "' is not a number");
    if (!std::isfinite(v) || errno == ERANGE) fail(flag, value, "'" + text + "' is not a finite number");
    return v;
}

long long parseInteger(const std::string& flag, const std::string& text, const std::string& value) {
    static const std::regex digits(R"(-?\d{1,12})");
    if (!std::regex_match(text, digits)) fail(flag, value, "'" + text + "' is not a whole number");
    return std::stoll(text);
}

std::vector<std::string> split(const std::string& text, char sep) {
    std::vector<std::string> parts;
    std::string part;
    std::istringstream in(text);
    while (std::getline(in, part, sep)) parts.push_back(part);
    if (!text.empty() && text.back() == sep) parts.push_back("");
    return parts;
}

// A frame keeps about ten float RGBA buffers of its size, so 8K UHD (33 Mpx, 4 GB)
// is the most we allow; each side is also bounded by the rasteriser's target limit.
constexpr long long kMaxPixels = 7680LL * 4320LL;

void parseSize(const std::string& text, int& width, int& height) {
    static const std::regex pattern(R"((\d{1,6})x(\d{1,6}))");
    std::smatch m;
    if (!std::regex_match(text, m, pattern)) fail("--size", text, "expected WIDTHxHEIGHT, e.g. 1280x720");
    const long long w = std::stoll(m[1]), h = std::stoll(m[2]);
    if (w < 1 || h < 1 || w > kMaxTargetSize || h > kMaxTargetSize)
        fail("--size", text, "each side must be 1.." + std::to_string(kMaxTargetSize));
    if (w * h > kMaxPixels) fail("--size", text, "at most " + std::to_string(kMaxPixels) + " pixels (7680x4320)");
    width = int(w), height = int(h);
}

CameraPose parsePose(const std::string& flag, const std::string& text, const std::string& value) {
    const std::vector<std::string> parts = split(text, ',');
    if (parts.size() != 5) fail(flag, value, "expected x,y,z,yaw,pitch (5 numbers, degrees for the angles)");
    float v[5];
    for (int i = 0; i < 5; ++i) v[i] = parseFloat(flag, parts[size_t(i)], value);
    for (int i = 0; i < 3; ++i)
        if (std::fabs(v[i]) > 1e6f) fail(flag, value, "a position beyond 1e6 units from the origin");
    if (std::fabs(v[3]) > 1e6f) fail(flag, value, "yaw beyond +-1e6 degrees");
    if (std::fabs(v[4]) > kMaxPitchDegrees) fail(flag, value, "pitch must be -89..89 degrees");
    return {{v[0], v[1], v[2]}, v[3], v[4]};
}

bool writableDirectory(const fs::path& dir) {
    std::error_code ec;
    return fs::is_directory(dir, ec) && ::access(dir.c_str(), W_OK | X_OK) == 0;
}

// An output file: a known extension, not a directory, in an existing writable directory.
void checkOutputFile(const std::string& flag, const std::string& path, bool exrAllowed) {
    if (path.empty()) fail(flag, path, "empty path");
    const fs::path p(path);
    std::string ext = p.extension().string();
    std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return char(std::tolower(c)); });
    if (ext != ".png" && !(exrAllowed && ext == ".exr"))
        fail(flag, path, exrAllowed ? "the file name must end in .png or .exr" : "the file name must end in .png");
    std::error_code ec;
    if (fs::is_directory(p, ec)) fail(flag, path, "is a directory");
    const fs::path dir = p.parent_path().empty() ? fs::path(".") : p.parent_path();
    if (!fs::exists(dir, ec)) fail(flag, path, "directory '" + dir.string() + "' does not exist");
    if (!writableDirectory(dir)) fail(flag, path, "directory '" + dir.string() + "' is not writable");
}

// An output directory: an existing writable one, or one we may create in an
// existing writable parent (created only when the first file is written).
void checkOutputDirectory(const std::string& flag, const std::string& path) {
    if (path.empty()) fail(flag, path, "empty path");
    const fs::path p(path);
    std::error_code ec;
    if (fs::exists(p, ec)) {
        if (!fs::is_directory(p, ec)) fail(flag, path, "exists and is not a directory");
        if (!writableDirectory(p)) fail(flag, path, "is not writable");
        return;
    }
    const fs::path parent = p.lexically_normal().parent_path().empty() ? fs::path(".") : p.lexically_normal().parent_path();
    if (!writableDirectory(parent))
        fail(flag, path, "cannot be created: '" + parent.string() + "' is not an existing writable directory");
}

void checkInputFile(const std::string& flag, const std::string& path) {
    std::error_code ec;
    if (!fs::exists(path, ec)) fail(flag, path, "no such file");
    if (!fs::is_regular_file(path, ec)) fail(flag, path, "not a regular file");
    if (::access(path.c_str(), R_OK) != 0) fail(flag, path, "not readable");
}

const char* viewName(FrameView v) {
    switch (v) {
    case FrameView::Final: return "final";
    case FrameView::Lighting: return "lighting";
    case FrameView::Tessellation: return "tessellation";
    case FrameView::Bonus: return "bonus";
    }
    return "?";
}

void applyKnobFlags(const FrameFlags& f, FrameSettings& s, MainSceneOptions& sceneOptions) {
    const long long bits = parseInteger("--subpixel-bits", f.subpixelBits, f.subpixelBits);
    if (bits < 0 || bits > kSubpixelBits)
        fail("--subpixel-bits", f.subpixelBits, "must be 0.." + std::to_string(kSubpixelBits) + " (D3D11: 8)");
    s.raster.subpixelBits = int(bits);
    s.raster.affineVaryings = f.affineVaryings;
    s.shadowFilter = f.shadowFilter == "pcf2x2"   ? ShadowFilter::Pcf2x2
                     : f.shadowFilter == "pcf3x3" ? ShadowFilter::Pcf3x3
                                                  : ShadowFilter::Point;
    const long long mapSize = parseInteger("--shadow-map", f.shadowMap, f.shadowMap);
    if (mapSize < 1 || mapSize > kMaxTargetSize)
        fail("--shadow-map", f.shadowMap, "the shadow map side must be 1.." + std::to_string(kMaxTargetSize));
    sceneOptions.shadowMapSize = int(mapSize);
    s.floorFilter = f.floorFilter == "point" ? Filter::Point : Filter::Bilinear;
    s.arithmetic = f.arithmetic == "fast" ? Arithmetic::Fast : Arithmetic::Exact;
    const long long ratio = parseInteger("--blur-ratio", f.blurRatio, f.blurRatio);
    if (ratio < 1 || ratio > 16) fail("--blur-ratio", f.blurRatio, "the blur's downscale factor must be 1..16");
    if (ratio % 2 != 0 && s.blurTaps == BlurTaps::Bilinear)
        fail("--blur-ratio", f.blurRatio, "bilinear blur taps need an even ratio (or --blur-taps exact)");
    s.blurRatio = int(ratio);
}

FrameJob toJob(const FrameFlags& f) {
    FrameJob job;
    job.sceneName = f.scene;
    job.scene = f.scene == "bunny"    ? SceneKind::Bunny
                : f.scene == "sphere" ? SceneKind::Sphere
                : f.scene == "bonus"  ? SceneKind::Bonus
                                      : SceneKind::Main;
    FrameSettings& s = job.settings;
    parseSize(f.size, s.width, s.height);
    s.tessFactor = parseFloat("--tess", f.tess, f.tess);
    if (s.tessFactor < kMinTessFactor || s.tessFactor > kMaxTessFactor)
        fail("--tess", f.tess, "the tessellation factor must be 1..64");
    const long long threads = parseInteger("--threads", f.threads, f.threads);
    if (threads < 0 || threads > 1024) fail("--threads", f.threads, "must be 0 (all cores) or 1..1024");
    job.threads = int(threads);
    s.showNormals = f.normals;
    s.path = f.scalar ? ShadePath::Scalar : ShadePath::Simd;
    s.blurTaps = f.blurTaps == "exact" ? BlurTaps::Exact : BlurTaps::Bilinear;
    applyKnobFlags(f, s, job.sceneOptions);
    s.view = f.view == "lighting"       ? FrameView::Lighting
             : f.view == "tessellation" ? FrameView::Tessellation
             : f.view == "bonus"        ? FrameView::Bonus
                                        : FrameView::Final;
    if (job.scene == SceneKind::Bonus) s.view = FrameView::Bonus;
    job.sphereView = f.sphereView == "normals" ? SphereView::Normals : SphereView::Colour;

    if (!f.model.empty()) checkInputFile("--model", f.model);
    if (!f.floorDiffuse.empty()) checkInputFile("--floor-diffuse", f.floorDiffuse);
    if (!f.floorNormal.empty()) checkInputFile("--floor-normal", f.floorNormal);
    job.sceneOptions.model = f.model;
    job.sceneOptions.floorDiffuse = f.floorDiffuse;
    job.sceneOptions.floorNormal = f.floorNormal;
    job.bunnyModel = f.model;
    if (job.scene == SceneKind::Sphere && !f.model.empty()) fail("--model", f.model, "--scene sphere draws no model");

    if (!f.camera.empty()) job.camera = parsePose("--camera", f.camera, f.camera);
    if (!f.keys.empty()) job.keys = parseKeyScript(f.keys);
    if (!f.cameraPath.empty()) {
        for (const std::string& pose : split(f.cameraPath, ';'))
            job.cameraPath.push_back(parsePose("--camera-path", pose, f.cameraPath));
        if (!f.keys.empty()) fail("--camera-path", f.cameraPath, "use either --keys or --camera-path, not both");
        if (!f.camera.empty()) fail("--camera-path", f.cameraPath, "use either --camera or --camera-path, not both");
    }
    if (job.scene == SceneKind::Sphere && job.controlled()) {
        const std::string flag = !f.keys.empty() ? "--keys" : !f.camera.empty() ? "--camera" : "--camera-path";
        const std::string& value = !f.keys.empty() ? f.keys : !f.camera.empty() ? f.camera : f.cameraPath;
        fail(flag, value, "--scene sphere has a fixed camera; use --scene main, bonus or bunny");
    }
    return job;
}

void addFrameFlags(CLI::App* cmd, FrameFlags& f) {
    cmd->add_option("--scene", f.scene, "main (the seed's frame), bunny (SCENES.md B1), sphere (B5), bonus")
        ->check(CLI::IsMember({"main", "bunny", "sphere", "bonus"}))
        ->group("Frame");
    cmd->add_option("--view", f.view, "what the main scene shows: final (NUMPAD 6), lighting (4), tessellation (5), "
                                      "bonus (0)")
        ->check(CLI::IsMember({"final", "lighting", "tessellation", "bonus"}))
        ->group("Frame");
    cmd->add_option("--sphere-view", f.sphereView, "for --scene sphere: colour or normals")
        ->check(CLI::IsMember({"colour", "normals"}))
        ->group("Frame");
    cmd->add_option("--size", f.size, "image size WIDTHxHEIGHT, each side 1..8192, at most 7680x4320 pixels")
        ->type_name("WxH")
        ->group("Frame");
    cmd->add_option("--tess", f.tess, "magic sphere tessellation factor, 1..64 (NUMPAD 2 / 3 step it by 1)")
        ->type_name("FLOAT")
        ->group("Frame");
    cmd->add_flag("--normals", f.normals, "overlay the model's face normals (NUMPAD 1)")->group("Frame");
    cmd->add_option("--blur-taps", f.blurTaps, "bilinear (the seed's sub-pixel trick) or exact")
        ->check(CLI::IsMember({"bilinear", "exact"}))
        ->group("Speed for accuracy");
    cmd->add_option("--subpixel-bits", f.subpixelBits, "vertex snapping precision, 0..8 (D3D11: 8)")
        ->type_name("BITS")
        ->group("Speed for accuracy");
    cmd->add_flag("--affine-varyings", f.affineVaryings, "interpolate varyings linearly in screen space")
        ->group("Speed for accuracy");
    cmd->add_option("--shadow-filter", f.shadowFilter, "point (the seed's test), pcf2x2 or pcf3x3")
        ->check(CLI::IsMember({"point", "pcf2x2", "pcf3x3"}))
        ->group("Speed for accuracy");
    cmd->add_option("--shadow-map", f.shadowMap, "shadow map side in texels, 1..8192")
        ->type_name("PX")
        ->group("Speed for accuracy");
    cmd->add_option("--floor-filter", f.floorFilter, "floor texture filtering: bilinear or point")
        ->check(CLI::IsMember({"bilinear", "point"}))
        ->group("Speed for accuracy");
    cmd->add_option("--arith", f.arithmetic,
                    "exact (IEEE, bit-exact) or fast (FMA, rcp/rsqrt estimates) in the lit scene's shaders")
        ->check(CLI::IsMember({"exact", "fast"}))
        ->group("Speed for accuracy");
    cmd->add_option("--blur-ratio", f.blurRatio, "the blur's downscale factor, 1..16 (even with bilinear taps)")
        ->type_name("N")
        ->group("Speed for accuracy");
    cmd->add_option("--model", f.model, "OBJ model instead of assets/bunny.obj")->type_name("FILE")->group("Inputs");
    cmd->add_option("--floor-diffuse", f.floorDiffuse, "floor diffuse texture (PNG/JPEG/EXR)")->type_name("FILE")->group("Inputs");
    cmd->add_option("--floor-normal", f.floorNormal, "floor tangent-space normal map (PNG/JPEG/EXR)")->type_name("FILE")->group("Inputs");
    cmd->add_option("--threads", f.threads, "worker threads, 1..1024 (0 = all cores)")->type_name("INT")->group("Execution");
    cmd->add_flag("--scalar", f.scalar,
                  "shade one pixel at a time with the float instantiation of each shader (the debugging path; "
                  "bit-identical image)")
        ->group("Execution");
    cmd->add_option("--camera", f.camera,
                    "start camera x,y,z,yaw,pitch (degrees; yaw 0 looks down -z, +yaw turns right, pitch -89..89)")
        ->type_name("X,Y,Z,YAW,PITCH")
        ->group("Controls");
    cmd->add_option("--keys", f.keys,
                    "key script, one token per held key and frame count, e.g. \"W*20 Left*15 Num2*3 Num5\" "
                    "(keys: W A S D E Q Left Right Up Down Num0..Num6 Idle; KEY+KEY holds both)")
        ->type_name("SCRIPT")
        ->group("Controls");
    cmd->add_option("--camera-path", f.cameraPath,
                    "for --frames: poses x,y,z,yaw,pitch separated by ';', passed through evenly, linear between")
        ->type_name("POSE;POSE...")
        ->group("Controls");
}

const char* kControlsHelp =
    "Controls (the seed's, one step per frame of a key script):\n"
    "  W/S forward/back and A/D left/right 0.05 units, E/Q up/down 0.05 units,\n"
    "  Left/Right yaw and Up/Down pitch 1 degree, Num0 bonus scene, Num1 toggle normals,\n"
    "  Num2/Num3 tessellation factor +1/-1 (1..64), Num4 lighting stages,\n"
    "  Num5 tessellation stages, Num6 final scene.\n";

// ---------------------------------------------------------------------------
// Output helpers.

void writeImage(const fs::path& path, const ColorTarget& image) {
    std::string ext = path.extension().string();
    std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return char(std::tolower(c)); });
    if (ext == ".exr") writeExr(path, image);
    else writePng(path, image);
}

// Every buffer of the frame as PNG (what a person looks at) and EXR (the floats,
// depth in alpha included, for tools and tests).
void writeBuffers(const std::string& flag, const fs::path& dir, const std::vector<NamedBuffer>& buffers) {
    std::error_code ec;
    fs::create_directories(dir, ec);
    if (ec || !fs::is_directory(dir)) fail(flag, dir.string(), "cannot create directory");
    for (const auto& b : buffers) {
        if (b.target->width() == 0) continue;
        writePng(dir / (b.name + ".png"), *b.target);
        writeExr(dir / (b.name + ".exr"), *b.target);
    }
}

// out.png, frame 7 of 100 -> out_0007.png (at least four digits, more if needed).
fs::path sequenceName(const fs::path& out, int frame, int frameCount) {
    const int digits = std::max(4, int(std::to_string(std::max(frameCount - 1, 0)).size()));
    char number[32];
    std::snprintf(number, sizeof number, "_%0*d", digits, frame);
    return out.parent_path() / (out.stem().string() + number + out.extension().string());
}

std::string formatSeconds(double s) {
    char buf[32];
    if (s < 90) std::snprintf(buf, sizeof buf, "%.0f s", s);
    else if (s < 5400) std::snprintf(buf, sizeof buf, "%.0f min %02.0f s", std::floor(s / 60), std::fmod(s, 60));
    else std::snprintf(buf, sizeof buf, "%.1f h", s / 3600);
    return buf;
}

// Progress of a sequence on stderr: a bar redrawn in place on a terminal, one line a
// frame otherwise. The estimate is this process's mean time per frame so far.
class Progress {
public:
    Progress(std::ostream& err, int total, bool terminal) : err_(err), total_(total), terminal_(terminal) {}
    void frameDone(int frame, const fs::path& file) {
        ++done_;
        const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
        const double perFrame = elapsed / done_;
        const double left = perFrame * (total_ - done_);
        constexpr int kBar = 24;
        const int filled = int(double(kBar) * done_ / total_);
        std::string bar = "[" + std::string(size_t(filled), '#') + std::string(size_t(kBar - filled), '.') + "]";
        char line[256];
        std::snprintf(line, sizeof line, "%s %d/%d frames  %.2f s/frame  ~%s left  (frame %d: %s)", bar.c_str(),
                      done_, total_, perFrame, formatSeconds(left).c_str(), frame, file.filename().c_str());
        if (terminal_) err_ << "\r" << line << "\x1b[K" << (done_ == total_ ? "\n" : "") << std::flush;
        else err_ << line << "\n";
    }

private:
    std::ostream& err_;
    int total_, done_ = 0;
    bool terminal_;
    std::chrono::steady_clock::time_point start_ = std::chrono::steady_clock::now();
};

std::optional<tbb::global_control> limitThreads(int threads) {
    std::optional<tbb::global_control> limit;
    if (threads > 0) limit.emplace(tbb::global_control::max_allowed_parallelism, size_t(threads));
    return limit;
}

// ---------------------------------------------------------------------------
// Subcommands.

struct RenderFlags {
    std::string out = "tileshade.png", dumpStages, frames, shard;
};

int runRender(const FrameFlags& ff, const RenderFlags& rf, std::ostream& out, std::ostream& err, bool terminal) {
    FrameJob job = toJob(ff);
    job.settings.keepFinalImage = !rf.dumpStages.empty();  // a dump writes every buffer
    checkOutputFile("--out", rf.out, true);
    if (!rf.dumpStages.empty()) checkOutputDirectory("--dump-stages", rf.dumpStages);
    int frameCount = 0;
    if (!rf.frames.empty()) {
        const long long n = parseInteger("--frames", rf.frames, rf.frames);
        if (n < 1 || n > 1000000) fail("--frames", rf.frames, "must be 1..1000000");
        frameCount = int(n);
    }
    int shardIndex = 0, shardCount = 1;
    if (!rf.shard.empty()) {
        static const std::regex pattern(R"((\d{1,9})/(\d{1,9}))");
        std::smatch m;
        if (!std::regex_match(rf.shard, m, pattern)) fail("--shard", rf.shard, "expected I/N, e.g. 0/4");
        shardIndex = std::stoi(m[1]), shardCount = std::stoi(m[2]);
        if (shardCount < 1 || shardIndex >= shardCount) fail("--shard", rf.shard, "needs N >= 1 and 0 <= I < N");
        if (frameCount == 0) fail("--shard", rf.shard, "needs --frames N");
    }
    if (!job.cameraPath.empty() && frameCount == 0) fail("--camera-path", ff.cameraPath, "needs --frames N");
    if (frameCount > 0 && !rf.dumpStages.empty()) fail("--dump-stages", rf.dumpStages, "is for single frames");

    auto threadLimit = limitThreads(job.threads);
    SceneRenderer renderer(job);
    Pipeline pipeline;

    if (frameCount == 0) {
        const auto start = std::chrono::steady_clock::now();
        std::vector<PassTiming> timings;
        const ControlState controls = renderer.finalControls();
        const ColorTarget& image = renderer.render(pipeline, controls, &timings);
        const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
        writeImage(rf.out, image);
        if (!rf.dumpStages.empty()) writeBuffers("--dump-stages", rf.dumpStages, renderer.buffers());
        char line[512];
        std::snprintf(line, sizeof line, "%s: %dx%d, scene %s, view %s, %.1f ms (load + render)\n", rf.out.c_str(),
                      image.width(), image.height(), job.sceneName.c_str(), viewName(controls.view), ms);
        out << line;
        if (job.controlled()) {
            const CameraPose& p = controls.pose;
            std::snprintf(line, sizeof line, "  camera %.6g,%.6g,%.6g,%.6g,%.6g  tess %g  normals %s\n", p.position.x,
                          p.position.y, p.position.z, p.yawDegrees, p.pitchDegrees, controls.tessFactor,
                          controls.showNormals ? "on" : "off");
            out << line;
        }
        for (const auto& t : timings) {
            std::snprintf(line, sizeof line, "  %-34s %8.2f ms  %9llu triangles  %10llu pixels shaded",
                          t.name.c_str(), t.milliseconds, (unsigned long long)t.stats.trianglesRasterised,
                          (unsigned long long)t.stats.pixelsShaded);
            out << line;
            // A frame's passes name their wave: the times of one wave's passes overlap.
            if (timings.size() > 1) out << "  wave " << t.wave;
            out << '\n';
        }
        return 0;
    }

    const std::vector<ControlState> states = renderer.sequence(frameCount);
    const std::vector<int> mine = shardFrames(frameCount, shardIndex, shardCount);
    Progress progress(err, int(mine.size()), terminal);
    for (int k : mine) {
        const fs::path file = sequenceName(rf.out, k, frameCount);
        writeImage(file, renderer.render(pipeline, states[size_t(k)]));
        progress.frameDone(k, file);
    }
    out << "wrote " << mine.size() << " of " << frameCount << " frames (shard " << shardIndex << "/" << shardCount
        << ")";
    if (!mine.empty()) out << ": " << sequenceName(rf.out, mine.front(), frameCount).string() << " ...";
    out << "\n";
    return 0;
}

int runStages(const FrameFlags& ff, const std::string& dir, std::ostream& out) {
    FrameJob job = toJob(ff);
    if (job.scene == SceneKind::Bunny || job.scene == SceneKind::Sphere)
        fail("--scene", ff.scene, "has one buffer; use render (stages lists the main frame's buffers)");
    job.settings.keepFinalImage = true;
    checkOutputDirectory("--dir", dir);
    auto threadLimit = limitThreads(job.threads);
    SceneRenderer renderer(job);
    Pipeline pipeline;
    renderer.render(pipeline, renderer.finalControls());
    const auto buffers = renderer.buffers();
    writeBuffers("--dir", dir, buffers);
    for (const auto& b : buffers)
        if (b.target->width() > 0)
            out << (fs::path(dir) / b.name).string() << ".{png,exr}  " << b.target->width() << "x"
                << b.target->height() << "\n";
    return 0;
}

int runTrace(const FrameFlags& ff, const std::string& pixel, bool json, std::ostream& out) {
    const FrameJob job = toJob(ff);
    static const std::regex pattern(R"((-?\d{1,9}),(-?\d{1,9}))");
    std::smatch m;
    if (!std::regex_match(pixel, m, pattern)) fail("--pixel", pixel, "expected X,Y, e.g. 320,180");
    const int x = std::stoi(m[1]), y = std::stoi(m[2]);
    const int w = job.settings.width, h = job.settings.height;
    if (x < 0 || y < 0 || x >= w || y >= h)
        fail("--pixel", pixel,
             "outside the " + std::to_string(w) + "x" + std::to_string(h) + " image (x 0.." + std::to_string(w - 1) +
                 ", y 0.." + std::to_string(h - 1) + ")");
    auto threadLimit = limitThreads(job.threads);
    SceneRenderer renderer(job);
    Pipeline pipeline;
    PixelTrace trace;
    trace.x = x, trace.y = y;
    pipeline.setTrace(&trace);
    const ControlState controls = renderer.finalControls();
    const ColorTarget& image = renderer.render(pipeline, controls);
    pipeline.setTrace(nullptr);
    TraceContext context{w, h, job.sceneName, viewName(controls.view), image.at(x, y)};
    if (json) writeTraceJson(out, trace, context);
    else writeTraceText(out, trace, context);
    return 0;
}

int runInfo(std::ostream& out) {
    out << "tileshade " << TILESHADE_VERSION << ", " << TILESHADE_BUILD_TYPE << " build, g++ " << __VERSION__ << "\n";
    const char* isa =
#if defined(__AVX512F__)
        "AVX-512";
#elif defined(__AVX2__)
        "AVX2";
#elif defined(__AVX__)
        "AVX";
#else
        "SSE2";
#endif
    out << "SIMD: " << kLanes << " float lanes per pixel block (4x2), compiled for " << isa << "\n";
    out << "tiles: " << kTileSize << "x" << kTileSize << " pixels (" << kLargeTileSize << "x" << kLargeTileSize
        << " for a draw into large targets kept in memory), subpixel bits " << kSubpixelBits
        << ", guard band +-" << kGuardBandPixels << " px, largest target " << kMaxTargetSize << " px a side\n";
    out << "threads: " << tbb::info::default_concurrency() << " available (--threads N caps it)\n";
    out << "live viewer (SDL2): " << (kViewerBuilt ? "built (tileshade view)" : "not built (install libsdl2-dev)")
        << "\n";
    out << "benchmarks: " << (TILESHADE_HAVE_BENCH ? "built" : "not built") << ", tests: "
        << (TILESHADE_HAVE_TESTS ? "built" : "not built") << "\n";
    out << "assets: " << TILESHADE_ASSET_DIR << "\n";
    return 0;
}

// What each pass of the seed's frame (normals overlay on) paid for: the stages it ran
// and the floats it interpolated per shaded pixel. A stage a pass does not use shows 0.
int runInfoPasses(const std::string& size, std::ostream& out) {
    FrameSettings settings;
    settings.showNormals = true;
    parseSize(size, settings.width, settings.height);
    MainFrame frame;
    Pipeline pipeline;
    const std::vector<PassTiming> passes = frame.render(pipeline, settings);
    char line[256];
    std::snprintf(line, sizeof line, "%-34s %4s %8s %8s %9s %8s %9s %10s %9s\n", "pass (frame with normals overlay)",
                  "wave", "VS", "HS", "DS", "GS", "triangles", "px shaded", "varyings");
    out << line;
    for (const PassTiming& p : passes) {
        const DrawStats& s = p.stats;
        std::snprintf(line, sizeof line, "%-34s %4d %8llu %8llu %9llu %8llu %9llu %10llu %9llu\n", p.name.c_str(),
                      p.wave, (unsigned long long)s.verticesShaded, (unsigned long long)s.hullPatches,
                      (unsigned long long)s.domainPoints, (unsigned long long)s.geometryInvocations,
                      (unsigned long long)s.trianglesRasterised, (unsigned long long)s.pixelsShaded,
                      (unsigned long long)s.varyingsPerPixel);
        out << line;
    }
    out << "wave: the passes of one wave run at once; VS/HS/DS/GS: invocations of each stage; varyings: floats\n"
           "interpolated per shaded pixel\n";
    return 0;
}

}  // namespace

int run(int argc, const char* const* argv, std::ostream& out, std::ostream& err, bool terminal) {
    CLI::App app{"tileshade: a tile-based CPU rasteriser running a Direct3D 11 shader scene"};
    app.require_subcommand(1);
    app.option_defaults()->always_capture_default();
    app.footer(std::string("\n") + kControlsHelp +
               "\nExamples:\n"
               "  tileshade render --scene bunny --out bunny.png\n"
               "  tileshade render --keys \"W*20 Left*15 Num2*3 Num5\" --out stages.png\n"
               "  tileshade render --keys \"Right*360\" --frames 360 --shard 0/4 --out orbit.png\n"
               "  tileshade stages --dir buffers --size 640x360\n"
               "  tileshade trace --pixel 320,200 --size 640x360 --json\n"
               "Run 'tileshade SUBCOMMAND --help' for a subcommand's flags.");

    FrameFlags renderFrame, stagesFrame, traceFrame;
    RenderFlags render;
    CLI::App* renderCmd = app.add_subcommand("render", "render a frame (or a sequence with --frames) to PNG or EXR");
    addFrameFlags(renderCmd, renderFrame);
    renderCmd->add_option("--out", render.out,
                          "output image (.png, or .exr for floats) in an existing directory; with --frames, NAME_0000.png ...")
        ->type_name("FILE")
        ->group("Output");
    renderCmd->add_option("--dump-stages", render.dumpStages, "also write every buffer of the frame here (PNG + EXR)")
        ->type_name("DIR")
        ->group("Output");
    renderCmd->add_option("--frames", render.frames,
                          "render a sequence of N frames: frame k shows the state after k+1 frames of --keys, or "
                          "k/(N-1) of the way along --camera-path")
        ->type_name("N")
        ->group("Output");
    renderCmd->add_option("--shard", render.shard, "with --frames: render only frames I, I+N, I+2N, ... (I/N)")
        ->type_name("I/N")
        ->group("Output");
    renderCmd->footer(kControlsHelp);

    std::string stagesDir;
    CLI::App* stagesCmd = app.add_subcommand("stages", "render a frame and write every buffer as PNG and EXR");
    addFrameFlags(stagesCmd, stagesFrame);
    stagesCmd->add_option("--dir", stagesDir, "directory for the buffers (created if missing)")
        ->type_name("DIR")
        ->required()
        ->group("Output");

    std::string tracePixel;
    bool traceJson = false;
    CLI::App* traceCmd = app.add_subcommand(
        "trace", "pixel history: every fragment that reached one pixel, in every pass of the frame");
    addFrameFlags(traceCmd, traceFrame);
    traceCmd->add_option("--pixel", tracePixel, "the pixel X,Y (0,0 is top-left), inside --size")
        ->type_name("X,Y")
        ->required()
        ->group("Output");
    traceCmd->add_flag("--json", traceJson, "print JSON instead of text")->group("Output");
    traceCmd->footer("Pixel coordinates apply in each pass's own target: the shadow maps (2048x2048) and the\n"
                     "half-size blur buffer are different places of the scene.");

    std::string studySize = "1280x720", studyRepeats = "5", studyThreads = "0", studyKnobs;
    std::string studyDir = "study";
    bool studyNoPlot = false;
    CLI::App* studyCmd = app.add_subcommand(
        "study", "measure the speed-for-accuracy knobs: each one's time and error against the exact frame, the "
                 "Pareto frontier and the tessellation curve (CSV, JSON, gnuplot PNG)");
    studyCmd->add_option("--size", studySize, "frame size WIDTHxHEIGHT")->type_name("WxH");
    studyCmd->add_option("--repeats", studyRepeats, "timed renders per variant, 1..1000 (the median is reported)")
        ->type_name("N");
    studyCmd->add_option("--threads", studyThreads, "worker threads, 1..1024 (0 = all cores)")->type_name("INT");
    studyCmd->add_option("--knobs", studyKnobs,
                         "only these knobs, comma-separated: arith, subpixel-bits, affine-varyings, shadow-filter, "
                         "shadow-map, floor-filter, blur-taps, blur-ratio, tess, tess-curve")
        ->type_name("LIST");
    studyCmd->add_option("--out-dir", studyDir, "directory for study.csv, study.json, tess_curve.csv and the plots")
        ->type_name("DIR");
    studyCmd->add_flag("--no-plot", studyNoPlot, "write the gnuplot script but do not run gnuplot");

    CLI::App* infoCmd = app.add_subcommand("info", "print the build: type, SIMD lanes, tile size, threads, parts built");
    bool infoPasses = false;
    std::string infoSize = "640x360";
    infoCmd->add_flag("--passes", infoPasses,
                      "render the frame once and list what each pass ran: stage invocations, varyings per pixel");
    infoCmd->add_option("--size", infoSize, "frame size for --passes, WxH")->type_name("WxH");

    FrameFlags viewFrame;
    CLI::App* viewCmd = nullptr;
    if (kViewerBuilt) {
        viewCmd = app.add_subcommand("view", "live viewer: the frame rendered on the CPU each frame, with the seed's "
                                             "controls (--keys are replayed first)");
        addFrameFlags(viewCmd, viewFrame);
        viewCmd->footer(kControlsHelp);
    }

    try {
        app.parse(argc, argv);
    } catch (const CLI::CallForHelp& e) {
        return app.exit(e, out, err);
    } catch (const CLI::CallForAllHelp& e) {
        return app.exit(e, out, err);
    } catch (const CLI::ParseError& e) {
        std::string message = e.what();
        std::replace(message.begin(), message.end(), '\n', ' ');
        err << "tileshade: " << message << " (see tileshade --help)\n";
        return 2;
    }
    try {
        if (*renderCmd) return runRender(renderFrame, render, out, err, terminal);
        if (*stagesCmd) return runStages(stagesFrame, stagesDir, out);
        if (*traceCmd) return runTrace(traceFrame, tracePixel, traceJson, out);
        if (*infoCmd) return infoPasses ? runInfoPasses(infoSize, out) : runInfo(out);
        if (*studyCmd) {
            StudyOptions o;
            parseSize(studySize, o.width, o.height);
            const long long repeats = parseInteger("--repeats", studyRepeats, studyRepeats);
            if (repeats < 1 || repeats > 1000) fail("--repeats", studyRepeats, "must be 1..1000");
            o.repeats = int(repeats);
            const long long threads = parseInteger("--threads", studyThreads, studyThreads);
            if (threads < 0 || threads > 1024) fail("--threads", studyThreads, "must be 0 (all cores) or 1..1024");
            if (!studyKnobs.empty()) o.onlyKnobs = split(studyKnobs, ',');
            o.outDir = studyDir;
            o.plot = !studyNoPlot;
            const auto limit = limitThreads(int(threads));
            return runStudy(o, out);
        }
        if (viewCmd && *viewCmd) return runViewer(toJob(viewFrame), out, err);
    } catch (const InputError& e) {
        err << "tileshade: " << e.what() << "\n";
        return 2;
    } catch (const std::exception& e) {
        err << "tileshade: internal error: " << e.what() << "\n";
        return 3;
    }
    return 0;
}

int run(const std::vector<std::string>& args, std::ostream& out, std::ostream& err) {
    std::vector<const char*> argv = {"tileshade"};
    for (const std::string& a : args) argv.push_back(a.c_str());
    return run(int(argv.size()), argv.data(), out, err, false);
}

}  // namespace ts::app
