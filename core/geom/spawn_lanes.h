#pragma once
/// offset_ray_origin_normalized (geom/spawn.h) on 8 lanes of AVX, for the batched
/// integrator's shading groups: the points, error bounds, normals and directions as rows of
/// 8 floats per axis (structure of arrays). Each lane makes the scalar function's IEEE
/// operations in the scalar function's order (a product, sum, compare and select for each
/// of its products, sums, compares and ?:), so each lane's origin has the same bits
/// (tests/unit/geom/spawn_test.cpp, SpawnLanes.*). Thread safe (pure functions).
#include <immintrin.h>

#include "geom/lane_rows.h"
#include "geom/spawn.h"
#include "math/error_bounds.h"

namespace tripla {

namespace detail {

/// step_away_from_surface on 8 lanes of one axis.
[[gnu::always_inline]] inline __m256 step_away_from_surface_x8(__m256 v, __m256 away) noexcept {
    const __m256 zero = _mm256_setzero_ps();
    const __m256i up = _mm256_castps_si256(_mm256_cmp_ps(away, zero, _CMP_GT_OQ));
    const __m256i down = _mm256_castps_si256(_mm256_cmp_ps(away, zero, _CMP_LT_OQ));
    __m256i bits = _mm256_castps_si256(v);
    const __m256i moving_zero =
        _mm256_and_si256(_mm256_castps_si256(_mm256_cmp_ps(v, zero, _CMP_EQ_OQ)), _mm256_or_si256(up, down));
    const __m256i sign_bit = _mm256_set1_epi32(static_cast<int>(0x80000000u));
    bits = _mm256_blendv_epi8(bits, _mm256_and_si256(down, sign_bit), moving_zero);
    const __m256i step_up = _mm256_or_si256(_mm256_slli_epi32(_mm256_srai_epi32(bits, 31), 1), _mm256_set1_epi32(1));
    const __m256i step_down = _mm256_sub_epi32(_mm256_setzero_si256(), step_up);
    __m256i step = _mm256_or_si256(_mm256_and_si256(up, step_up), _mm256_and_si256(down, step_down));
    const __m256 nan = _mm256_cmp_ps(v, v, _CMP_UNORD_Q);
    const __m256i stuck = _mm256_or_si256(
        _mm256_castps_si256(nan),
        _mm256_or_si256(
            _mm256_and_si256(up, _mm256_castps_si256(_mm256_cmp_ps(v, _mm256_set1_ps(INFINITY), _CMP_EQ_OQ))),
            _mm256_and_si256(down, _mm256_castps_si256(_mm256_cmp_ps(v, _mm256_set1_ps(-INFINITY), _CMP_EQ_OQ)))));
    step = _mm256_andnot_si256(stuck, step);
    return _mm256_castsi256_ps(_mm256_add_epi32(bits, step));
}

/// `c ? a : b` per lane for a compare mask c.
[[gnu::always_inline]] inline __m256 select_x8(__m256 c, __m256 a, __m256 b) noexcept {
    return _mm256_blendv_ps(b, a, c);
}

}  // namespace detail

/// out lane l = offset_ray_origin_normalized({p_l, error_l}, n_l, w_l) for all 8 lanes.
inline void offset_ray_origins_normalized(const Vec3Lanes& p, const Vec3Lanes& error, const Vec3Lanes& n,
                                          const Vec3Lanes& w, Vec3Lanes& out) noexcept {
    const __m256 px = _mm256_load_ps(p.x), py = _mm256_load_ps(p.y), pz = _mm256_load_ps(p.z);
    const __m256 nx = _mm256_load_ps(n.x), ny = _mm256_load_ps(n.y), nz = _mm256_load_ps(n.z);
    const __m256 zero = _mm256_setzero_ps();
    const auto dot = [](__m256 ax, __m256 ay, __m256 az, __m256 bx, __m256 by, __m256 bz) {
        return _mm256_add_ps(_mm256_add_ps(_mm256_mul_ps(ax, bx), _mm256_mul_ps(ay, by)), _mm256_mul_ps(az, bz));
    };
    // std::abs: the sign bit cleared.
    const auto abs = [](__m256 a) { return _mm256_andnot_ps(_mm256_set1_ps(-0.0f), a); };
    const __m256 wn = dot(_mm256_load_ps(w.x), _mm256_load_ps(w.y), _mm256_load_ps(w.z), nx, ny, nz);
    const __m256 side = detail::select_x8(_mm256_cmp_ps(wn, zero, _CMP_LT_OQ), _mm256_set1_ps(-1.0f),
                                          _mm256_set1_ps(1.0f));
    // max_component(abs(p)): a.x > a.y ? (a.x > a.z ? a.x : a.z) : (a.y > a.z ? a.y : a.z).
    const __m256 ax = abs(px), ay = abs(py), az = abs(pz);
    const __m256 largest = detail::select_x8(
        _mm256_cmp_ps(ax, ay, _CMP_GT_OQ), detail::select_x8(_mm256_cmp_ps(ax, az, _CMP_GT_OQ), ax, az),
        detail::select_x8(_mm256_cmp_ps(ay, az, _CMP_GT_OQ), ay, az));
    const __m256 floor_d = _mm256_add_ps(_mm256_mul_ps(_mm256_set1_ps(16.0f * float_unit_roundoff), largest),
                                         _mm256_set1_ps(0x1p-100f));
    const __m256 bound = dot(abs(nx), abs(ny), abs(nz), _mm256_load_ps(error.x), _mm256_load_ps(error.y),
                             _mm256_load_ps(error.z));
    // std::max(bound, floor_d) = bound < floor_d ? floor_d : bound.
    const __m256 d = detail::select_x8(_mm256_cmp_ps(bound, floor_d, _CMP_LT_OQ), floor_d, bound);
    const __m256 push = _mm256_mul_ps(side, d);
    const auto axis = [&](__m256 pc, __m256 nc, float* o) {
        const __m256 po = _mm256_add_ps(pc, _mm256_mul_ps(push, nc));
        _mm256_store_ps(o, detail::step_away_from_surface_x8(po, _mm256_mul_ps(side, nc)));
    };
    axis(px, nx, out.x);
    axis(py, ny, out.y);
    axis(pz, nz, out.z);
}

}  // namespace tripla
