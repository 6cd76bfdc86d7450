#pragma once
/// The inverse of transpose_lanes (geom/lane_rows.h): eight rows of 8 lanes back into eight
/// consecutive floats of each lane's structure, for the batched integrator's shading groups
/// (their rows computed on 8 lanes, their per-lane code reading structures). Values are
/// moved, never computed. Thread safe (pure).
#include <immintrin.h>

namespace tripla {

/// lanes[l][r] = rows[r][l] for r, l < 8: each rows[r] 32-byte aligned (a null row stores
/// zeros), each lanes[l] writable for 8 floats (unaligned).
inline void transpose_rows_to_lanes(const float* const rows[8], float* const lanes[8]) noexcept {
    __m256 v[8];
    for (int r = 0; r < 8; ++r) v[r] = rows[r] ? _mm256_load_ps(rows[r]) : _mm256_setzero_ps();
    const __m256 a0 = _mm256_unpacklo_ps(v[0], v[1]), a1 = _mm256_unpackhi_ps(v[0], v[1]);
    const __m256 a2 = _mm256_unpacklo_ps(v[2], v[3]), a3 = _mm256_unpackhi_ps(v[2], v[3]);
    const __m256 a4 = _mm256_unpacklo_ps(v[4], v[5]), a5 = _mm256_unpackhi_ps(v[4], v[5]);
    const __m256 a6 = _mm256_unpacklo_ps(v[6], v[7]), a7 = _mm256_unpackhi_ps(v[6], v[7]);
    const __m256 b0 = _mm256_shuffle_ps(a0, a2, 0x44), b1 = _mm256_shuffle_ps(a0, a2, 0xee);
    const __m256 b2 = _mm256_shuffle_ps(a1, a3, 0x44), b3 = _mm256_shuffle_ps(a1, a3, 0xee);
    const __m256 b4 = _mm256_shuffle_ps(a4, a6, 0x44), b5 = _mm256_shuffle_ps(a4, a6, 0xee);
    const __m256 b6 = _mm256_shuffle_ps(a5, a7, 0x44), b7 = _mm256_shuffle_ps(a5, a7, 0xee);
    _mm256_storeu_ps(lanes[0], _mm256_permute2f128_ps(b0, b4, 0x20));
    _mm256_storeu_ps(lanes[1], _mm256_permute2f128_ps(b1, b5, 0x20));
    _mm256_storeu_ps(lanes[2], _mm256_permute2f128_ps(b2, b6, 0x20));
    _mm256_storeu_ps(lanes[3], _mm256_permute2f128_ps(b3, b7, 0x20));
    _mm256_storeu_ps(lanes[4], _mm256_permute2f128_ps(b0, b4, 0x31));
    _mm256_storeu_ps(lanes[5], _mm256_permute2f128_ps(b1, b5, 0x31));
    _mm256_storeu_ps(lanes[6], _mm256_permute2f128_ps(b2, b6, 0x31));
    _mm256_storeu_ps(lanes[7], _mm256_permute2f128_ps(b3, b7, 0x31));
}

}  // namespace tripla
