// The post-processing passes against analytic answers: the blur against a double
// box filter and a step edge's ramp, the depth of field's focus and monotonicity,
// the blend's pass-through and zero refraction.
#include <catch2/catch.hpp>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <random>
#include <vector>

#include "raster/fullscreen.hpp"
#include "stages/blend_shader.hpp"
#include "stages/blur_shader.hpp"
#include "stages/depth_of_field_shader.hpp"
#include "stages/texture_shader.hpp"

using namespace ts;

namespace {

ColorTarget randomImage(int w, int h, uint32_t seed) {
    std::mt19937 rng(seed);
    std::uniform_real_distribution<float> u(0.0f, 1.0f);
    ColorTarget img(w, h);
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) img.at(x, y) = {u(rng), u(rng), u(rng), u(rng)};
    return img;
}

// A target holds one NaN, 0x7FC00000 (raster/output_merger.hpp): the shader's NaN
// as the output merger stores it, by the bits.
Rgba oneNaN(Rgba c) {
    for (float* v : {&c.r, &c.g, &c.b, &c.a}) {
        uint32_t b;
        std::memcpy(&b, v, 4);
        if ((b & 0x7FFFFFFFu) > 0x7F800000u) b = 0x7FC00000u;
        std::memcpy(v, &b, 4);
    }
    return c;
}

// A NaN with a payload and the sign bit set: what a target must never hold.
float payloadNaN(uint32_t payload) {
    const uint32_t b = 0xFFC00000u | (payload & 0x3FFFFFu);
    float f;
    std::memcpy(&f, &b, 4);
    return f;
}

// The footprint box in double with clamped (edge-repeating) indices.
void boxReference(const ColorTarget& src, int ox, int oy, int ratio, int footprint, double* out) {
    double acc[4] = {0, 0, 0, 0};
    const int cx = (2 * ox + 1) * ratio / 2, cy = (2 * oy + 1) * ratio / 2;  // footprint centre (integer)
    for (int j = 0; j < footprint; ++j)
        for (int i = 0; i < footprint; ++i) {
            const int x = std::clamp(cx - footprint / 2 + i, 0, src.width() - 1);
            const int y = std::clamp(cy - footprint / 2 + j, 0, src.height() - 1);
            const Rgba t = src.at(x, y);
            acc[0] += t.r, acc[1] += t.g, acc[2] += t.b, acc[3] += t.a;
        }
    for (int c = 0; c < 4; ++c) out[c] = acc[c] / (footprint * footprint);
}

ColorTarget blur(const ColorTarget& src, BlurTaps taps, int ratio = 2, int footprint = 8) {
    ColorTarget out(src.width() / ratio, src.height() / ratio);
    Pipeline pipeline;
    drawFullscreen(pipeline, out, BlurShader(Texture2D::viewOf(src), ratio, footprint, taps));
    return out;
}

}  // namespace

TEST_CASE("blur matches a double-precision box of the same footprint", "[postprocess][blur]") {
    const auto taps = GENERATE(BlurTaps::Bilinear, BlurTaps::Exact);
    const ColorTarget src = randomImage(70, 46, 3);  // odd-ish sizes: the border clamps
    const ColorTarget out = blur(src, taps);
    double maxErr = 0.0;
    for (int y = 0; y < out.height(); ++y)
        for (int x = 0; x < out.width(); ++x) {
            double ref[4];
            boxReference(src, x, y, 2, 8, ref);
            const Rgba o = out.at(x, y);
            const float got[4] = {o.r, o.g, o.b, o.a};
            for (int c = 0; c < 4; ++c) maxErr = std::max(maxErr, std::fabs(got[c] - ref[c]));
        }
    // Bound: 16 (or 64) float additions of values in [0, 1] lose at most n * 2^-24
    // relative each; the bilinear weights are 0.5 up to the rounding of u * W
    // (|err| <= 2^-23 per tap). 4e-6 covers both with margin.
    INFO("max abs error " << maxErr);
    CHECK(maxErr < 4e-6);
}

TEST_CASE("blur of a step edge is the analytic ramp", "[postprocess][blur]") {
    ColorTarget src(64, 16);
    for (int y = 0; y < 16; ++y)
        for (int x = 0; x < 64; ++x) src.at(x, y) = x >= 29 ? Rgba{1, 1, 1, 1} : Rgba{0, 0, 0, 0};
    const ColorTarget out = blur(src, BlurTaps::Bilinear);
    for (int ox = 0; ox < out.width(); ++ox) {
        // Footprint of output ox: source texels 2ox-3 .. 2ox+4 (clamped); the fraction >= 29.
        int lit = 0;
        for (int i = 0; i < 8; ++i) lit += std::clamp(2 * ox - 3 + i, 0, 63) >= 29;
        CHECK(out.at(ox, 4).r == Approx(lit / 8.0).margin(1e-6));
    }
}

