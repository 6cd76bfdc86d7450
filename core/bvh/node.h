#pragma once
/// The 32-byte binary BVH node (Wald's layout, as in tinybvh): box min, a packed index, box
/// max, a count. Invariant: `count == 0` marks an inner node whose children are nodes
/// `first` and `first + 1`; `count > 0` marks a leaf holding records
/// [first, first + count) of the leaf-order arrays (leaf_records.h). The box is closed and
/// contains the boxes of everything below it. Plain value, thread safe.
#include <cstdint>

#include "math/bounds.h"
#include "math/vec.h"

namespace tripla {

struct alignas(32) BvhNode {
    Vec3f lo;              ///< offset  0: box minimum
    std::uint32_t first;   ///< offset 12: left child (inner) or first record (leaf)
    Vec3f hi;              ///< offset 16: box maximum
    std::uint32_t count;   ///< offset 28: 0 for an inner node, else the number of records

    constexpr bool is_leaf() const noexcept { return count != 0; }
    constexpr Bounds3f bounds() const noexcept { return {lo, hi}; }
};
static_assert(sizeof(BvhNode) == 32, "two nodes per cache line");

}  // namespace tripla
