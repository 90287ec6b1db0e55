// Fixed-function state of a draw: viewport, rasteriser and output-merger state,
// and the counters a draw reports. Run-time values only; what shapes the inner
// loops (the stage types, the varying count) is a template parameter of draw().
#pragma once

#include <cstdint>
#include <limits>
#include <optional>

#include "raster/target.hpp"

namespace ts {

struct PixelTrace;

enum class CullMode { None, Front, Back };
enum class DepthFunc { Always, Less, LessEqual };
enum class BlendMode { Opaque, Alpha };
// Scalar calls the float instantiation of the pixel shader one pixel at a time (the
// reference build and the one to step through in gdb); Simd calls the FloatV one on
// 4x2 blocks. Both give bit-identical images.
enum class ShadePath { Simd, Scalar };

enum WriteMask : uint8_t { kWriteR = 1, kWriteG = 2, kWriteB = 4, kWriteA = 8, kWriteRGB = 7, kWriteAll = 15 };

// A pixel rectangle, half-open [x0, x1) x [y0, y1); empty when x0 >= x1 or y0 >= y1.
struct ScreenRect {
    int x0 = 0, y0 = 0, x1 = 0, y1 = 0;

    friend bool operator==(const ScreenRect&, const ScreenRect&) = default;
    bool empty() const { return x0 >= x1 || y0 >= y1; }
    bool contains(int x, int y) const { return x >= x0 && x < x1 && y >= y0 && y < y1; }
    // The smallest rectangle holding both; an empty one adds nothing.
    ScreenRect united(const ScreenRect& o) const {
        if (o.empty()) return *this;
        if (empty()) return o;
        return {x0 < o.x0 ? x0 : o.x0, y0 < o.y0 ? y0 : o.y0, x1 > o.x1 ? x1 : o.x1, y1 > o.y1 ? y1 : o.y1};
    }
    // The pixels in both (empty when they do not overlap).
    ScreenRect intersected(const ScreenRect& o) const {
        return {x0 > o.x0 ? x0 : o.x0, y0 > o.y0 ? y0 : o.y0, x1 < o.x1 ? x1 : o.x1, y1 < o.y1 ? y1 : o.y1};
    }
};

// Every pixel of any target: a rectangle that promises nothing about where a draw did
// not reach (BlendShader::sphereDrawn's default).
inline constexpr ScreenRect kEveryPixel{0, 0, std::numeric_limits<int>::max(), std::numeric_limits<int>::max()};

// D3D11_VIEWPORT; origin and size in pixels (integers: no pass of ours needs more).
struct Viewport {
    int x = 0, y = 0, width = 0, height = 0;
    float minDepth = 0.0f, maxDepth = 1.0f;
};

struct RasterState {
    CullMode cull = CullMode::Back;
    // D3D11 default FrontCounterClockwise = FALSE: a triangle that winds clockwise as
    // seen on screen is front-facing. The viewport's y flip changes coordinates, not
    // the picture, so a mesh wound counter-clockwise seen from outside (GLM's and
    // OpenGL's convention, and our scene's meshes) is front only with this set true.
    bool frontCounterClockwise = false;
};

// Speed-for-accuracy knobs of the fixed-function stages. The defaults are D3D11's
// exact behaviour; anything else trades accuracy for speed or study and is named
// here so the study tool can measure it (README, "Speed for accuracy").
struct RasterKnobs {
    int subpixelBits = 8;        // D3D11: 8. Fewer snaps vertices to a coarser grid.
    bool affineVaryings = false; // D3D11: perspective-correct. true = screen-space linear.

    friend bool operator==(const RasterKnobs&, const RasterKnobs&) = default;
};

struct DepthState {
    DepthFunc func = DepthFunc::Less;
    bool write = true;
};

struct BlendState {
    BlendMode mode = BlendMode::Opaque;
    uint8_t writeMask = kWriteAll;
};

// What a draw binds: a colour target, a depth target, or both. Either may be null.
// The clear values are the draw's load actions: set, the target is cleared to that
// value as the draw begins, as by Pipeline::clear just before it, but tile by tile in
// the tile loop (raster/clears.hpp says why). That pays where the draw covers much of
// the target (B5: the lit pass 28.9-31.1 -> 26.3-27.0 ms on 1 thread, the floor
// first); where it covers little, a tile's rows are short strided writes, slower than
// Pipeline::clear's whole rows (the magic sphere's passes 2.3 -> 2.7 ms, B1 +3%).
//
// storeDepth is the draw's store action for depth. Discard says no one reads this
// depth after the draw (B1's, the magic sphere's): a draw that also clears depth and
// whose tiles cover the target then keeps each tile's depth in a tile-sized buffer of
// the task shading it, in that core's cache, and never writes it to the target. After
// such a draw the depth target holds what it held before or the draw's depth,
// whichever path ran; read it and you read a stale buffer, as in D3D's DiscardView.
enum class DepthStore { Keep, Discard };

// The colour target is RGBA32F (`color`) or R8G8B8A8_UNORM (`colorRgba8`), at most one
// of them. A triangle draw shades an RGBA8 target's tile in float and converts it as it
// stores the tile, which is what D3D's per-write conversion gives: an opaque write
// replaces the value, and a blend reads the converted one (the output merger converts
// after blending into such a tile). Lines and points write RGBA32F only.
struct Targets {
    ColorTarget* color = nullptr;
    DepthTarget* depth = nullptr;
    std::optional<Rgba> clearColor = std::nullopt;
    std::optional<float> clearDepth = std::nullopt;
    DepthStore storeDepth = DepthStore::Keep;
    Rgba8Target* colorRgba8 = nullptr;

