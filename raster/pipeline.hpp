// The draw() templates: the pipeline as one readable sequence of stages.
//   vertex stage (parallel over vertices)
//   -> primitive assembly, clipping, setup, binning (parallel over chunks)
//   -> tiles (parallel over tiles, each owned by one task) -> output merger.
// Stages are functors composed at compile time; a stage a draw does not name is not
// in its code. Output is bit-identical for any thread count: every parallel loop
// writes disjoint, pre-sized slots and tiles see primitives in submission order.
#pragma once

#include <algorithm>
#include <array>
#include <cassert>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <span>
#include <type_traits>
#include <vector>

#include <tbb/blocked_range.h>

#include "raster/parallel.hpp"

#include "raster/bin.hpp"
#include "raster/check.hpp"
#include "raster/clears.hpp"
#include "raster/clip.hpp"
#include "raster/scratch.hpp"
#include "raster/setup.hpp"
#include "raster/state.hpp"
#include "raster/target.hpp"
#include "raster/tile_raster.hpp"
#include "raster/trace.hpp"
#include "raster/varyings.hpp"

namespace ts {

class Pipeline {
public:
    // Vertex stage, then everything drawTransformed does. `indices` lists triangles
    // (3 per triangle); empty means the vertices themselves, in order.
    template <class In, class VS, class PS>
    DrawStats draw(const Targets& targets, const PipelineState& state, std::span<const In> vertices,
                   std::span<const uint32_t> indices, const VS& vs, const PS& ps) {
        using Out = std::invoke_result_t<const VS&, const In&>;
        auto& shaded = scratch<std::vector<Out>>();
        shaded.resize(vertices.size());
        // The vertex stage runs inside rasterise's per-vertex pass, so each vertex's
        // outcode and screen position are computed while its output is still in registers
        // or L1, in one parallel loop instead of two.
        auto shade = [&](size_t begin, size_t end) {
            for (size_t i = begin; i != end; ++i) shaded[i] = vs(vertices[i]);
        };
        DrawStats stats = rasterise<Out>(targets, state, std::span<const Out>(shaded), shade, indices, ps);
        stats.verticesShaded = vertices.size();
        return stats;
    }

    template <class In, class VS, class PS>
    DrawStats draw(const Targets& targets, const PipelineState& state, const std::vector<In>& vertices,
                   const std::vector<uint32_t>& indices, const VS& vs, const PS& ps) {
        return draw(targets, state, std::span<const In>(vertices), std::span<const uint32_t>(indices), vs, ps);
    }

    // Rasterise vertices that a vertex, domain or geometry stage already produced.
    template <class Out, class PS>
    DrawStats drawTransformed(const Targets& targets, const PipelineState& state, std::span<const Out> vertices,
                              std::span<const uint32_t> indices, const PS& ps) {
        return rasterise<Out>(targets, state, vertices, [](size_t, size_t) {}, indices, ps);
    }

    // The tile size of a draw into `targets` over `scissor`: kLargeTileSize when no tile
    // of it lives in a tile buffer (those hold kTileSize tiles) and it still has
    // kMinLargeTiles of them, so that the threads' shares stay even; else kTileSize.
    // Measured with one size for every draw, alternated (B4 per pass): the 2048^2
    // shadow maps at 1 thread 12.8 -> 11.3 and 14.2 -> 12.6 ms, at 2 threads 7.2 -> 6.6
    // and 8.1 -> 7.4 (256: no further gain); the lit pass at 1280x720 (60 large tiles)
    // the same at 1 thread but 12.3 -> 12.8 ms at 2; B1 and B2 unchanged. The output
    // does not depend on the size: each pixel sees its fragments in submission order.
    static constexpr int kMinLargeTiles = 128;
    static int tileSizeFor(const Targets& targets, const ScreenRect& scissor) {
        const bool tileBuffers = depthKeptInTile(targets) || targets.colorRgba8 != nullptr;
        const bool manyLargeTiles = TileGrid::over(scissor, kLargeTileSize).count() >= kMinLargeTiles;
        return !tileBuffers && manyLargeTiles ? kLargeTileSize : kTileSize;
    }

