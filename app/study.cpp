#include "app/study.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <fstream>
#include <limits>
#include <map>
#include <sstream>
#include <thread>

#include "scene/errors.hpp"
#include "scene/image_compare.hpp"
#include "scene/sphere_error.hpp"

namespace ts::app {

namespace fs = std::filesystem;

namespace {

const std::vector<std::string> kLitPass = {"scene with light and shadow"};
const std::vector<std::string> kShadowAndLitPasses = {"shadow map", "scene with light and shadow"};
const std::vector<std::string> kBlurPass = {"blur"};
const std::vector<std::string> kSpherePasses = {"magic sphere"};
constexpr const char* kLitBuffer = "scene_with_light_and_shadow";

// The factors of the tessellation curve: every power of two and the points between.
constexpr float kCurveFactors[] = {1, 2, 3, 4, 6, 8, 12, 16, 24, 32, 48, 64};

double median(std::vector<double> v) {
    if (v.empty()) return 0.0;
    std::sort(v.begin(), v.end());
    const size_t n = v.size();
    return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

bool startsWithAny(const std::string& name, const std::vector<std::string>& prefixes) {
    return std::any_of(prefixes.begin(), prefixes.end(),
                       [&](const std::string& p) { return name.compare(0, p.size(), p) == 0; });
}

// Median times of `repeats` renders after one warm-up (which sizes every buffer).
struct Timing {
    double frameMs = 0.0;
    std::map<std::string, double> passMs;  // per pass name
    double passesMs(const std::vector<std::string>& prefixes) const {
        double sum = 0.0;
        for (const auto& [name, ms] : passMs)
            if (startsWithAny(name, prefixes)) sum += ms;
        return sum;
    }
};

// The renders of one setting, gathered into medians.
struct TimingSamples {
    std::vector<double> totals;
    std::map<std::string, std::vector<double>> passes;

    // The passes in list order: a pass that shared the threads with the rest of its
    // wave would take longer for their work, and its time is meant to be its own.
    void render(MainFrame& frame, Pipeline& pipeline, FrameSettings settings) {
        settings.concurrentPasses = false;
        for (const PassTiming& t : frame.render(pipeline, settings)) passes[t.name].push_back(t.milliseconds);
        totals.push_back(frame.frameMilliseconds());
    }
    Timing medians() const {
        Timing timing;
        timing.frameMs = median(totals);
        for (const auto& [name, ms] : passes) timing.passMs[name] = median(ms);
        return timing;
    }
};

Timing timeFrame(MainFrame& frame, Pipeline& pipeline, const FrameSettings& settings, int repeats) {
    frame.render(pipeline, settings);
    TimingSamples samples;
    for (int r = 0; r < repeats; ++r) samples.render(frame, pipeline, settings);
    return samples.medians();
}

// The reference and a variant rendered alternately, so both see the same background
// load and the speed-up is a ratio measured in one stretch of time. The variant renders
// last: the frame's buffers hold its images afterwards.
std::pair<Timing, Timing> timeAgainstReference(MainFrame& frame, Pipeline& pipeline, const FrameSettings& reference,
                                               const FrameSettings& variant, int repeats) {
    frame.render(pipeline, reference);
    frame.render(pipeline, variant);
    TimingSamples ref, var;
    for (int r = 0; r < repeats; ++r) {
        ref.render(frame, pipeline, reference);
        var.render(frame, pipeline, variant);
    }
    return {ref.medians(), var.medians()};
}

const ColorTarget* findBuffer(MainFrame& frame, const std::string& name) {
    for (const NamedBuffer& b : frame.buffers())
        if (b.name == name) return b.target;
    return nullptr;
}

struct Row {
    std::string knob, value;
    double frameMs = 0.0, passMs = 0.0;
    // The reference frame and the same passes in it, timed alternately with this row.
    double referenceFrameMs = 0.0, referencePassMs = 0.0;
    double relativeTime() const { return frameMs / referenceFrameMs; }
    std::string passes;
    ImageError frameError, passError;
    bool pareto = false;
};

std::string joined(const std::vector<std::string>& parts) {
    std::string s;
    for (const std::string& p : parts) s.append(s.empty() ? "" : "+").append(p);  // append: see CMakeLists.txt
    return s;
}

// A finite number, or an empty CSV field / JSON null for "not applicable" and +inf.
std::string number(double v, bool comparable = true) {
    if (!comparable || !std::isfinite(v)) return "";
    char buf[64];
    std::snprintf(buf, sizeof buf, "%.9g", v);
    return buf;
}
std::string jsonNumber(double v, bool comparable = true) {
    const std::string s = number(v, comparable);
    return s.empty() ? "null" : s;
}

// Non-dominated rows: no other row is at least as fast and at least as accurate
// (final-image RMSE) and strictly better in one.
void markPareto(std::vector<Row>& rows) {
    for (Row& a : rows) {
        a.pareto = std::none_of(rows.begin(), rows.end(), [&](const Row& b) {
            return b.relativeTime() <= a.relativeTime() && b.frameError.rmse <= a.frameError.rmse &&
                   (b.relativeTime() < a.relativeTime() || b.frameError.rmse < a.frameError.rmse);
        });
    }
}

std::string cpuModel() {
    std::ifstream in("/proc/cpuinfo");
    std::string line;
    while (std::getline(in, line))
        if (line.rfind("model name", 0) == 0) {
            const size_t colon = line.find(':');
            return colon == std::string::npos ? line : line.substr(colon + 2);
        }
    return "unknown CPU";
}

std::string loadAverage() {
    std::ifstream in("/proc/loadavg");
    std::string one;
    in >> one;
    return one.empty() ? "?" : one;
}

struct CurvePoint {
    float factor;
    SphereGeometryError error;
    double spherePassesMs, frameMs;
};

// Writes through a temporary and renames, so a failed run leaves no half file.
void writeFile(const fs::path& path, const std::string& text) {
    const fs::path temp = path.string() + ".tmp";
    {
        std::ofstream out(temp, std::ios::binary);
        out << text;
        if (!out.flush()) throw InputError("study: cannot write " + temp.string());
    }
    std::error_code ec;
    fs::rename(temp, path, ec);
    if (ec) throw InputError("study: cannot write " + path.string() + ": " + ec.message());
}

std::string csvOf(const std::vector<Row>& rows) {
    std::ostringstream s;
    s << "knob,value,frame_ms,frame_speedup,frame_max_abs,frame_rmse,frame_psnr_db,frame_fraction_differing,"
         "passes,pass_ms,pass_speedup,pass_max_abs,pass_rmse,pass_psnr_db,pass_fraction_differing,pareto\n";
    for (const Row& r : rows) {
        const ImageError &f = r.frameError, &p = r.passError;
        s << r.knob << ',' << r.value << ',' << number(r.frameMs) << ',' << number(r.referenceFrameMs / r.frameMs) << ','
          << number(f.maxAbs, f.comparable) << ',' << number(f.rmse, f.comparable) << ','
          << number(f.psnrDb, f.comparable) << ',' << number(f.fractionDiffering, f.comparable) << ',' << r.passes
          << ',' << number(r.passMs) << ',' << number(r.referencePassMs / r.passMs, r.passMs > 0)
          << ',' << number(p.maxAbs, p.comparable) << ',' << number(p.rmse, p.comparable) << ','
          << number(p.psnrDb, p.comparable) << ',' << number(p.fractionDiffering, p.comparable) << ','
          << (r.pareto ? 1 : 0) << '\n';
    }
    return s.str();
}

std::string curveCsvOf(const std::vector<CurvePoint>& curve, double radius) {
    std::ostringstream s;
    s << "factor,triangles,max_radial_error,rms_radial_error,max_relative,rms_relative,sphere_passes_ms,frame_ms\n";
    for (const CurvePoint& c : curve)
        s << c.factor << ',' << c.error.triangles << ',' << number(c.error.maxRadial) << ','
          << number(c.error.rmsRadial) << ',' << number(c.error.maxRadial / radius) << ','
          << number(c.error.rmsRadial / radius) << ',' << number(c.spherePassesMs) << ',' << number(c.frameMs)
          << '\n';
    return s.str();
}

std::string jsonOf(const StudyOptions& o, const std::vector<Row>& rows, const std::vector<CurvePoint>& curve,
                   double radius, const std::string& machine) {
    std::ostringstream s;
    auto error = [&](const ImageError& e) {
        std::ostringstream t;
        t << "{\"max_abs\": " << jsonNumber(e.maxAbs, e.comparable) << ", \"rmse\": " << jsonNumber(e.rmse, e.comparable)
          << ", \"psnr_db\": " << jsonNumber(e.psnrDb, e.comparable)
          << ", \"fraction_differing\": " << jsonNumber(e.fractionDiffering, e.comparable) << "}";
        return t.str();
    };
    s << "{\n  \"machine\": \"" << machine << "\",\n  \"size\": [" << o.width << ", " << o.height
      << "],\n  \"repeats\": " << o.repeats << ",\n  \"reference\": \"every knob at its exact default\",\n"
      << "  \"variants\": [\n";
    for (size_t i = 0; i < rows.size(); ++i) {
        const Row& r = rows[i];
        s << "    {\"knob\": \"" << r.knob << "\", \"value\": \"" << r.value << "\", \"frame_ms\": "
          << jsonNumber(r.frameMs) << ", \"reference_frame_ms\": " << jsonNumber(r.referenceFrameMs)
          << ", \"frame_error\": " << error(r.frameError) << ", \"passes\": \"" << r.passes
          << "\", \"pass_ms\": " << jsonNumber(r.passMs)
          << ", \"reference_pass_ms\": " << jsonNumber(r.referencePassMs) << ", \"pass_error\": " << error(r.passError)
          << ", \"pareto\": " << (r.pareto ? "true" : "false") << "}" << (i + 1 < rows.size() ? "," : "") << "\n";
    }
    s << "  ],\n  \"tessellation_curve\": {\"radius\": " << jsonNumber(radius) << ", \"points\": [\n";
    for (size_t i = 0; i < curve.size(); ++i) {
        const CurvePoint& c = curve[i];
        s << "    {\"factor\": " << c.factor << ", \"triangles\": " << c.error.triangles
          << ", \"max_radial_error\": " << jsonNumber(c.error.maxRadial)
          << ", \"rms_radial_error\": " << jsonNumber(c.error.rmsRadial)
          << ", \"sphere_passes_ms\": " << jsonNumber(c.spherePassesMs) << ", \"frame_ms\": " << jsonNumber(c.frameMs)
          << "}" << (i + 1 < curve.size() ? "," : "") << "\n";
    }
    s << "  ]}\n}\n";
    return s.str();
}

// Data files for gnuplot (whitespace-separated, labels quoted) and the script.
std::string plotData(const std::vector<Row>& rows, bool frontierOnly) {
    std::vector<const Row*> chosen;
    for (const Row& r : rows)
        if (!frontierOnly || r.pareto) chosen.push_back(&r);
    std::sort(chosen.begin(), chosen.end(),
              [](const Row* a, const Row* b) { return a->relativeTime() < b->relativeTime(); });
    std::ostringstream s;
    s << "# frame_time_relative_to_exact rmse_or_floor label pareto\n";
    for (const Row* r : chosen) {
        // A log axis has no 0: bit-identical rows sit on the floor, labelled so.
        const bool identical = r->frameError.rmse == 0.0;
        s << number(r->relativeTime()) << ' ' << (identical ? "1e-9" : number(r->frameError.rmse)) << " \"" << r->knob
          << (r->value.empty() ? "" : "=" + r->value) << (identical ? " (identical)" : "") << "\" "
          << (r->pareto ? 1 : 0) << '\n';
    }
    return s.str();
}

const char* kPlotScript = R"gp(# gnuplot script written by `tileshade study`; run in this directory.
set terminal pngcairo size 1100,700 font "sans,10"
set datafile separator whitespace
set output "study.png"
set title "Speed for accuracy: each knob on its own vs the exact frame"
set xlabel "frame time relative to the exact frame (medians, rendered alternately with it)"
set ylabel "RMSE of the final image vs exact (log; 1e-9 = bit-identical)"
set logscale y
set grid
set key top right
plot "study_points.dat" using 1:2 with points pt 7 ps 1.2 lc rgb "#3070b0" title "variant", \
     "" using 1:2:3 with labels offset 0.8,0.6 left font "sans,8" notitle, \
     "study_frontier.dat" using 1:2 with linespoints lw 2 pt 6 ps 2 lc rgb "#d04020" title "Pareto frontier"
)gp";

// Appended when the run measured the tessellation curve.
const char* kCurvePlotScript = R"gp(
set output "tess_curve.png"
set datafile separator ","
set multiplot layout 1,2 title "Magic sphere: geometric error vs tessellation factor and vs time"
set title "radial error vs F"
set xlabel "tessellation factor F"
set ylabel "radial error / radius"
set logscale xy
plot "tess_curve.csv" using 1:5 skip 1 with linespoints pt 7 title "max", \
     "" using 1:6 skip 1 with linespoints pt 5 title "RMS"
set title "radial error vs time of the two sphere passes"
set xlabel "sphere passes, ms (median)"
unset logscale x
plot "tess_curve.csv" using 7:5 skip 1 with linespoints pt 7 title "max", \
     "" using 7:6 skip 1 with linespoints pt 5 title "RMS", \
     "" using 7:5:1 skip 1 with labels offset 1,0.5 font "sans,8" notitle
unset multiplot
)gp";

}  // namespace

