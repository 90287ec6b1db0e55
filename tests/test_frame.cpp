// The whole frame: every buffer the seed lists exists, has its size, can be written
// as PNG and EXR and read back (the EXR keeps float depth exactly), and the frame is
// bit-identical on 1 and 2 threads and on both shading paths.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cstring>
#include <filesystem>

#include "raster/fullscreen.hpp"
#include "scene/frame.hpp"
#include "scene/image_io.hpp"
#include "stages/blend_shader.hpp"
#include "tests/test_support.hpp"

using namespace ts;
namespace fs = std::filesystem;

namespace {

FrameSettings smallFrame(FrameView view = FrameView::Final) {
    FrameSettings s;
    s.width = 192;
    s.height = 108;
    s.view = view;
    return s;
}

MainSceneOptions smallMaps() {
    MainSceneOptions o;
    o.shadowMapSize = 512;
    return o;
}

}  // namespace

TEST_CASE("the frame graph lists the seed's passes and buffers in order", "[frame]") {
    MainFrame frame(smallMaps());
    const auto passes = frame.passes(smallFrame());
    std::vector<std::string> names;
    for (const auto& p : passes) names.push_back(p.name);
    const std::vector<std::string> drawn{"shadow map 1",         "shadow map 2", "scene with light and shadow",
                                         "magic sphere diffuse colours", "magic sphere normals", "blend",
                                         "blur",                         "depth of field"};
    CHECK(names == drawn);  // the depth of field pass draws the final view itself
    FrameSettings kept = smallFrame();
    kept.keepFinalImage = true;
    names.clear();
    for (const auto& p : frame.passes(kept)) names.push_back(p.name);
    std::vector<std::string> drawnAndShown = drawn;
    drawnAndShown.push_back("view: final scene");
    CHECK(names == drawnAndShown);
    FrameSettings withNormals = smallFrame(FrameView::Lighting);
    withNormals.showNormals = true;
    bool overlay = false;
    for (const auto& p : frame.passes(withNormals)) overlay = overlay || p.name == "normals overlay";
    CHECK(overlay);
    CHECK(frame.passes(smallFrame(FrameView::Bonus)).size() == 1);
}

namespace {

std::vector<std::vector<std::string>> waveNames(const std::vector<MainFrame::Pass>& passes) {
    std::vector<std::vector<std::string>> names;
    for (const auto& wave : passWaves(passes)) {
        names.emplace_back();
        for (size_t i : wave) names.back().push_back(passes[i].name);
    }
    return names;
}

MainFrame::Pass pass(std::string name, std::vector<std::string> reads, std::vector<std::string> writes) {
    return {std::move(name), std::move(reads), std::move(writes), nullptr};
}

}  // namespace

TEST_CASE("a pass waits for the passes whose buffers it reads or writes, and only for them", "[frame][waves]") {
    // Each rule alone: read after write, write after read, write after write; two
    // readers of one buffer and passes that share nothing go in one wave.
    CHECK(waveNames({pass("a", {}, {"x"}), pass("b", {"x"}, {"y"})}) ==
          std::vector<std::vector<std::string>>{{"a"}, {"b"}});
    CHECK(waveNames({pass("a", {"x"}, {"y"}), pass("b", {}, {"x"})}) ==
          std::vector<std::vector<std::string>>{{"a"}, {"b"}});
    CHECK(waveNames({pass("a", {}, {"x"}), pass("b", {}, {"x"})}) ==
          std::vector<std::vector<std::string>>{{"a"}, {"b"}});
    CHECK(waveNames({pass("a", {"x"}, {"y"}), pass("b", {"x"}, {"z"}), pass("c", {}, {"w"})}) ==
          std::vector<std::vector<std::string>>{{"a", "b", "c"}});
    // A pass goes after the latest pass it depends on, not after the latest pass.
    CHECK(waveNames({pass("a", {}, {"x"}), pass("b", {"x"}, {"y"}), pass("c", {"y"}, {"z"}),
                     pass("d", {"x"}, {"v"})}) == std::vector<std::vector<std::string>>{{"a"}, {"b", "d"}, {"c"}});
}