    // Depth no one reads after the draw, cleared by it: each tile's lives in the task's
    // own buffer (Targets::storeDepth) and never in the target.
    static bool depthKeptInTile(const Targets& targets) {
        return targets.storeDepth == DepthStore::Discard && targets.clearDepth.has_value();
    }

    // Speed-for-accuracy knobs for every draw of this pipeline (state.hpp).
    void setKnobs(const RasterKnobs& knobs) {
        TS_CHECK(knobs.subpixelBits >= 0 && knobs.subpixelBits <= kSubpixelBits, "subpixel bits " << knobs.subpixelBits);
        knobs_ = knobs;
    }
    const RasterKnobs& knobs() const { return knobs_; }

    // The memory this pipeline's draws keep between draws, for stages built on it
    // (drawPatches keeps its point lists here). Like the pipeline, one draw at a time.
    ScratchSlots& drawScratch() { return scratch_; }

    // Pixel history for every draw of this pipeline (null: off). The frame graph
    // names the pass in trace->pass before each one.
    void setTrace(PixelTrace* trace) { trace_ = trace; }
    PixelTrace* trace() const { return trace_; }

    // Clears a whole target now, in parallel (raster/clears.hpp). A draw that follows
    // at once can clear as it goes instead: Targets::clearColor, clearDepth.
    static void clear(ColorTarget& target, Rgba value) { clearRowsInParallel(target, value); }
    static void clear(DepthTarget& target, float value) { clearRowsInParallel(target, value); }

private:
    // Everything after the vertex stage. `vertices` holds the vertex stage's outputs
    // once `produce(begin, end)` has run for their range: the per-vertex pass calls it
    // on each of its ranges first (draw runs the vertex stage there; drawTransformed's
    // vertices exist already).
    template <class Out, class PS, class Produce>
    DrawStats rasterise(const Targets& targetsIn, const PipelineState& stateIn, std::span<const Out> vertices,
                        const Produce& produce, std::span<const uint32_t> indices, const PS& ps) {
        using Traits = VaryingTraits<Out>;
        constexpr int K = Traits::kFloats;
        constexpr int M = Traits::kInterpolated;

        PipelineState state = stateIn;
        if (!state.trace) state.trace = trace_;
        const ScreenRect scissor = resolveViewport(targetsIn, state.viewport);
        const size_t triangleCount = indices.empty() ? vertices.size() / 3 : indices.size() / 3;
        TS_CHECK(indices.size() % 3 == 0, "index count " << indices.size() << " is not a multiple of 3");
        // Load actions run in the tile loop when its tiles cover the targets.
        const bool loadClears = hasLoadClears(targetsIn);
        const ScreenRect whole = wholeTarget(targetsIn);
        const Targets targets = !loadClears || scissor == whole ? targetsIn : withLoadClearsDone(targetsIn);

        const bool depthInTile = depthKeptInTile(targets);  // the rest of the clears run in memory
        const TileGrid grid = TileGrid::over(scissor, tileSizeFor(targets, scissor));
        assert(grid.size == kTileSize || !(depthInTile || targets.colorRgba8));  // the tile buffers' size
        const ClipPlanes planes = ClipPlanes::forViewport(state.viewport.x, state.viewport.y, state.viewport.width,
                                                          state.viewport.height);
        const ViewportTransform vt = ViewportTransform::of(state.viewport, knobs_);
        const size_t chunkCount = (triangleCount + kChunkTriangles - 1) / kChunkTriangles;
        auto& chunks = scratch<std::vector<Chunk<M>>>();
        if (chunks.size() < chunkCount) chunks.resize(chunkCount);
        // Per-chunk and per-tile counters, summed after the loops; kept across draws
        // like the rest of the scratch, so a steady-state draw allocates nothing.
        auto& chunkStats = scratch<std::vector<DrawStats>>();
        chunkStats.assign(chunkCount, DrawStats{});

        // Per vertex, once, right after the vertex stage made it: the outcode against the
        // clip planes and, for vertices inside all of them, the screen position that
        // setup would compute.
        const float* base = reinterpret_cast<const float*>(vertices.data());
        auto& screen = scratch<std::vector<ScreenVertex>>();
        auto& outcodes = scratch<std::vector<uint32_t>>();
        screen.resize(vertices.size());
        outcodes.resize(vertices.size());
        parallelFor(tbb::blocked_range<size_t>(0, vertices.size(), 1024), [&](const auto& r) {
            produce(r.begin(), r.end());
            for (size_t i = r.begin(); i != r.end(); ++i) {
                const float* v = base + i * K;
                const bool finite = std::isfinite(v[0]) && std::isfinite(v[1]) && std::isfinite(v[2]) &&
                                    std::isfinite(v[3]);
                outcodes[i] = finite ? planes.outcode(v) : kNonFiniteVertex;
                if (outcodes[i] == 0) screen[i] = toScreen(v, vt);
            }
        });

        // An indexed mesh's triangles read their shaded vertices in index order, not
        // memory order (B1: 2.8 MB of them), and setup waited on those loads: its
        // varying constants were the hot spot of setupTriangle. Asking for the
        // vertices of the triangle 8 ahead: B1 at 2 threads 5.73-5.90 -> 5.32-5.51 ms.
        constexpr size_t kVertexPrefetchAhead = 8;
        // Each chunk checks its indices as it reads them, before it reads their vertices,
        // and stops at its first bad one; after the loop the first chunk that stopped
        // names it: the first bad index of the buffer, as a serial pass would (which
        // took 0.12 ms of each bunny draw, 3.5% of B1 at 2 threads).
        constexpr size_t kIndicesValid = SIZE_MAX;
        const unsigned culled = culledWindings(state.raster);  // for cullFacing and setup
        auto& badIndexAt = scratch<BadIndexPositions>().positions;  // per chunk: a position in `indices`
        badIndexAt.assign(chunkCount, kIndicesValid);
        parallelFor(size_t(0), chunkCount, [&](size_t c) {
            Chunk<M>& chunk = chunks[c];
            DrawStats& st = chunkStats[c];
            chunk.clear();
            const size_t first = c * kChunkTriangles, last = std::min(triangleCount, first + kChunkTriangles);
            auto indexOf = [&](size_t tri, int i) {
                return indices.empty() ? uint32_t(3 * tri + size_t(i)) : indices[3 * tri + size_t(i)];
            };
            // First the triangles that face away or have no area, among those inside the
            // clip volume: counted and dropped in a loop without a branch on facing, which
            // in mesh order is a coin toss the predictor loses. The rest, in order, go on.
            // Alternated medians, 1 thread: B1 4.97 -> 4.46 ms, B2 F=64 3.15 -> 2.99.
            uint32_t reachSetup[kChunkTriangles];
            const uint32_t reachCount = cullFacing(first, last, indexOf, uint32_t(vertices.size()), outcodes.data(),
                                                   screen.data(), culled, reachSetup, st);
            for (uint32_t r = 0; r < reachCount; ++r) {
                const size_t tri = reachSetup[r];
                if (!indices.empty() && r + kVertexPrefetchAhead < reachCount)
                    for (int i = 0; i < 3; ++i) {
                        const uint32_t ahead = indices[3 * size_t(reachSetup[r + kVertexPrefetchAhead]) + size_t(i)];
                        if (ahead >= vertices.size()) continue;  // checked when its triangle comes
                        __builtin_prefetch(base + size_t(ahead) * K);  // its first and last float:
                        __builtin_prefetch(base + size_t(ahead) * K + K - 1);  // it may span two lines
                        __builtin_prefetch(&screen[ahead]);
                    }
                uint32_t idx[3];
                for (int i = 0; i < 3; ++i) {
                    idx[i] = indexOf(tri, i);
                    if (idx[i] >= vertices.size()) {  // only an index buffer can name a missing vertex
                        badIndexAt[c] = 3 * tri + size_t(i);
                        return;
                    }
                }
                const float* v[3] = {base + idx[0] * K, base + idx[1] * K, base + idx[2] * K};
                const uint32_t codes[3] = {outcodes[idx[0]], outcodes[idx[1]], outcodes[idx[2]]};
                if ((codes[0] | codes[1] | codes[2]) == 0) {
                    const ScreenVertex sv[3] = {screen[idx[0]], screen[idx[1]], screen[idx[2]]};
                    emitTriangle<M>(sv, v, culled, scissor, uint32_t(tri), chunk, st);
                } else {
                    clipAndEmit<M>(v, codes, planes, vt, culled, scissor, uint32_t(tri), chunk, st);
                }
            }
            st.trianglesIn = last - first;
            chunk.bin(grid);
            st.tileEntries = chunk.tileTriangles.size();
            // Every sample the tile loop can hit lies in its triangle's pixel bounds.
            st.written = st.drawn = chunk.bounds;
        });

        for (size_t c = 0; c < chunkCount; ++c)
            TS_CHECK(badIndexAt[c] == kIndicesValid,
                     "index " << indices[badIndexAt[c]] << " >= vertex count " << vertices.size());

        auto& tileStats = scratch<TileStats>().stats;
        tileStats.assign(size_t(grid.count()), DrawStats{});
        // Set-up triangles are read in tile order, not memory order, and a small one
        // is rasterised in less time than a load from memory takes: ask for them
        // several triangles ahead. Per shadow map of B5 (1 thread, medians of 20
        // frames): 1 ahead 25.5-26.4 ms, 4 ahead 23.4-24.3, 8 ahead 23.1-23.7;
        // the load of the triangle's first fields fell from 16% to 6.5% of the
        // depth-only tile loop's samples.
        constexpr uint32_t kPrefetchAhead = 8;
        Targets clearedInMemory = targets;
        if (depthInTile) clearedInMemory.clearDepth.reset();
        // An RGBA8 target's tile is cleared in the tile buffer, unless no triangle
        // touches the tile: then its bytes are cleared in memory and no buffer is needed.
        Targets clearedInMemoryBesideBuffers = clearedInMemory;
        clearedInMemoryBesideBuffers.colorRgba8 = nullptr;
        auto tileHasTriangles = [&](int tile) {
            for (size_t c = 0; c < chunkCount; ++c)
                if (chunks[c].tileStart[size_t(tile)] != chunks[c].tileStart[size_t(tile) + 1]) return true;
            return false;
        };
        // A small triangle inside its tile takes its draw's walk of its own, if it has one,
        // without rasteriseTriangleInTile's preamble for every path (tile_raster.hpp).
        // Alternated medians, 1 thread: B4 30.59 -> 29.77 ms, B1 4.32 -> 4.23.
        const SmallTriangleWalk smallWalk = SmallTriangleWalk::of<M>(targets, state);
        const KnownClearOfDraw knownClear = beginKnownClear(clearedInMemory, !depthInTile, grid);
        WholeTilePlanes* depthPlanes = beginDepthPlanes(targets, grid, depthInTile);
        const bool recordsPlanes = depthPlanes && M == 0 && recordsWholeTilePlanes(clearedInMemory, state);
        parallelFor(0, grid.count(), [&](int tile) {
            TileJob job{grid.rect(tile), &targets, &state, DepthView::ofTarget(targets.depth),
                        ColorView::ofTarget(targets.color)};
            const bool touched = tileHasTriangles(tile);
            if (depthPlanes && depthPlanes->holds(tile)) {
                if (clearedInMemory.clearDepth)
                    depthPlanes->drop(tile);  // not known clear: the load clear below fills it
                else if (touched)
                    resolveDepthPlane(*depthPlanes, tile, job);  // before the triangles test against it
            }
            if (!touched) {
                runLoadClears(clearedInMemory, knownClear, tile, job.rect, false);
                return;
            }
            if constexpr (M == 0) {
                if (recordsPlanes) {
                    const SetupTriangle<M>* only = onlyTriangleOf(chunks, chunkCount, tile);
                    if (only && coversTile(*only, job.rect, grid.size)) {
                        depthPlanes->set(tile, wholeTilePlaneOf(*only, state.viewport, *clearedInMemory.clearDepth));
                        if (!knownClear.depth.empty()) knownClear.depth[size_t(tile)] = 0;
                        tileStats[size_t(tile)].pixelsCovered += uint64_t(grid.size) * uint64_t(grid.size);
                        return;
                    }
                }
            }
            alignas(64) float tileDepth[kTileSize * kTileSize];
            if (depthInTile) {
                fillSpan(tileDepth, tileDepth + kTileSize * kTileSize, *targets.clearDepth);
                job.depth = DepthView::ofTileBuffer(tileDepth, job.rect, *targets.depth);
            }
            // An RGBA8 target's tile is shaded in float in the task's own buffer (64 KB,
            // in that core's cache) and written to the target once, as bytes. Bytes, not
            // an Rgba array: Rgba's member initialisers zeroed all 64 KB for every tile
            // of every draw, RGBA8 or not (a memset of 1.1% of B4); the load fills it.
            alignas(64) unsigned char tileColorBytes[kTileSize * kTileSize * sizeof(Rgba)];
            if (targets.colorRgba8) {
                job.color = ColorView::ofTileBuffer(reinterpret_cast<Rgba*>(tileColorBytes), job.rect,
                                                    *targets.colorRgba8);
                loadRgba8Tile(job.color, *targets.colorRgba8, targets.clearColor);
            }
            PendingPixels<M> pending(job.rect);
            runLoadClears(clearedInMemoryBesideBuffers, knownClear, tile, job.rect, true);
            for (size_t c = 0; c < chunkCount; ++c) {
                const Chunk<M>& chunk = chunks[c];
                const uint32_t begin = chunk.tileStart[size_t(tile)], end = chunk.tileStart[size_t(tile) + 1];
                for (uint32_t i = begin; i < std::min(end, begin + kPrefetchAhead); ++i)
                    prefetchObject<PrefetchFor::Reading>(&chunk.triangles[chunk.tileTriangles[i]]);
                for (uint32_t i = begin; i < end; ++i) {
                    if (i + kPrefetchAhead < end)
                        prefetchObject<PrefetchFor::Reading>(&chunk.triangles[chunk.tileTriangles[i + kPrefetchAhead]]);
                    const SetupTriangle<M>& tri = chunk.triangles[chunk.tileTriangles[i]];
                    if (!smallWalk.run<Out>(tri, job, ps, pending, tileStats[size_t(tile)]))
                        rasteriseTriangleInTile<Out>(tri, job, ps, tileStats[size_t(tile)], pending);
                }
            }
            flushPendingLanes<Out>(pending, job, ps);
            if (targets.colorRgba8) storeRgba8Tile(job.color, *targets.colorRgba8, job.rect);
        });

        DrawStats total;
        for (const auto& s : chunkStats) total += s;
        for (const auto& s : tileStats) total += s;
        if (loadClears) total.written = whole;  // a cleared target was written everywhere
        total.varyingsPerPixel = uint64_t(M);
        total.varyingsInterpolated = total.pixelsShaded * uint64_t(M);
        return total;
    }

