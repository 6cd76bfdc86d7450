#pragma once
/// The throughput update and Russian roulette's survival probability
/// (render/russian_roulette.h) on 8 lanes of AVX, for the batched integrator's BSDF stage:
/// each lane makes the scalar code's IEEE operations in its order, std::min / std::max and
/// max_component's ?: as the selects they are defined as, so each lane has the per-path
/// loop's bits (tests/unit/render/surface_lanes_test.cpp, RouletteLanes.*). Thread safe.
#include <immintrin.h>

#include "geom/lane_rows.h"
#include "render/russian_roulette.h"

namespace tripla {

/// throughput[l] *= weight[l] (Spectrum's *=: per channel), then survive[l] =
/// russian_roulette_survival(throughput[l]), for the 8 lanes.
inline void throughput_and_survival_x8(Vec3Lanes& throughput, const Vec3Lanes& weight, float* survive) noexcept {
    const __m256 r = _mm256_mul_ps(_mm256_load_ps(throughput.x), _mm256_load_ps(weight.x));
    const __m256 g = _mm256_mul_ps(_mm256_load_ps(throughput.y), _mm256_load_ps(weight.y));
    const __m256 b = _mm256_mul_ps(_mm256_load_ps(throughput.z), _mm256_load_ps(weight.z));
    _mm256_store_ps(throughput.x, r);
    _mm256_store_ps(throughput.y, g);
    _mm256_store_ps(throughput.z, b);
    // max_component: m = r > g ? r : g; m > b ? m : b.
    const __m256 m = _mm256_blendv_ps(g, r, _mm256_cmp_ps(r, g, _CMP_GT_OQ));
    const __m256 mx = _mm256_blendv_ps(b, m, _mm256_cmp_ps(m, b, _CMP_GT_OQ));
    const __m256 root = _mm256_sqrt_ps(mx);
    // std::max(lo, root) = (lo < root) ? root : lo; std::min(1, x) = (x < 1) ? x : 1.
    const __m256 lo = _mm256_set1_ps(kRussianRouletteMinSurvival), one = _mm256_set1_ps(1.0f);
    const __m256 at_least = _mm256_blendv_ps(lo, root, _mm256_cmp_ps(lo, root, _CMP_LT_OQ));
    _mm256_store_ps(survive, _mm256_blendv_ps(one, at_least, _mm256_cmp_ps(at_least, one, _CMP_LT_OQ)));
}

}  // namespace tripla
