// The geometry stage: one functor call per input primitive, appending vertices to a
// point, line-strip or triangle-strip stream (D3D11.3 spec 13). Sits between the
// vertex stage and rasterisation: strips are expanded to lists here, and primitive
// i's output precedes primitive i+1's in the rasterisers' submission order.
#pragma once

#include <algorithm>
#include <array>
#include <cstdint>
#include <span>
#include <type_traits>
#include <vector>

#include <tbb/blocked_range.h>

#include "raster/parallel.hpp"

#include "raster/check.hpp"
#include "raster/line_raster.hpp"
#include "raster/pipeline.hpp"
#include "raster/state.hpp"
#include "raster/varyings.hpp"

namespace ts {

// Input primitive (HLSL point / line / triangle / triangleadj); the value is its
// vertex count. With adjacency, D3D11 order: 0, 2, 4 are the triangle, 1 is the
// vertex across edge 0-2, 3 across 2-4, 5 across 4-0.
enum class GsInput { Point = 1, Line = 2, Triangle = 3, TriangleAdj = 6 };
// Output stream (HLSL PointStream / LineStream / TriangleStream).
enum class GsTopology { PointList, LineStrip, TriangleStrip };

inline constexpr int gsInputVertices(GsInput in) { return int(in); }
inline constexpr int gsPrimitiveVertices(GsTopology t) {
    return t == GsTopology::PointList ? 1 : t == GsTopology::LineStrip ? 2 : 3;
}

// D3D11: one invocation outputs at most 1024 32-bit scalars (maxvertexcount times
// the output record's size), and maxvertexcount itself is at most 1024.
inline constexpr int kGsMaxOutputScalars = 1024;
template <class Out> inline constexpr int kGsMaxVerticesFor = kGsMaxOutputScalars / VaryingTraits<Out>::kFloats;

template <class Out, GsTopology T> class GsStream;

// A geometry shader declares, HLSL-like:
//   using Out = MyVaryings<float>;                      // the stream's record
//   static constexpr GsInput kInput = GsInput::Triangle;
//   static constexpr GsTopology kOutput = GsTopology::LineStrip;
//   static constexpr int kMaxVertexCount = 4;           // [maxvertexcount(4)]
//   void operator()(const std::array<VSOut, 3>& in, uint32_t primitiveId,
//                   GsStream<Out, kOutput>& stream) const;
// gsDeclarationValid says whether the declaration is within D3D11's limits.
template <class GS> constexpr bool gsDeclarationValid() {
    return GS::kMaxVertexCount >= 1 && GS::kMaxVertexCount <= kGsMaxOutputScalars &&
           GS::kMaxVertexCount * VaryingTraits<typename GS::Out>::kFloats <= kGsMaxOutputScalars;
}

// The stream one invocation appends to. Strips are expanded as they grow: a line
// strip's k-th vertex (k >= 1) closes line (k-1, k); a triangle strip's k-th vertex
// (k >= 2) closes triangle i = k - 2 as (i, i+1, i+2) for even i and (i+1, i, i+2)
// for odd i, so every triangle keeps the winding of the first (the D3D11 triangle-strip
// order of the input assembler, which the GS output stream shares).
// Appends past the declared maximum are dropped and counted, as D3D11 ends the
// invocation there.
template <class Out, GsTopology T> class GsStream {
public:
    static constexpr GsTopology kTopology = T;

    GsStream(std::vector<Out>& output, int maxVertices) : out_(&output), max_(maxVertices) {}

    void append(const Out& v) {
        if (emitted_ >= max_) {
            ++dropped_;
            return;
        }
        ++emitted_;
        if constexpr (T == GsTopology::PointList) {
            out_->push_back(v);
        } else if constexpr (T == GsTopology::LineStrip) {
            if (strip_ >= 1) {
                out_->push_back(prev_[1]);
                out_->push_back(v);
            }
        } else {
            if (strip_ >= 2) {
                const bool odd = ((strip_ - 2) & 1) != 0;
                out_->push_back(odd ? prev_[1] : prev_[0]);
                out_->push_back(odd ? prev_[0] : prev_[1]);
                out_->push_back(v);
            }
        }
        prev_[0] = prev_[1];
        prev_[1] = v;
        ++strip_;
    }

    // HLSL RestartStrip: the next append starts a new strip.
    void restartStrip() { strip_ = 0; }

    // The pipeline's side: a new invocation starts a new strip and a new budget.
    void beginInvocation() {
        emitted_ = 0;
        strip_ = 0;
    }
    uint64_t dropped() const { return dropped_; }

private:
    std::vector<Out>* out_;
    int max_;
    int emitted_ = 0, strip_ = 0;
    Out prev_[2]{};  // the strip's last two vertices, oldest first
    uint64_t dropped_ = 0;
};

struct GsStats {
    uint64_t invocations = 0;      // input primitives
    uint64_t verticesDropped = 0;  // appended past kMaxVertexCount
    uint64_t primitivesOut = 0;    // points, lines or triangles after strip expansion

