#pragma once
/// A binary BVH over triangles: topology and boxes only. It does not know the triangle
/// record type, so one build serves planes, projection and the yardsticks alike
/// (leaf_records.h lays the records out in the leaf order given here).
///
/// Layout: `nodes[0]` is the root; `nodes[1]` is unused padding so that every sibling pair
/// starts at an even index and therefore shares one 64-byte cache line (the array is
/// cache-aligned); the pairs follow in depth-first order. An empty BVH (no non-degenerate
/// triangle) has no nodes. `tri_ids[i]` is the scene triangle (RAYS.md primID) of leaf
/// slot i; degenerate triangles have no slot. Depth (root = 0) never exceeds
/// `bvh_max_depth`, so traversal's fixed stack cannot overflow.
/// Thread safety: immutable after the build; any number of threads may traverse it.
#include <cstdint>
#include <vector>

#include "bvh/cache_aligned.h"
#include "bvh/node.h"

namespace tripla {

/// Depth bound enforced by the builder (build_sah.cpp) and the traversal stack size
/// (traverse.h): nearest-first traversal pushes at most one node per level.
inline constexpr std::uint32_t bvh_max_depth = 64;

struct Bvh {
    CacheAlignedVector<BvhNode> nodes;
    std::vector<std::uint32_t> tri_ids;

    bool empty() const noexcept { return nodes.empty(); }
};

}  // namespace tripla