TEST_CASE("blur: the SIMD pass equals the float shader called per pixel", "[postprocess][blur]") {
    const ColorTarget src = randomImage(128, 72, 9);
    ColorTarget a(64, 36), b(64, 36);
    Pipeline p;
    drawFullscreen(p, a, BlurShader(Texture2D::viewOf(src), 2, 8, BlurTaps::Bilinear));
    // The scalar path: one pixel at a time through the float instantiation.
    const BlurShader shader(Texture2D::viewOf(src), 2, 8, BlurTaps::Bilinear);
    for (int y = 0; y < 36; ++y)
        for (int x = 0; x < 64; ++x) {
            const Vec4<float> c = shader(ScreenVaryings<float>{{float(x) + 0.5f, float(y) + 0.5f, 0.0f, 1.0f}});
            b.at(x, y) = {c.x, c.y, c.z, c.w};
        }
    CHECK(std::memcmp(a.texels().data(), b.texels().data(), a.texels().size() * sizeof(Rgba)) == 0);
}

TEST_CASE("depth of field: the centre is sharp, blur grows with depth difference, fog with distance",
          "[postprocess][dof]") {
    const int w = 64, h = 32;
    ColorTarget sharp(w, h), blurred(w / 2, h / 2), out(w, h);
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) sharp.at(x, y) = {0.2f, 0.4f, 0.6f, 1.0f + 0.05f * float(x)};  // depth ramps in x
    blurred.clear({1.0f, 1.0f, 1.0f, 0.0f});
    DepthOfFieldShader dof{Texture2D::viewOf(sharp), Texture2D::viewOf(blurred)};
    dof.fogPerUnit = 0.0f;
    Pipeline p;
    drawFullscreen(p, out, dof);
    const Rgba centre = out.at(w / 2, h / 2);
    CHECK(centre.r == 0.2f);  // weight exactly 0: the sharp colour, bit for bit
    CHECK(centre.g == 0.4f);
    // Moving away from the centre column the depth difference grows: more blur (r -> 1).
    for (int x = w / 2; x + 1 < w; ++x) CHECK(out.at(x + 1, 3).r >= out.at(x, 3).r);
    for (int x = w / 2; x > 0; --x) CHECK(out.at(x - 1, 3).r >= out.at(x, 3).r);
    CHECK(out.at(w - 1, 3).r == 1.0f);  // |1.0 - 2.55| * 0.9 > 1: saturated, all blur

    // Fog: with no blur difference, colour falls with distance.
    dof.blurred = Texture2D::viewOf(sharp);
    dof.fogPerUnit = 0.05f;
    drawFullscreen(p, out, dof);
    for (int x = 0; x + 1 < w; ++x) CHECK(out.at(x + 1, 5).b <= out.at(x, 5).b);
    CHECK(out.at(w - 1, 5).b < out.at(0, 5).b);
}

TEST_CASE("blend: hidden sphere pixels are the scene's; a camera-facing normal does not refract",
          "[postprocess][blend]") {
    const int w = 40, h = 30;
    ColorTarget scene = randomImage(w, h, 5), colour(w, h), normals(w, h), out(w, h);
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
            scene.at(x, y).a = 5.0f;                                         // scene depth
            colour.at(x, y) = {0.4f, 0.7f, 1.0f, x < w / 2 ? 3.0f : 7.0f};   // left: sphere in front
            normals.at(x, y) = {0.5f, 0.5f, 1.0f, 1.0f};                     // (0, 0, 1): faces the camera
        }
    BlendShader blend{Texture2D::viewOf(scene), Texture2D::viewOf(colour), Texture2D::viewOf(normals)};
    Pipeline p;
    drawFullscreen(p, out, blend);
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
            const Rgba o = out.at(x, y), s = scene.at(x, y);
            if (x >= w / 2) {
                REQUIRE(o == s);  // hidden: exactly the scene
            } else {
                const float k = blend.sphereOpacity;  // no offset: the texel behind itself
                REQUIRE(o.r == s.r + (0.4f - s.r) * k);
                REQUIRE(o.b == s.b + (1.0f - s.b) * k);
                REQUIRE(o.a == 3.0f);  // the nearer depth
            }
        }
    // A tilted normal moves the sample: some visible pixel must differ from the
    // unrefracted blend.
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) normals.at(x, y) = {0.9f, 0.5f, 0.8f, 1.0f};
    ColorTarget refracted(w, h);
    drawFullscreen(p, refracted, blend);
    int moved = 0;
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w / 2 - 2; ++x) moved += !(refracted.at(x, y) == out.at(x, y));
    CHECK(moved > 0);
}