    GsStats& operator+=(const GsStats& o) {
        invocations += o.invocations;
        verticesDropped += o.verticesDropped;
        primitivesOut += o.primitivesOut;
        return *this;
    }
};

// The stage's output: a flat list (1, 2 or 3 vertices per primitive), primitive
// order kept: primitive i's output precedes primitive i+1's.
template <class Out> struct GsOutput {
    GsTopology topology;
    std::vector<Out> vertices;
    GsStats stats;
};

inline constexpr size_t kGsChunkPrimitives = 256;

// Runs the geometry stage over shaded vertices. `indices` holds gsInputVertices(kInput)
// indices per primitive; empty means the vertices in order. Parallel over chunks of
// primitives, each into its own buffer; buffers are concatenated in chunk order.
template <class GS, class In>
GsOutput<typename GS::Out> runGeometryStage(const GS& gs, std::span<const In> vertices,
                                            std::span<const uint32_t> indices) {
    using Out = typename GS::Out;
    constexpr int N = gsInputVertices(GS::kInput);
    constexpr GsTopology T = GS::kOutput;
    static_assert(gsDeclarationValid<GS>(),
                  "kMaxVertexCount must be 1..1024 and kMaxVertexCount * output floats <= 1024 (D3D11)");
    static_assert(std::is_invocable_v<const GS&, const std::array<In, size_t(N)>&, uint32_t, GsStream<Out, T>&>,
                  "the GS must take (const std::array<In, kInput vertices>&, uint32_t, GsStream<Out, kOutput>&)");
    (void)VaryingTraits<Out>::kFloats;  // Out must be a varying record

    TS_CHECK(indices.size() % size_t(N) == 0, "index count " << indices.size() << " is not a multiple of " << N);
    for (uint32_t index : indices)
        TS_CHECK(index < vertices.size(), "index " << index << " >= vertex count " << vertices.size());
    const size_t count = indices.empty() ? vertices.size() / size_t(N) : indices.size() / size_t(N);
    const size_t chunkCount = (count + kGsChunkPrimitives - 1) / kGsChunkPrimitives;
    std::vector<std::vector<Out>> chunkOut(chunkCount);
    std::vector<GsStats> chunkStats(chunkCount);

    parallelFor(size_t(0), chunkCount, [&](size_t c) {
        std::vector<Out>& out = chunkOut[c];
        out.reserve(kGsChunkPrimitives * size_t(GS::kMaxVertexCount));
        GsStream<Out, T> stream(out, GS::kMaxVertexCount);
        const size_t first = c * kGsChunkPrimitives, last = std::min(count, first + kGsChunkPrimitives);
        std::array<In, size_t(N)> prim;
        for (size_t p = first; p < last; ++p) {
            for (int i = 0; i < N; ++i)
                prim[size_t(i)] = vertices[indices.empty() ? p * N + size_t(i) : indices[p * N + size_t(i)]];
            stream.beginInvocation();
            gs(prim, uint32_t(p), stream);
        }
        chunkStats[c].invocations = last - first;
        chunkStats[c].verticesDropped = stream.dropped();
        chunkStats[c].primitivesOut = out.size() / size_t(gsPrimitiveVertices(T));
    });

    GsOutput<Out> result{T, {}, {}};
    std::vector<size_t> offset(chunkCount + 1, 0);
    for (size_t c = 0; c < chunkCount; ++c) {
        offset[c + 1] = offset[c] + chunkOut[c].size();
        result.stats += chunkStats[c];
    }
    result.vertices.resize(offset.back());
    parallelFor(size_t(0), chunkCount, [&](size_t c) {
        std::copy(chunkOut[c].begin(), chunkOut[c].end(), result.vertices.begin() + std::ptrdiff_t(offset[c]));
    });
    return result;
}

struct GeometryDrawStats {
    GsInput input = GsInput::Triangle;
    uint64_t verticesShaded = 0;
    GsStats gs;
    DrawStats triangles;  // Pipeline::drawTransformed, when the stream makes triangles
    LineStats lines;      // the line rasteriser, for line and point streams

