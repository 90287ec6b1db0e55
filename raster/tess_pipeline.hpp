// Tessellation draws: vertex -> hull -> fixed-function tessellator -> domain -> raster.
// Sits beside pipeline.hpp and in front of Pipeline::drawTransformed, which does
// everything after the domain stage; Pipeline::draw is untouched, so a draw that
// names no hull or domain stage pays nothing for them.
// Contract: output order is patch order, then the tessellator's order within a patch;
// every parallel loop writes disjoint pre-sized slots, so the image and the counters
// are bit-identical for any thread count. A patch whose factors cull it (any edge
// factor <= 0 or NaN, D3D11.3 spec 11.7.12) reaches neither the domain stage nor
// the rasteriser, and is counted.
#pragma once

#include <chrono>
#include <concepts>
#include <cstdint>
#include <cstring>
#include <limits>
#include <span>
#include <type_traits>
#include <utility>
#include <vector>

#include <tbb/blocked_range.h>

#include "raster/parallel.hpp"

#include "raster/check.hpp"
#include "raster/pipeline.hpp"
#include "raster/tessellator.hpp"

namespace ts {

// [domain] of the hull shader (spec 11.5). Isolines are not modelled: no pass of the
// scene draws lines through the tessellator.
enum class TessDomain { Tri, Quad };

// The hull stage is one struct holding both of D3D11's hull functions and the
// compile-time attributes of the hull shader:
//
//   struct MyHull {
//       static constexpr TessDomain kDomain = TessDomain::Quad;             // [domain]
//       static constexpr Partitioning kPartitioning = Partitioning::Integer; // [partitioning]
//       static constexpr OutputTopology kOutputTopology = OutputTopology::TriangleCW;
//       static constexpr int kOutputControlPoints = 4;                    // [outputcontrolpoints]
//       // Control-point phase: one call per output control point (SV_OutputControlPointID).
//       HSOut controlPoint(std::span<const VSOut> inputPatch, uint32_t controlPointId) const;
//       // Patch-constant phase, after all control points of the patch: the tess
//       // factors (QuadTessFactors or TriTessFactors, matching kDomain), or a struct
//       // that carries them in a member named `factors` beside other constants.
//       Constants patchConstant(std::span<const VSOut> inputPatch, std::span<const HSOut> outputPatch) const;
//   };
//
// The domain stage is called once per domain point the tessellator emits:
//   V<float> operator()(std::span<const HSOut> outputPatch, const Constants&, const DomainPoint&) const;
// SV_PrimitiveID is not passed to either stage: no shader of the scene reads it.
template <class HS>
concept HullAttributes = requires {
    { HS::kDomain } -> std::convertible_to<TessDomain>;
    { HS::kPartitioning } -> std::convertible_to<Partitioning>;
    { HS::kOutputTopology } -> std::convertible_to<OutputTopology>;
    { HS::kOutputControlPoints } -> std::convertible_to<int>;
};

// What a tessellated draw did, beside the DrawStats of its rasterisation.
struct TessStats {
    uint64_t patches = 0;        // patches submitted
    uint64_t culledPatches = 0;  // culled by their factors: no domain points, no triangles
    uint64_t domainPoints = 0;   // domain-stage invocations
    uint64_t triangles = 0;      // triangles the tessellator emitted (before clipping/culling)
    // Wall-clock time of each phase of the draw; each phase is one parallel loop, so
    // the times add up to the draw's time.
    double hullSeconds = 0;         // vertex stage on control points + both hull phases
    double tessellatorSeconds = 0;  // the fixed-function tessellator
    double domainSeconds = 0;       // domain stage, and assembling the index list
    double rasterSeconds = 0;       // drawTransformed: clip, setup, bin, tiles
};

// Memory a tessellated draw keeps between draws (per-patch point lists, the domain
// stage's output), typed by the stages' records. drawPatches keeps it in the
// pipeline's drawScratch() unless it is given another.
using TessScratch = ScratchSlots;

namespace detail {

template <class Constants> const auto& tessFactorsOf(const Constants& c) {
    if constexpr (std::is_same_v<Constants, QuadTessFactors> || std::is_same_v<Constants, TriTessFactors>)
        return c;
    else
        return c.factors;
}

// What produced a patch slot's TessellatedPatch: the tessellator is a pure function
// of the factors (compared as bits), the partitioning and the topology, so a slot
// whose inputs are the last draw's keeps its points and indices (a steady frame then
// neither re-tessellates nor allocates).
struct TessMemo {
    float factors[6];  // QuadTessFactors or TriTessFactors, as bytes
    Partitioning mode;
    OutputTopology topology;
    bool valid = false;
    bool alive = false;
    template <class Factors> bool same(const Factors& f, Partitioning m, OutputTopology t) const {
        static_assert(sizeof(Factors) <= sizeof(factors));
        return valid && mode == m && topology == t && std::memcmp(factors, &f, sizeof(Factors)) == 0;
    }
    template <class Factors> void set(const Factors& f, Partitioning m, OutputTopology t, bool a) {
        std::memcpy(factors, &f, sizeof(Factors));
        mode = m, topology = t, valid = true, alive = a;
    }
};

template <class VSOut, class HSOut, class Constants, class Out> struct TessBuffers {
    std::vector<VSOut> vsOut;
    std::vector<HSOut> hsOut;
    std::vector<Constants> constants;
    std::vector<TessellatedPatch> patches;  // kept: each keeps its capacity across draws
    std::vector<uint8_t> alive;             // not vector<bool>: written from parallel tasks
    std::vector<TessMemo> memo;             // what each slot of `patches` was made from
    std::vector<size_t> pointBase, indexBase;
    std::vector<Out> vertices;
    std::vector<uint32_t> indices;
};

}  // namespace detail

template <class ControlPointIn, class VS, class HS, class DS, class PS>
DrawStats drawPatches(Pipeline& pipeline, const Targets& targets, const PipelineState& state,
                      std::span<const ControlPointIn> controlPoints, int controlPointsPerPatch, const VS& vs,
                      const HS& hs, const DS& ds, const PS& ps, TessStats* tessStats = nullptr,
                      TessScratch* scratch = nullptr) {
    static_assert(HullAttributes<HS>, "the hull stage needs kDomain, kPartitioning, kOutputTopology and "
                                      "kOutputControlPoints (see tess_pipeline.hpp)");
    // D3D11 allows 1..32 control points per patch, in and out (spec 11.3).
    constexpr int N = HS::kOutputControlPoints;
    static_assert(N >= 1 && N <= 32, "kOutputControlPoints must be in 1..32");
    using VSOut = std::invoke_result_t<const VS&, const ControlPointIn&>;
    using HSOut = decltype(hs.controlPoint(std::span<const VSOut>(), uint32_t(0)));
    using Constants = decltype(hs.patchConstant(std::span<const VSOut>(), std::span<const HSOut>()));
    using Factors = std::remove_cvref_t<decltype(detail::tessFactorsOf(std::declval<const Constants&>()))>;
    using Out = std::invoke_result_t<const DS&, std::span<const HSOut>, const Constants&, const DomainPoint&>;
    static_assert(HS::kDomain == TessDomain::Quad ? std::is_same_v<Factors, QuadTessFactors>
                                                  : std::is_same_v<Factors, TriTessFactors>,
                  "the patch constants' tess factors do not match the hull stage's kDomain");

    TS_CHECK(controlPointsPerPatch >= 1 && controlPointsPerPatch <= 32,
             "controlPointsPerPatch " << controlPointsPerPatch << " outside 1..32");
    TS_CHECK(controlPoints.size() % size_t(controlPointsPerPatch) == 0,
             controlPoints.size() << " control points do not make whole patches of " << controlPointsPerPatch);
    const size_t cpp = size_t(controlPointsPerPatch);
    const size_t patchCount = controlPoints.size() / cpp;

    if (!scratch) scratch = &pipeline.drawScratch();
    auto& buf = scratch->get<detail::TessBuffers<VSOut, HSOut, Constants, Out>>();

    TessStats stats;
    stats.patches = patchCount;
    // Times a phase only when asked: a draw without a TessStats reads no clock.
    auto phase = [&](double TessStats::*seconds, auto&& body) {
        if (!tessStats) {
            body();
            return;
        }
        const auto start = std::chrono::steady_clock::now();
        body();
        stats.*seconds += std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    };

    // Vertex stage on every control point, then the hull's two phases per patch.
    phase(&TessStats::hullSeconds, [&] {
        buf.vsOut.resize(controlPoints.size());
        parallelFor(tbb::blocked_range<size_t>(0, controlPoints.size(), 1024), [&](const auto& r) {
            for (size_t i = r.begin(); i != r.end(); ++i) buf.vsOut[i] = vs(controlPoints[i]);
        });
        buf.hsOut.resize(patchCount * N);
        buf.constants.resize(patchCount);
        parallelFor(tbb::blocked_range<size_t>(0, patchCount, 64), [&](const auto& r) {
            for (size_t p = r.begin(); p != r.end(); ++p) {
                const std::span<const VSOut> inputPatch(buf.vsOut.data() + p * cpp, cpp);
                for (int id = 0; id < N; ++id)
                    buf.hsOut[p * N + size_t(id)] = hs.controlPoint(inputPatch, uint32_t(id));
                buf.constants[p] = hs.patchConstant(inputPatch, std::span<const HSOut>(buf.hsOut.data() + p * N, N));
            }
        });
    });

    phase(&TessStats::tessellatorSeconds, [&] {
        if (buf.patches.size() < patchCount) {
            buf.patches.resize(patchCount);
            buf.memo.resize(patchCount);
        }
        buf.alive.resize(patchCount);
        parallelFor(tbb::blocked_range<size_t>(0, patchCount, 1), [&](const auto& r) {
            for (size_t p = r.begin(); p != r.end(); ++p) {
                const auto& factors = detail::tessFactorsOf(buf.constants[p]);
                detail::TessMemo& memo = buf.memo[p];
                if (!memo.same(factors, HS::kPartitioning, HS::kOutputTopology)) {
                    bool alive;
                    if constexpr (HS::kDomain == TessDomain::Quad)
                        alive = tessellateQuad(factors, HS::kPartitioning, HS::kOutputTopology, buf.patches[p]);
                    else
                        alive = tessellateTri(factors, HS::kPartitioning, HS::kOutputTopology, buf.patches[p]);
                    memo.set(factors, HS::kPartitioning, HS::kOutputTopology, alive);
                }
                buf.alive[p] = memo.alive ? 1 : 0;
            }
        });
    });

    // Where each patch's points and indices go in the draw's vertex and index lists:
    // patch order, which is what makes the output independent of scheduling.
    buf.pointBase.resize(patchCount);
    buf.indexBase.resize(patchCount);
    size_t points = 0, indices = 0;
    for (size_t p = 0; p < patchCount; ++p) {
        buf.pointBase[p] = points;
        buf.indexBase[p] = indices;
        points += buf.patches[p].points.size();
        indices += buf.patches[p].indices.size();
        stats.culledPatches += buf.alive[p] ? 0 : 1;
    }
    TS_CHECK(points <= std::numeric_limits<uint32_t>::max(),
             points << " domain points overflow 32-bit indices: split the draw");
    stats.domainPoints = points;
    stats.triangles = indices / 3;

    phase(&TessStats::domainSeconds, [&] {
        buf.vertices.resize(points);
        buf.indices.resize(indices);
        // Nested loops: over patches, and over each patch's points, so that a draw of a
        // few big patches (the cube: 6) still fills every thread.
        parallelFor(size_t(0), patchCount, [&](size_t p) {
            const TessellatedPatch& patch = buf.patches[p];
            const std::span<const HSOut> outputPatch(buf.hsOut.data() + p * N, N);
            const Constants& constants = buf.constants[p];
            Out* out = buf.vertices.data() + buf.pointBase[p];
            parallelFor(tbb::blocked_range<size_t>(0, patch.points.size(), 512), [&](const auto& r) {
                for (size_t i = r.begin(); i != r.end(); ++i) out[i] = ds(outputPatch, constants, patch.points[i]);
            });
            const uint32_t base = uint32_t(buf.pointBase[p]);
            uint32_t* idx = buf.indices.data() + buf.indexBase[p];
            for (size_t i = 0; i < patch.indices.size(); ++i) idx[i] = patch.indices[i] + base;
        });
    });

    DrawStats drawStats;
    phase(&TessStats::rasterSeconds, [&] {
        drawStats = pipeline.drawTransformed<Out>(targets, state, std::span<const Out>(buf.vertices),
                                                  std::span<const uint32_t>(buf.indices), ps);
    });
    drawStats.verticesShaded = controlPoints.size();  // vertex-stage invocations: one per control point
    drawStats.hullPatches = stats.patches;
    drawStats.domainPoints = stats.domainPoints;
    if (tessStats) *tessStats = stats;
    return drawStats;
}

template <class ControlPointIn, class VS, class HS, class DS, class PS>
DrawStats drawPatches(Pipeline& pipeline, const Targets& targets, const PipelineState& state,
                      const std::vector<ControlPointIn>& controlPoints, int controlPointsPerPatch, const VS& vs,
                      const HS& hs, const DS& ds, const PS& ps, TessStats* tessStats = nullptr,
                      TessScratch* scratch = nullptr) {
    return drawPatches(pipeline, targets, state, std::span<const ControlPointIn>(controlPoints),
                       controlPointsPerPatch, vs, hs, ds, ps, tessStats, scratch);
}

}  // namespace ts
