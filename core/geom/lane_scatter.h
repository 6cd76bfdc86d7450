#pragma once
/// The inverse of transpose_lanes (geom/lane_rows.h): eight rows of 8 lanes back into eight
/// consecutive floats of each lane's structure, for the batched integrator's shading groups
/// (their rows computed on 8 lanes, their per-lane code reading structures). Values are
/// moved, never computed. Thread safe (pure).
#include <immintrin.h>

#include "geom/lane_rows.h"

namespace tripla {

/// lanes[l][r] = rows[r][l] for r, l < 8: each rows[r] 32-byte aligned (a null row stores
/// zeros), each lanes[l] writable for 8 floats (unaligned).
inline void transpose_rows_to_lanes(const float* const rows[8], float* const lanes[8]) noexcept {
    __m256 v[8];
    for (int r = 0; r < 8; ++r) v[r] = rows[r] ? _mm256_load_ps(rows[r]) : _mm256_setzero_ps();
    transpose8x8(v);
    for (int l = 0; l < 8; ++l) _mm256_storeu_ps(lanes[l], v[l]);
}

}  // namespace tripla