TEST_CASE("the frame's waves: both shadow maps and the sphere's colours at once", "[frame][waves]") {
    MainFrame frame(smallMaps());
    CHECK(waveNames(frame.passes(smallFrame())) ==
          std::vector<std::vector<std::string>>{
              {"shadow map 1", "shadow map 2", "magic sphere diffuse colours"},
              {"scene with light and shadow", "magic sphere normals"},
              {"blend"},
              {"blur"},
              {"depth of field"}});
    FrameSettings withNormals = smallFrame(FrameView::Lighting);
    withNormals.showNormals = true;
    CHECK(waveNames(frame.passes(withNormals)) ==
          std::vector<std::vector<std::string>>{
              {"shadow map 1", "shadow map 2", "magic sphere diffuse colours"},
              {"scene with light and shadow", "magic sphere normals"},
              {"normals overlay"},
              {"blend"},
              {"blur"},
              {"depth of field"},
              {"view: lighting render stages"}});
}

TEST_CASE("every buffer has its size, decodes from PNG, and keeps its floats in EXR", "[frame][dump]") {
    MainFrame frame(smallMaps());
    Pipeline pipeline;
    FrameSettings kept = smallFrame();
    kept.keepFinalImage = true;  // as --dump-stages asks
    const auto timings = frame.render(pipeline, kept);
    CHECK(timings.size() == 9);
    const fs::path dir = fs::temp_directory_path() / "tileshade_test_dump";
    fs::remove_all(dir);
    fs::create_directories(dir);
    const auto buffers = frame.buffers();
    CHECK(buffers.size() == 9);
    for (const auto& b : buffers) {
        INFO(b.name);
        const bool shadow = b.name.rfind("shadow_map", 0) == 0;
        const bool blurred = b.name == "blurred_blend";
        CHECK(b.target->width() == (shadow ? 512 : blurred ? 96 : 192));
        CHECK(b.target->height() == (shadow ? 512 : blurred ? 54 : 108));
        writePng(dir / (b.name + ".png"), *b.target);
        writeExr(dir / (b.name + ".exr"), *b.target);
        const Texture2D png = loadImageRgba8(dir / (b.name + ".png"));
        CHECK(png.width() == b.target->width());
        CHECK(png.height() == b.target->height());
        const Texture2D exr = loadImageFloat(dir / (b.name + ".exr"));
        REQUIRE(exr.width() == b.target->width());
        REQUIRE(exr.floatTexels() != nullptr);
        CHECK(std::memcmp(exr.floatTexels(), b.target->texels().data(), b.target->texels().size() * sizeof(Rgba)) == 0);
    }
    fs::remove_all(dir);
}

TEST_CASE("the final view is the same bits drawn by the depth of field pass itself or copied from the kept final "
          "image",
          "[frame]") {
    MainFrame intoView(smallMaps()), kept(smallMaps());
    FrameSettings s = smallFrame();
    s.showNormals = true;
    Pipeline pipeline;
    intoView.render(pipeline, s);
    s.keepFinalImage = true;
    kept.render(pipeline, s);
    CHECK(test::sameBits(intoView.view, kept.view));
    // The kept final image is the depth of field's output: the view's rgb, the blend's
    // depth in alpha where the view has 1.
    bool rgbIsView = true, alphaIsDepth = true, viewOpaque = true;
    for (int y = 0; y < kept.view.height(); ++y)
        for (int x = 0; x < kept.view.width(); ++x) {
            const Rgba f = kept.finalImage.at(x, y), v = kept.view.at(x, y), b = kept.blended.at(x, y);
            rgbIsView = rgbIsView && std::memcmp(&f, &v, 3 * sizeof(float)) == 0;
            alphaIsDepth = alphaIsDepth && std::memcmp(&f.a, &b.a, sizeof(float)) == 0;
            viewOpaque = viewOpaque && v.a == 1.0f;
        }
    CHECK(rgbIsView);
    CHECK(alphaIsDepth);
    CHECK(viewOpaque);
    // Only a frame that wrote the final image lists it among its buffers.
    auto lists = [](MainFrame& f, const std::string& name) {
        const auto buffers = f.buffers();
        return std::any_of(buffers.begin(), buffers.end(), [&](const NamedBuffer& b) { return b.name == name; });
    };
    CHECK(lists(kept, "final_image"));
    CHECK_FALSE(lists(intoView, "final_image"));
    CHECK(lists(intoView, "view"));
}

