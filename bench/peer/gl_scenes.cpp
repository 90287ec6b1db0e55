// The llvmpipe runners (see gl_scenes.hpp). Every frame sets the state it needs,
// clears what tileshade clears, draws what tileshade draws and ends in glFinish;
// uniforms that never change are set once, when a runner is made.
#include "gl_scenes.hpp"

#include <array>
#include <deque>
#include <cstddef>
#include <stdexcept>

#include <glm/glm.hpp>
#include <glm/gtc/type_ptr.hpp>

#include "gl_context.hpp"
#include "gl_shaders.hpp"
#include "scene/camera.hpp"
#include "scene/magic_sphere.hpp"
#include "stages/blend_shader.hpp"
#include "stages/depth_of_field_shader.hpp"

namespace peer {

namespace {

constexpr int kWidth = 1280, kHeight = 720;
constexpr float kAspect = float(kWidth) / float(kHeight);

// ---- uniforms, by name (an unused one is -1, which GL ignores) ----------------------

GLint at(GLuint program, const char* name) { return glGetUniformLocation(program, name); }
void setMat4(GLuint p, const char* n, const glm::mat4& m) {
    glProgramUniformMatrix4fv(p, at(p, n), 1, GL_FALSE, glm::value_ptr(m));
}
void setMat3(GLuint p, const char* n, const glm::mat3& m) {
    glProgramUniformMatrix3fv(p, at(p, n), 1, GL_FALSE, glm::value_ptr(m));
}
void setVec3(GLuint p, const char* n, const glm::vec3& v) { glProgramUniform3f(p, at(p, n), v.x, v.y, v.z); }
void setFloat(GLuint p, const char* n, float v) { glProgramUniform1f(p, at(p, n), v); }
void setUnit(GLuint p, const char* n, int unit) { glProgramUniform1i(p, at(p, n), unit); }

// ---- fixed-function state --------------------------------------------------------

struct PassState {
    bool depthTest = true;   // LESS
    bool depthWrite = true;
    bool cullBack = true;    // counter-clockwise fronts, as tileshade's frontCounterClockwise
    bool rgbOnly = false;    // colour write mask RGB
};

void apply(const PassState& s) {
    if (s.depthTest) {
        glEnable(GL_DEPTH_TEST);
        glDepthFunc(GL_LESS);
    } else {
        glDisable(GL_DEPTH_TEST);
    }
    glDepthMask(s.depthWrite ? GL_TRUE : GL_FALSE);
    if (s.cullBack) {
        glEnable(GL_CULL_FACE);
        glCullFace(GL_BACK);
        glFrontFace(GL_CCW);
    } else {
        glDisable(GL_CULL_FACE);
    }
    glColorMask(GL_TRUE, GL_TRUE, GL_TRUE, s.rgbOnly ? GL_FALSE : GL_TRUE);
}

void bind(const GlTarget& t) {
    glBindFramebuffer(GL_FRAMEBUFFER, t.fbo);
    glViewport(0, 0, t.width, t.height);
}

// Binds and clears (masks opened first: glClear obeys them); a negative depth
// leaves depth alone.
void bindAndClear(const GlTarget& t, const glm::vec4& colour, float depth) {
    bind(t);
    glColorMask(GL_TRUE, GL_TRUE, GL_TRUE, GL_TRUE);
    glDepthMask(GL_TRUE);
    glClearNamedFramebufferfv(t.fbo, GL_COLOR, 0, glm::value_ptr(colour));
    if (depth >= 0.0f && t.depth) glClearNamedFramebufferfv(t.fbo, GL_DEPTH, 0, &depth);
}

void texture(int unit, GLuint tex, GLuint sampler) {
    glBindTextureUnit(GLuint(unit), tex);
    glBindSampler(GLuint(unit), sampler);
}

// ---- shared objects ----------------------------------------------------------------

// A ts::Mesh as a VAO over its MeshVertex array, exactly as tileshade holds it.
struct GlMesh {
    GLuint vao = 0, vbo = 0, ibo = 0;
    GLsizei indexCount = 0;

