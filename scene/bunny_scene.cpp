#include "scene/bunny_scene.hpp"

namespace ts {

BunnyScene::BunnyScene(Mesh mesh) : bunny(std::move(mesh)) {
    lighting.lights[0] = {{3.0f, 4.0f, 2.0f}, {1.0f, 0.9f, 0.8f}};
    lighting.lights[1] = {{-3.0f, 3.0f, 1.0f}, {0.3f, 0.4f, 0.6f}};
    lighting.lightCount = 2;
    lighting.ambient = 0.1f;
}

DrawStats BunnyScene::render(Pipeline& pipeline, Rgba8Target& color, DepthTarget& depth, ShadePath path) const {
    LightShaderVS vs;
    vs.viewProjection = camera.projection(float(color.width()) / float(color.height())) * camera.view();
    PipelineState state;
    state.path = path;
    state.raster.frontCounterClockwise = true;  // our meshes are counter-clockwise outside
    // Cleared by the draw, tile by tile, while the tile's lines are in the cache
    // (raster/clears.hpp): B1, 2 threads, 5.06-5.67 -> 4.99-5.27 ms. No one reads the
    // depth afterwards, so it never leaves the tile (Targets::storeDepth), and the
    // colour leaves it once, as bytes (Targets::colorRgba8).
    const Targets cleared{.depth = &depth,
                          .clearColor = Rgba{0.0f, 0.0f, 0.0f, 1.0f},
                          .clearDepth = 1.0f,
                          .storeDepth = DepthStore::Discard,
                          .colorRgba8 = &color};
    return pipeline.draw(cleared, state, bunny.vertices, bunny.indices, vs, lighting);
}

}  // namespace ts
