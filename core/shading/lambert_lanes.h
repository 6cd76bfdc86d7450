#pragma once
/// LambertBsdf::sample (shading/bsdf_gltf.h) on 8 lanes of AVX, for the batched
/// integrator's shading groups: wo's local z, the BSDF draw and the results as rows of 8
/// floats. Each lane makes the scalar function's IEEE operations in its order (the
/// cosine-weighted hemisphere of sampling/warp_lanes.h, then its pdf), so each lane's
/// direction and pdf have LambertBsdf::sample's bits
/// (tests/unit/shading/lambert_lanes_test.cpp). The weight is the reflectance, as in the
/// scalar class; the caller keeps it per lane. Thread safe (pure functions).
#include <immintrin.h>

#include "sampling/warp_lanes.h"

namespace tripla {

/// For each lane l: LambertBsdf::sample(wo with z wo_z[l], {ux[l], uy[l]}, -) gives
/// wi = (wi_x[l], wi_y[l], wi_z[l]) and pdf[l]. Returns the lanes whose pdf is > 0 (bit l);
/// a lane that the scalar function returns early from (wo below the horizon) gets pdf 0
/// and a direction that nothing reads (the scalar sample's default wi).
[[gnu::always_inline]] inline unsigned lambert_sample_x8(__m256 wo_z, __m256 ux, __m256 uy, __m256& wi_x, __m256& wi_y,
                                                         __m256& wi_z, __m256& pdf) noexcept {
    sample_cosine_hemisphere_x8(ux, uy, wi_x, wi_y, wi_z);
    const __m256 zero = _mm256_setzero_ps();
    const __m256 ok = _mm256_and_ps(_mm256_cmp_ps(wo_z, zero, _CMP_GT_OQ), _mm256_cmp_ps(wi_z, zero, _CMP_GT_OQ));
    // cosine_hemisphere_pdf: std::max(cos, 0) * (1 / pi), MAXPS(0, cos) as in warp_lanes.h.
    pdf = _mm256_and_ps(ok, _mm256_mul_ps(_mm256_max_ps(zero, wi_z), _mm256_set1_ps(kInvPi)));
    return static_cast<unsigned>(_mm256_movemask_ps(_mm256_cmp_ps(pdf, zero, _CMP_GT_OQ)));
}

}  // namespace tripla