    bool hasColor() const { return color || colorRgba8; }
};

// The pixels of the bound targets; at least one is bound, and when more are they
// agree in size (resolveViewport checks them).
inline ScreenRect wholeTarget(const Targets& targets) {
    if (targets.color) return {0, 0, targets.color->width(), targets.color->height()};
    if (targets.colorRgba8) return {0, 0, targets.colorRgba8->width(), targets.colorRgba8->height()};
    return {0, 0, targets.depth->width(), targets.depth->height()};
}

struct PipelineState {
    Viewport viewport;  // width == 0 means "the whole bound target"
    RasterState raster;
    DepthState depth;
    BlendState blend;
    ShadePath path = ShadePath::Simd;
    PixelTrace* trace = nullptr;  // pixel history (raster/trace.hpp); costs one test per lane block
};

// Counters of one draw; summed per task and then added, so they are deterministic.
struct DrawStats {
    uint64_t verticesShaded = 0;
    uint64_t trianglesIn = 0;
    uint64_t droppedNonFinite = 0;   // a position with NaN or Inf
    uint64_t clippedAway = 0;        // wholly outside one clip plane
    uint64_t clipped = 0;            // crossed a plane and was cut
    uint64_t culledBackFace = 0;     // by the cull mode, after snapping
    uint64_t culledZeroArea = 0;     // zero area after snapping
    uint64_t trianglesRasterised = 0;
    uint64_t tileEntries = 0;        // (triangle, tile) pairs binned
    uint64_t pixelsCovered = 0;      // samples inside a triangle, before the depth test
    uint64_t pixelsShaded = 0;       // passed the depth test and reached the pixel stage
    // What the draw paid for beyond the vertex and pixel stages ("model only what a
    // scene requires"): zero unless the draw had that stage.
    uint64_t hullPatches = 0;          // patches through the hull stage
    uint64_t domainPoints = 0;         // domain-stage invocations
    uint64_t geometryInvocations = 0;  // geometry-stage invocations (input primitives)
    // Floats interpolated for each shaded pixel: the varyings after svPosition that the
    // vertex (domain, geometry) stage hands on, none of which the pixel stage ignores
    // (tests/test_stage_costs.cpp). The most of any draw summed in.
    uint64_t varyingsPerPixel = 0;
    uint64_t varyingsInterpolated = 0;  // pixelsShaded x varyingsPerPixel, summed over draws
    // Holds every pixel the draw may have written, in any bound target: the union of
    // the pixel boxes (clipped to the scissor) of the primitives that reached the
    // rasteriser. A pixel outside it kept its value. A union does not depend on the
    // order it is taken in, so it is the same for every thread count. Lets a later pass
    // know where a draw left something other than what was there (stages/shadow_shader.hpp).
    ScreenRect written;
    // The same union without the draw's load clears: `written` when the draw clears
    // nothing. A pixel outside it holds the clear value of a draw that cleared, and
    // tells a later pass it need not read there (stages/blend_shader.hpp).
    ScreenRect drawn;

    DrawStats& operator+=(const DrawStats& o);
};

inline DrawStats& DrawStats::operator+=(const DrawStats& o) {
    verticesShaded += o.verticesShaded;
    trianglesIn += o.trianglesIn;
    droppedNonFinite += o.droppedNonFinite;
    clippedAway += o.clippedAway;
    clipped += o.clipped;
    culledBackFace += o.culledBackFace;
    culledZeroArea += o.culledZeroArea;
    trianglesRasterised += o.trianglesRasterised;
    tileEntries += o.tileEntries;
    pixelsCovered += o.pixelsCovered;
    pixelsShaded += o.pixelsShaded;
    hullPatches += o.hullPatches;
    domainPoints += o.domainPoints;
    geometryInvocations += o.geometryInvocations;
    varyingsPerPixel = varyingsPerPixel > o.varyingsPerPixel ? varyingsPerPixel : o.varyingsPerPixel;
    varyingsInterpolated += o.varyingsInterpolated;
    written = written.united(o.written);
    drawn = drawn.united(o.drawn);
    return *this;
}

}  // namespace ts
