// The tileshade runners (see ts_scenes.hpp).
#include "ts_scenes.hpp"

#include <cstring>
#include <filesystem>
#include <random>
#include <stdexcept>

#include "raster/fullscreen.hpp"
#include "raster/pipeline.hpp"
#include "scene/bunny_scene.hpp"
#include "scene/frame.hpp"
#include "scene/magic_sphere.hpp"
#include "stages/blur_shader.hpp"

namespace peer {

const ts::Mesh& SceneInputs::bunny() {
    if (!bunny_) bunny_ = ts::loadObj(std::filesystem::path(TILESHADE_ASSET_DIR) / "bunny.obj");
    return *bunny_;
}

ts::MainScene& SceneInputs::mainScene() {
    if (!main_) main_ = std::make_unique<ts::MainScene>();
    return *main_;
}

const ts::ColorTarget& SceneInputs::blurInput() {
    if (!blur_) {
        blur_.emplace(1280, 720);
        std::mt19937 rng(1);
        std::uniform_real_distribution<float> u(0.0f, 1.0f);
        for (int y = 0; y < 720; ++y)
            for (int x = 0; x < 1280; ++x) {
                const float r = u(rng), g = u(rng), b = u(rng), a = u(rng);
                blur_->at(x, y) = {r, g, b, a};
            }
    }
    return *blur_;
}

void SceneInputs::release() {
    main_.reset();
    blur_.reset();
}

float tessFactorOf(const std::string& caseId) {
    if (caseId.rfind("B2F", 0) != 0) throw std::invalid_argument("not a B2 case: " + caseId);
    return std::stof(caseId.substr(3));
}

Image imageOf(const ts::ColorTarget& target) {
    Image img;
    img.width = target.width();
    img.height = target.height();
    img.rgba.resize(target.texels().size() * 4);
    static_assert(sizeof(ts::Rgba) == 4 * sizeof(float));
    std::memcpy(img.rgba.data(), target.texels().data(), img.rgba.size() * sizeof(float));
    return img;
}

namespace {

constexpr int kWidth = 1280, kHeight = 720;

// Every runner owns its targets and pipeline; frame() is one arena.execute.
class TsRunner : public Runner {
public:
    explicit TsRunner(tbb::task_arena& arena) : arena_(arena) {}

protected:
    tbb::task_arena& arena_;
    ts::Pipeline pipeline_;
    ts::ColorTarget colour_{kWidth, kHeight};
    ts::DepthTarget depth_{kWidth, kHeight};
};

// B1: clear, the bunny, ambient + two Lamberts, D32F LESS.
class TsBunny final : public TsRunner {
public:
    TsBunny(tbb::task_arena& arena, const ts::Mesh& bunny) : TsRunner(arena), scene_(bunny) {}
    void frame() override {
        arena_.execute([&] { scene_.render(pipeline_, colour8_, depth_); });
    }
    Image image() const override {
        ts::ColorTarget expanded;
        ts::expandToFloat(colour8_, expanded);
        return imageOf(expanded);
    }

private:
    ts::BunnyScene scene_;
    ts::Rgba8Target colour8_{kWidth, kHeight};  // SCENES.md: B1's target is RGBA8 UNORM
};

// B2: the cube of 6 quad patches at factor F onto the unit sphere, PS = N * 0.5 + 0.5.
class TsTessSphere final : public TsRunner {
public:
    TsTessSphere(tbb::task_arena& arena, float factor) : TsRunner(arena), factor_(factor) {}
    void frame() override {
        arena_.execute([&] {
            scene_.render(pipeline_, colour_, depth_, factor_, ts::SphereView::Normals);
        });
    }
    Image image() const override { return imageOf(colour_); }

private:
    ts::MagicSphereScene scene_ = ts::MagicSphereScene::b2();
    float factor_;
};

// B3: 1280x720 RGBA32F -> 640x360, 8x8 box as 16 bilinear taps.
class TsBlur final : public TsRunner {
public:
    TsBlur(tbb::task_arena& arena, const ts::ColorTarget& input)
        : TsRunner(arena), shader_(ts::Texture2D::viewOf(input), 2, 8, ts::BlurTaps::Bilinear) {}
    void frame() override {
        arena_.execute([&] { ts::drawFullscreen(pipeline_, out_, shader_); });
    }
    Image image() const override { return imageOf(out_); }

private:
    ts::ColorTarget out_{kWidth / 2, kHeight / 2};
    ts::BlurShader shader_;
};

// B4: both shadow passes and the lit scene pass.
class TsShadowScene final : public TsRunner {
public:
    TsShadowScene(tbb::task_arena& arena, ts::MainScene& scene) : TsRunner(arena), scene_(scene) {}
    void frame() override {
        arena_.execute([&] { scene_.render(pipeline_, colour_, depth_); });
    }
    Image image() const override { return imageOf(colour_); }

private:
    ts::MainScene& scene_;
};

// B5: the whole frame graph at its default settings (tess 16, final view).
class TsChain final : public TsRunner {
public:
    explicit TsChain(tbb::task_arena& arena) : TsRunner(arena) {}
    void frame() override {
        arena_.execute([&] { frame_.render(pipeline_, settings_); });
    }
    Image image() const override { return imageOf(frame_.view); }

private:
    ts::MainFrame frame_;
    ts::FrameSettings settings_;
};

}  // namespace

std::unique_ptr<Runner> makeTileshadeRunner(const std::string& id, SceneInputs& inputs, tbb::task_arena& arena) {
    if (id == "B1") return std::make_unique<TsBunny>(arena, inputs.bunny());
    if (id.rfind("B2F", 0) == 0) return std::make_unique<TsTessSphere>(arena, tessFactorOf(id));
    if (id == "B3") return std::make_unique<TsBlur>(arena, inputs.blurInput());
    if (id == "B4") return std::make_unique<TsShadowScene>(arena, inputs.mainScene());
    if (id == "B5") return std::make_unique<TsChain>(arena);
    throw std::invalid_argument("unknown scene " + id);
}

}  // namespace peer