TEST_CASE("the sphere tints both shadow maps and keeps the depth behind it", "[frame]") {
    MainFrame frame(smallMaps());
    Pipeline pipeline;
    frame.render(pipeline, smallFrame());
    const glm::vec3 tint = frame.sphere.tint;
    frame.scene.resolveShadowAlpha();
    for (const ShadowMap& map : frame.scene.shadowMaps) {
        int tinted = 0;
        bool whiteOutside = true, alphaIsDepth = true;
        for (int y = 0; y < map.colour.height(); ++y)
            for (int x = 0; x < map.colour.width(); ++x) {
                const Rgba t = map.colour.at(x, y);
                const float d = map.depth.at(x, y);
                tinted += t.r == tint.x && t.g == tint.y && t.b == tint.z;
                REQUIRE(t.a <= 1.0f);  // alpha stays the depth of opaque objects (or the clear)
                // ShadowMap's promise, which the lit pass's depth-view lookup relies on.
                alphaIsDepth = alphaIsDepth && std::memcmp(&t.a, &d, sizeof(float)) == 0;
                const bool white = t.r == 1.0f && t.g == 1.0f && t.b == 1.0f;
                if (!map.tinted.contains(x, y)) whiteOutside = whiteOutside && white;
            }
        CHECK(tinted > 100);
        CHECK(alphaIsDepth);
        CHECK(whiteOutside);
        // The rectangle bounds the sphere, not the map.
        CHECK(int64_t(map.tinted.x1 - map.tinted.x0) * (map.tinted.y1 - map.tinted.y0) <
              int64_t(map.colour.width()) * map.colour.height() / 4);
    }
}

TEST_CASE("the whole frame is bit-identical on 1 and 2 threads, with or without concurrent passes, and on both "
          "paths", "[frame][threads]") {
    auto render = [](int threads, ShadePath path, FrameView view, bool concurrent, RasterKnobs knobs = {}) {
        ColorTarget out;
        test::withThreads(threads, [&] {
            MainFrame frame(smallMaps());
            FrameSettings s = smallFrame(view);
            s.path = path;
            s.showNormals = true;
            s.concurrentPasses = concurrent;
            s.raster = knobs;
            Pipeline pipeline;
            frame.render(pipeline, s);
            frame.render(pipeline, s);  // the second frame reuses every pipeline's scratch
            out = frame.view;
        });
        return out;
    };
    for (FrameView view : {FrameView::Final, FrameView::Lighting, FrameView::Tessellation}) {
        const ColorTarget listOrder = render(1, ShadePath::Simd, view, false);
        CHECK(test::sameBits(listOrder, render(2, ShadePath::Simd, view, false)));
        CHECK(test::sameBits(listOrder, render(2, ShadePath::Simd, view, true)));
        CHECK(test::sameBits(listOrder, render(2, ShadePath::Scalar, view, true)));
    }
    // The frame's own pipelines draw with the caller's knobs: a coarse grid moves
    // every shadow edge, and the second shadow map and the sphere's colours are drawn
    // through them.
    RasterKnobs coarse;
    coarse.subpixelBits = 2;
    const ColorTarget coarseInOrder = render(1, ShadePath::Simd, FrameView::Lighting, false, coarse);
    CHECK_FALSE(test::sameBits(coarseInOrder, render(1, ShadePath::Simd, FrameView::Lighting, false)));
    CHECK(test::sameBits(coarseInOrder, render(2, ShadePath::Simd, FrameView::Lighting, true, coarse)));
}

TEST_CASE("the frame's time spans its passes, which overlap within a wave", "[frame][waves]") {
    test::withThreads(2, [&] {
        MainFrame frame(smallMaps());
        Pipeline pipeline;
        const FrameSettings s = smallFrame();
        frame.render(pipeline, s);
        const std::vector<PassTiming>& timings = frame.render(pipeline, s);
        std::vector<double> longestOfWave;
        for (const PassTiming& t : timings) {
            if (longestOfWave.size() <= size_t(t.wave)) longestOfWave.resize(size_t(t.wave) + 1, 0.0);
            longestOfWave[size_t(t.wave)] = std::max(longestOfWave[size_t(t.wave)], t.milliseconds);
        }
        double sum = 0.0;
        for (double ms : longestOfWave) sum += ms;
        CHECK(longestOfWave.size() == 5);
        CHECK(frame.frameMilliseconds() >= sum);
    });
}

