// `tileshade study`: the speed-for-accuracy trade, measured. Renders the default
// (exact) frame as the reference, then the frame with each knob turned on its own;
// reports per variant the median time of the frame and of the pass the knob acts on,
// and the error of the final image and of that pass's buffer against the reference
// (max abs, RMSE, PSNR, fraction of pixels differing), marks the Pareto frontier, and
// adds the tessellation curve (the sphere's analytic geometric error against the
// factor and against time). Writes study.csv, study.json, tess_curve.csv and a
// gnuplot script that plots both (study.png, tess_curve.png) when gnuplot is found.
#pragma once

#include <filesystem>
#include <ostream>
#include <string>
#include <vector>

#include "scene/frame.hpp"

namespace ts::app {

struct StudyOptions {
    int width = 1280, height = 720;
    int repeats = 5;                    // timed renders per variant (after one warm-up)
    std::filesystem::path outDir = "study";
    MainSceneOptions scene;             // model, floor textures
    std::vector<std::string> onlyKnobs; // empty: every knob
    bool plot = true;                   // run gnuplot when it is installed
};

// One knob turned from its exact default to `value`.
struct KnobVariant {
    std::string knob, value;
    void (*apply)(FrameSettings&);
    std::vector<std::string> passes;  // name prefixes of the passes it acts on
    std::string buffer;               // the buffer (MainFrame::buffers name) those passes write
};

// The variants the study runs (also the README's table rows), in order.
const std::vector<KnobVariant>& knobVariants();

// The reference: every knob at its exact default, at the given size.
FrameSettings referenceSettings(int width, int height);

int runStudy(const StudyOptions& options, std::ostream& out);

}  // namespace ts::app
