// The frame graph's passes. Each pass is a few lines that bind targets and call one
// scene object or one full-screen shader; the order here is the order of the frame.
#include "scene/frame.hpp"

#include <algorithm>
#include <chrono>

#include "raster/fullscreen.hpp"
#include "scene/normals_overlay.hpp"
#include "stages/blend_shader.hpp"
#include "stages/depth_of_field_shader.hpp"
#include "stages/depth_shader.hpp"
#include "stages/texture_shader.hpp"

namespace ts {

namespace {
// The magic sphere colour buffer where the sphere is not: black, at the farthest
// depth (its alpha keeps depth, and the blend shows the sphere where it is nearer).
constexpr Rgba kSphereBackground{0.0f, 0.0f, 0.0f, 1.0f};
}  // namespace

MainFrame::MainFrame(const MainSceneOptions& options) : scene(options) {}

bool MainFrame::finalImageInView(const FrameSettings& s) { return s.view == FrameView::Final && !s.keepFinalImage; }

Targets MainFrame::sphereTargets(ColorTarget& colour, Rgba background) {
    return {&colour, &sphereDepth, background, 1.0f, DepthStore::Discard};
}

glm::mat4 MainFrame::viewProjection() const {
    return scene.camera.projection(float(litScene.width()) / float(litScene.height())) * scene.camera.view();
}

void MainFrame::resize(const FrameSettings& s) {
    auto fit = [](auto& target, int w, int h) {
        if (target.width() != w || target.height() != h) target.resize(w, h);
    };
    for (ColorTarget* t : {&litScene, &sphereColour, &sphereNormals, &blended, &finalImage, &view}) fit(*t, s.width, s.height);
    for (DepthTarget* t : {&litDepth, &sphereDepth, &bonusDepth}) fit(*t, s.width, s.height);
    fit(blurred, std::max(1, s.width / s.blurRatio), std::max(1, s.height / s.blurRatio));
}

std::vector<MainFrame::Pass> MainFrame::passes(const FrameSettings& s) {
    std::vector<Pass> list;
    const ShadePath path = s.path;
    if (s.view == FrameView::Bonus) {
        list.push_back({"bonus scene", {}, {"view"}, [this, path](Pipeline& p) {
                            return bonus.render(p, view, bonusDepth, path);
                        }});
        return list;
    }
    scene.prepareShadowMaps();
    for (int light = 0; light < int(scene.shadowMaps.size()); ++light) {
        if (scene.shadowMaps[size_t(light)].colour.width() == 0) continue;  // not a shadow caster
        const std::string name = "shadow map " + std::to_string(light + 1);
        list.push_back({name, {}, {name}, [this, light, path, f = s.tessFactor](Pipeline& p) {
                            DrawStats st = scene.renderShadowMap(p, light, path);
                            // The sphere last, RGB only: it leaves its tint and keeps the depth of
                            // what is behind it, so light passes through it coloured. Its tint lies
                            // within what the draw may have written (ShadowMap's promise).
                            ShadowMap& map = scene.shadowMaps[size_t(light)];
                            const DrawStats tint = sphere.drawColour(p, {&map.colour, &map.depth},
                                                                     transmissionState(path), map.viewProjection, f);
                            map.tinted = map.tinted.united(tint.written);
                            st += tint;
                            return st;
                        }});
    }
    list.push_back({"scene with light and shadow", {"shadow map 1", "shadow map 2"}, {"scene with light and shadow"},
                    [this, path](Pipeline& p) { return scene.renderLitScene(p, litScene, litDepth, path); }});
    if (s.showNormals)
        list.push_back({"normals overlay", {"scene with light and shadow"}, {"scene with light and shadow"},
                        [this](Pipeline& p) {
                            return drawNormalsOverlay(p, litScene, litDepth, scene.model, scene.modelWorld,
                                                      viewProjection());
                        }});
    // Both sphere passes clear and test sphereDepth (kept in their tiles, but bound).
    // Their colour is cleared by the draw too, tile by tile, so the tiles the sphere
    // left alone last frame still hold the background and are not filled again
    // (KnownClearTiles, raster/target.hpp): most of the screen.
    list.push_back({"magic sphere diffuse colours", {}, {"magic sphere diffuse colours", "magic sphere depth"},
                    [this, path, f = s.tessFactor](Pipeline& p) {
                        const DrawStats st = sphere.drawColour(p, sphereTargets(sphereColour, kSphereBackground),
                                                               magicSphereState(path), viewProjection(), f);
                        sphereColourDrawn = st.drawn;
                        return st;
                    }});
    list.push_back({"magic sphere normals", {}, {"magic sphere normals", "magic sphere depth"},
                    [this, path, f = s.tessFactor](Pipeline& p) {
                        return sphere.drawNormals(p, sphereTargets(sphereNormals, {0.5f, 0.5f, 1.0f, 1.0f}),
                                                  magicSphereState(path), viewProjection(), f);
                    }});
    list.push_back({"blend", {"scene with light and shadow", "magic sphere diffuse colours", "magic sphere normals"},
                    {"scene blended with the magic sphere"}, [this](Pipeline& p) {
                        BlendShader blend{Texture2D::viewOf(litScene), Texture2D::viewOf(sphereColour),
                                          Texture2D::viewOf(sphereNormals)};
                        blend.worldToView = glm::mat3(scene.camera.view());
                        blend.sphereDrawn = sphereColourDrawn;
                        blend.sphereBackground = kSphereBackground;
                        return drawFullscreen(p, blended, blend);
                    }});
    list.push_back({"blur", {"scene blended with the magic sphere"}, {"blurred version of the blend"},
                    [this, s](Pipeline& p) {
                        return drawFullscreen(p, blurred, BlurShader(Texture2D::viewOf(blended), s.blurRatio,
                                                                     s.blurFootprint, s.blurTaps));
                    }});
    const bool intoView = finalImageInView(s);
    list.push_back({"depth of field", {"scene blended with the magic sphere", "blurred version of the blend"},
                    {intoView ? "view" : "final image"}, [this, intoView](Pipeline& p) {
                        DepthOfFieldShader dof{Texture2D::viewOf(blended), Texture2D::viewOf(blurred)};
                        dof.nearZ = scene.camera.nearZ;
                        dof.farZ = scene.camera.farZ;
                        dof.opaque = intoView;
                        return drawFullscreen(p, intoView ? view : finalImage, dof);
                    }});
    if (s.view == FrameView::Final && !intoView)
        list.push_back({"view: final scene", {"final image"}, {"view"}, [this](Pipeline& p) {
                            const ColorTarget* q[] = {&finalImage};
                            return composeQuarters(p, q);
                        }});
    if (s.view == FrameView::Lighting)
        list.push_back({"view: lighting render stages",
                        {"shadow map 1", "shadow map 2", "final image", "scene with light and shadow"}, {"view"},
                        [this](Pipeline& p) {
                            const auto map = [this](size_t i) {
                                return i < scene.shadowMaps.size() ? &scene.shadowMaps[i].colour : nullptr;
                            };
                            const ColorTarget* q[] = {map(0), map(1), &finalImage, &litScene};
                            return composeQuarters(p, q);
                        }});
    if (s.view == FrameView::Tessellation)
        list.push_back({"view: tessellation render stages",
                        {"magic sphere diffuse colours", "magic sphere normals", "scene blended with the magic sphere",
                         "blurred version of the blend"},
                        {"view"}, [this](Pipeline& p) {
                            const ColorTarget* q[] = {&sphereColour, &sphereNormals, &blended, &blurred};
                            return composeQuarters(p, q);
                        }});
    return list;
}

// One buffer fills the view; four fill its quarters (top-left, top-right,
// bottom-left, bottom-right), each drawn as a textured quad with the texture shader,
// as the seed's stage views were. A null quarter stays black.
DrawStats MainFrame::composeQuarters(Pipeline& p, std::span<const ColorTarget* const> quarters) {
    // One buffer of the view's own size: the quad's texels land 1:1 (TextureLoadPS).
    if (quarters.size() == 1 && quarters[0] && quarters[0]->width() == view.width() &&
        quarters[0]->height() == view.height())
        return drawFullscreen(p, view, TextureLoadPS{Texture2D::viewOf(*quarters[0])});
    Pipeline::clear(view, {0.0f, 0.0f, 0.0f, 1.0f});
    static const std::vector<MeshVertex> quad = [] {
        std::vector<MeshVertex> v(4);
        v[0].position = {-1, -1, 0}, v[0].uv = {0, 1};
        v[1].position = {1, -1, 0}, v[1].uv = {1, 1};
        v[2].position = {1, 1, 0}, v[2].uv = {1, 0};
        v[3].position = {-1, 1, 0}, v[3].uv = {0, 0};
        return v;
    }();
    static const std::vector<uint32_t> quadIndices = {0, 1, 2, 0, 2, 3};
    DrawStats stats;
    const bool single = quarters.size() == 1;
    for (size_t i = 0; i < quarters.size(); ++i) {
        if (!quarters[i] || quarters[i]->width() == 0) continue;
        PipelineState st;
        st.raster.cull = CullMode::None;
        st.depth = {DepthFunc::Always, false};
        st.blend.writeMask = kWriteRGB;  // alpha holds depth in most buffers: the view stays opaque
        const int hw = view.width() / 2, hh = view.height() / 2;
        st.viewport = single ? Viewport{0, 0, view.width(), view.height()}
                             : Viewport{int(i % 2) * hw, int(i / 2) * hh, hw, hh};
        TextureShaderPS ps;
        ps.texture = Texture2D::viewOf(*quarters[i]);
        ps.sampler = Sampler::make(single ? Filter::Point : Filter::Bilinear, AddressMode::Clamp);
        stats += p.draw(Targets{&view, nullptr}, st, quad, quadIndices, TextureShaderVS{}, ps);
    }
    return stats;
}

MainFrame::GraphKey MainFrame::graphKey(const FrameSettings& s) const {
    unsigned casters = 0;
    for (size_t i = 0; i < scene.shadowMaps.size(); ++i)
        if (scene.shadowMaps[i].colour.width() > 0) casters |= 1u << i;
    return {s.tessFactor, s.showNormals, s.view, s.path, s.blurRatio, s.blurFootprint, s.blurTaps,
            finalImageInView(s), casters};
}

const std::vector<PassTiming>& MainFrame::render(Pipeline& pipeline, const FrameSettings& settings) {
    resize(settings);
    pipeline.setKnobs(settings.raster);
    scene.shadowFilter = settings.shadowFilter;
    scene.arithmetic = settings.arithmetic;
    scene.floorSampler.filter = settings.floorFilter;
    if (settings.shadowMapSize > 0) scene.shadowMapSize = settings.shadowMapSize;
    scene.prepareShadowMaps();  // passes() does too; the key reads which lights cast
    const GraphKey key = graphKey(settings);
    if (!passCache_.valid || !(passCache_.key == key)) {
        passCache_.passes = passes(settings);
        passCache_.waves = passWaves(passCache_.passes);
        passCache_.key = key;
        passCache_.valid = true;
        // A pass's name and wave change only with the list.
        timings_.assign(passCache_.passes.size(), PassTiming{});
        for (size_t w = 0; w < passCache_.waves.size(); ++w)
            for (size_t i : passCache_.waves[w]) {
                timings_[i].name = passCache_.passes[i].name;
                timings_[i].wave = int(w);
            }
    }
    const auto start = std::chrono::steady_clock::now();
    if (!settings.concurrentPasses || PassLanes::inOrder(pipeline)) {
        for (size_t i = 0; i < passCache_.passes.size(); ++i) runPass(i, pipeline);
    } else {
        for (const std::vector<size_t>& wave : passCache_.waves)
            passCache_.lanes.run(pipeline, wave.size(), [&](size_t k, Pipeline& p) { runPass(wave[k], p); });
    }
    frameMilliseconds_ = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
    return timings_;
}

void MainFrame::runPass(size_t index, Pipeline& pipeline) {
    Pass& pass = passCache_.passes[index];
    if (pipeline.trace()) pipeline.trace()->pass = pass.name;
    const auto start = std::chrono::steady_clock::now();
    PassTiming& t = timings_[index];
    t.stats = pass.run(pipeline);
    t.milliseconds = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
}

std::vector<std::vector<size_t>> passWaves(const std::vector<MainFrame::Pass>& passes) {
    auto touches = [](const std::vector<std::string>& buffers, const std::string& name) {
        return std::find(buffers.begin(), buffers.end(), name) != buffers.end();
    };
    // a must run before b (a earlier in the list): they share a buffer one of them writes.
    auto mustPrecede = [&](const MainFrame::Pass& a, const MainFrame::Pass& b) {
        for (const std::string& w : a.writes)
            if (touches(b.reads, w) || touches(b.writes, w)) return true;
        for (const std::string& r : a.reads)
            if (touches(b.writes, r)) return true;
        return false;
    };
    std::vector<size_t> waveOf(passes.size());
    std::vector<std::vector<size_t>> waves;
    for (size_t i = 0; i < passes.size(); ++i) {
        size_t wave = 0;
        for (size_t j = 0; j < i; ++j)
            if (mustPrecede(passes[j], passes[i])) wave = std::max(wave, waveOf[j] + 1);
        waveOf[i] = wave;
        if (waves.size() <= wave) waves.resize(wave + 1);
        waves[wave].push_back(i);
    }
    return waves;
}

std::vector<NamedBuffer> MainFrame::buffers() {
    scene.resolveShadowAlpha();  // a dumped shadow map holds its depth in alpha
    std::vector<NamedBuffer> list;
    for (size_t i = 0; i < scene.shadowMaps.size(); ++i)
        if (scene.shadowMaps[i].colour.width() > 0)
            list.push_back({"shadow_map_" + std::to_string(i + 1), &scene.shadowMaps[i].colour});
    list.push_back({"scene_with_light_and_shadow", &litScene});
    list.push_back({"magic_sphere_diffuse_colours", &sphereColour});
    list.push_back({"magic_sphere_normals", &sphereNormals});
    list.push_back({"scene_blended_with_magic_sphere", &blended});
    list.push_back({"blurred_blend", &blurred});
    if (!(passCache_.valid && passCache_.key.finalImageInView)) list.push_back({"final_image", &finalImage});
    list.push_back({"view", &view});
    return list;
}

}  // namespace ts
