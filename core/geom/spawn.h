#pragma once
/// Robust origins for secondary rays (pbrt-v4, Pharr, Jakob & Humphreys, sec. 6.8.4-6.8.6):
/// a hit point rebuilt from barycentrics carries an absolute error bounded per component;
/// the spawned origin is pushed along the geometric normal by that bound projected on the
/// normal, to the side the new ray leaves by, then one float further away from the
/// surface per component, so the new ray cannot hit its own surface again.
/// tests/unit/geom/spawn_test.cpp (SpawnedRaysNeverReintersect, near and far from the origin).
/// Thread safe (pure functions).
#include <algorithm>

#include "math/error_bounds.h"
#include "math/float_bits.h"
#include "math/vec.h"

namespace tripla {

/// A hit point and a per-component bound on its absolute error.
struct SurfacePoint {
    Vec3f p;
    Vec3f error;
};

/// P = b0 v0 + b1 v1 + b2 v2 in float with b0 = 1 - b1 - b2. pbrt-v4 eq. (6.26): the error is
/// at most gamma_7 (|b0 v0| + |b1 v1| + |b2 v2|) per component; the barycentrics' own error
/// moves P within the triangle's plane and does not matter for leaving the surface. The
/// bound is padded by a factor of 2 for the rounding of b0 itself.
inline SurfacePoint surface_point(Vec3f v0, Vec3f v1, Vec3f v2, float b1, float b2) noexcept {
    const float b0 = 1.0f - b1 - b2;
    const Vec3f p = b0 * v0 + b1 * v1 + b2 * v2;
    const Vec3f sum = abs(b0 * v0) + abs(b1 * v1) + abs(b2 * v2);
    return {p, (2.0f * higham_gamma(7)) * sum};
}

/// The origin for a ray leaving the surface at `sp` in direction `w`, with `ng` the geometric
/// normal (any length, either orientation).
inline Vec3f offset_ray_origin(const SurfacePoint& sp, Vec3f ng, Vec3f w) noexcept;

/// The same with n = normalize(ng) already made: a renderer that spawns several rays from a
/// point normalises once (offset_ray_origin(sp, ng, w) == offset_ray_origin_normalized(sp,
/// normalize(ng), w), bit for bit).
inline Vec3f offset_ray_origin_normalized(const SurfacePoint& sp, Vec3f n, Vec3f w) noexcept {
    const float side = dot(w, n) < 0.0f ? -1.0f : 1.0f;
    // The point's own error bound can be 0 (a point exactly on an axis-aligned plane through
    // 0, e.g. a floor at y = 0), but the intersectors evaluate the plane distance n.O + d
    // with an error of up to about 2 gamma_4 |n|_1 |O|_inf (two dot products of |O|-sized
    // terms, tri_planes.h / tri_projection.h), and a distance that is too small underflows
    // t = distance / (n.D) to -0, which t_min = 0 accepts. So the offset is at least
    // 16 u |P|_inf (above that error for unit n), and at least 2^-100 so that t stays far
    // from underflow for |D| < 2^40 — tests/unit/geom/spawn_test.cpp,
    // SpawnTest.ExactPointOnAxisAlignedPlane (found on the Cornell and materials floors).
    const float floor_d = 16.0f * float_unit_roundoff * max_component(abs(sp.p)) + 0x1p-100f;
    const float d = std::max(dot(abs(n), sp.error), floor_d);
    const Vec3f po = sp.p + (side * d) * n;
    // Round away from p along every axis the normal has a component on: the addition may
    // have rounded back towards the surface.
    // Per named component rather than a loop over operator[], which GCC 12 kept in memory
    // (stack round trips: this function was 6-10 % of a Cornell render, issue 13).
    const auto away_from_surface = [side](float p, float n_i) noexcept {
        const float away = side * n_i;
        if (away > 0.0f) return next_float_up(p);
        if (away < 0.0f) return next_float_down(p);
        return p;
    };
    return {away_from_surface(po.x, n.x), away_from_surface(po.y, n.y),
            away_from_surface(po.z, n.z)};
}

inline Vec3f offset_ray_origin(const SurfacePoint& sp, Vec3f ng, Vec3f w) noexcept {
    return offset_ray_origin_normalized(sp, normalize(ng), w);
}

}  // namespace tripla
