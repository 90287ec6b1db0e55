// The frame graph: the seed's whole frame as an explicit list of passes and the
// buffers they read and write, named as the seed names them. One hop from a pass
// name to the code that draws it; every buffer can be looked at (stage views,
// --dump-stages).
#pragma once

#include <functional>
#include <span>
#include <string>
#include <vector>

#include "raster/pipeline.hpp"
#include "scene/bonus_scene.hpp"
#include "scene/magic_sphere.hpp"
#include "scene/main_scene.hpp"
#include "scene/pass_lanes.hpp"
#include "stages/blur_shader.hpp"

namespace ts {

// The seed's controls pick what the frame shows: NUMPAD 6 final scene, 4 lighting
// render stages, 5 tessellation render stages, 0 bonus scene.
enum class FrameView { Final, Lighting, Tessellation, Bonus };

struct FrameSettings {
    int width = 1280, height = 720;
    float tessFactor = 16.0f;      // NUMPAD 2 / 3
    bool showNormals = false;      // NUMPAD 1
    FrameView view = FrameView::Final;
    ShadePath path = ShadePath::Simd;
    int blurRatio = 2;             // SCENES.md B3: 8x8 box into a half-size buffer
    int blurFootprint = 8;
    BlurTaps blurTaps = BlurTaps::Bilinear;
    // Speed-for-accuracy knobs (README, "Speed for accuracy"); the defaults are exact.
    RasterKnobs raster;            // subpixel precision, affine varyings (off = D3D11 exact)
    ShadowFilter shadowFilter = ShadowFilter::Point;
    Arithmetic arithmetic = Arithmetic::Exact;  // of the lit scene's shaders
    Filter floorFilter = Filter::Bilinear;      // the floor's diffuse and normal maps
    int shadowMapSize = 0;                      // 0: the scene's own (MainSceneOptions)
    // The passes of one wave (passWaves) at once, each on its own Pipeline; off: one
    // after another in list order. The image is the same bits either way. A bound
    // pixel trace runs them in list order too (it names one pass at a time), as does
    // one thread (nothing could overlap, and a debugger steps through the list).
    bool concurrentPasses = true;
    // The final view: off, the depth of field pass draws straight into `view` (alpha 1),
    // as the seed's draws into the back buffer, and the final image is not written (the
    // seed has no such buffer; the view's copy of it was 0.85 of B5's 31 ms at 2
    // threads). On, it writes the final image (rgb, a depth), which the view then shows:
    // for --dump-stages and the study, which read it. The view is the same bits either
    // way. The other views always write it (the lighting view shows it).
    bool keepFinalImage = false;
};

struct PassTiming {
    std::string name;
    double milliseconds = 0.0;  // from the pass's start to its end; a wave's passes overlap
    DrawStats stats;
    int wave = 0;               // its wave in passWaves
};

struct NamedBuffer {
    std::string name;  // file-friendly: lowercase, underscores
    const ColorTarget* target;
};

class MainFrame {
public:
    explicit MainFrame(const MainSceneOptions& options = {});

    MainScene scene;
    MagicSphere sphere;
    BonusScene bonus;
    DepthTarget bonusDepth;

    // The seed's buffers (its "Buffers" list), besides the shadow maps in scene.
    ColorTarget litScene;       DepthTarget litDepth;     // scene with light and shadow
    ColorTarget sphereColour;   DepthTarget sphereDepth;  // magic sphere diffuse colours
    ColorTarget sphereNormals;                            // magic sphere normals
    ColorTarget blended;                                  // scene blended with the magic sphere
    ColorTarget blurred;                                  // blurred version of the blend
    ColorTarget finalImage;                               // depth of field and fog
    ColorTarget view;                                     // what the settings' view shows

    struct Pass {
        std::string name;
        std::vector<std::string> reads, writes;
        std::function<DrawStats(Pipeline&)> run;
    };

    // The passes for these settings, in order (also what `tileshade info` lists).
    std::vector<Pass> passes(const FrameSettings& settings);

    // Runs every pass; returns each one's time and counters (valid until the next
    // render). `view` holds the result. The pass list is built once and kept while
    // the settings that shape it stay the same, so a steady frame allocates nothing.
    // The first pass of each wave draws through `pipeline`, the others through
    // pipelines of the frame's own with the same knobs.
    const std::vector<PassTiming>& render(Pipeline& pipeline, const FrameSettings& settings);
    // The last render's time from its first pass's start to its last pass's end.
    double frameMilliseconds() const { return frameMilliseconds_; }

    // Every buffer of the frame, for dumping (the shadow maps' alpha resolved first);
    // the final image only when the last render wrote it (FrameSettings::keepFinalImage).
    std::vector<NamedBuffer> buffers();

private:
    void resize(const FrameSettings& settings);
    DrawStats composeQuarters(Pipeline& pipeline, std::span<const ColorTarget* const> quarters);
    glm::mat4 viewProjection() const;
    // Whether these settings' depth of field pass draws into `view` (keepFinalImage).
    static bool finalImageInView(const FrameSettings& settings);
    // A magic sphere pass's targets: `colour`, cleared to `background` by the draw, and
    // sphereDepth, which only the draw itself reads: cleared by it and kept in the tile.
    Targets sphereTargets(ColorTarget& colour, Rgba background);
    // The magic sphere colour pass's DrawStats::drawn, outside of which its load clear
    // left sphereColour its background: the blend pass need not read there
    // (BlendShader::sphereDrawn). Everywhere until that pass has run.
    ScreenRect sphereColourDrawn = kEveryPixel;

    // What passes() reads from the settings and the scene, besides `this`.
    struct GraphKey {
        float tessFactor;
        bool showNormals;
        FrameView view;
        ShadePath path;
        int blurRatio, blurFootprint;
        BlurTaps blurTaps;
        bool finalImageInView;   // the depth of field pass draws the final view itself
        unsigned shadowCasters;  // bit i: light i has a shadow map
        friend bool operator==(const GraphKey&, const GraphKey&) = default;
    };
    GraphKey graphKey(const FrameSettings& settings) const;
    void runPass(size_t index, Pipeline& pipeline);
    // The kept pass list, its waves and the pipelines of a wave's second, third...
    // pass. Its passes point at this frame, so a copy starts empty.
    struct PassCache {
        std::vector<Pass> passes;
        std::vector<std::vector<size_t>> waves;
        PassLanes lanes;
        GraphKey key{};
        bool valid = false;
        PassCache() = default;
        PassCache(const PassCache&) {}
        PassCache& operator=(const PassCache&) {
            valid = false;
            return *this;
        }
    };
    PassCache passCache_;
    std::vector<PassTiming> timings_;
    double frameMilliseconds_ = 0.0;
};

// The passes in waves, in list order within each. A pass goes in the wave after the
// last earlier pass it must follow: one that writes a buffer it reads or writes, or
// reads a buffer it writes. So no buffer that one pass of a wave writes is read or
// written by another, and the passes of a wave may run at once; and any order that
// runs the waves one after another gives the list order's result.
std::vector<std::vector<size_t>> passWaves(const std::vector<MainFrame::Pass>& passes);

}  // namespace ts
