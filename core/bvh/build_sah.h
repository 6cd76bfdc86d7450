#pragma once
/// Binned SAH BVH builder (Wald 2007, "On fast Construction of SAH-based Bounding Volume
/// Hierarchies", sec. 3), parallel with TBB, with an optional exact full-sweep SAH for small
/// nodes (MacDonald & Booth 1990; Wald 2007 sec. 2).
///
/// Contract:
/// - Degenerate triangles (triangle_geometry() says so: non-finite vertex, zero area) are
///   left out; every other triangle lands in exactly one leaf (in one or more, never twice
///   in the same, with SahBuildOptions::presplit).
/// - A node becomes a leaf when that is cheaper under the SAH than its best split (and it has
///   at most `max_leaf_size` triangles), not at a fixed size.
/// - Deterministic: the same input and options give a bit-identical Bvh on every run and for
///   any number of TBB threads (bins merge by min/max/integer sums, which are exact and
///   order-free; partitions run sequentially per node and are stable; node slots are fixed
///   by the ranges).
/// - Depth <= bvh_max_depth: when the remaining depth could not absorb a balanced subtree,
///   the node is split at the object median instead; coincident centroids (no SAH split
///   exists) are split at the object median too.
/// - O(n log n) time, about 130 bytes per triangle of transient memory (the refs, a second
///   copy for the out-of-place partitions, 2n node slots).
/// Thread safety: reentrant; uses the calling thread's TBB arena.
#include <cstddef>
#include <cstdint>
#include <span>

#include "bvh/bvh.h"
#include "geom/triangle.h"
#include "math/bounds.h"

namespace tripla {

struct SahBuildOptions {
    /// Bins per axis. 16: on 2CylinderEngine.glb (tools/bench_rays --bins, docs/performance.md)
    /// the SAH cost is 99.94 / 98.60 / 97.79 for 8 / 16 / 32 bins, so 32 gains 0.8 % for
    /// ~1.2x the build time. Nodes with at most `bins` triangles are swept exactly.
    int bins = 16;
    /// SAH cost of visiting an inner node (two box tests) and of one triangle test, in the
    /// same unit. 1:1 is the textbook default, not tuned against measured Mrays/s (tuning
    /// it means sweeping --sah-traversal-cost with the ray benchmark).
    float traversal_cost = 1.0f;
    float triangle_cost = 1.0f;
    /// Leaves never hold more triangles than this (8 = one AVX2 SoA pack for the wide BVH).
    std::uint32_t max_leaf_size = 8;
    /// Nodes with at most this many triangles use the exact sweep instead of bins (0 = off).
    std::uint32_t sweep_below = 0;
    /// Nodes with at least this many triangles build their two subtrees as parallel tasks
    /// (and compact() copies them in parallel). It decides how the work is split, never the
    /// tree (BuildSah.DeterministicAcrossRunsAndThreadCounts). 4096 rather than the 2^14 of
    /// the parallel bin and bound passes: SAH splits are uneven, and 2 threads need the finer
    /// tasks to balance. The parallel compact() takes 2-thread wall time on 2CylinderEngine /
    /// elephant / armadillo from 30.7 / 19.4 / 10.2 ms to 26.6 / 15.4 / 9.9 ms (medians of 5
    /// alternated runs of `tripla_bench_rays --bvh binary --runs 9 --no-embree --task-min`,
    /// docs/performance.md).
    std::uint32_t task_min = 4096;
    /// Extra references from triangle pre-splitting, as a fraction of the triangles (0 = off;
    /// bvh/presplit.h, Karras & Aila 2013 sec. 4, whose budget this is). With it a triangle
    /// may sit in several leaves (never twice in one), so "exactly one leaf" becomes "at
    /// least one". Only the triangle build uses it.
    float presplit = 0.0f;
    /// Spatial splits (bvh/sah_spatial.h; Stich, Friedrich & Dietrich 2009, "SBVH"): the
    /// most extra references they may add, as a fraction of the triangles (0 = off; Embree's
    /// high build quality uses spatial splits). A triangle may then sit in several leaves,
    /// as with presplit. Only the triangle build uses it.
    float spatial_splits = 0.0f;
    /// A node tries spatial splits only when its best object split's children overlap by
    /// more than this fraction of the root's surface area (the paper's alpha, sec. 4.5).
    /// 1e-3, not the paper's 1e-5: on 2CylinderEngine and stanford-dragon 1e-5 takes 1.8x and
    /// 2.6x the build time for a binary SAH cost 0.1 % and 0.7 % lower (83.65 against 83.72,
    /// 47.71 against 48.07; docs/performance.md).
    float spatial_alpha = 1e-3f;
};

struct SahBuildReport {
    double build_ms = 0.0;          ///< wall time, degeneracy filter included
    double filter_ms = 0.0;         ///< of which the degeneracy filter and the boxes
    std::size_t triangles = 0;      ///< input triangles
    std::size_t degenerate = 0;     ///< left out
    std::size_t median_splits = 0;  ///< nodes split at the object median (depth guard, ties)
    std::size_t references = 0;     ///< the refs built over (more than kept triangles when presplit)
    double presplit_ms = 0.0;       ///< of build_ms, the pre-splitting
    std::size_t spatial_splits = 0;  ///< nodes split spatially
};

/// Builds from triangles, leaving out degenerate ones. primIDs are the span indices.
Bvh build_sah(std::span<const Triangle> triangles, const SahBuildOptions& options = {},
              SahBuildReport* report = nullptr);

/// Builds from primitive boxes: `boxes[i]` bounds primitive `ids[i]`. Boxes must be
/// non-empty and finite.
Bvh build_sah(std::span<const Bounds3f> boxes, std::span<const std::uint32_t> ids,
              const SahBuildOptions& options = {}, SahBuildReport* report = nullptr);

}  // namespace tripla