    explicit GlMesh(const ts::Mesh& m) {
        glCreateBuffers(1, &vbo);
        glNamedBufferStorage(vbo, GLsizeiptr(m.vertices.size() * sizeof(ts::MeshVertex)), m.vertices.data(), 0);
        glCreateBuffers(1, &ibo);
        glNamedBufferStorage(ibo, GLsizeiptr(m.indices.size() * sizeof(uint32_t)), m.indices.data(), 0);
        glCreateVertexArrays(1, &vao);
        glVertexArrayVertexBuffer(vao, 0, vbo, 0, sizeof(ts::MeshVertex));
        glVertexArrayElementBuffer(vao, ibo);
        auto attribute = [&](GLuint location, GLint components, size_t offset) {
            glEnableVertexArrayAttrib(vao, location);
            glVertexArrayAttribFormat(vao, location, components, GL_FLOAT, GL_FALSE, GLuint(offset));
            glVertexArrayAttribBinding(vao, location, 0);
        };
        attribute(0, 3, offsetof(ts::MeshVertex, position));
        attribute(1, 3, offsetof(ts::MeshVertex, normal));
        attribute(2, 2, offsetof(ts::MeshVertex, uv));
        attribute(3, 3, offsetof(ts::MeshVertex, tangent));
        attribute(4, 3, offsetof(ts::MeshVertex, binormal));
        indexCount = GLsizei(m.indices.size());
        checkGl("GlMesh");
    }
    ~GlMesh() {
        glDeleteVertexArrays(1, &vao);
        glDeleteBuffers(1, &vbo);
        glDeleteBuffers(1, &ibo);
    }
    GlMesh(const GlMesh&) = delete;
    GlMesh& operator=(const GlMesh&) = delete;

    void draw() const {
        glBindVertexArray(vao);
        glDrawElements(GL_TRIANGLES, indexCount, GL_UNSIGNED_INT, nullptr);
    }
};

// The magic sphere's 6 patches (ts::MagicSphere::cubePatches()) and its two programs.
class GlSphere {
public:
    GlSphere() {
        const auto& corners = ts::MagicSphere::cubePatches();
        vertexCount_ = GLsizei(corners.size());
        glCreateBuffers(1, &vbo_);
        glNamedBufferStorage(vbo_, GLsizeiptr(corners.size() * sizeof(glm::vec3)), corners.data(), 0);
        glCreateVertexArrays(1, &vao_);
        glVertexArrayVertexBuffer(vao_, 0, vbo_, 0, sizeof(glm::vec3));
        glEnableVertexArrayAttrib(vao_, 0);
        glVertexArrayAttribFormat(vao_, 0, 3, GL_FLOAT, GL_FALSE, 0);
        glVertexArrayAttribBinding(vao_, 0, 0);
        colour_ = program("tess colour", glsl::kTessColourFS);
        normals_ = program("tess normal", glsl::kTessNormalFS);
        checkGl("GlSphere");
    }
    ~GlSphere() {
        glDeleteProgram(colour_);
        glDeleteProgram(normals_);
        glDeleteVertexArrays(1, &vao_);
        glDeleteBuffers(1, &vbo_);
    }
    GlSphere(const GlSphere&) = delete;
    GlSphere& operator=(const GlSphere&) = delete;

    enum class View { Colour, Normals };
    void draw(View view, const glm::mat4& viewProjection, float factor, const ts::MagicSphere& s) const {
        const GLuint p = view == View::Colour ? colour_ : normals_;
        setMat4(p, "uViewProjection", viewProjection);
        setFloat(p, "uTessFactor", factor);
        setVec3(p, "uCentre", s.centre);
        setFloat(p, "uRadius", s.radius);
        setVec3(p, "uTint", s.tint);
        glUseProgram(p);
        glBindVertexArray(vao_);
        glPatchParameteri(GL_PATCH_VERTICES, ts::MagicSphere::kControlPointsPerPatch);
        glDrawArrays(GL_PATCHES, 0, vertexCount_);
    }

private:
    static GLuint program(const char* name, const char* fs) {
        return makeProgram(name, {{GL_VERTEX_SHADER, glsl::kSphereVS},
                                  {GL_TESS_CONTROL_SHADER, glsl::kSphereTCS},
                                  {GL_TESS_EVALUATION_SHADER, glsl::kSphereTES},
                                  {GL_FRAGMENT_SHADER, fs}});
    }
    GLuint vao_ = 0, vbo_ = 0, colour_ = 0, normals_ = 0;
    GLsizei vertexCount_ = 0;
};

// A full-screen program and the empty VAO core profile needs to draw it.
class GlFullscreen {
public:
    GlFullscreen(const char* name, const char* fs)
        : program(makeProgram(name, {{GL_VERTEX_SHADER, glsl::kFullscreenVS}, {GL_FRAGMENT_SHADER, fs}})) {
        glCreateVertexArrays(1, &vao_);
    }
    ~GlFullscreen() {
        glDeleteProgram(program);
        glDeleteVertexArrays(1, &vao_);
    }
    GlFullscreen(const GlFullscreen&) = delete;
    GlFullscreen& operator=(const GlFullscreen&) = delete;

