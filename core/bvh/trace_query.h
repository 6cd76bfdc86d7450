#pragma once
/// What a traversal is asked and what it answers, for the binary (traverse.h) and wide
/// (traverse_wide.h) BVHs alike: the query kind, whether counters are compiled in, the
/// counters, and the hit. Values only.
#include <cstdint>
#include <limits>

namespace tripla {

enum class Query { Closest, Any };
enum class Stats { Off, On };

/// Work counters for the timing report; summed over rays by the caller.
struct TraversalCounters {
    std::uint64_t node_visits = 0;  ///< nodes whose children or triangles were tested
    std::uint64_t box_tests = 0;    ///< ray-box slab tests
    std::uint64_t tri_tests = 0;    ///< ray-record tests
    TraversalCounters& operator+=(const TraversalCounters& o) noexcept {
        node_visits += o.node_visits;
        box_tests += o.box_tests;
        tri_tests += o.tri_tests;
        return *this;
    }
};

/// A traversal result: t, the barycentrics of vertices 1 and 2, and which record was hit,
/// `id`, in each traversal's terms: trace() (traverse.h) gives the binary leaf slot of the
/// record (LeafRecords::tri_ids maps it to the triangle), trace_wide() the triangle's index
/// itself (WideLeaves::lane_ids, looked up once per ray), brute force the record's index.
struct TraceHit {
    static constexpr std::uint32_t no_id = 0xFFFFFFFFu;
    float t = std::numeric_limits<float>::infinity();
    float beta = 0.0f;
    float gamma = 0.0f;
    std::uint32_t id = no_id;
};

/// Ties at exactly equal t. Every closest-hit traversal of the wide BVH (trace_wide and the
/// packet, group and stream kernels) returns, of the hits with the smallest t, the one in
/// the lowest leaf slot of WideLeaves (pack p, lane i: slot p * W + i); the pack tests take
/// the lowest lane of a pack (closest_lane, tri_planes_simd.h), and a traversal takes a hit
/// at exactly its current t only from a lower slot than the current hit's. So the answer is
/// a function of the ray and the tree alone, whatever order the leaves are visited in, and
/// the one-ray and the stream kernels name the same triangle. (The slot needs no memory
/// read, where the triangle index would need WideLeaves::lane_ids per hit; the slot order
/// is fixed by the tree, which every kernel of one render shares.)
///
/// `tie_slot` is where a traversal's tie rule starts: a hit at exactly the ray's t_max is
/// taken only from a slot below it. no_tie_slot (every slot is below it) takes such a hit
/// from any slot, what a lone query wants; 0 takes none, what a two-level traversal wants
/// when a hit at that t was already found in a level ranked before this one
/// (render/accel.h).
inline constexpr std::uint32_t no_tie_slot = 0xFFFFFFFFu;

}  // namespace tripla
