#pragma once
/// Rows of 8 lanes (structure of arrays) for the batched integrator's shading groups, and
/// the 8 x 8 transpose that turns eight lanes' structures into rows: the values are moved,
/// never computed, so a row holds each lane's value bit for bit. Thread safe (pure).
#include <immintrin.h>

namespace tripla {

/// Three rows of 8 lanes: x[l], y[l], z[l] are lane l's vector.
struct alignas(32) Vec3Lanes {
    float x[8] = {}, y[8] = {}, z[8] = {};
};

/// v[r][l] becomes v[l][r] for r, l < 8, in registers: pairs, then quads within each 128-bit
/// half, then the halves exchanged (24 shuffles). Its own inverse.
[[gnu::always_inline]] inline void transpose8x8(__m256 v[8]) noexcept {
    const __m256 a0 = _mm256_unpacklo_ps(v[0], v[1]), a1 = _mm256_unpackhi_ps(v[0], v[1]);
    const __m256 a2 = _mm256_unpacklo_ps(v[2], v[3]), a3 = _mm256_unpackhi_ps(v[2], v[3]);
    const __m256 a4 = _mm256_unpacklo_ps(v[4], v[5]), a5 = _mm256_unpackhi_ps(v[4], v[5]);
    const __m256 a6 = _mm256_unpacklo_ps(v[6], v[7]), a7 = _mm256_unpackhi_ps(v[6], v[7]);
    const __m256 b0 = _mm256_shuffle_ps(a0, a2, 0x44), b1 = _mm256_shuffle_ps(a0, a2, 0xee);
    const __m256 b2 = _mm256_shuffle_ps(a1, a3, 0x44), b3 = _mm256_shuffle_ps(a1, a3, 0xee);
    const __m256 b4 = _mm256_shuffle_ps(a4, a6, 0x44), b5 = _mm256_shuffle_ps(a4, a6, 0xee);
    const __m256 b6 = _mm256_shuffle_ps(a5, a7, 0x44), b7 = _mm256_shuffle_ps(a5, a7, 0xee);
    v[0] = _mm256_permute2f128_ps(b0, b4, 0x20), v[1] = _mm256_permute2f128_ps(b1, b5, 0x20);
    v[2] = _mm256_permute2f128_ps(b2, b6, 0x20), v[3] = _mm256_permute2f128_ps(b3, b7, 0x20);
    v[4] = _mm256_permute2f128_ps(b0, b4, 0x31), v[5] = _mm256_permute2f128_ps(b1, b5, 0x31);
    v[6] = _mm256_permute2f128_ps(b2, b6, 0x31), v[7] = _mm256_permute2f128_ps(b3, b7, 0x31);
}

/// rows[r][l] = lanes[l][r] for r, l < 8: eight consecutive floats of each lane (each
/// lanes[l] readable for 8 floats) into eight rows; a null rows[r] is not stored. Eight
/// loads, 24 shuffles and up to eight stores, where filling the rows float by float takes 64
/// loads and stores.
inline void transpose_lanes(const float* const lanes[8], float* const rows[8]) noexcept {
    __m256 v[8];
    for (int l = 0; l < 8; ++l) v[l] = _mm256_loadu_ps(lanes[l]);
    transpose8x8(v);
    for (int k = 0; k < 8; ++k)
        if (rows[k]) _mm256_store_ps(rows[k], v[k]);
}

}  // namespace tripla
