#pragma once
/// The one BVH traversal: closest hit or any hit, for every triangle record type, with
/// optional counters. `trace<R, Q, S>` is fully specialised at compile time; callers pick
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
#include <span>

#include "bvh/bvh.h"
#include "bvh/leaf_records.h"
#include "geom/hit.h"
#include "geom/ray.h"
#include "geom/record_concept.h"
#include "math/assert.h"
#include "math/error_bounds.h"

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

/// A traversal result: t, the barycentrics of vertices 1 and 2, and the leaf slot.
struct TraceHit {
    static constexpr std::uint32_t no_slot = 0xFFFFFFFFu;
    float t = std::numeric_limits<float>::infinity();
    float beta = 0.0f;
    float gamma = 0.0f;
    std::uint32_t slot = no_slot;
};

namespace detail {

/// Per-ray data of the slab test: origin, reciprocal direction and which box face is near
/// on each axis (from the sign bit, so -0 counts as negative like its -inf reciprocal).
struct BoxRay {
    Vec3f o;
    Vec3f inv_d;
    bool negative[3];
};

/// Inlined by force: once per ray, and GCC kept it out of line in trace_wide (a call per ray).
[[gnu::always_inline]] inline BoxRay prepare_box_ray(const Ray& ray) noexcept {
    // 1/+-0 = +-inf: a zero component makes that axis's slab distances +-inf, or NaN when
    // the origin lies exactly on the slab plane (0 * inf), which slab_test absorbs.
    const Vec3f inv{1.0f / ray.d.x, 1.0f / ray.d.y, 1.0f / ray.d.z};
    return BoxRay{ray.o, inv, {std::signbit(ray.d.x), std::signbit(ray.d.y),
                               std::signbit(ray.d.z)}};
}

/// Ize 2013, "Robust BVH Ray Traversal", JCGT 2(2), sec. 3 (pbrt-v4 sec. 6.8.2): each slab
/// distance (b - o) * inv_d carries three roundings (the reciprocal, the difference, the
/// product), so it is within a factor 1 +- gamma_3 of the exact one; widening the far end by
/// (1 + 2 gamma_3) keeps every box the exact ray meets —
/// tests/unit/bvh/traverse_test.cpp, RaysTouchingABoxEdgeHit.
inline constexpr float slab_far_scale = 1.0f + 2.0f * higham_gamma(3);

/// Returns true if the ray meets the closed box within [t_min, t_max] and writes the entry
/// distance. NaN (origin on a slab plane with a zero direction component: the ray lies in
/// that face's plane, so the slab does not restrict it) is absorbed by writing each
/// running min/max with the candidate first: `c > acc ? c : acc` keeps acc for a NaN c.
inline bool slab_test(const BvhNode& node, const BoxRay& r, float t_min, float t_max,
                      float& t_entry) noexcept {
    float entry = t_min;
    float exit = std::numeric_limits<float>::infinity();
    for (int a = 0; a < 3; ++a) {
        const float near_plane = r.negative[a] ? node.hi[a] : node.lo[a];
        const float far_plane = r.negative[a] ? node.lo[a] : node.hi[a];
        const float t_near = (near_plane - r.o[a]) * r.inv_d[a];
        const float t_far = (far_plane - r.o[a]) * r.inv_d[a];
        entry = t_near > entry ? t_near : entry;
        exit = t_far < exit ? t_far : exit;
    }
    // Scaling the ray's own t_max too only makes the test more conservative.
    exit = t_max < exit ? t_max : exit;
    t_entry = entry;
    return entry <= exit * slab_far_scale;
}

}  // namespace detail

template <TriangleRecord R, Query Q, Stats S>
bool trace(const Bvh& bvh, const LeafRecords<R>& leaves, const Ray& ray, TraceHit& hit,
           [[maybe_unused]] TraversalCounters& counters) noexcept {
    if (bvh.empty()) return false;
    if (!(is_finite(ray.o) && !std::isnan(ray.d.x) && !std::isnan(ray.d.y) &&
          !std::isnan(ray.d.z)))
        return false;
    const detail::BoxRay box_ray = detail::prepare_box_ray(ray);
    const typename R::RayPrep prep = R::prepare(ray);
    const BvhNode* nodes = bvh.nodes.data();
    const R* records = leaves.records.data();

    float t_max = ray.t_max;
    bool found = false;
    float t_entry = 0.0f;
    if constexpr (S == Stats::On) ++counters.box_tests;
    if (!detail::slab_test(nodes[0], box_ray, ray.t_min, t_max, t_entry)) return false;

    struct Entry {
        std::uint32_t node;
        float t_entry;
    };
    Entry stack[bvh_max_depth];
    std::uint32_t stack_size = 0;
    std::uint32_t current = 0;
    for (;;) {
        const BvhNode& node = nodes[current];
        if constexpr (S == Stats::On) ++counters.node_visits;
        if (node.is_leaf()) {
            const std::uint32_t end = node.first + node.count;
            for (std::uint32_t i = node.first; i < end; ++i) {
                if constexpr (S == Stats::On) ++counters.tri_tests;
                TriHit h;
                if (records[i].intersect(prep, t_max, h)) {
                    hit = TraceHit{h.t, h.beta, h.gamma, i};
                    if constexpr (Q == Query::Any) return true;
                    t_max = h.t;
                    found = true;
                }
            }
        } else {
            const std::uint32_t left = node.first;
            float t_left = 0.0f;
            float t_right = 0.0f;
            if constexpr (S == Stats::On) counters.box_tests += 2;
            const bool hit_left =
                detail::slab_test(nodes[left], box_ray, ray.t_min, t_max, t_left);
            const bool hit_right =
                detail::slab_test(nodes[left + 1], box_ray, ray.t_min, t_max, t_right);
            if (hit_left && hit_right) {
                // Nearest child first; the other waits with its entry distance so that it
                // can be skipped once a closer hit is known.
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
        // Pop the next node whose box may still hold a hit closer than t_max (the entry
        // distance is compared with the same widening as in slab_test).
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

/// Brute force over all records in order, no BVH: the traversal's oracle in the tests and
/// in the benchmark's validation. `hit.slot` is the index into `records`. Same acceptance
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

}  // namespace tripla