TEST_CASE("blur: the pass kernel writes the per-pixel shader's bits", "[postprocess][blur]") {
    // Sizes that make the border clamp on every side, odd output widths and heights,
    // targets that are not source / ratio, sources smaller than the box.
    struct Case {
        int sw, sh, ow, oh, ratio, footprint;
        BlurTaps taps;
    };
    const Case c = GENERATE(Case{1280, 720, 640, 360, 2, 8, BlurTaps::Bilinear}, Case{70, 46, 35, 23, 2, 8, BlurTaps::Bilinear},
                            Case{71, 45, 37, 21, 2, 8, BlurTaps::Bilinear}, Case{64, 40, 16, 10, 4, 8, BlurTaps::Bilinear},
                            Case{33, 17, 9, 5, 4, 6, BlurTaps::Bilinear}, Case{50, 30, 25, 15, 2, 2, BlurTaps::Bilinear},
                            Case{40, 24, 20, 12, 2, 10, BlurTaps::Bilinear}, Case{3, 5, 1, 2, 2, 8, BlurTaps::Bilinear},
                            Case{1, 1, 1, 1, 2, 8, BlurTaps::Bilinear}, Case{20, 12, 31, 17, 2, 8, BlurTaps::Bilinear},
                            Case{70, 46, 35, 23, 2, 8, BlurTaps::Exact}, Case{71, 45, 24, 15, 3, 8, BlurTaps::Exact},
                            Case{33, 17, 33, 17, 1, 4, BlurTaps::Exact}, Case{2, 3, 1, 1, 2, 8, BlurTaps::Exact});
    CAPTURE(c.sw, c.sh, c.ow, c.oh, c.ratio, c.footprint, int(c.taps));
    ColorTarget src = randomImage(c.sw, c.sh, uint32_t(c.sw * 131 + c.sh));
    // Signed zeros, negatives and large values: the order of additions shows in them.
    src.at(0, 0) = {-0.0f, -3.5f, 1e20f, -1e-30f};
    if (c.sw > 2) src.at(c.sw - 1, c.sh - 1) = {-0.0f, 7e5f, -1e20f, 3.0f};
    // A NaN with a payload: every output it reaches must hold the one NaN.
    if (c.sw > 4) src.at(c.sw / 2, c.sh / 2).b = payloadNaN(0x2a);
    const BlurShader shader(Texture2D::viewOf(src), c.ratio, c.footprint, c.taps);
    ColorTarget fast(c.ow, c.oh), slow(c.ow, c.oh);
    fast.clear({9, 9, 9, 9});
    Pipeline p;
    const DrawStats fastStats = drawFullscreen(p, fast, shader);
    const DrawStats slowStats = drawFullscreenPerPixel(p, slow, shader);
    CHECK(std::memcmp(fast.texels().data(), slow.texels().data(), fast.texels().size() * sizeof(Rgba)) == 0);
    CHECK(fastStats.trianglesIn == slowStats.trianglesIn);
    CHECK(fastStats.trianglesRasterised == slowStats.trianglesRasterised);
    CHECK(fastStats.clipped == slowStats.clipped);
    CHECK(fastStats.tileEntries == slowStats.tileEntries);
    CHECK(fastStats.pixelsCovered == slowStats.pixelsCovered);
    CHECK(fastStats.pixelsShaded == slowStats.pixelsShaded);
}

