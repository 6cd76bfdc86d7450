#pragma once
/// The walk of a binary Bvh shared by the triangle traversal (traverse.h) and the
/// top-level instance traversal (traverse_instances.h): nearest child first, the farther
/// one stacked with its entry distance so that it is skipped once a hit closer than it is
/// known, with the conservative slab test (Ize 2013, slab_test.h).
///
/// `visit_leaf(begin, end)` tests the leaf's slots [begin, end): it returns true when it
/// found a hit, and for Query::Closest it has lowered `t_max` (the same variable the walk
/// tests boxes against) to that hit's t. Returns true iff some visit_leaf did; Query::Any
/// stops at the first. The callers check the ray for NaN/infinity first. Reads only.
#include <cstdint>

#include "bvh/bvh.h"
#include "bvh/slab_test.h"
#include "bvh/trace_query.h"
#include "math/assert.h"

namespace tripla::detail {

template <Query Q, Stats S, class VisitLeaf>
bool walk_binary(const BvhNode* nodes, const BoxRay& box_ray, float t_min, float& t_max,
                 [[maybe_unused]] TraversalCounters& counters, VisitLeaf&& visit_leaf) noexcept {
    float t_entry = 0.0f;
    if constexpr (S == Stats::On) ++counters.box_tests;
    if (!slab_test(nodes[0], box_ray, t_min, t_max, t_entry)) return false;

    struct Entry {
        std::uint32_t node;
        float t_entry;
    };
    Entry stack[bvh_max_depth];
    std::uint32_t stack_size = 0;
    std::uint32_t current = 0;
    bool found = false;
    for (;;) {
        const BvhNode& node = nodes[current];
        if constexpr (S == Stats::On) ++counters.node_visits;
        if (node.is_leaf()) {
            if (visit_leaf(node.first, node.first + node.count)) {
                if constexpr (Q == Query::Any) return true;
                found = true;
            }
        } else {
            const std::uint32_t left = node.first;
            float t_left = 0.0f;
            float t_right = 0.0f;
            if constexpr (S == Stats::On) counters.box_tests += 2;
            const bool hit_left = slab_test(nodes[left], box_ray, t_min, t_max, t_left);
            const bool hit_right = slab_test(nodes[left + 1], box_ray, t_min, t_max, t_right);
            if (hit_left && hit_right) {
                const bool left_first = t_left <= t_right;
                current = left_first ? left : left + 1;
                TRIPLA_ASSERT(stack_size < bvh_max_depth);
                stack[stack_size++] = Entry{left_first ? left + 1 : left, left_first ? t_right : t_left};
                continue;
            }
            if (hit_left || hit_right) {
                current = hit_left ? left : left + 1;
                continue;
            }
        }
        // Pop the next node whose box may still hold a hit closer than t_max (the entry
        // distance is compared with the same widening as in slab_test).
        for (;;) {
            if (stack_size == 0) return found;
            const Entry e = stack[--stack_size];
            if (e.t_entry <= t_max * slab_far_scale) {
                current = e.node;
                break;
            }
        }
    }
}

}  // namespace tripla::detail