    void draw() const {
        glUseProgram(program);
        glBindVertexArray(vao_);
        glDrawArrays(GL_TRIANGLES, 0, 3);
    }
    const GLuint program;

private:
    GLuint vao_ = 0;
};

constexpr PassState kFullscreenState{false, false, false, false};

GlTarget colourTarget(int w, int h, GLenum format, bool withDepth, std::vector<GLuint>& depthOwner) {
    GLuint depth = 0;
    if (withDepth) {
        depth = makeDepthBuffer(w, h);
        depthOwner.push_back(depth);
    }
    return makeTarget(w, h, format, depth);
}

// Owns targets and renderbuffers; frees them with the runner.
struct TargetSet {
    std::deque<GlTarget> targets;  // a deque: add() hands out references that must stay valid
    std::vector<GLuint> depths;
    GlTarget& add(int w, int h, GLenum format, bool withDepth) {
        targets.push_back(colourTarget(w, h, format, withDepth, depths));
        return targets.back();
    }
    ~TargetSet() {
        for (GlTarget& t : targets) destroyTarget(t);
        if (!depths.empty()) glDeleteRenderbuffers(GLsizei(depths.size()), depths.data());
    }
};

GLuint uploadTexture(const ts::Texture2D& t) {
    if (t.format() == ts::TexelFormat::Rgba8Unorm)
        return makeTexture(t.width(), t.height(), GL_RGBA8, GL_RGBA, GL_UNSIGNED_BYTE, t.rgba8Texels());
    return makeTexture(t.width(), t.height(), GL_RGBA32F, GL_RGBA, GL_FLOAT, t.floatTexels());
}

// ---- B1 ----------------------------------------------------------------------------

class GlBunny final : public Runner {
public:
    explicit GlBunny(const ts::Mesh& bunny) : mesh_(bunny) {
        target_ = makeTarget(kWidth, kHeight, GL_RGBA8, depth_ = makeDepthBuffer(kWidth, kHeight));
        program_ = makeProgram("B1 light shader", {{GL_VERTEX_SHADER, glsl::kLitVS}, {GL_FRAGMENT_SHADER, glsl::kLightFS}});
        const ts::Camera camera;
        setMat4(program_, "uWorld", glm::mat4(1.0f));
        setMat4(program_, "uViewProjection", camera.projection(kAspect) * camera.view());
        setMat3(program_, "uNormalMatrix", glm::mat3(1.0f));
        // scene/bunny_scene.cpp's lights.
        const glm::vec3 positions[2] = {{3.0f, 4.0f, 2.0f}, {-3.0f, 3.0f, 1.0f}};
        const glm::vec3 colours[2] = {{1.0f, 0.9f, 0.8f}, {0.3f, 0.4f, 0.6f}};
        glProgramUniform3fv(program_, at(program_, "uLightPosition"), 2, glm::value_ptr(positions[0]));
        glProgramUniform3fv(program_, at(program_, "uLightColour"), 2, glm::value_ptr(colours[0]));
        setFloat(program_, "uAmbient", 0.1f);
        checkGl("B1 setup");
    }
    ~GlBunny() override {
        glDeleteProgram(program_);
        destroyTarget(target_);
        glDeleteRenderbuffers(1, &depth_);
    }
    void frame() override {
        apply({});
        bindAndClear(target_, {0.0f, 0.0f, 0.0f, 1.0f}, 1.0f);
        glUseProgram(program_);
        mesh_.draw();
        glFinish();
    }
    Image image() const override { return readBack(target_); }

private:
    GlMesh mesh_;
    GlTarget target_;
    GLuint depth_ = 0, program_ = 0;
};

// ---- B2 ----------------------------------------------------------------------------

class GlTessSphere final : public Runner {
public:
    explicit GlTessSphere(float factor) : factor_(factor) {
        target_ = &targets_.add(kWidth, kHeight, GL_RGBA32F, true);
        const ts::MagicSphereScene scene = ts::MagicSphereScene::b2();
        sphere_ = scene.sphere;
        viewProjection_ = scene.camera.projection(kAspect) * scene.camera.view();
    }
    void frame() override {
        apply({});
        bindAndClear(*target_, {0.0f, 0.0f, 0.0f, 1.0f}, 1.0f);
        gl_.draw(GlSphere::View::Normals, viewProjection_, factor_, sphere_);
        glFinish();
    }
    Image image() const override { return readBack(*target_); }

private:
    TargetSet targets_;
    GlTarget* target_ = nullptr;
    GlSphere gl_;
    ts::MagicSphere sphere_;
    glm::mat4 viewProjection_{1.0f};
    float factor_;
};

// ---- B3 ----------------------------------------------------------------------------

class GlBlur final : public Runner {
public:
    explicit GlBlur(const ts::ColorTarget& input)
        : pass_("B3 blur", glsl::kBlurFS), sampler_(makeSampler(GL_LINEAR, GL_CLAMP_TO_EDGE)) {
        source_ = makeTexture(input.width(), input.height(), GL_RGBA32F, GL_RGBA, GL_FLOAT, input.texels().data());
        out_ = &targets_.add(input.width() / 2, input.height() / 2, GL_RGBA32F, false);
        setUnit(pass_.program, "uSource", 0);
    }
    ~GlBlur() override {
        glDeleteTextures(1, &source_);
        glDeleteSamplers(1, &sampler_);
    }
    void frame() override {
        apply(kFullscreenState);
        bind(*out_);
        texture(0, source_, sampler_);
        pass_.draw();
        glFinish();
    }
    Image image() const override { return readBack(*out_); }

private:
    TargetSet targets_;
    GlTarget* out_ = nullptr;
    GlFullscreen pass_;
    GLuint source_ = 0, sampler_ = 0;
};

// ---- B4 (and B5's first three passes) ------------------------------------------------

class GlMainScene {
public:
    explicit GlMainScene(const ts::MainScene& s)
        : floor_(s.floor), model_(s.model),
          pointClamp_(makeSampler(GL_NEAREST, GL_CLAMP_TO_EDGE)),
          linearWrap_(makeSampler(GL_LINEAR, GL_REPEAT)) {
        if (s.lights.count != 2) throw std::runtime_error("the GL main scene has SCENES.md's two lights");
        for (int i = 0; i < 2; ++i) {
            shadow[size_t(i)] = &targets_.add(s.shadowMapSize, s.shadowMapSize, GL_RGBA32F, true);
            shadowViewProjection[size_t(i)] = ts::lightViewProjection(s.lights.lights[size_t(i)], s.shadowProjection);
        }
        lit = &targets_.add(kWidth, kHeight, GL_RGBA32F, true);
        cameraViewProjection = s.camera.projection(kAspect) * s.camera.view();
        modelWorld_ = s.modelWorld;
        diffuse_ = uploadTexture(s.floorDiffuse);
        normalMap_ = uploadTexture(s.floorNormal);

        depth_ = makeProgram("depth shader", {{GL_VERTEX_SHADER, glsl::kDepthVS}, {GL_FRAGMENT_SHADER, glsl::kDepthFS}});
        floorProgram_ = makeProgram("normal shadow shader", {{GL_VERTEX_SHADER, glsl::kNormalShadowVS},
                                                             {GL_FRAGMENT_SHADER, glsl::normalShadowFS()}});
        modelProgram_ = makeProgram("shadow shader", {{GL_VERTEX_SHADER, glsl::kLitVS},
                                                      {GL_FRAGMENT_SHADER, glsl::shadowFS()}});
        for (GLuint p : {floorProgram_, modelProgram_}) {
            const glm::vec3 pos[2] = {s.lights.lights[0].position, s.lights.lights[1].position};
            const glm::vec3 col[2] = {s.lights.lights[0].diffuse, s.lights.lights[1].diffuse};
            glProgramUniform3fv(p, at(p, "uLightPosition"), 2, glm::value_ptr(pos[0]));
            glProgramUniform3fv(p, at(p, "uLightColour"), 2, glm::value_ptr(col[0]));
            setVec3(p, "uSceneAmbient", s.lights.ambient);
            glProgramUniformMatrix4fv(p, at(p, "uShadowViewProjection"), 2, GL_FALSE,
                                      glm::value_ptr(shadowViewProjection[0]));
            setUnit(p, "uShadowMap[0]", 0);
            setUnit(p, "uShadowMap[1]", 1);
            setFloat(p, "uBias", s.shadowBias);
            setMat4(p, "uViewProjection", cameraViewProjection);
        }
        setMat4(floorProgram_, "uWorld", glm::mat4(1.0f));
        setMat3(floorProgram_, "uNormalMatrix", glm::mat3(1.0f));
        setUnit(floorProgram_, "uDiffuseMap", 2);
        setUnit(floorProgram_, "uNormalMap", 3);
        setMat4(modelProgram_, "uWorld", s.modelWorld);
        setMat3(modelProgram_, "uNormalMatrix", glm::transpose(glm::inverse(glm::mat3(s.modelWorld))));
        setVec3(modelProgram_, "uColour", s.modelColour);
        checkGl("main scene setup");
    }
    ~GlMainScene() {
        for (GLuint p : {depth_, floorProgram_, modelProgram_}) glDeleteProgram(p);
        glDeleteTextures(1, &diffuse_);
        glDeleteTextures(1, &normalMap_);
        glDeleteSamplers(1, &pointClamp_);
        glDeleteSamplers(1, &linearWrap_);
    }
    GlMainScene(const GlMainScene&) = delete;
    GlMainScene& operator=(const GlMainScene&) = delete;

