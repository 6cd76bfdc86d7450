#pragma once
/// The ray-box slab test both traversals use (the wide one lane for lane, traverse_wide.h):
/// the per-ray part (BoxRay), the far-distance widening that keeps it conservative, and the
/// scalar test of one binary node. NaN behaviour and the widening's derivation below.
/// Thread safety: pure functions.
#include <cmath>
#include <limits>

#include "bvh/node.h"
#include "geom/ray.h"
#include "math/error_bounds.h"
#include "math/vec.h"

namespace tripla {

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

}  // namespace tripla
