#pragma once
/// SIMD lanes: W floats in one SSE (W = 4) or AVX (W = 8) register, with the operations the
/// triangle packs (tri_planes_simd.h, tri_projection_simd.h, tri_planes_robust_simd.h) and
/// the wide box test (bvh/traverse_wide.h) use, and the lane predicates as the packs combine
/// them. Every operation is one correctly rounded IEEE instruction, so a lane computes what
/// scalar code computes in the same order. Record-independent: a header of its own so the
/// BVH needs no triangle header for it.
#include <immintrin.h>

namespace tripla {

namespace detail {

/// W float lanes in one SSE (W = 4) or AVX (W = 8) register, with the few operations the
/// packs use. Each is a single correctly rounded IEEE instruction, so a lane computes what
/// the scalar code computes when the order of operations is the same.
template <int W>
struct Lanes;

template <>
struct Lanes<4> {
    using F = __m128;
    static F load(const float* p) noexcept { return _mm_load_ps(p); }
    static F broadcast(const float* p) noexcept { return _mm_broadcast_ss(p); }
    static F set1(float v) noexcept { return _mm_set1_ps(v); }
    static F add(F a, F b) noexcept { return _mm_add_ps(a, b); }
    static F sub(F a, F b) noexcept { return _mm_sub_ps(a, b); }
    static F mul(F a, F b) noexcept { return _mm_mul_ps(a, b); }
    static F div(F a, F b) noexcept { return _mm_div_ps(a, b); }
    /// Flips the sign bit, like scalar unary minus.
    static F neg(F a) noexcept { return _mm_xor_ps(a, _mm_set1_ps(-0.0f)); }
    /// Ordered, quiet predicates: false when either operand is NaN.
    static F ge(F a, F b) noexcept { return _mm_cmp_ps(a, b, _CMP_GE_OQ); }
    static F le(F a, F b) noexcept { return _mm_cmp_ps(a, b, _CMP_LE_OQ); }
    static F both(F a, F b) noexcept { return _mm_and_ps(a, b); }
    static F either(F a, F b) noexcept { return _mm_or_ps(a, b); }
    /// `c > acc ? c : acc` and `c < acc ? c : acc`: MAXPS/MINPS return the second operand
    /// when either is NaN, so a NaN candidate keeps the accumulator.
    static F max_keep(F c, F acc) noexcept { return _mm_max_ps(c, acc); }
    static F min_keep(F c, F acc) noexcept { return _mm_min_ps(c, acc); }
    static unsigned mask(F m) noexcept { return static_cast<unsigned>(_mm_movemask_ps(m)); }
    static void store(float* p, F a) noexcept { _mm_store_ps(p, a); }
};

template <>
struct Lanes<8> {
    using F = __m256;
    static F load(const float* p) noexcept { return _mm256_load_ps(p); }
    static F broadcast(const float* p) noexcept { return _mm256_broadcast_ss(p); }
    static F set1(float v) noexcept { return _mm256_set1_ps(v); }
    static F add(F a, F b) noexcept { return _mm256_add_ps(a, b); }
    static F sub(F a, F b) noexcept { return _mm256_sub_ps(a, b); }
    static F mul(F a, F b) noexcept { return _mm256_mul_ps(a, b); }
    static F div(F a, F b) noexcept { return _mm256_div_ps(a, b); }
    static F neg(F a) noexcept { return _mm256_xor_ps(a, _mm256_set1_ps(-0.0f)); }
    static F ge(F a, F b) noexcept { return _mm256_cmp_ps(a, b, _CMP_GE_OQ); }
    static F le(F a, F b) noexcept { return _mm256_cmp_ps(a, b, _CMP_LE_OQ); }
    static F both(F a, F b) noexcept { return _mm256_and_ps(a, b); }
    static F either(F a, F b) noexcept { return _mm256_or_ps(a, b); }
    static F max_keep(F c, F acc) noexcept { return _mm256_max_ps(c, acc); }
    static F min_keep(F c, F acc) noexcept { return _mm256_min_ps(c, acc); }
    static unsigned mask(F m) noexcept { return static_cast<unsigned>(_mm256_movemask_ps(m)); }
    static void store(float* p, F a) noexcept { _mm256_store_ps(p, a); }
};

/// Lane predicates as the packs combine them: with AVX-512VL in the build (the bench preset's
/// -march=native on Zen 4), opmask registers, so that compares are EVEX-encoded and may read
/// all 32 vector registers (a VEX compare reaches only ymm0-15, which the robust test's nine
/// compares crowd; measured on elephant.glb: within +-2 points of the vector masks, so a
/// matter of register room rather than speed); else the all-ones vector masks of Lanes.
/// Same predicates (ordered, quiet), same bits either way.
template <int W>
struct LaneMasks {
    using L = Lanes<W>;
    using F = typename L::F;
#if defined(__AVX512VL__)
    using M = __mmask8;
    static M ge(F a, F b) noexcept {
        if constexpr (W == 8) return _mm256_cmp_ps_mask(a, b, _CMP_GE_OQ);
        else return _mm_cmp_ps_mask(a, b, _CMP_GE_OQ);
    }
    static M le(F a, F b) noexcept {
        if constexpr (W == 8) return _mm256_cmp_ps_mask(a, b, _CMP_LE_OQ);
        else return _mm_cmp_ps_mask(a, b, _CMP_LE_OQ);
    }
    static M gt(F a, F b) noexcept {
        if constexpr (W == 8) return _mm256_cmp_ps_mask(a, b, _CMP_GT_OQ);
        else return _mm_cmp_ps_mask(a, b, _CMP_GT_OQ);
    }
    static M both(M a, M b) noexcept { return static_cast<M>(a & b); }
    static M either(M a, M b) noexcept { return static_cast<M>(a | b); }
    static unsigned bits(M m) noexcept { return static_cast<unsigned>(m); }
#else
    using M = F;
    static M ge(F a, F b) noexcept { return L::ge(a, b); }
    static M le(F a, F b) noexcept { return L::le(a, b); }
    static M gt(F a, F b) noexcept {
        if constexpr (W == 8) return _mm256_cmp_ps(a, b, _CMP_GT_OQ);
        else return _mm_cmp_ps(a, b, _CMP_GT_OQ);
    }
    static M both(M a, M b) noexcept { return L::both(a, b); }
    static M either(M a, M b) noexcept { return L::either(a, b); }
    static unsigned bits(M m) noexcept { return L::mask(m); }
#endif
};

}  // namespace detail

}  // namespace tripla
