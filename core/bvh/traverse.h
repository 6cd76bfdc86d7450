#pragma once
/// Traversal of the binary BVH (the reference the wide one, traverse_wide.h, which the
/// renderer uses, is checked against): closest hit or any hit, for every triangle record
/// type, with optional counters. `trace<R, Q, S>` is fully specialised at compile time; callers pick
/// the instantiation once (per render or benchmark run), never per node or triangle.
///
/// Contract: returns true iff some record accepts the ray with t in [ray.t_min, ray.t_max];
/// for Query::Closest, `hit` then holds the smallest such t found (ties between triangles
/// at exactly the same t go to the one visited last) and the leaf slot of its record
/// (LeafRecords::tri_ids maps it to the primID); for Query::Any, the first accepted hit.
/// The box test is conservative (Ize 2013, below), so traversal never culls a box that the
/// exact ray meets: with the same record type it returns what brute force over all
/// records returns — tests/unit/bvh/traverse_test.cpp, MatchesBruteForce*.
/// NaN: a ray with a NaN or infinite origin or a NaN direction misses (checked once per
/// ray); otherwise NaNs from 0 * inf inside the slab test are absorbed (see slab_test).
/// Thread safety: reads only; any number of threads may trace concurrently.
#include <cmath>
#include <cstdint>
#include <cstddef>
#include <limits>

#include "bvh/bvh.h"
#include "bvh/leaf_records.h"
#include "bvh/slab_test.h"
#include "bvh/trace_query.h"
#include "bvh/walk_binary.h"
#include "geom/hit.h"
#include "geom/ray.h"
#include "geom/record_concept.h"
#include "math/assert.h"
#include "math/error_bounds.h"

namespace tripla {

template <TriangleRecord R, Query Q, Stats S>
bool trace(const Bvh& bvh, const LeafRecords<R>& leaves, const Ray& ray, TraceHit& hit,
           [[maybe_unused]] TraversalCounters& counters) noexcept {
    if (bvh.empty()) return false;
    if (!(is_finite(ray.o) && !std::isnan(ray.d.x) && !std::isnan(ray.d.y) &&
          !std::isnan(ray.d.z)))
        return false;
    const detail::BoxRay box_ray = detail::prepare_box_ray(ray);
    const typename R::RayPrep prep = R::prepare(ray);
    const R* records = leaves.records.data();
    float t_max = ray.t_max;
    return detail::walk_binary<Q, S>(
        bvh.nodes.data(), box_ray, ray.t_min, t_max, counters, [&](std::uint32_t begin, std::uint32_t end) {
            bool found = false;
            for (std::uint32_t i = begin; i < end; ++i) {
                if constexpr (S == Stats::On) ++counters.tri_tests;
                TriHit h;
                if (records[i].intersect(prep, t_max, h)) {
                    hit = TraceHit{h.t, h.beta, h.gamma, i};
                    if constexpr (Q == Query::Any) return true;
                    t_max = h.t;
                    found = true;
                }
            }
            return found;
        });
}

}  // namespace tripla