TEST_CASE("B4's shadow maps drawn at once hold the bits drawn one after another", "[frame][threads]") {
    auto depths = [](int threads, bool atOnce, RasterKnobs knobs) {
        std::vector<DepthTarget> out;
        test::withThreads(threads, [&] {
            MainScene scene(smallMaps());
            Pipeline pipeline;
            pipeline.setKnobs(knobs);
            if (atOnce) {
                scene.renderShadowMaps(pipeline);
            } else {
                for (int i = 0; i < scene.lights.count; ++i) scene.renderShadowMap(pipeline, i);
            }
            for (const ShadowMap& m : scene.shadowMaps) {
                out.push_back(m.depth);
                out.back().resolvePlanes();  // the floor's whole-tile planes, written out
            }
        });
        return out;
    };
    // The second map is drawn through the scene's own pipeline, which must take the
    // caller's knobs: a coarse grid moves its edges.
    RasterKnobs coarse;
    coarse.subpixelBits = 2;
    for (const RasterKnobs& knobs : {RasterKnobs{}, coarse}) {
        const std::vector<DepthTarget> inOrder = depths(1, false, knobs), atOnce = depths(2, true, knobs);
        REQUIRE(inOrder.size() == 2);
        REQUIRE(atOnce.size() == 2);
        for (size_t i = 0; i < 2; ++i) CHECK(test::sameBits(inOrder[i], atOnce[i]));
    }
    CHECK_FALSE(test::sameBits(depths(1, false, {})[1], depths(1, false, coarse)[1]));
}

// A frame's targets keep, from the frame before, which tiles still hold their clear
// value (KnownClearTiles) and skip clearing those. A frame that follows others with
// other settings and the sphere elsewhere (so other tiles are touched, in the views
// and the shadow maps) must leave every buffer as a first frame leaves it.
TEST_CASE("a frame after other frames equals a first frame, buffer by buffer", "[frame]") {
    FrameSettings after = smallFrame(FrameView::Final);
    after.width = 384;
    after.height = 216;
    FrameSettings before = after;
    before.view = FrameView::Lighting;
    before.tessFactor = 3.0f;
    before.showNormals = true;
    MainFrame second(smallMaps()), first(smallMaps());
    Pipeline pipeline, freshPipeline;
    const MagicSphere sphere = second.sphere;
    second.render(pipeline, after);
    second.sphere.centre = {-1.2f, 0.4f, -0.8f};
    second.sphere.radius = 0.3f;
    second.render(pipeline, before);
    second.render(pipeline, after);
    second.sphere = sphere;
    second.render(pipeline, after);
    first.render(freshPipeline, after);
    const auto got = second.buffers(), expected = first.buffers();
    REQUIRE(got.size() == expected.size());
    for (size_t i = 0; i < got.size(); ++i) {
        INFO(got[i].name << ": " << test::firstDifference(*got[i].target, *expected[i].target));
        CHECK(test::sameBits(*got[i].target, *expected[i].target));
    }
    CHECK(test::sameBits(second.view, first.view));
}

TEST_CASE("the frame's blend is the blend shader run per pixel over the frame's own buffers", "[frame]") {
    // The blend pass's kernel reads the sphere's colours only inside the rectangle the
    // sphere's colour pass drew in (MainFrame::sphereColourDrawn); the per-pixel shader
    // reads every texel. Checked on a frame after one with the sphere elsewhere, so
    // that the colour buffer's known-clear tiles and the rectangle both move.
    MainFrame frame(smallMaps());
    const FrameSettings s = smallFrame(FrameView::Final);
    Pipeline pipeline;
    const MagicSphere sphere = frame.sphere;
    frame.sphere.centre = {-1.2f, 0.4f, -0.8f};
    frame.render(pipeline, s);
    frame.sphere = sphere;
    frame.render(pipeline, s);
    BlendShader blend{Texture2D::viewOf(frame.litScene), Texture2D::viewOf(frame.sphereColour),
                      Texture2D::viewOf(frame.sphereNormals)};
    blend.worldToView = glm::mat3(frame.scene.camera.view());
    ColorTarget perPixel(frame.blended.width(), frame.blended.height());
    drawFullscreenPerPixel(pipeline, perPixel, blend);
    INFO(test::firstDifference(frame.blended, perPixel));
    CHECK(test::sameBits(frame.blended, perPixel));
    int sphereShown = 0;  // not vacuous: the sphere is in the blend
    for (int y = 0; y < frame.blended.height(); ++y)
        for (int x = 0; x < frame.blended.width(); ++x)
            sphereShown += std::memcmp(&frame.blended.at(x, y), &frame.litScene.at(x, y), sizeof(Rgba)) != 0;
    CHECK(sphereShown > 100);
}