const std::vector<KnobVariant>& knobVariants() {
    static const std::vector<KnobVariant> variants = {
        {"arith", "fast", [](FrameSettings& s) { s.arithmetic = Arithmetic::Fast; }, kLitPass, kLitBuffer},
        {"subpixel-bits", "4", [](FrameSettings& s) { s.raster.subpixelBits = 4; }, kLitPass, kLitBuffer},
        {"subpixel-bits", "2", [](FrameSettings& s) { s.raster.subpixelBits = 2; }, kLitPass, kLitBuffer},
        {"subpixel-bits", "0", [](FrameSettings& s) { s.raster.subpixelBits = 0; }, kLitPass, kLitBuffer},
        {"affine-varyings", "on", [](FrameSettings& s) { s.raster.affineVaryings = true; }, kLitPass, kLitBuffer},
        {"shadow-filter", "pcf2x2", [](FrameSettings& s) { s.shadowFilter = ShadowFilter::Pcf2x2; }, kLitPass,
         kLitBuffer},
        {"shadow-filter", "pcf3x3", [](FrameSettings& s) { s.shadowFilter = ShadowFilter::Pcf3x3; }, kLitPass,
         kLitBuffer},
        {"shadow-map", "512", [](FrameSettings& s) { s.shadowMapSize = 512; }, kShadowAndLitPasses, kLitBuffer},
        {"shadow-map", "1024", [](FrameSettings& s) { s.shadowMapSize = 1024; }, kShadowAndLitPasses, kLitBuffer},
        {"shadow-map", "4096", [](FrameSettings& s) { s.shadowMapSize = 4096; }, kShadowAndLitPasses, kLitBuffer},
        {"floor-filter", "point", [](FrameSettings& s) { s.floorFilter = Filter::Point; }, kLitPass, kLitBuffer},
        {"blur-taps", "exact", [](FrameSettings& s) { s.blurTaps = BlurTaps::Exact; }, kBlurPass, "blurred_blend"},
        {"blur-ratio", "4", [](FrameSettings& s) { s.blurRatio = 4; }, kBlurPass, "blurred_blend"},
        {"tess", "4", [](FrameSettings& s) { s.tessFactor = 4.0f; }, kSpherePasses, "magic_sphere_diffuse_colours"},
        {"tess", "8", [](FrameSettings& s) { s.tessFactor = 8.0f; }, kSpherePasses, "magic_sphere_diffuse_colours"},
        {"tess", "64", [](FrameSettings& s) { s.tessFactor = 64.0f; }, kSpherePasses, "magic_sphere_diffuse_colours"},
    };
    return variants;
}

