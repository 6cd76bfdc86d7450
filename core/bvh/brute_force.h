#pragma once
/// The traversals' oracle: every record tested in order, no BVH.
#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <span>

#include "bvh/trace_query.h"
#include "geom/hit.h"
#include "geom/ray.h"
#include "geom/record_concept.h"

namespace tripla {

/// Brute force over all records in order, no BVH: the traversal's oracle in the tests and
/// in the benchmark's validation. `hit.id` is the index into `records`. Same acceptance
/// rule as trace (t_max shrinks to each accepted hit, so ties go to the last record).
template <TriangleRecord R, Query Q>
bool trace_brute_force(std::span<const R> records, const Ray& ray, TraceHit& hit) noexcept {
    const typename R::RayPrep prep = R::prepare(ray);
    float t_max = ray.t_max;
    bool found = false;
    for (std::size_t i = 0; i < records.size(); ++i) {
        TriHit h;
        if (records[i].intersect(prep, t_max, h)) {
            hit = TraceHit{h.t, h.beta, h.gamma, static_cast<std::uint32_t>(i)};
            if constexpr (Q == Query::Any) return true;
            t_max = h.t;
            found = true;
        }
    }
    return found;
}

/// A widened record's brute-force hit that a BVH may legitimately not return: its computed
/// barycentrics lie outside the closed triangle (accepted only through the bound), so the
/// crossing may lie outside the triangle's box (by up to the bound; found on
/// 2CylinderEngine.glb, a 233-unit sliver whose widened hit is 6e-4 outside its box:
/// tests/unit/bvh/traverse_test.cpp, MatchesBruteForceOnRealMesh), and
/// the traversal then returns the next hit (a neighbour at the same t within rounding) or
/// nothing (a ray grazing past a silhouette). Never tolerated for a plain-inside hit.
inline bool widened_hit_culled(bool got, float t_got, const TraceHit& want) {
    const float edge = std::min({want.beta, want.gamma, 1.0f - want.beta - want.gamma});
    return edge < 0.0f && (!got || t_got >= want.t);
}

}  // namespace tripla
