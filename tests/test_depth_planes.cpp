// Whole-tile depth planes (raster/depth_planes.hpp): the tiles a depth-only clearing
// draw's one triangle covers are kept as its plane, and every reader sees the depth the
// tile loop would have written. The reference for each check is the same draws into a
// target that keeps no planes.
#include <catch2/catch.hpp>
#include <cstring>
#include <vector>

#include <glm/glm.hpp>
#include <glm/gtc/matrix_transform.hpp>

#include "raster/pipeline.hpp"
#include "raster/texel_lanes.hpp"
#include "scene/main_scene.hpp"
#include "scene/shapes.hpp"
#include "stages/depth_shader.hpp"
#include "tests/test_support.hpp"

using namespace ts;

namespace {

bool sameBits(float a, float b) { return std::memcmp(&a, &b, sizeof(float)) == 0; }

// A floor-like quad seen at an angle through a perspective camera, so that depth varies
// non-linearly in the world and as a plane on the screen; and a small occluder above it.
struct PlaneScene {
    Mesh floor = makePlane(4.0f, -1.0f);
    Mesh occluder = makeBox({-0.3f, -0.9f, -0.3f}, {0.3f, -0.2f, 0.3f});
    glm::mat4 viewProjection = glm::perspective(glm::radians(60.0f), 1.0f, 0.5f, 20.0f) *
                               glm::lookAt(glm::vec3(0.7f, 3.0f, 2.5f), glm::vec3(0.0f, -1.0f, 0.0f),
                                           glm::vec3(0.0f, 1.0f, 0.0f));
};

struct Drawn {
    DepthTarget depth;
    DrawStats floorStats, occluderStats;
};

// The floor with a depth clear, then the occluder tested against it, `frames` times.
void drawFrames(const PlaneScene& s, DepthTarget& depth, const PipelineState& state, int frames, Drawn& out) {
    Pipeline pipeline;
    DepthShaderVS vs;
    vs.worldViewProjection = s.viewProjection;
    Targets cleared{nullptr, &depth};
    cleared.clearDepth = 1.0f;
    for (int f = 0; f < frames; ++f) {
        out.floorStats = pipeline.draw(cleared, state, s.floor.vertices, s.floor.indices, vs, DepthShaderPS{});
        out.occluderStats =
            pipeline.draw(Targets{nullptr, &depth}, state, s.occluder.vertices, s.occluder.indices, vs, DepthShaderPS{});
    }
}

PipelineState stateFor(DepthFunc func, float minDepth, float maxDepth) {
    PipelineState st = depthPassState();
    st.depth.func = func;
    st.viewport.minDepth = minDepth;
    st.viewport.maxDepth = maxDepth;
    return st;
}

int heldTiles(const WholeTilePlanes& planes, int tileCount) {
    int held = 0;
    for (int t = 0; t < tileCount; ++t) held += planes.holds(t);
    return held;
}

}  // namespace

TEST_CASE("depth planes: each held tile's values are the ones the tile loop writes, scalar and in lanes",
          "[depthplanes]") {
    const PlaneScene scene;
    // LESS against the range's end (the shadow maps), LESS-EQUAL, and a narrow range
    // that clamps part of the floor at both ends.
    const auto [func, lo, hi] = GENERATE(table<DepthFunc, float, float>(
        {{DepthFunc::Less, 0.0f, 1.0f}, {DepthFunc::LessEqual, 0.0f, 1.0f}, {DepthFunc::Less, 0.9f, 0.95f}}));
    CAPTURE(int(func), lo, hi);
    const PipelineState state = stateFor(func, lo, hi);
    const int size = 512;
    DepthTarget planes(size, size), reference(size, size);
    planes.keepWholeTilePlanes(true);

    Pipeline pipeline;
    DepthShaderVS vs;
    vs.worldViewProjection = scene.viewProjection;
    Targets withPlanes{nullptr, &planes}, inMemory{nullptr, &reference};
    withPlanes.clearDepth = inMemory.clearDepth = 1.0f;
    const DrawStats a = pipeline.draw(withPlanes, state, scene.floor.vertices, scene.floor.indices, vs, DepthShaderPS{});
    const DrawStats b = pipeline.draw(inMemory, state, scene.floor.vertices, scene.floor.indices, vs, DepthShaderPS{});
    CHECK(a.pixelsCovered == b.pixelsCovered);
    CHECK(a.pixelsShaded == b.pixelsShaded);

    const WholeTilePlanes& p = planes.planes();
    REQUIRE(p.tileSize() > 0);
    const int tileCount = (size / p.tileSize()) * (size / p.tileSize());
    const int held = heldTiles(p, tileCount);
    CAPTURE(held, tileCount);
    CHECK(held > tileCount / 4);  // the floor covers most tiles whole
    CHECK(held < tileCount);      // not its edges, its diagonal or the sky

    size_t differing = 0, fromPlanes = 0;
    for (int y = 0; y < size; ++y)
        for (int x = 0; x < size; ++x) {
            float d = planes.memory()[size_t(y) * size + size_t(x)];
            fromPlanes += p.depthAt(x, y, d);
            differing += !sameBits(d, reference.at(x, y));
        }
    CHECK(fromPlanes == size_t(held) * size_t(p.tileSize()) * size_t(p.tileSize()));
    CHECK(differing == 0);

    // The lanes the shadow lookup computes, over every 4x2 block of every held tile.
    size_t laneDiffering = 0;
    for (int tile = 0; tile < tileCount; ++tile) {
        if (!p.holds(tile)) continue;
        const int x0 = (tile % p.tilesX()) * p.tileSize(), y0 = (tile / p.tilesX()) * p.tileSize();
        for (int y = y0; y < y0 + p.tileSize(); y += 2)
            for (int x = x0; x < x0 + p.tileSize(); x += 4) {
                const IntV xs([&](auto i) { return x + int(i) % 4; }), ys([&](auto i) { return y + int(i) / 4; });
                const FloatV lanes = detail::planeDepthLanes(p.plane(tile), xs, ys);
                for (int i = 0; i < kLanes; ++i) laneDiffering += !sameBits(lanes[i], reference.at(xs[i], ys[i]));
            }
    }
    CHECK(laneDiffering == 0);

    planes.resolvePlanes();
    CHECK(heldTiles(planes.planes(), tileCount) == 0);
    CHECK(test::sameBits(planes, reference));
}