    static constexpr uint32_t kNonFiniteVertex = 1u << 31;  // beside the 7 plane bits

    // ---- Whole-tile depth planes (raster/depth_planes.hpp) ----------------------------
    // The depth target's planes for this draw's tile loop to keep, or null when it keeps
    // none: then any it holds are resolved first (another grid, a scissored draw, or a
    // target that does not keep them).
    static WholeTilePlanes* beginDepthPlanes(const Targets& targets, const TileGrid& grid, bool depthInTile) {
        if (!targets.depth) return nullptr;
        DepthTarget& depth = *targets.depth;
        if (depthInTile || grid.scissor != ScreenRect{0, 0, depth.width(), depth.height()}) {
            depth.resolvePlanes();
            return nullptr;
        }
        return depth.planesForDraw(grid.size, grid.tilesX, grid.tilesY);
    }

    // A draw may record planes when it writes depth alone, traces nothing, and clears
    // depth in memory to a value after which every pixel a triangle covers holds that
    // triangle's depth (clamped to the viewport's range, so at most maxDepth): one that
    // every such depth passes, or for LESS the range's end itself, which a depth of
    // maxDepth fails against but then keeps, the same bits (a clamped depth equal to
    // maxDepth has its bits: x86 min returns its second operand on a tie).
    static bool recordsWholeTilePlanes(const Targets& inMemory, const PipelineState& state) {
        if (inMemory.hasColor() || !inMemory.clearDepth || !state.depth.write || state.trace) return false;
        const float clear = *inMemory.clearDepth, maxDepth = state.viewport.maxDepth;
        if (state.depth.func == DepthFunc::LessEqual) return clear >= maxDepth;
        if (state.depth.func == DepthFunc::Less)
            return clear > maxDepth || std::memcmp(&clear, &maxDepth, sizeof(float)) == 0;
        return false;
    }

