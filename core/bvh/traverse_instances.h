#pragma once
/// Traversal of a top-level BVH over instances (render/accel.h): the binary Bvh built from
/// the instances' world boxes (build_sah's box form, `tri_ids` = instance ids), walked
/// nearest child first by walk_binary.h (the walk of traverse.h), calling `enter(id, t_max)` for each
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
#include "bvh/walk_binary.h"
#include "geom/ray.h"

namespace tripla {

template <Query Q, class Enter>
bool trace_instances(const Bvh& top, const Ray& ray, float& t_max, Enter&& enter) noexcept {
    if (top.empty()) return false;
    if (!(is_finite(ray.o) && is_finite(ray.d))) return false;
    const detail::BoxRay box_ray = detail::prepare_box_ray(ray);
    TraversalCounters unused;
    return detail::walk_binary<Q, Stats::Off>(top.nodes.data(), box_ray, ray.t_min, t_max, unused,
                                              [&](std::uint32_t begin, std::uint32_t end) {
                                                  bool found = false;
                                                  for (std::uint32_t i = begin; i < end; ++i)
                                                      if (enter(top.tri_ids[i], t_max)) {
                                                          if constexpr (Q == Query::Any) return true;
                                                          found = true;
                                                      }
                                                  return found;
                                              });
}

}  // namespace tripla
