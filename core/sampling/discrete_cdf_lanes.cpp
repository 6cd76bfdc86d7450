// DiscreteCdf::sample_lanes: the guide table's search (sampling/discrete_cdf.h) for 8
// numbers in AVX2 registers. Every lane makes sample()'s double operations (the clamp, the
// product u * n truncated to a bucket, the compares u < cdf(i + 1)), so it lands on the same
// bucket and the same bounds, and returns the unique first index whose step ends above u:
// sample()'s index, whatever the order of the search's steps.
#include <immintrin.h>

#include <algorithm>
#include <cmath>

#include "math/assert.h"
#include "sampling/discrete_cdf.h"

namespace tripla {
namespace {

/// Up to this many steps in the lanes' longest range the search counts the ends <= u (all
/// reads at once) instead of halving (each read after the last). A guide table's range
/// holds under 2 steps on average (discrete_cdf.h), so a group's longest is mostly 2 or 3.
constexpr int kLinearSearchMax = 4;

}  // namespace

void DiscreteCdf::sample_lanes(const double (&u)[8], std::uint32_t (&index)[8], float (&pmf)[8]) const noexcept {
    TRIPLA_ASSERT(!pmf_.empty());
    const std::size_t n = pmf_.size();
    // The gathers take signed 32-bit indices: a table that large keeps the scalar search.
    if (n >= 0x7FFFFFFFu) {
        for (int l = 0; l < 8; ++l) {
            const Sample s = sample(u[l]);
            index[l] = s.index, pmf[l] = s.pmf;
        }
        return;
    }
    const __m256d nd = _mm256_set1_pd(static_cast<double>(n));
    const __m256d below_one = _mm256_set1_pd(0x1.fffffffffffffp-1);
    // std::clamp(u, 0, 1 - 2^-53): MAXPD returns its second operand when either is NaN, so
    // NaN becomes 0; for every other u both instructions are the clamp's selects.
    const auto clamp = [&](const double* at) {
        return _mm256_min_pd(_mm256_max_pd(_mm256_loadu_pd(at), _mm256_setzero_pd()), below_one);
    };
    const __m256d u_lo = clamp(u), u_hi = clamp(u + 4);
    // The bucket, min(size_t(u * n), n - 1): u * n < n < 2^31 truncates exactly into int32.
    const __m256i bucket = _mm256_min_epi32(
        _mm256_set_m128i(_mm256_cvttpd_epi32(_mm256_mul_pd(u_hi, nd)), _mm256_cvttpd_epi32(_mm256_mul_pd(u_lo, nd))),
        _mm256_set1_epi32(static_cast<int>(n - 1)));
    const auto* guide = reinterpret_cast<const int*>(guide_.data());
    // upper_bound over ends[guide[bucket]] .. ends[guide[bucket + 1]] (both included).
    __m256i first = _mm256_i32gather_epi32(guide, bucket, 4);
    __m256i len = _mm256_sub_epi32(
        _mm256_add_epi32(_mm256_i32gather_epi32(guide + 1, bucket, 4), _mm256_set1_epi32(1)), first);
    const double* ends = cdf_.data() + 1;  // ends[i] = cdf(i + 1)
    const __m256i zero = _mm256_setzero_si256(), one = _mm256_set1_epi32(1);
    // The 64-bit compare masks of two halves as 8 x 32 bits in lane order.
    const __m256i pack = _mm256_setr_epi32(0, 2, 4, 6, 1, 3, 5, 7);
    const auto lanes_of = [&](__m256d lo, __m256d hi) {
        return _mm256_permute2x128_si256(_mm256_permutevar8x32_epi32(_mm256_castpd_si256(lo), pack),
                                         _mm256_permutevar8x32_epi32(_mm256_castpd_si256(hi), pack), 0x20);
    };
    // !(u < ends[at]) in the lanes of `reading` (a lane outside it may point past the last end).
    const auto past = [&](__m256i at, __m256i reading) {
        const __m256d end_lo = _mm256_mask_i32gather_pd(
            _mm256_setzero_pd(), ends, _mm256_castsi256_si128(at),
            _mm256_castsi256_pd(_mm256_cvtepi32_epi64(_mm256_castsi256_si128(reading))), 8);
        const __m256d end_hi = _mm256_mask_i32gather_pd(
            _mm256_setzero_pd(), ends, _mm256_extracti128_si256(at, 1),
            _mm256_castsi256_pd(_mm256_cvtepi32_epi64(_mm256_extracti128_si256(reading, 1))), 8);
        return _mm256_and_si256(reading, lanes_of(_mm256_cmp_pd(u_lo, end_lo, _CMP_NLT_UQ),
                                                  _mm256_cmp_pd(u_hi, end_hi, _CMP_NLT_UQ)));
    };
    alignas(32) int lens[8];
    _mm256_store_si256(reinterpret_cast<__m256i*>(lens), len);
    const int longest = *std::max_element(lens, lens + 8);
    if (longest <= kLinearSearchMax) {
        // The ends are sorted, so those <= u in the range are a prefix: upper_bound is the
        // range's start plus their count. The reads do not depend on each other (the binary
        // search's each wait for the last).
        __m256i count = zero;
        for (int k = 0; k < longest; ++k) {
            const __m256i at = _mm256_add_epi32(first, _mm256_set1_epi32(k));
            count = _mm256_sub_epi32(count, past(at, _mm256_cmpgt_epi32(len, _mm256_set1_epi32(k))));
        }
        first = _mm256_add_epi32(first, count);
    } else {
        for (;;) {
            const __m256i searching = _mm256_cmpgt_epi32(len, zero);
            if (_mm256_testz_si256(searching, searching)) break;
            const __m256i half = _mm256_srli_epi32(len, 1);
            const __m256i mid = _mm256_add_epi32(first, half);
            // upper_bound's step: !(u < end) moves past mid, else the range ends at mid.
            const __m256i right = past(mid, searching);
            first = _mm256_blendv_epi8(first, _mm256_add_epi32(mid, one), right);
            len = _mm256_blendv_epi8(half, _mm256_sub_epi32(_mm256_sub_epi32(len, half), one), right);
        }
    }
    _mm256_storeu_si256(reinterpret_cast<__m256i*>(index), first);
    _mm256_storeu_ps(pmf, _mm256_i32gather_ps(pmf_.data(), first, 4));
}

}  // namespace tripla