    // The tile's one triangle in this draw, or null when it has none or several.
    template <int M>
    static const SetupTriangle<M>* onlyTriangleOf(const std::vector<Chunk<M>>& chunks, size_t chunkCount, int tile) {
        const SetupTriangle<M>* only = nullptr;
        for (size_t c = 0; c < chunkCount; ++c) {
            const uint32_t begin = chunks[c].tileStart[size_t(tile)], end = chunks[c].tileStart[size_t(tile) + 1];
            if (end == begin) continue;
            if (only || end - begin > 1) return nullptr;
            only = &chunks[c].triangles[chunks[c].tileTriangles[begin]];
        }
        return only;
    }

    // Whether t covers every pixel of the tile `rect`, a whole tile of `size` pixels: the
    // edges are affine, so their least values over the tile are at its corner pixels.
    template <int M> static bool coversTile(const SetupTriangle<M>& t, const ScreenRect& rect, int size) {
        if (rect.x1 - rect.x0 != size || rect.y1 - rect.y0 != size) return false;
        for (int k = 0; k < 3; ++k)
            for (const int y : {rect.y0, rect.y1 - 1})
                for (const int x : {rect.x0, rect.x1 - 1})
                    if (t.C[k] + int64_t(t.A[k]) * pixelCentreFixed(x) + int64_t(t.B[k]) * pixelCentreFixed(y) <
                        t.threshold[k])
                        return false;
        return true;
    }

