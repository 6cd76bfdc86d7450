#pragma once
/// The wide BVH: the binary Bvh collapsed into nodes of W = 4 or 8 children, whose leaves
/// hold the triangle records as SoA packs of W lanes (geom/tri_planes_simd.h,
/// geom/tri_projection_simd.h), so traverse_wide.h tests one ray against W boxes and then
/// against W triangles per instruction. The binary Bvh stays the simple reference.
///
/// Collapse (SAH-driven, greedy): every binary node x gets a cost bottom-up,
///   as a leaf:  pack_cost * A(x) * ceil(n(x) / W)               (n(x) <= max_leaf_packs W)
///   as a node:  node_cost * A(x) + sum of the costs of its children, where the children are
///               found by repeatedly opening the child of largest area that is an inner node
///               not itself chosen as a leaf, until there are W (Wald, Benthin & Boulos 2008,
///               "Getting Rid of Packets", sec. 3; the surface-area greedy opening of
///               Dammertz et al. 2008),
/// and becomes a leaf when that is not more expensive. The wide tree is then laid out top
/// down with those choices. Not the optimal dynamic programme of Ylitie, Karras & Laine
/// 2017; a binary leaf with more than max_leaf_packs W triangles becomes a leaf of several
/// packs.
///
/// Topology is record-independent (`WideBvh<W>`: nodes plus, per lane, the binary leaf slot
/// it holds), so one collapse serves every record alike; `make_wide_leaves<R>` then writes
/// the packs of record type R (its Pack trait, geom/record_concept.h) in the same lane
/// order, with one LocalFrame per pack when R's frame is per pack. Nothing here names a
/// concrete record: the BVH reads only the record traits.
///
/// Invariants (tests/unit/bvh/wide_bvh_simd_test.cpp): every binary leaf slot is in exactly
/// one lane; every child box contains the boxes of everything below it (they are binary
/// node boxes); a lane's record equals the binary LeafRecords record of its slot; depth
/// <= bvh_max_depth (collapsing never deepens the tree). Deterministic: both passes run in
/// parallel over disjoint subtrees (TBB), each node's choice reads only the nodes below it,
/// and the top-down layout writes at offsets counted bottom-up, so the tree is the same for
/// any thread count and schedule (WideBvh.CollapseIsTheSameOnAnyThreadCount). Thread safety: immutable after
/// the collapse; any number of threads may traverse.
#include <cstddef>
#include <cstdint>
#include <limits>
#include <span>
#include <vector>

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include "bvh/bvh.h"
#include "bvh/cache_aligned.h"
#include "bvh/trace_query.h"
#include "geom/local_frame.h"
#include "geom/record_concept.h"
#include "geom/triangle.h"

namespace tripla {

/// W child boxes SoA, then W child references (byte offsets for W = 8 / W = 4):
///   0 / 0: lo_x, lo_y, lo_z, hi_x, hi_y, hi_z   (W floats each)
///   192 / 96: child   inner: wide node index; leaf: first pack index
///   224 / 112: packs  0 = inner child, k > 0 = leaf of k packs, `empty_slot` = no child
/// An empty slot has the empty box lo = +inf, hi = -inf, which the slab test rejects for
/// every finite ray (its distances are +-inf, never NaN), and `packs == empty_slot`.
/// 256 / 128 bytes: 4 / 2 cache lines.
template <int W>
struct alignas(64) WideNode {
    static constexpr std::uint32_t empty_slot = 0xFFFFFFFFu;
    float lo_x[W], lo_y[W], lo_z[W];
    float hi_x[W], hi_y[W], hi_z[W];
    std::uint32_t child[W];
    std::uint32_t packs[W];