    // One DrawStats for callers that want the usual counters: the vertex count, the
    // input primitives as trianglesIn only when they are triangles, and the pixel,
    // clip and tile counters of whichever rasteriser ran.
    DrawStats summary() const {
        DrawStats s = triangles;
        s += lines.draw;
        s.verticesShaded = verticesShaded;
        s.geometryInvocations = gs.invocations;
        if (input == GsInput::Triangle || input == GsInput::TriangleAdj) s.trianglesIn = gs.invocations;
        return s;
    }
};

// The draw with a geometry stage: vertex stage (parallel over vertices) -> geometry
// stage (parallel over chunks of primitives, order kept) -> triangles to
// Pipeline::drawTransformed, lines and points to the line rasteriser.
template <class In, class VS, class GS, class PS>
GeometryDrawStats drawGeometry(Pipeline& pipeline, LineRasteriser& lineRaster, const Targets& targets,
                               const PipelineState& state, std::span<const In> vertices,
                               std::span<const uint32_t> indices, const VS& vs, const GS& gs, const PS& ps) {
    using VsOut = std::invoke_result_t<const VS&, const In&>;
    using Out = typename GS::Out;
    std::vector<VsOut> shaded(vertices.size());
    parallelFor(tbb::blocked_range<size_t>(0, vertices.size(), 1024), [&](const auto& r) {
        for (size_t i = r.begin(); i != r.end(); ++i) shaded[i] = vs(vertices[i]);
    });
    GeometryDrawStats stats;
    stats.input = GS::kInput;
    stats.verticesShaded = vertices.size();
    const GsOutput<Out> out = runGeometryStage(gs, std::span<const VsOut>(shaded), indices);
    stats.gs = out.stats;
    const std::span<const Out> prims(out.vertices);
    if constexpr (GS::kOutput == GsTopology::TriangleStrip)
        stats.triangles = pipeline.drawTransformed<Out>(targets, state, prims, {}, ps);
    else if constexpr (GS::kOutput == GsTopology::LineStrip)
        stats.lines = lineRaster.drawLines<Out>(targets, state, prims, ps);
    else
        stats.lines = lineRaster.drawPoints<Out>(targets, state, prims, ps);
    return stats;
}

template <class In, class VS, class GS, class PS>
GeometryDrawStats drawGeometry(Pipeline& pipeline, LineRasteriser& lineRaster, const Targets& targets,
                               const PipelineState& state, const std::vector<In>& vertices,
                               const std::vector<uint32_t>& indices, const VS& vs, const GS& gs, const PS& ps) {
    return drawGeometry(pipeline, lineRaster, targets, state, std::span<const In>(vertices),
                        std::span<const uint32_t>(indices), vs, gs, ps);
}

}  // namespace ts