    template <int M>
    static WholeTilePlane wholeTilePlaneOf(const SetupTriangle<M>& t, const Viewport& vp, float clearDepth) {
        return {t.A[0], t.B[0], t.A[2], t.B[2], t.C[0], t.C[2], t.rcpArea, t.z0, t.dz1, t.dz2,
                vp.minDepth, vp.maxDepth, clearDepth};
    }

    // Writes a plane's tile into the target as the draw that recorded it would have: its
    // load clear, then the whole-block path over every 8x8 block (every depth passes).
    static void resolveDepthPlane(WholeTilePlanes& planes, int tile, const TileJob& job) {
        const WholeTilePlane& p = planes.plane(tile);
        SetupTriangle<0> t{};
        t.A[0] = p.A0, t.B[0] = p.B0, t.C[0] = p.C0, t.A[2] = p.A2, t.B[2] = p.B2, t.C[2] = p.C2;
        t.rcpArea = p.rcpArea, t.z0 = p.z0, t.dz1 = p.dz1, t.dz2 = p.dz2;
        fillRect(*job.targets->depth, job.rect, p.clearDepth);
        for (int by = job.rect.y0; by < job.rect.y1; by += kBlockSize)
            for (int bx = job.rect.x0; bx < job.rect.x1; bx += kBlockSize)
                detail::depthOnlyInsideBlock<DepthFunc::LessEqual>(t, bx, by, job.depth, p.minDepth, p.maxDepth);
        planes.drop(tile);
    }