    /// Every slot empty: the empty box and `packs == empty_slot`.
    void clear() noexcept {
        for (int i = 0; i < W; ++i) {
            lo_x[i] = lo_y[i] = lo_z[i] = std::numeric_limits<float>::infinity();
            hi_x[i] = hi_y[i] = hi_z[i] = -std::numeric_limits<float>::infinity();
            child[i] = 0;
            packs[i] = empty_slot;
        }
    }
    /// Slot i: the box [lo, hi] and its child reference (see above).
    void set_child(int i, Vec3f lo, Vec3f hi, std::uint32_t child_ref, std::uint32_t pack_count) noexcept {
        lo_x[i] = lo.x;
        lo_y[i] = lo.y;
        lo_z[i] = lo.z;
        hi_x[i] = hi.x;
        hi_y[i] = hi.y;
        hi_z[i] = hi.z;
        child[i] = child_ref;
        packs[i] = pack_count;
    }
};
static_assert(sizeof(WideNode<8>) == 256 && sizeof(WideNode<4>) == 128);

struct WideCollapseOptions {
    /// SAH cost of one wide node test (W boxes) and of one pack test (W triangles), same
    /// unit. 1 : 2 by operation count: the 8-wide box test is 18 vector sub/mul/min/max and
    /// a compare; the three-plane pack test is 17 mul/add for t, a division, 6 for P and 14
    /// for beta, gamma and the compares. Swept with tools/bench_rays --collapse-pack-cost 1, 2,
    /// 4 on 2CylinderEngine.glb (wide8, planes): 1-thread ratios to Embree 0.99 / 1.00 / 0.99
    /// (primary), 0.95 / 0.95 / 0.94 (diffuse), 0.87 / 0.83 / 0.81 (shadow): flat within the
    /// machine's noise, so the operation-count value stays.
    double node_cost = 1.0;
    double pack_cost = 2.0;
    /// A subtree with at most max_leaf_packs * W triangles may become one leaf.
    std::uint32_t max_leaf_packs = 1;
};

template <int W>
struct WideBvh {
    static_assert(W == 4 || W == 8);
    static constexpr int width = W;
    /// nodes[0] is the root (empty vector for an empty Bvh).
    CacheAlignedVector<WideNode<W>> nodes;
    /// lane_slots[p * W + i]: the binary leaf slot (index into Bvh::tri_ids and
    /// LeafRecords) held by lane i of pack p, or no_slot for a padding lane. The topology
    /// only: the traversal reads the leaves' lane_ids instead.
    std::vector<std::uint32_t> lane_slots;
    std::size_t pack_count() const noexcept { return lane_slots.size() / W; }
    bool empty() const noexcept { return nodes.empty(); }

    static constexpr std::uint32_t no_slot = 0xFFFFFFFFu;
};

/// Collapses `bvh` (built by build_sah) into a W-wide BVH. O(number of binary nodes * W).
template <int W>
WideBvh<W> collapse_wide(const Bvh& bvh, const WideCollapseOptions& options = {});

/// What a pack test of a global record reads of its pack's frame: nothing.
struct NoPackFrames {
    template <class PackRay>
    [[gnu::always_inline]] const PackRay& enter(const PackRay& ray, std::size_t) const noexcept {
        return ray;
    }
};

/// The frames of per-pack records: pack p's records are stored relative to frames[p], so
/// its test reads the pack ray shifted into that frame (O - C rounded once, lane for lane
/// LocalFrame::enter; tri_planes_local.h).
struct PackFrames {
    const LocalFrame* frames;
    template <class PackRay>
    [[gnu::always_inline]] auto enter(const PackRay& ray, std::size_t p) const noexcept {
        return ray.shifted(frames[p].origin);
    }
};

/// The wide leaves of record type R: packs in the lane order of WideBvh::lane_slots, and for
/// a per-pack record (R::frame) the frame of each pack. The frame is a parameter of the
/// leaves, not of the record: a pack stores the 48-byte records of R relative to its frame.
template <PackedRecord R, int W>
struct WideLeaves {
    using Pack = PackOf<R, W>;
    static constexpr bool per_pack_frames = R::frame == RecordFrame::per_pack;

    CacheAlignedVector<Pack> packs;
    /// Per-pack records only: frames[p] is the origin pack p's records are stored relative
    /// to; empty for global records. 12 bytes per pack, kept out of the pack so that packs
    /// stay 48 bytes per triangle and cache-line aligned.
    std::vector<LocalFrame> frames;
    /// lane_ids[p * W + i]: the triangle index (the primID, Bvh::tri_ids of the lane's
    /// slot) of lane i of pack p, or TraceHit::no_id for a padding lane: what trace_wide
    /// reports as TraceHit::id, so that a hit names its triangle with one lookup, not two
    /// (lane -> slot -> triangle; on the 5.4 M scene the bench's primary rays run at
    /// 0.98-1.00 of Embree's speed with one lookup, and at 0.87-0.89 with the two lookups
    /// and a primID table read of the bench's own; docs/performance.md).
    std::vector<std::uint32_t> lane_ids;

