#pragma once
/// The cosine-weighted hemisphere of sampling/warp.h on 8 lanes of AVX, for the batched
/// integrator's shading groups: the square's points and the directions as rows of 8 floats
/// (structure of arrays). Each lane makes the scalar functions' IEEE operations in their
/// order (sample_uniform_disk_concentric's wedge choice as a select, its sincos by the same
/// polynomial, math/poly_trig.h), so each lane's direction has the scalar function's bits
/// (tests/unit/sampling/warp_lanes_test.cpp). Thread safe (pure functions).
#include <immintrin.h>

#include "math/poly_trig.h"
#include "sampling/warp.h"

namespace tripla {

/// sample_uniform_disk_concentric({ux[l], uy[l]}) = (dx[l], dy[l]) for the 8 lanes.
[[gnu::always_inline]] inline void sample_uniform_disk_concentric_x8(__m256 ux, __m256 uy, __m256& dx,
                                                                     __m256& dy) noexcept {
    const __m256 one = _mm256_set1_ps(1.0f), two = _mm256_set1_ps(2.0f), zero = _mm256_setzero_ps();
    const __m256 ox = _mm256_sub_ps(_mm256_mul_ps(two, ux), one);
    const __m256 oy = _mm256_sub_ps(_mm256_mul_ps(two, uy), one);
    // std::abs: the sign bit cleared.
    const __m256 magnitude = _mm256_castsi256_ps(_mm256_set1_epi32(0x7fffffff));
    const __m256 wide = _mm256_cmp_ps(_mm256_and_ps(ox, magnitude), _mm256_and_ps(oy, magnitude), _CMP_GT_OQ);
    const __m256 r = _mm256_blendv_ps(oy, ox, wide);
    // The centre's lanes divide 0 by 0 here; their NaN is replaced by the scalar's zeros below.
    const __m256 q = _mm256_div_ps(_mm256_blendv_ps(ox, oy, wide), r);
    const __m256 phi = _mm256_mul_ps(_mm256_set1_ps(kPi / 4.0f), q);
    const SinCos<F8> sc = poly_sincos_quarter(F8{phi});
    const __m256 s = sc.sin.v, c = sc.cos.v;
    const __m256 centre = _mm256_and_ps(_mm256_cmp_ps(ox, zero, _CMP_EQ_OQ), _mm256_cmp_ps(oy, zero, _CMP_EQ_OQ));
    dx = _mm256_andnot_ps(centre, _mm256_mul_ps(r, _mm256_blendv_ps(s, c, wide)));
    dy = _mm256_andnot_ps(centre, _mm256_mul_ps(r, _mm256_blendv_ps(c, s, wide)));
}

/// sample_cosine_hemisphere({ux[l], uy[l]}) = (x[l], y[l], z[l]) for the 8 lanes.
[[gnu::always_inline]] inline void sample_cosine_hemisphere_x8(__m256 ux, __m256 uy, __m256& x, __m256& y,
                                                               __m256& z) noexcept {
    sample_uniform_disk_concentric_x8(ux, uy, x, y);
    const __m256 rest = _mm256_sub_ps(_mm256_sub_ps(_mm256_set1_ps(1.0f), _mm256_mul_ps(x, x)), _mm256_mul_ps(y, y));
    // safe_sqrt's std::max(rest, 0): MAXPS(0, rest) is 0 > rest ? 0 : rest, which keeps a
    // NaN and a -0 as std::max does.
    z = _mm256_sqrt_ps(_mm256_max_ps(_mm256_setzero_ps(), rest));
}

}  // namespace tripla