    // The triangles first..last that reach setup, in order, into `out`; returns how
    // many. Dropped, and counted as setup counts them, when the draw culls a winding
    // (`culled`, its culledWindings): those whose vertices are all inside the clip volume
    // and that face away or have no area (facing() decides, as in setupTriangle). Kept: the rest, and every
    // triangle with a bad index, which the caller reports (its vertices are not read).
    template <class IndexOf>
    static uint32_t cullFacing(size_t first, size_t last, const IndexOf& indexOf, uint32_t vertexCount,
                               const uint32_t* outcodes, const ScreenVertex* screen, unsigned culled,
                               uint32_t* out, DrawStats& st) {
        uint32_t kept = 0, backFace = 0, zeroArea = 0;
        if (culled == 0) {  // no cull mode: only zero-area triangles to drop, which are rare: setup does
            for (size_t tri = first; tri < last; ++tri) out[kept++] = uint32_t(tri);
            return kept;
        }
        // The screen positions and outcodes are read in index order, and half of them
        // were written by the other core's vertex pass: their loads were 40% of the chunk
        // loop's samples in B1 at 2 threads. Asked for 32 triangles ahead (8 and 16 gained
        // less, 64 no more): B1 at 2 threads 2.16 -> 2.06 ms.
        constexpr size_t kScreenPrefetchAhead = 32;
        for (size_t tri = first; tri < last; ++tri) {
            if (tri + kScreenPrefetchAhead < last)
                for (int i = 0; i < 3; ++i) {
                    const uint32_t ahead = indexOf(tri + kScreenPrefetchAhead, i);
                    if (ahead >= vertexCount) continue;  // checked when its triangle comes
                    __builtin_prefetch(&screen[ahead]);
                    __builtin_prefetch(&outcodes[ahead]);
                }
            uint32_t idx[3];
            bool valid = true;
            for (int i = 0; i < 3; ++i) {
                idx[i] = indexOf(tri, i);
                valid &= idx[i] < vertexCount;
            }
            for (uint32_t& i : idx) i = valid ? i : 0;
            const bool inside = valid && (outcodes[idx[0]] | outcodes[idx[1]] | outcodes[idx[2]]) == 0;
            // A vertex outside has no screen position (the slot holds an old one): zeros.
            ScreenVertex sv[3];
            for (int i = 0; i < 3; ++i) sv[i] = {inside ? screen[idx[i]].x : 0, inside ? screen[idx[i]].y : 0, 0, 0};
            const SetupResult f = inside ? facing(snappedArea(sv[0], sv[1], sv[2]), culled) : SetupResult::Ok;
            out[kept] = uint32_t(tri);
            kept += f == SetupResult::Ok;
            backFace += f == SetupResult::BackFace;
            zeroArea += f == SetupResult::ZeroArea;
        }
        st.culledBackFace += backFace;
        st.culledZeroArea += zeroArea;
        return kept;
    }