TEST_CASE("blur: with a pixel trace bound the per-pixel path runs, with the same bits", "[postprocess][blur]") {
    const ColorTarget src = randomImage(48, 32, 4);
    const BlurShader shader(Texture2D::viewOf(src), 2, 8, BlurTaps::Bilinear);
    ColorTarget a(24, 16), b(24, 16);
    Pipeline p;
    drawFullscreen(p, a, shader);
    PixelTrace trace;
    trace.x = 5, trace.y = 7;
    p.setTrace(&trace);
    drawFullscreen(p, b, shader);
    p.setTrace(nullptr);
    REQUIRE(trace.fragments.size() == 1);
    const Rgba traced = trace.fragments[0].output;
    CHECK(std::memcmp(&traced, &a.at(5, 7), sizeof(Rgba)) == 0);
    CHECK(std::memcmp(a.texels().data(), b.texels().data(), a.texels().size() * sizeof(Rgba)) == 0);
}

namespace {

// The scalar shade path: the float instantiation called once per pixel.
template <class PS> ColorTarget perPixelFloat(const PS& ps, int w, int h) {
    ColorTarget out(w, h);
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
            const Vec4<float> c = ps(ScreenVaryings<float>{{float(x) + 0.5f, float(y) + 0.5f, 0.0f, 1.0f}});
            out.at(x, y) = oneNaN(Rgba{c.x, c.y, c.z, c.w});
        }
    return out;
}

bool sameBits(const ColorTarget& a, const ColorTarget& b) {
    return a.width() == b.width() && a.height() == b.height() &&
           std::memcmp(a.texels().data(), b.texels().data(), a.texels().size() * sizeof(Rgba)) == 0;
}

// A pass kernel against both shade paths through the rasteriser (SIMD) and the float
// shader per pixel (scalar), and its counters against the rasteriser's.
template <class PS> void checkKernel(const PS& ps, int w, int h) {
    ColorTarget fast(w, h), slow(w, h);
    fast.clear({9, 9, 9, 9});
    Pipeline p;
    const DrawStats fastStats = drawFullscreen(p, fast, ps);
    const DrawStats slowStats = drawFullscreenPerPixel(p, slow, ps);
    CHECK(sameBits(fast, slow));
    CHECK(sameBits(fast, perPixelFloat(ps, w, h)));
    CHECK(fastStats.tileEntries == slowStats.tileEntries);
    CHECK(fastStats.pixelsShaded == slowStats.pixelsShaded);
    CHECK(fastStats.trianglesRasterised == slowStats.trianglesRasterised);
}

// With a pixel trace bound the rasteriser runs, and its bits are the kernel's.
template <class PS> void checkTraceFallback(const PS& ps, int w, int h) {
    ColorTarget a(w, h), b(w, h);
    Pipeline p;
    drawFullscreen(p, a, ps);
    PixelTrace trace;
    trace.x = w / 3, trace.y = h / 2;
    p.setTrace(&trace);
    drawFullscreen(p, b, ps);
    p.setTrace(nullptr);
    REQUIRE(trace.fragments.size() == 1);
    const Rgba traced = trace.fragments[0].output;
    CHECK(std::memcmp(&traced, &a.at(w / 3, h / 2), sizeof(Rgba)) == 0);
    CHECK(sameBits(a, b));
}

struct PassSize {
    int w, h;    // target
    int iw, ih;  // full-resolution inputs (the target's size, or not: loadAt clamps)
};

}  // namespace

TEST_CASE("blend: the pass kernel writes the per-pixel shader's bits", "[postprocess][blend]") {
    const PassSize c = GENERATE(PassSize{1280, 720, 1280, 720}, PassSize{71, 45, 71, 45}, PassSize{33, 17, 33, 17},
                                PassSize{1, 1, 1, 1}, PassSize{40, 31, 37, 29}, PassSize{9, 7, 16, 12});
    CAPTURE(c.w, c.h, c.iw, c.ih);
    ColorTarget scene = randomImage(c.iw, c.ih, uint32_t(c.iw * 7 + c.ih));
    ColorTarget colour = randomImage(c.iw, c.ih, uint32_t(c.iw * 11 + c.ih));
    ColorTarget normals = randomImage(c.iw, c.ih, uint32_t(c.iw * 13 + c.ih));
    std::mt19937 rng(uint32_t(c.w));
    for (int y = 0; y < c.ih; ++y)
        for (int x = 0; x < c.iw; ++x) {
            scene.at(x, y).a = 2.0f + 8.0f * scene.at(x, y).a;
            colour.at(x, y).a = (rng() % 3 == 0) ? 1e30f : 1.0f + 9.0f * colour.at(x, y).a;  // some hidden
            if (rng() % 4 == 0) normals.at(x, y) = {0.5f, 0.5f, 1.0f, 1.0f};  // camera-facing: no offset
            if (rng() % 5 == 0) colour.at(x, y).a = scene.at(x, y).a;  // a tie: hidden
        }
    // NaN depth (a payload NaN: the copy must store the one NaN) and signed zeros.
    scene.at(0, 0) = {-0.0f, 0.25f, -1.0f, payloadNaN(0x1234)};
    if (c.iw > 3) scene.at(3, 0).g = payloadNaN(0x55);
    if (c.iw > 2) colour.at(1, 0) = {-0.0f, 0.5f, 0.5f, 0.0f};
    // Eight hidden pixels in a row, which the kernel copies as one lane block: its
    // NaNs must come out as the one NaN too.
    if (c.iw >= 16 && c.ih >= 2)
        for (int x = 8; x < 16; ++x) {
            colour.at(x, 1).a = 1e30f;
            if (x % 3 == 0) scene.at(x, 1) = {payloadNaN(0x31), -0.0f, payloadNaN(0x400001), payloadNaN(0x2)};
        }
    BlendShader blend{Texture2D::viewOf(scene), Texture2D::viewOf(colour), Texture2D::viewOf(normals)};
    const float a = 0.3f;
    blend.worldToView = glm::mat3(std::cos(a), 0.0f, -std::sin(a), 0.0f, 1.0f, 0.0f, std::sin(a), 0.0f, std::cos(a));
    blend.refraction = 0.2f;  // offsets of many texels: the bilinear sample clamps at the borders
    checkKernel(blend, c.w, c.h);
}