    // Clear to white / far, then floor and model with the depth shader, no culling.
    // Leaves the light's framebuffer bound.
    void shadowPass(int light) {
        const GlTarget& t = *shadow[size_t(light)];
        bindAndClear(t, {1.0f, 1.0f, 1.0f, 1.0f}, 1.0f);
        apply({true, true, false, false});
        glUseProgram(depth_);
        const glm::mat4& vp = shadowViewProjection[size_t(light)];
        setMat4(depth_, "uWorldViewProjection", vp);
        floor_.draw();
        setMat4(depth_, "uWorldViewProjection", vp * modelWorld_);
        model_.draw();
    }

    // Floor (normal shadow shader) then model (shadow shader) into `lit`.
    void litPass() {
        bindAndClear(*lit, {0.0f, 0.0f, 0.0f, 1.0f}, 1.0f);
        apply({});
        texture(0, shadow[0]->colour, pointClamp_);
        texture(1, shadow[1]->colour, pointClamp_);
        texture(2, diffuse_, linearWrap_);
        texture(3, normalMap_, linearWrap_);
        glUseProgram(floorProgram_);
        floor_.draw();
        glUseProgram(modelProgram_);
        model_.draw();
    }

private:
    TargetSet targets_;
    GlMesh floor_, model_;
    GLuint pointClamp_ = 0, linearWrap_ = 0, diffuse_ = 0, normalMap_ = 0;
    GLuint depth_ = 0, floorProgram_ = 0, modelProgram_ = 0;
    glm::mat4 modelWorld_{1.0f};

public:
    std::array<GlTarget*, 2> shadow{};
    std::array<glm::mat4, 2> shadowViewProjection{};
    GlTarget* lit = nullptr;
    glm::mat4 cameraViewProjection{1.0f};
};

class GlShadowScene final : public Runner {
public:
    explicit GlShadowScene(const ts::MainScene& s) : scene_(s) {}
    void frame() override {
        scene_.shadowPass(0);
        scene_.shadowPass(1);
        scene_.litPass();
        glFinish();
    }
    Image image() const override { return readBack(*scene_.lit); }

private:
    GlMainScene scene_;
};

// ---- B5 ----------------------------------------------------------------------------

// scene/frame.cpp's passes in its order: shadow maps (with the sphere's tint, RGB
// only), the lit scene, sphere colour, sphere normals, blend, blur, and depth of field
// straight into the view (the final view's graph: no final image copied).
class GlChain final : public Runner {
public:
    explicit GlChain(const ts::MainScene& s)
        : scene_(s), blend_("blend", glsl::kBlendFS), blur_("blur", glsl::kBlurFS),
          dof_("depth of field", glsl::kDepthOfFieldFS),
          linearClamp_(makeSampler(GL_LINEAR, GL_CLAMP_TO_EDGE)), pointClamp_(makeSampler(GL_NEAREST, GL_CLAMP_TO_EDGE)) {
        sphereColour_ = &targets_.add(kWidth, kHeight, GL_RGBA32F, true);
        sphereNormals_ = &targets_.add(kWidth, kHeight, GL_RGBA32F, false);
        // The two sphere passes share one depth buffer, as the frame's sphereDepth.
        glNamedFramebufferRenderbuffer(sphereNormals_->fbo, GL_DEPTH_ATTACHMENT, GL_RENDERBUFFER, sphereColour_->depth);
        sphereNormals_->depth = sphereColour_->depth;
        blended_ = &targets_.add(kWidth, kHeight, GL_RGBA32F, false);
        blurred_ = &targets_.add(kWidth / 2, kHeight / 2, GL_RGBA32F, false);
        view_ = &targets_.add(kWidth, kHeight, GL_RGBA32F, false);

        const ts::BlendShader blendDefaults{};
        setUnit(blend_.program, "uScene", 0);
        setUnit(blend_.program, "uSphereColour", 1);
        setUnit(blend_.program, "uSphereNormals", 2);
        setMat3(blend_.program, "uWorldToView", glm::mat3(s.camera.view()));
        setFloat(blend_.program, "uRefraction", blendDefaults.refraction);
        setFloat(blend_.program, "uOpacity", blendDefaults.sphereOpacity);
        setUnit(blur_.program, "uSource", 0);
        const ts::DepthOfFieldShader dofDefaults{};
        setUnit(dof_.program, "uSharp", 0);
        setUnit(dof_.program, "uBlurred", 1);
        setFloat(dof_.program, "uNear", s.camera.nearZ);
        setFloat(dof_.program, "uFar", s.camera.farZ);
        setFloat(dof_.program, "uFocusScale", dofDefaults.focusScale);
        setFloat(dof_.program, "uFogPerUnit", dofDefaults.fogPerUnit);
        checkGl("B5 setup");
    }
    ~GlChain() override {
        glDeleteSamplers(1, &linearClamp_);
        glDeleteSamplers(1, &pointClamp_);
    }

