// What one invocation renders, after validation: the scene, the size, the shading
// path and the controls (camera, key script, camera path), and the object that
// renders frames of it. Shared by every subcommand and the live viewer; the CLI
// (app/cli.cpp) fills a FrameJob from argv, nothing here sees argv.
#pragma once

#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "raster/pipeline.hpp"
#include "scene/bunny_scene.hpp"
#include "scene/controls.hpp"
#include "scene/frame.hpp"
#include "scene/magic_sphere.hpp"

namespace ts::app {

enum class SceneKind { Main, Bunny, Sphere, Bonus };

struct FrameJob {
    SceneKind scene = SceneKind::Main;
    std::string sceneName = "main";
    FrameSettings settings;              // size, tess, normals, view, path, blur taps
    SphereView sphereView = SphereView::Colour;
    MainSceneOptions sceneOptions;       // model and floor textures (main and bonus)
    std::filesystem::path bunnyModel;    // --model for --scene bunny (empty: the asset)
    int threads = 0;                     // 0: all cores

    // Controls (main and bonus only): a starting pose, then the key script.
    std::optional<CameraPose> camera;
    std::vector<KeyFrame> keys;
    std::vector<CameraPose> cameraPath;  // --camera-path, for sequences
    bool live = false;                   // the viewer: the keyboard may move the camera
    // Whether the controls' pose drives the camera; otherwise the scenes keep their
    // own look-at cameras bit for bit.
    bool controlled() const { return live || camera || !keys.empty() || !cameraPath.empty(); }
};

// Loads the job's scene once and renders frames of it with given controls.
class SceneRenderer {
public:
    explicit SceneRenderer(const FrameJob& job);

    // The controls a job starts from: the scene's camera (or --camera) and the
    // settings' tess factor, normals and view.
    ControlState startControls() const;
    // The state a plain render shows: the start with the whole key script applied.
    ControlState finalControls() const { return applyKeys(startControls(), job_.keys); }
    // Every frame's state of a frameCount-long sequence: along the camera path if
    // there is one, else keySequence of the script (scene/controls.hpp).
    std::vector<ControlState> sequence(int frameCount) const;

    // Renders one frame; returns the image (valid until the next call).
    const ColorTarget& render(Pipeline& pipeline, const ControlState& controls, std::vector<PassTiming>* timings = nullptr);

    // The main frame's buffers (empty for bunny and sphere).
    std::vector<NamedBuffer> buffers();
    const FrameJob& job() const { return job_; }

private:
    FrameJob job_;
    std::unique_ptr<MainFrame> frame_;
    std::unique_ptr<BunnyScene> bunny_;
    ColorTarget color_;
    Rgba8Target bunnyColor_;  // the bunny's own target (SCENES.md B1), then color_ as floats
    DepthTarget depth_;
    Camera defaultCamera_;
};

}  // namespace ts::app