    template <int M>
    static void emitTriangle(const ScreenVertex sv[3], const float* const v[3], unsigned culled,
                             const ScreenRect& scissor, uint32_t primitiveId, Chunk<M>& out, DrawStats& st) {
        const SetupResult result = setupTriangle<M>(sv, v, culled, scissor, primitiveId, out.newSlot());
        if (result != SetupResult::Ok) out.dropSlot();
        switch (result) {
            case SetupResult::Ok: ++st.trianglesRasterised; break;
            case SetupResult::BackFace: ++st.culledBackFace; break;
            case SetupResult::ZeroArea: ++st.culledZeroArea; break;
            case SetupResult::Empty: break;
        }
    }

    // A triangle with a vertex outside some plane: drop it if a position is not
    // finite or all three are outside one plane, else clip it and fan the polygon.
    template <int M>
    static void clipAndEmit(const float* const v[3], const uint32_t codes[3], const ClipPlanes& planes,
                            const ViewportTransform& vt, unsigned culled, const ScreenRect& scissor,
                            uint32_t primitiveId, Chunk<M>& out, DrawStats& st) {
        constexpr int K = M + 4;
        if ((codes[0] | codes[1] | codes[2]) & kNonFiniteVertex) {
            ++st.droppedNonFinite;
            return;
        }
        if (codes[0] & codes[1] & codes[2]) {
            ++st.clippedAway;
            return;
        }
        ++st.clipped;
        ClipPolygon<K> poly;
        poly.count = 3;
        for (int i = 0; i < 3; ++i) std::copy(v[i], v[i] + K, poly.v[size_t(i)].begin());
        clipPolygon(poly, planes, codes[0] | codes[1] | codes[2]);
        for (int i = 0; i < poly.count; ++i)
            if (!snapsInsideGuardBand(poly.v[size_t(i)].data(), vt)) return;  // clipping lost precision
        for (int i = 1; i + 1 < poly.count; ++i) {
            const float* tri[3] = {poly.v[0].data(), poly.v[size_t(i)].data(), poly.v[size_t(i + 1)].data()};
            const ScreenVertex sv[3] = {toScreen(tri[0], vt), toScreen(tri[1], vt), toScreen(tri[2], vt)};
            emitTriangle<M>(sv, tri, culled, scissor, primitiveId, out, st);
        }
    }

    struct TileStats {
        std::vector<DrawStats> stats;
    };
    struct BadIndexPositions {
        std::vector<size_t> positions;
    };

    template <class T> T& scratch() { return scratch_.get<T>(); }
    ScratchSlots scratch_;
    PixelTrace* trace_ = nullptr;
    RasterKnobs knobs_;
};

}  // namespace ts