TEST_CASE("blend: outside sphereDrawn the kernel takes the background's alpha, with the per-pixel shader's bits",
          "[postprocess][blend]") {
    // The frame's promise: the sphere's colours hold the background outside a
    // rectangle, whose edges here fall inside lane blocks. A background nearer than the
    // scene (alpha 0.5 against 2..10) shows the sphere outside the rectangle too, so a
    // kernel that skipped those pixels, or read the wrong alpha, would differ.
    const PassSize c = GENERATE(PassSize{71, 45, 71, 45}, PassSize{1280, 720, 1280, 720}, PassSize{40, 31, 37, 29});
    const Rgba background = GENERATE(Rgba{0.0f, 0.0f, 0.0f, 1e30f}, Rgba{0.3f, 0.6f, 0.9f, 0.5f});
    CAPTURE(c.w, c.h, background.a);
    const ScreenRect drawn{13, 5, std::min(c.iw, 29), std::min(c.ih, 23)};
    ColorTarget scene = randomImage(c.iw, c.ih, 31), colour = randomImage(c.iw, c.ih, 32);
    const ColorTarget normals = randomImage(c.iw, c.ih, 33);
    for (int y = 0; y < c.ih; ++y)
        for (int x = 0; x < c.iw; ++x) {
            scene.at(x, y).a = 2.0f + 8.0f * scene.at(x, y).a;
            Rgba& t = colour.at(x, y);
            t = drawn.contains(x, y) ? Rgba{t.r, t.g, t.b, 1.0f + 9.0f * t.a} : background;
        }
    BlendShader blend{Texture2D::viewOf(scene), Texture2D::viewOf(colour), Texture2D::viewOf(normals)};
    blend.sphereDrawn = drawn;
    blend.sphereBackground = background;
    checkKernel(blend, c.w, c.h);
}

TEST_CASE("blend: with a pixel trace bound the per-pixel path runs, with the same bits", "[postprocess][blend]") {
    const ColorTarget scene = randomImage(24, 16, 21), colour = randomImage(24, 16, 22), normals = randomImage(24, 16, 23);
    checkTraceFallback(BlendShader{Texture2D::viewOf(scene), Texture2D::viewOf(colour), Texture2D::viewOf(normals)}, 24,
                       16);
}