    /// What the traversal asks to shift the pack ray into pack p's frame (a no-op for global
    /// records), taken once per ray.
    auto frame_view() const noexcept {
        if constexpr (per_pack_frames) return PackFrames{frames.data()};
        else return NoPackFrames{};
    }
};

/// The packs of record type R over the triangles `triangles` (indexed by primID), in the
/// lane order of `wide`, where `tri_ids` maps a binary leaf slot to its primID (Bvh::tri_ids,
/// the Bvh `wide` was collapsed from). Each lane is R built from its triangle's vertices, so
/// for a global record it holds bit for bit the binary LeafRecords record of its slot;
/// padding lanes get the never-hit record. Per-pack records: each pack's frame is
/// LocalFrame::around its triangles and its lanes are R::in_frame of their vertices (they
/// differ from the binary OwnFrame records, whose frame is per triangle, in the last bits of
/// t, beta, gamma). Parallel over packs (TBB); the result does not depend on the thread count.
template <PackedRecord R, int W>
WideLeaves<R, W> make_wide_leaves(const WideBvh<W>& wide, std::span<const std::uint32_t> tri_ids,
                                  std::span<const Triangle> triangles) {
    using Leaves = WideLeaves<R, W>;
    using Lane = typename Leaves::Pack::Record;
    Leaves out;
    out.packs.resize(wide.pack_count());
    out.lane_ids.assign(wide.lane_slots.size(), TraceHit::no_id);
    if constexpr (Leaves::per_pack_frames) out.frames.resize(wide.pack_count());
    constexpr std::size_t grain = 1024;
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, out.packs.size(), grain),
                      [&](const tbb::blocked_range<std::size_t>& range) {
        for (std::size_t p = range.begin(); p < range.end(); ++p) {
            // Real lanes come first in every pack (collapse_wide fills packs from lane 0).
            std::size_t count = 0;
            Triangle tris[W];
            while (count < static_cast<std::size_t>(W) &&
                   wide.lane_slots[p * W + count] != WideBvh<W>::no_slot) {
                const std::uint32_t id = tri_ids[wide.lane_slots[p * W + count]];
                out.lane_ids[p * W + count] = id;
                tris[count] = triangles[id];
                ++count;
            }
            // The builder left degenerate triangles out; a record-specific failure (a
            // coefficient that overflows float) still gets the never-hit record.
            DegenerateCount degenerate;
            Lane lanes[W];
            if constexpr (Leaves::per_pack_frames) {
                const LocalFrame frame = LocalFrame::around(std::span<const Triangle>(tris, count));
                for (std::size_t i = 0; i < count; ++i)
                    lanes[i] = R::in_frame(tris[i].v0, tris[i].v1, tris[i].v2, frame, degenerate).base();
                out.frames[p] = frame;
            } else {
                for (std::size_t i = 0; i < count; ++i)
                    lanes[i] = R::from_vertices(tris[i].v0, tris[i].v1, tris[i].v2, degenerate);
            }
            out.packs[p] = Leaves::Pack::from_records(std::span<const Lane>(lanes, count));
        }
    });
    return out;
}

/// Shape of a collapsed tree for the build report: the SAH cost of the wide tree under the
/// collapse's own cost model, normalised by the root area like BvhSummary::sah_cost,
///   cost = (node_cost sum_node A(node) + pack_cost sum_leaf A(leaf) packs(leaf)) / A(root),
/// where a node's box is its box in the parent (the union of the root's child boxes for the
/// root), and the mean number of children and of filled lanes per pack.
struct WideSummary {
    std::size_t nodes = 0;
    std::size_t leaves = 0;  ///< leaf children (each a run of packs)
    std::size_t packs = 0;
    double mean_children = 0.0;     ///< used child slots per node
    double mean_lanes_filled = 0.0; ///< real triangles per pack
    double sah_cost = 0.0;
};

template <int W>
WideSummary summarize_wide(const WideBvh<W>& wide, const WideCollapseOptions& options = {});

/// Bytes the wide traversal reads per triangle: nodes, packs and the lane-to-triangle map,
/// divided by the scene's triangle count (compare bytes_per_tri in leaf_records.h).
template <PackedRecord R, int W>
double wide_bytes_per_tri(const WideBvh<W>& wide, const WideLeaves<R, W>& leaves,
                          std::size_t triangles) {
    if (triangles == 0) return 0.0;
    const double bytes = static_cast<double>(wide.nodes.size() * sizeof(WideNode<W>) +
                                             leaves.packs.size() * sizeof(PackOf<R, W>) +
                                             leaves.frames.size() * sizeof(LocalFrame) +
                                             leaves.lane_ids.size() * sizeof(std::uint32_t));
    return bytes / static_cast<double>(triangles);
}

}  // namespace tripla