    void frame() override {
        for (int light = 0; light < 2; ++light) {
            scene_.shadowPass(light);
            apply({true, false, false, true});  // transmission: tested, no depth write, RGB only
            sphere_.draw(GlSphere::View::Colour, scene_.shadowViewProjection[size_t(light)], kTess, ball_);
        }
        scene_.litPass();

        bindAndClear(*sphereColour_, {0.0f, 0.0f, 0.0f, 1.0f}, 1.0f);
        apply({});
        sphere_.draw(GlSphere::View::Colour, scene_.cameraViewProjection, kTess, ball_);
        bindAndClear(*sphereNormals_, {0.5f, 0.5f, 1.0f, 1.0f}, 1.0f);
        apply({});
        sphere_.draw(GlSphere::View::Normals, scene_.cameraViewProjection, kTess, ball_);

        apply(kFullscreenState);
        bind(*blended_);
        texture(0, scene_.lit->colour, linearClamp_);
        texture(1, sphereColour_->colour, pointClamp_);
        texture(2, sphereNormals_->colour, pointClamp_);
        blend_.draw();

        bind(*blurred_);
        texture(0, blended_->colour, linearClamp_);
        blur_.draw();

        bind(*view_);
        texture(0, blended_->colour, linearClamp_);
        texture(1, blurred_->colour, linearClamp_);
        dof_.draw();
        glFinish();
    }
    Image image() const override { return readBack(*view_); }

private:
    static constexpr float kTess = 16.0f;  // FrameSettings' default
    GlMainScene scene_;
    GlSphere sphere_;
    ts::MagicSphere ball_;  // SCENES.md B5's sphere: the defaults
    TargetSet targets_;
    GlFullscreen blend_, blur_, dof_;
    GLuint linearClamp_ = 0, pointClamp_ = 0;
    GlTarget *sphereColour_ = nullptr, *sphereNormals_ = nullptr, *blended_ = nullptr, *blurred_ = nullptr,
             *view_ = nullptr;
};

}  // namespace

std::unique_ptr<Runner> makeLlvmpipeRunner(const std::string& id, SceneInputs& inputs) {
    std::unique_ptr<Runner> r;
    if (id == "B1") r = std::make_unique<GlBunny>(inputs.bunny());
    else if (id.rfind("B2F", 0) == 0) r = std::make_unique<GlTessSphere>(tessFactorOf(id));
    else if (id == "B3") r = std::make_unique<GlBlur>(inputs.blurInput());
    else if (id == "B4") r = std::make_unique<GlShadowScene>(inputs.mainScene());
    else if (id == "B5") r = std::make_unique<GlChain>(inputs.mainScene());
    else throw std::invalid_argument("unknown scene " + id);
    checkGl("runner setup");
    return r;
}

}  // namespace peer
