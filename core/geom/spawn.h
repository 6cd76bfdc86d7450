#pragma once
/// Robust origins for secondary rays (pbrt-v4, Pharr, Jakob & Humphreys, sec. 6.8.4-6.8.6):
/// a hit point rebuilt from barycentrics carries an absolute error bounded per component;
/// the spawned origin is pushed along the geometric normal by that bound projected on the
/// normal, to the side the new ray leaves by, then one float further away from the
/// surface per component, so the new ray cannot hit its own surface again.
/// tests/unit/geom/spawn_test.cpp (SpawnedRaysNeverReintersect, near and far from the origin).
/// Thread safe (pure functions).
#include <immintrin.h>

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

/// next_float_up(p_i) where away_i > 0, next_float_down(p_i) where away_i < 0, p_i where
/// away_i is 0 (or NaN): the last step of offset_ray_origin_normalized, on four SSE lanes
/// without a branch. The scalar form (a branch per component, and a result assembled on the
/// stack that the caller reads back as one 8-byte load, a store-forwarding stall) costs 6 %
/// of a Cornell render's cycles (docs/performance.md). The same bits as next_float_up/down
/// for every input, NaN, infinities and both zeros included (tests/unit/geom/spawn_test.cpp,
/// StepAwayFromSurface.EqualsNextFloatUpAndDown).
[[gnu::always_inline]] inline Vec3f step_away_from_surface(Vec3f p, Vec3f away) noexcept {
    const __m128 v = _mm_setr_ps(p.x, p.y, p.z, 0.0f);
    const __m128 a = _mm_setr_ps(away.x, away.y, away.z, 0.0f);
    const __m128 zero = _mm_setzero_ps();
    const __m128i up = _mm_castps_si128(_mm_cmpgt_ps(a, zero));
    const __m128i down = _mm_castps_si128(_mm_cmplt_ps(a, zero));
    __m128i bits = _mm_castps_si128(v);
    // A zero of either sign steps from +0 up and from -0 down (next_float_up/down's rule).
    const __m128i moving_zero = _mm_and_si128(_mm_castps_si128(_mm_cmpeq_ps(v, zero)), _mm_or_si128(up, down));
    const __m128i sign_bit = _mm_set1_epi32(static_cast<int>(0x80000000u));
    bits = _mm_blendv_epi8(bits, _mm_and_si128(down, sign_bit), moving_zero);
    // One step up the number line is +1 on the bits of a positive float, -1 on a negative one.
    const __m128i step_up = _mm_or_si128(_mm_slli_epi32(_mm_srai_epi32(bits, 31), 1), _mm_set1_epi32(1));
    const __m128i step_down = _mm_sub_epi32(_mm_setzero_si128(), step_up);
    __m128i step = _mm_or_si128(_mm_and_si128(up, step_up), _mm_and_si128(down, step_down));
    // NaN stays, +inf stays when stepping up, -inf when stepping down.
    const __m128 nan = _mm_cmpunord_ps(v, v);
    const __m128i stuck = _mm_or_si128(
        _mm_castps_si128(nan),
        _mm_or_si128(_mm_and_si128(up, _mm_castps_si128(_mm_cmpeq_ps(v, _mm_set1_ps(INFINITY)))),
                     _mm_and_si128(down, _mm_castps_si128(_mm_cmpeq_ps(v, _mm_set1_ps(-INFINITY))))));
    step = _mm_andnot_si128(stuck, step);
    const __m128 r = _mm_castsi128_ps(_mm_add_epi32(bits, step));
    return {_mm_cvtss_f32(r), _mm_cvtss_f32(_mm_movehdup_ps(r)), _mm_cvtss_f32(_mm_movehl_ps(r, r))};
}

/// The origin for a ray leaving the surface at `sp` in direction `w`, with `ng` the geometric
/// normal (any length, either orientation).
inline Vec3f offset_ray_origin(const SurfacePoint& sp, Vec3f ng, Vec3f w) noexcept;

/// The same with n = normalize(ng) already made: a renderer that spawns several rays from a
/// point normalises once (offset_ray_origin(sp, ng, w) == offset_ray_origin_normalized(sp,
/// normalize(ng), w), bit for bit).
[[gnu::always_inline]] inline Vec3f offset_ray_origin_normalized(const SurfacePoint& sp, Vec3f n,
                                                                  Vec3f w) noexcept {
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
    return step_away_from_surface(po, side * n);
}

inline Vec3f offset_ray_origin(const SurfacePoint& sp, Vec3f ng, Vec3f w) noexcept {
    return offset_ray_origin_normalized(sp, normalize(ng), w);
}

}  // namespace tripla
