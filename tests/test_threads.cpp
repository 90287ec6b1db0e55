// Determinism: the same frame, bit for bit, on 1, 2 and 4 threads and on both
// shading paths; and DrawStats::written, which holds every pixel a draw changed and is
// the same on any thread count.
#include <catch2/catch.hpp>

#include <filesystem>
#include <random>

#include "raster/pipeline.hpp"
#include "scene/bunny_scene.hpp"
#include "tests/test_support.hpp"

using namespace ts;

namespace {

struct Image {
    ColorTarget color;
    DepthTarget depth;
    DrawStats stats;
};

Image renderBunny(int threads, ShadePath path) {
    static const BunnyScene scene(loadObj(std::filesystem::path(TILESHADE_ASSET_DIR) / "bunny.obj"));
    Image img{ColorTarget(640, 360), DepthTarget(640, 360), {}};
    Rgba8Target color(640, 360);
    test::withThreads(threads, [&] {
        Pipeline pipeline;
        img.stats = scene.render(pipeline, color, img.depth, path);
    });
    expandToFloat(color, img.color);
    return img;
}

}  // namespace

TEST_CASE("the bunny frame is bit-identical on 1, 2 and 4 threads and both paths", "[raster][threads]") {
    const Image one = renderBunny(1, ShadePath::Simd);
    CHECK(one.stats.trianglesIn == 69666);
    CHECK(one.stats.pixelsShaded > 10000);
    for (int threads : {2, 4}) {
        const Image many = renderBunny(threads, ShadePath::Simd);
        INFO(threads << " threads: " << test::firstDifference(one.color, many.color));
        CHECK(test::sameBits(one.color, many.color));
        CHECK(test::sameBits(one.depth, many.depth));
        CHECK(one.stats.pixelsShaded == many.stats.pixelsShaded);
    }
    const Image scalar = renderBunny(2, ShadePath::Scalar);
    CHECK(test::sameBits(one.color, scalar.color));
}

TEST_CASE("overlapping random triangles resolve identically on any thread count", "[raster][threads]") {
    // Equal depths everywhere with LESS_EQUAL: the last triangle in submission order
    // must win in every tile, which only holds if tiles keep primitive order.
    std::mt19937 rng(21);
    std::uniform_real_distribution<float> pos(-1.5f, 1.5f), attr(0.0f, 1.0f);
    std::vector<test::Attr4<float>> v;
    for (int i = 0; i < 3000 * 3; ++i) v.push_back({{pos(rng), pos(rng), 0.5f, 1.0f}, {attr(rng), attr(rng), attr(rng), 1}});
    auto run = [&](int threads) {
        Image img{ColorTarget(300, 200), DepthTarget(300, 200), {}};
        img.depth.clear(1.0f);
        test::withThreads(threads, [&] {
            Pipeline pipeline;
            PipelineState state;
            state.raster.cull = CullMode::None;
            state.depth.func = DepthFunc::LessEqual;
            img.stats = pipeline.drawTransformed<test::Attr4<float>>({&img.color, &img.depth}, state, v, {},
                                                                     test::EchoPS{});
        });
        return img;
    };
    const Image one = run(1);
    for (int threads : {2, 4}) CHECK(test::sameBits(one.color, run(threads).color));
}

TEST_CASE("DrawStats::written holds every pixel a draw changed, the same on 1 and 2 threads", "[raster][threads]") {
    std::mt19937 rng(GENERATE(31u, 32u));
    std::uniform_real_distribution<float> pos(-1.3f, 1.3f), attr(0.0f, 1.0f);
    const int width = 173, height = 97;
    // A viewport inside the target now and then: the bound is clipped to it.
    const bool inset = rng() % 2 == 0;
    int draws = 0, tight = 0;
    for (int draw = 0; draw < 150; ++draw) {
        // One to three small or large triangles, some partly off-screen, some culled.
        std::vector<test::Attr4<float>> v;
        const int triangles = 1 + int(rng() % 3);
        const float scale = rng() % 2 ? 0.1f : 1.0f;
        const float cx = pos(rng), cy = pos(rng);
        for (int i = 0; i < 3 * triangles; ++i)
            v.push_back({{cx + scale * pos(rng), cy + scale * pos(rng), 0.5f, 1.0f},
                         {attr(rng), attr(rng), 1.0f, 1.0f}});
        auto run = [&](int threads, ColorTarget& color, DepthTarget& depth) {
            color.clear({-1.0f, -1.0f, -1.0f, -1.0f});
            depth.clear(1.0f);
            DrawStats stats;
            test::withThreads(threads, [&] {
                Pipeline pipeline;
                PipelineState state;
                state.raster.cull = draw % 4 == 0 ? CullMode::Back : CullMode::None;
                if (inset) state.viewport = {11, 7, width - 30, height - 20};
                stats = pipeline.drawTransformed<test::Attr4<float>>({&color, &depth}, state, v, {}, test::EchoPS{});
            });
            return stats;
        };
        ColorTarget c1(width, height), c2(width, height);
        DepthTarget d1(width, height), d2(width, height);
        const DrawStats one = run(1, c1, d1), two = run(2, c2, d2);
        CHECK(one.written.x0 == two.written.x0);
        CHECK(one.written.y0 == two.written.y0);
        CHECK(one.written.x1 == two.written.x1);
        CHECK(one.written.y1 == two.written.y1);
        ScreenRect changed;  // the box of the pixels that changed
        bool inside = true;
        for (int y = 0; y < height; ++y)
            for (int x = 0; x < width; ++x)
                if (c1.at(x, y).r != -1.0f || d1.at(x, y) != 1.0f) {
                    inside = inside && one.written.contains(x, y);
                    changed = changed.united({x, y, x + 1, y + 1});
                }
        INFO("draw " << draw << ": written [" << one.written.x0 << ", " << one.written.x1 << ") x [" << one.written.y0
                     << ", " << one.written.y1 << "), changed [" << changed.x0 << ", " << changed.x1 << ") x ["
                     << changed.y0 << ", " << changed.y1 << ")");
        CHECK(inside);
        CHECK(one.written.empty() == (one.trianglesRasterised == 0));
        if (!changed.empty()) ++draws;
        // Not vacuous: the bound's edges are often the changed pixels' own (a bound one
        // pixel too small would then miss some).
        if (!changed.empty())
            tight += (changed.x0 == one.written.x0) + (changed.x1 == one.written.x1) +
                     (changed.y0 == one.written.y0) + (changed.y1 == one.written.y1);
    }
    INFO(tight << " of " << 4 * draws << " edges tight");
    CHECK(draws > 100);
    CHECK(tight > draws);
}
