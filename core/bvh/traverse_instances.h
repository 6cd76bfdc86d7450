#pragma once
/// Traversal of a top-level BVH over instances (render/accel.h): the binary Bvh built from
/// the instances' world boxes (build_sah's box form, `tri_ids` = instance ids), walked
/// nearest child first with the slab test of traverse.h, calling `enter(id, t_max)` for each
/// instance whose box the ray meets within [ray.t_min, t_max]. `enter` transforms the ray
/// into the instance and traces its bottom-level BVH; it returns true when it found a hit,
/// and for Query::Closest it lowers t_max to that hit's t (the ray parameter is the same in
/// both spaces: the object ray is o' = M^-1 o, d' = M^-1 d, unnormalised, so t stays
/// comparable across instances and with the flattened triangles).
///
/// Contract: returns true iff some `enter` call returned true; Query::Any stops at the
/// first. The box test is conservative (Ize 2013, slab_test.h), so an instance whose world
/// box the exact ray meets is always entered. NaN: a ray with a non-finite origin or
/// direction enters nothing. Thread safety: reads only.
#include <cstdint>

#include "bvh/bvh.h"
#include "bvh/slab_test.h"
#include "bvh/trace_query.h"
#include "geom/ray.h"
#include "math/assert.h"

namespace tripla {

template <Query Q, class Enter>
bool trace_instances(const Bvh& top, const Ray& ray, float& t_max, Enter&& enter) noexcept {
    if (top.empty()) return false;
    if (!(is_finite(ray.o) && is_finite(ray.d))) return false;
    const detail::BoxRay box_ray = detail::prepare_box_ray(ray);
    const BvhNode* nodes = top.nodes.data();
    float t_entry = 0.0f;
    if (!detail::slab_test(nodes[0], box_ray, ray.t_min, t_max, t_entry)) return false;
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
        if (node.is_leaf()) {
            for (std::uint32_t i = node.first; i < node.first + node.count; ++i) {
                if (enter(top.tri_ids[i], t_max)) {
                    if constexpr (Q == Query::Any) return true;
                    found = true;
                }
            }
        } else {
            const std::uint32_t left = node.first;
            float t_left = 0.0f, t_right = 0.0f;
            const bool hit_left = detail::slab_test(nodes[left], box_ray, ray.t_min, t_max, t_left);
            const bool hit_right =
                detail::slab_test(nodes[left + 1], box_ray, ray.t_min, t_max, t_right);
            if (hit_left && hit_right) {
                const bool left_first = t_left <= t_right;
                current = left_first ? left : left + 1;
                TRIPLA_ASSERT(stack_size < bvh_max_depth);
                stack[stack_size++] =
                    Entry{left_first ? left + 1 : left, left_first ? t_right : t_left};
                continue;
            }
            if (hit_left || hit_right) {
                current = hit_left ? left : left + 1;
                continue;
            }
        }
        for (;;) {
            if (stack_size == 0) return found;
            const Entry e = stack[--stack_size];
            if (e.t_entry <= t_max * detail::slab_far_scale) {
                current = e.node;
                break;
            }
        }
    }
}

}  // namespace tripla