FrameSettings referenceSettings(int width, int height) {
    FrameSettings s;
    s.width = width;
    s.height = height;
    s.shadowMapSize = 2048;  // SCENES.md; explicit, so a variant's size never lingers
    s.keepFinalImage = true;  // the study compares the final image (rgb and its depth alpha)
    return s;
}

int runStudy(const StudyOptions& o, std::ostream& out) {
    std::error_code ec;
    fs::create_directories(o.outDir, ec);
    if (ec || !fs::is_directory(o.outDir)) throw InputError("--out-dir '" + o.outDir.string() + "': cannot create directory");
    for (const std::string& k : o.onlyKnobs)
        if (k != "tess-curve" && std::none_of(knobVariants().begin(), knobVariants().end(),
                                              [&](const KnobVariant& v) { return v.knob == k; }))
            throw InputError("--knobs '" + k + "': not a knob (see tileshade study --help)");
    auto wanted = [&](const std::string& knob) {
        return o.onlyKnobs.empty() || std::find(o.onlyKnobs.begin(), o.onlyKnobs.end(), knob) != o.onlyKnobs.end();
    };

    MainFrame frame(o.scene);
    Pipeline pipeline;
    const FrameSettings reference = referenceSettings(o.width, o.height);
    const std::string machine = cpuModel() + ", " + std::to_string(std::thread::hardware_concurrency()) + " threads";
    out << "study: " << o.width << "x" << o.height << ", median of " << o.repeats << " renders each, " << machine
        << ", load " << loadAverage() << "\n";

    const Timing refTiming = timeFrame(frame, pipeline, reference, o.repeats);
    // Copies of the reference buffers: every variant renders into the same frame.
    std::map<std::string, ColorTarget> refBuffers;
    for (const NamedBuffer& b : frame.buffers()) refBuffers[b.name] = *b.target;

    std::vector<Row> rows;
    Row refRow{"exact", "", refTiming.frameMs, 0.0, refTiming.frameMs, 0.0, "", {}, {}, false};
    refRow.frameError = compareImages(refBuffers["final_image"], refBuffers["final_image"]);
    refRow.passError = refRow.frameError;
    rows.push_back(refRow);
    for (const KnobVariant& v : knobVariants()) {
        if (!wanted(v.knob)) continue;
        FrameSettings s = reference;
        v.apply(s);
        const auto [ref, t] = timeAgainstReference(frame, pipeline, reference, s, o.repeats);
        Row r{v.knob,     v.value, t.frameMs, t.passesMs(v.passes), ref.frameMs, ref.passesMs(v.passes),
              joined(v.passes), {}, {}, false};
        r.frameError = compareImages(*findBuffer(frame, "final_image"), refBuffers["final_image"]);
        r.passError = compareImages(*findBuffer(frame, v.buffer), refBuffers[v.buffer]);
        char line[256];
        std::snprintf(line, sizeof line, "  %-16s %-7s frame %8.2f ms (x%.2f)  RMSE %.3g  max %.3g  differing %.1f%%\n",
                      v.knob.c_str(), v.value.c_str(), r.frameMs, r.referenceFrameMs / r.frameMs, r.frameError.rmse,
                      r.frameError.maxAbs, 100.0 * r.frameError.fractionDiffering);
        out << line << std::flush;
        rows.push_back(r);
    }
    markPareto(rows);

    std::vector<CurvePoint> curve;
    if (wanted("tess-curve")) {
        for (float f : kCurveFactors) {
            FrameSettings s = reference;
            s.tessFactor = f;
            const Timing t = timeFrame(frame, pipeline, s, o.repeats);
            curve.push_back({f, sphereGeometryError(frame.sphere, f), t.passesMs(kSpherePasses), t.frameMs});
            const CurvePoint& c = curve.back();
            char line[200];
            std::snprintf(line, sizeof line, "  tess-curve F=%-4g %6zu triangles  max %.3g  RMS %.3g  sphere %.2f ms\n",
                          double(f), c.error.triangles, c.error.maxRadial, c.error.rmsRadial, c.spherePassesMs);
            out << line << std::flush;
        }
    }

    writeFile(o.outDir / "study.csv", csvOf(rows));
    writeFile(o.outDir / "tess_curve.csv", curveCsvOf(curve, double(frame.sphere.radius)));
    writeFile(o.outDir / "study.json", jsonOf(o, rows, curve, double(frame.sphere.radius), machine));
    writeFile(o.outDir / "study_points.dat", plotData(rows, false));
    writeFile(o.outDir / "study_frontier.dat", plotData(rows, true));
    writeFile(o.outDir / "study.gp", std::string(kPlotScript) + (curve.empty() ? "" : kCurvePlotScript));
    out << "study: wrote " << (o.outDir / "study.csv").string() << ", study.json, tess_curve.csv, study.gp\n";
    if (o.plot) {
        if (std::system("command -v gnuplot > /dev/null 2>&1") != 0) {
            out << "study: gnuplot not found (Debian: gnuplot-nox); plot later with: cd " << o.outDir.string()
                << " && gnuplot study.gp\n";
        } else {
            const std::string command = "cd '" + o.outDir.string() + "' && gnuplot study.gp";
            if (std::system(command.c_str()) != 0) throw InputError("study: gnuplot failed on " + (o.outDir / "study.gp").string());
            out << "study: plotted study.png" << (curve.empty() ? "" : " and tess_curve.png") << "\n";
        }
    }
    return 0;
}

}  // namespace ts::app
