#pragma once
/// The traversal stack of the multi-ray kernels of the 8-wide BVH (trace_packet,
/// traverse_packet.h, and trace_group, traverse_group.h). An entry names a node or a leaf
/// (`child`; `packs`, 0 for a node) and the set of rays that entered it (`rays`); what else it
/// keeps (per-ray or smallest entry distances) is the kernel's. Shared: how a node's hit
/// children are ordered onto the stack, and the walk that pops entries and tests leaves until
/// the next node. Both kernels thereby visit in the same order as before they shared it, so
/// their results are unchanged (tests/unit/bvh/stream_traversal_test.cpp).
/// Thread safety: one stack per traversal call.
#include <cstdint>

#include "bvh/bvh.h"
#include "bvh/trace_query.h"
#include "math/assert.h"

namespace tripla::detail {

template <class Entry>
struct RaySetStack {
    /// Each level of the tree pushes at most 7 of a node's 8 children (the nearest is taken at
    /// once), and the depth is at most bvh_max_depth (bvh.h).
    static constexpr std::uint32_t capacity = 7 * bvh_max_depth + 1;
    Entry entries[capacity];
    std::uint32_t size = 0;

    /// A node's n hit children hit[0..n) (n <= 8, in child order): the one to visit now into
    /// `next` and the others pushed. Closest hit: sorted by `key(k)` with the farthest pushed
    /// first, the nearest next (an insertion sort, so equal keys keep the later child nearer);
    /// any hit: hit[0] next and the others pushed in order (any hit ends a ray, so order
    /// matters less than the sort's cost). Returns whether there is a next (n > 0).
    template <Query Q, class Key>
    [[gnu::always_inline]] bool take_nearest(const Entry* hit, int n, Key&& key, Entry& next) noexcept {
        if (n == 0) return false;
        if (n == 1) {
            next = hit[0];
            return true;
        }
        if constexpr (Q == Query::Any) {
            next = hit[0];
            for (int k = 1; k < n; ++k) entries[size++] = hit[k];
        } else {
            int order[8];
            for (int k = 0; k < n; ++k) {
                int j = k;
                for (; j > 0 && key(order[j - 1]) < key(k); --j) order[j] = order[j - 1];
                order[j] = k;
            }
            for (int k = 0; k < n - 1; ++k) entries[size++] = hit[order[k]];
            next = hit[order[n - 1]];
        }
        TRIPLA_ASSERT(size <= capacity);
        return true;
    }

    /// Walks on from `next` (when `have_next`) or from the entries it pops, testing each leaf
    /// with `leaf(first pack, pack count, rays)`, until a node is next (as trace_wide): returns
    /// true with `next` that node. A popped entry's rays are first narrowed to `keep(entry)`
    /// (the rays still live whose hit is not nearer than the box) and the entry dropped when
    /// none is left. Returns false when the walk is over: the stack is empty, or (any hit)
    /// `live`, which the leaf test clears ray by ray, holds no ray.
    template <Query Q, class Keep, class Leaf, class Mask>
    [[gnu::always_inline]] bool next_node(Entry& next, bool have_next, Keep&& keep, Leaf&& leaf,
                                          const Mask& live) noexcept {
        for (;;) {
            if (!have_next) {
                if (size == 0) return false;
                next = entries[--size];
                next.rays = keep(next);
                if (next.rays == 0) continue;
            }
            have_next = false;
            if (next.packs == 0) return true;
            leaf(next.child, next.packs, next.rays);
            if (Q == Query::Any && live == 0) return false;
        }
    }
};

}  // namespace tripla::detail
