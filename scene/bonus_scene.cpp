// The bonus scene's contents. Each light sits in front of one object so its effect
// reads on its own: left, a broad red highlight (power 8); middle, a tight green one
// (power 128); right, a blue light with strong quadratic fall-off; and a white light
// low over the floor whose range cut-off draws a hard-edged disc.
#include "scene/bonus_scene.hpp"

#include "scene/shapes.hpp"
#include "stages/shadow_shader.hpp"

namespace ts {

BonusScene::BonusScene() {
    objects.push_back({makePlane(6.0f, -1.0f), {0.8f, 0.8f, 0.8f}});
    objects.push_back({makeUvSphere({-2.2f, -0.2f, 0.0f}, 0.8f, 64, 32), {0.9f, 0.9f, 0.9f}});
    objects.push_back({makeUvSphere({0.0f, -0.2f, 0.0f}, 0.8f, 64, 32), {0.9f, 0.9f, 0.9f}});
    objects.push_back({makeUvSphere({2.2f, -0.2f, 0.0f}, 0.8f, 64, 32), {0.9f, 0.9f, 0.9f}});
    objects.push_back({makeBox({-1.5f, -1.0f, -2.0f}, {-0.7f, 0.2f, -1.2f}), {0.7f, 0.6f, 0.5f}});

    auto point = [](glm::vec3 pos, glm::vec3 colour, float power) {
        Light l;
        l.position = pos;
        l.diffuse = colour * 0.8f;
        l.specular = colour;
        l.specularPower = power;
        l.attenuationConstant = 1.0f;
        l.attenuationLinear = 0.1f;
        l.attenuationQuadratic = 0.02f;
        return l;
    };
    Light red = point({-2.2f, 1.4f, 1.8f}, {1.0f, 0.25f, 0.2f}, 8.0f);
    Light green = point({0.0f, 1.4f, 1.8f}, {0.25f, 1.0f, 0.3f}, 128.0f);
    Light blue = point({2.2f, 1.4f, 1.8f}, {0.3f, 0.45f, 1.0f}, 32.0f);
    blue.attenuationLinear = 0.0f;
    blue.attenuationQuadratic = 0.6f;  // half intensity at 1.3 units, a tenth at 3.9
    blue.diffuse = glm::vec3(1.2f, 1.8f, 4.0f);
    Light disc = point({0.0f, -0.4f, 1.7f}, {1.0f, 0.95f, 0.85f}, 16.0f);
    disc.range = 2.0f;  // the floor is 0.6 below: a lit disc of radius 1.9 with a hard rim,
                       // and a hard-edged cap on each sphere's front
    disc.attenuationLinear = 0.0f;
    disc.attenuationQuadratic = 0.0f;
    disc.diffuse = glm::vec3(0.3f, 0.28f, 0.25f);
    disc.specular = glm::vec3(0.5f, 0.48f, 0.42f);
    lights.add(red);
    lights.add(green);
    lights.add(blue);
    lights.add(disc);
    lights.ambient = glm::vec3(0.04f);

    camera.eye = {0.0f, 2.2f, 6.0f};
    camera.target = {0.0f, -0.4f, 0.0f};
}

DrawStats BonusScene::render(Pipeline& pipeline, ColorTarget& color, DepthTarget& depth, ShadePath path) const {
    Pipeline::clear(color, {0.0f, 0.0f, 0.0f, 1.0f});
    Pipeline::clear(depth, 1.0f);
    PipelineState state;
    state.path = path;
    state.raster.frontCounterClockwise = true;
    ShadowShaderVS vs;
    vs.viewProjection = camera.projection(float(color.width()) / float(color.height())) * camera.view();
    ShadowShaderPS ps;
    ps.lights = lights;
    ps.eye = camera.eye;
    DrawStats stats;
    for (const BonusObject& o : objects) {
        ps.colour = o.colour;
        stats += pipeline.draw(Targets{&color, &depth}, state, o.mesh.vertices, o.mesh.indices, vs, ps);
    }
    return stats;
}

}  // namespace ts
