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

}  // namespace tripla
