// SCENES.md B1: the Stanford bunny lit by two point lights, ambient + Lambert,
// depth-tested into an RGBA8 UNORM target. The first image tileshade renders, and the
// raster benchmark's whole-frame case.
#pragma once

#include "raster/pipeline.hpp"
#include "scene/camera.hpp"
#include "scene/mesh.hpp"
#include "stages/light_shader.hpp"

namespace ts {

struct BunnyScene {
    Mesh bunny;
    Camera camera;
    LightShaderPS lighting;

    explicit BunnyScene(Mesh mesh);

    // Clears both targets and draws the bunny; the targets' size sets the aspect.
    DrawStats render(Pipeline& pipeline, Rgba8Target& color, DepthTarget& depth,
                     ShadePath path = ShadePath::Simd) const;
};

}  // namespace ts