TEST_CASE("depth planes: later draws, later frames and thread counts see the depth a plane stands for",
          "[depthplanes]") {
    const PlaneScene scene;
    const PipelineState state = depthPassState();
    const int frames = GENERATE(1, 3);
    const int threads = GENERATE(1, 2);
    CAPTURE(frames, threads);
    Drawn planes{DepthTarget(512, 512), {}, {}}, reference{DepthTarget(512, 512), {}, {}};
    planes.depth.keepWholeTilePlanes(true);
    test::withThreads(threads, [&] {
        drawFrames(scene, planes.depth, state, frames, planes);
        drawFrames(scene, reference.depth, state, frames, reference);
    });
    CHECK(planes.occluderStats.pixelsCovered == reference.occluderStats.pixelsCovered);
    CHECK(planes.occluderStats.pixelsShaded == reference.occluderStats.pixelsShaded);
    CHECK(planes.occluderStats.pixelsCovered > 1000);  // the occluder is drawn over the floor's planes
    // Some tiles are still planes after the occluder (it resolved only those it touched).
    const WholeTilePlanes& p = planes.depth.planes();
    const int tileCount = (512 / p.tileSize()) * (512 / p.tileSize());
    CHECK(heldTiles(p, tileCount) > 0);
    planes.depth.resolvePlanes();
    CHECK(test::sameBits(planes.depth, reference.depth));
}

TEST_CASE("depth planes: a shadow map's planes light the scene exactly as its depth in memory", "[depthplanes][shadow]") {
    const ShadePath path = GENERATE(ShadePath::Simd, ShadePath::Scalar);
    CAPTURE(int(path));
    MainSceneOptions options;
    options.shadowMapSize = 1024;
    MainScene withPlanes(options), inMemory(options);
    inMemory.prepareShadowMaps();
    for (ShadowMap& m : inMemory.shadowMaps) m.depth.keepWholeTilePlanes(false);
    Pipeline pipeline;
    ColorTarget a(320, 180), b(320, 180);
    DepthTarget da(320, 180), db(320, 180);
    for (int frame = 0; frame < 2; ++frame) {  // the second frame drops and records the planes again
        test::withThreads(2, [&] {
            withPlanes.renderShadowMaps(pipeline, path);
            inMemory.renderShadowMaps(pipeline, path);
        });
        // The floor's planes are in place when the lit pass looks them up.
        for (const ShadowMap& m : withPlanes.shadowMaps) {
            const WholeTilePlanes& p = m.depth.planes();
            REQUIRE(p.tileSize() > 0);
            CHECK(heldTiles(p, (1024 / p.tileSize()) * (1024 / p.tileSize())) > 0);
        }
        test::withThreads(2, [&] {
            withPlanes.renderLitScene(pipeline, a, da, path);
            inMemory.renderLitScene(pipeline, b, db, path);
        });
        INFO("frame " << frame << ": " << test::firstDifference(a, b));
        CHECK(test::sameBits(a, b));
    }
    withPlanes.resolveShadowAlpha();
    inMemory.resolveShadowAlpha();
    for (size_t i = 0; i < withPlanes.shadowMaps.size(); ++i) {
        CHECK(test::sameBits(withPlanes.shadowMaps[i].depth, inMemory.shadowMaps[i].depth));
        CHECK(test::sameBits(withPlanes.shadowMaps[i].colour, inMemory.shadowMaps[i].colour));
    }
}
