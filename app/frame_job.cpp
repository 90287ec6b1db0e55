// SceneRenderer: one loaded scene, rendered frame after frame with given controls.
#include "app/frame_job.hpp"

#include <chrono>

#include "scene/mesh.hpp"

namespace ts::app {

SceneRenderer::SceneRenderer(const FrameJob& job) : job_(job) {
    switch (job_.scene) {
    case SceneKind::Main:
    case SceneKind::Bonus:
        frame_ = std::make_unique<MainFrame>(job_.sceneOptions);
        defaultCamera_ = job_.scene == SceneKind::Bonus ? frame_->bonus.camera : frame_->scene.camera;
        break;
    case SceneKind::Bunny: {
        const std::filesystem::path model =
            job_.bunnyModel.empty() ? std::filesystem::path(TILESHADE_ASSET_DIR) / "bunny.obj" : job_.bunnyModel;
        bunny_ = std::make_unique<BunnyScene>(loadObj(model));
        defaultCamera_ = bunny_->camera;
        break;
    }
    case SceneKind::Sphere:
        break;
    }
}

ControlState SceneRenderer::startControls() const {
    ControlState s = initialControls(defaultCamera_, job_.settings);
    if (job_.camera) s.pose = *job_.camera;
    return s;
}

std::vector<ControlState> SceneRenderer::sequence(int frameCount) const {
    if (job_.cameraPath.empty()) return keySequence(startControls(), job_.keys, frameCount);
    std::vector<ControlState> states(size_t(std::max(frameCount, 0)), startControls());
    for (int k = 0; k < frameCount; ++k) states[size_t(k)].pose = posePathAt(job_.cameraPath, k, frameCount);
    return states;
}

const ColorTarget& SceneRenderer::render(Pipeline& pipeline, const ControlState& controls,
                                         std::vector<PassTiming>* timings) {
    std::vector<PassTiming> local;
    std::vector<PassTiming>& out = timings ? *timings : local;
    out.clear();
    FrameSettings settings = job_.settings;
    applyControls(controls, settings);
    if (frame_) {
        // Without controls the scenes keep their own cameras bit for bit; with them,
        // one camera moves through both, as in the seed.
        if (job_.controlled()) {
            applyPose(controls.pose, frame_->scene.camera);
            applyPose(controls.pose, frame_->bonus.camera);
        }
        out = frame_->render(pipeline, settings);
        return frame_->view;
    }
    color_.resize(settings.width, settings.height);
    depth_.resize(settings.width, settings.height);
    if (pipeline.trace()) pipeline.trace()->pass = job_.sceneName;
    DrawStats stats;
    const auto start = std::chrono::steady_clock::now();
    if (bunny_) {
        if (job_.controlled()) applyPose(controls.pose, bunny_->camera);
        bunnyColor_.resize(settings.width, settings.height);
        stats = bunny_->render(pipeline, bunnyColor_, depth_, settings.path);
    } else {
        stats = renderSphereScene(pipeline, color_, depth_, settings.tessFactor, job_.sphereView, settings.path);
    }
    const double milliseconds =
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
    if (bunny_) expandToFloat(bunnyColor_, color_);  // the views and writers read floats
    out.push_back({job_.sceneName, milliseconds, stats});
    return color_;
}

std::vector<NamedBuffer> SceneRenderer::buffers() { return frame_ ? frame_->buffers() : std::vector<NamedBuffer>{}; }

}  // namespace ts::app
