// The whole frame: every buffer the seed lists exists, has its size, can be written
// as PNG and EXR and read back (the EXR keeps float depth exactly), and the frame is
// bit-identical on 1 and 2 threads and on both shading paths.
#include <catch2/catch.hpp>

#include <cstring>
#include <filesystem>

#include "scene/frame.hpp"
#include "scene/image_io.hpp"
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
    CHECK(names == std::vector<std::string>{"shadow map 1", "shadow map 2", "scene with light and shadow",
                                            "magic sphere diffuse colours", "magic sphere normals", "blend", "blur",
                                            "depth of field", "view: final scene"});
    FrameSettings withNormals = smallFrame(FrameView::Lighting);
    withNormals.showNormals = true;
    bool overlay = false;
    for (const auto& p : frame.passes(withNormals)) overlay = overlay || p.name == "normals overlay";
    CHECK(overlay);
    CHECK(frame.passes(smallFrame(FrameView::Bonus)).size() == 1);
}

TEST_CASE("every buffer has its size, decodes from PNG, and keeps its floats in EXR", "[frame][dump]") {
    MainFrame frame(smallMaps());
    Pipeline pipeline;
    const auto timings = frame.render(pipeline, smallFrame());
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

TEST_CASE("the whole frame is bit-identical on 1 and 2 threads and on both paths", "[frame][threads]") {
    auto render = [](int threads, ShadePath path, FrameView view) {
        ColorTarget out;
        test::withThreads(threads, [&] {
            MainFrame frame(smallMaps());
            FrameSettings s = smallFrame(view);
            s.path = path;
            s.showNormals = true;
            Pipeline pipeline;
            frame.render(pipeline, s);
            out = frame.view;
        });
        return out;
    };
    for (FrameView view : {FrameView::Final, FrameView::Lighting, FrameView::Tessellation}) {
        const ColorTarget one = render(1, ShadePath::Simd, view);
        CHECK(test::sameBits(one, render(2, ShadePath::Simd, view)));
        CHECK(test::sameBits(one, render(2, ShadePath::Scalar, view)));
    }
}