TEST_CASE("depth of field: the pass kernel writes the per-pixel shader's bits", "[postprocess][dof]") {
    const PassSize c = GENERATE(PassSize{1280, 720, 1280, 720}, PassSize{71, 45, 71, 45}, PassSize{33, 17, 33, 17},
                                PassSize{1, 1, 1, 1}, PassSize{2, 3, 2, 3}, PassSize{40, 31, 37, 29},
                                PassSize{9, 7, 16, 12});
    const bool linear = GENERATE(false, true);
    CAPTURE(c.w, c.h, c.iw, c.ih, linear);
    ColorTarget sharp = randomImage(c.iw, c.ih, uint32_t(c.iw * 17 + c.ih));
    const ColorTarget blurred = randomImage(std::max(1, c.iw / 2), std::max(1, c.ih / 2), uint32_t(c.iw * 19 + c.ih));
    if (linear)
        for (int y = 0; y < c.ih; ++y)
            for (int x = 0; x < c.iw; ++x) sharp.at(x, y).a = 1.0f + 60.0f * sharp.at(x, y).a;
    sharp.at(0, 0) = {-0.0f, 2.0f, -1.0f, linear ? 3.0f : 0.5f};  // out-of-range colour: saturate clamps
    if (c.iw > 2) sharp.at(2, 0).b = payloadNaN(0x777);               // stored as the one NaN
    DepthOfFieldShader dof{Texture2D::viewOf(sharp), Texture2D::viewOf(blurred)};
    if (!linear) dof.nearZ = 0.1f, dof.farZ = 100.0f;
    checkKernel(dof, c.w, c.h);
}

TEST_CASE("depth of field: with a pixel trace bound the per-pixel path runs, with the same bits",
          "[postprocess][dof]") {
    const ColorTarget sharp = randomImage(24, 16, 31), blurred = randomImage(12, 8, 32);
    checkTraceFallback(DepthOfFieldShader{Texture2D::viewOf(sharp), Texture2D::viewOf(blurred)}, 24, 16);
}

namespace {

// The one-buffer stage view as it was drawn before TextureLoadPS: the texture shader on a
// quad over the whole target, point sampled with clamp, RGB written over an opaque clear.
ColorTarget quadView(const ColorTarget& buffer) {
    ColorTarget view(buffer.width(), buffer.height());
    view.clear({0.0f, 0.0f, 0.0f, 1.0f});
    std::vector<MeshVertex> quad(4);
    quad[0].position = {-1, -1, 0}, quad[0].uv = {0, 1};
    quad[1].position = {1, -1, 0}, quad[1].uv = {1, 1};
    quad[2].position = {1, 1, 0}, quad[2].uv = {1, 0};
    quad[3].position = {-1, 1, 0}, quad[3].uv = {0, 0};
    const std::vector<uint32_t> indices = {0, 1, 2, 0, 2, 3};
    PipelineState st;
    st.raster.cull = CullMode::None;
    st.depth = {DepthFunc::Always, false};
    st.blend.writeMask = kWriteRGB;
    TextureShaderPS ps;
    ps.texture = Texture2D::viewOf(buffer);
    ps.sampler = Sampler::make(Filter::Point, AddressMode::Clamp);
    Pipeline p;
    p.draw(Targets{&view, nullptr}, st, quad, indices, TextureShaderVS{}, ps);
    return view;
}

}  // namespace

TEST_CASE("texture load: the one-buffer view is the texture shader's quad, bit for bit", "[postprocess][view]") {
    const PassSize c = GENERATE(PassSize{1280, 720, 1280, 720}, PassSize{1920, 1080, 1920, 1080},
                                PassSize{3840, 2160, 3840, 2160}, PassSize{71, 45, 71, 45}, PassSize{33, 17, 33, 17},
                                PassSize{1, 1, 1, 1}, PassSize{2, 3, 2, 3}, PassSize{640, 1, 640, 1});
    CAPTURE(c.w, c.h);
    ColorTarget buffer = randomImage(c.w, c.h, uint32_t(c.w * 23 + c.h));
    // Bits the copy must keep or fix as the quad's output merger does: -0, a payload
    // NaN, Inf, a denormal.
    buffer.at(0, 0) = {-0.0f, payloadNaN(0x99), std::numeric_limits<float>::infinity(), 0.5f};
    buffer.at(c.w - 1, c.h - 1) = {1e-40f, -1e30f, -0.0f, payloadNaN(0x3)};
    const TextureLoadPS load{Texture2D::viewOf(buffer)};
    const ColorTarget quad = quadView(buffer);
    ColorTarget fast(c.w, c.h), slow(c.w, c.h);
    fast.clear({9, 9, 9, 9});
    Pipeline p;
    drawFullscreen(p, fast, load);
    drawFullscreenPerPixel(p, slow, load);
    CHECK(sameBits(fast, quad));
    CHECK(sameBits(slow, quad));
    // A target of another size is not a copy: the kernel declines and writes nothing.
    ColorTarget other(c.w + 1, c.h);
    other.clear({9, 9, 9, 9});
    CHECK_FALSE(load.drawTarget(other));
    CHECK(other.at(0, 0).r == 9.0f);
}
