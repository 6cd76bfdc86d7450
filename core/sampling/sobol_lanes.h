#pragma once
/// One draw of up to 8 samplers at once (the batched integrator's shading groups,
/// render/batched_integrator.h): lane l gets the next pattern of sampler l, as its own
/// get_1d / get_2d / get_3d would return it, bit for bit. Lane = path here, where
/// sampling/sobol_block.h puts two patterns of one path side by side: each lane's sampler
/// state (SobolSampler::LaneWords) and table rows are read as 16-byte quads and turned into
/// rows of 8 lanes (a 4 x 4 transpose in each half of an AVX register), and every other step
/// is the same 32-bit integer operation as the scalar definition on 8 lanes (wrapping
/// multiply, xor, add, shifts), so the values are the same
/// (tests/unit/sampling/sobol_lanes_test.cpp).
///
/// Why: in a shading group the scalar samplers' draws are eight dependent chains, each
/// starting from its own sampler state in memory; here they are one chain of the same
/// length, and a pattern's 2-3 components of 8 lanes take one pass. The patterns' seeds are
/// hashed on the 8 lanes rather than read from the pixels' seed caches: a cached seed is
/// three dependent loads per lane and pattern (the sampler's cache pointer, the cache's fill
/// count, the seed words), which took 40 % of the draws' time, and its branch on the fill;
/// the hashes are ten multiplies per pattern on 8 lanes, overlapped with the other
/// patterns'. Draws of 1 or 2 components (every draw of a Lambertian path) compute Sobol
/// dimensions 0 and 1 with bit operations on the 8 lanes (sobol_reversed_01_x8) instead of
/// 32 per-lane table reads and a second transpose. Thread safe (pure but for the samplers
/// it is given).
#include <immintrin.h>

#include <bit>
#include <cstdint>

#include "sampling/sampler.h"
#include "sampling/sobol_block.h"

namespace tripla {

namespace detail {

/// rows[d] lane l = quads[l] word d (d = 0-3, l = 0-7).
[[gnu::always_inline]] inline void transpose_quads(const __m128i quads[8], __m256i rows[4]) noexcept {
    const __m256i r0 = _mm256_set_m128i(quads[4], quads[0]);
    const __m256i r1 = _mm256_set_m128i(quads[5], quads[1]);
    const __m256i r2 = _mm256_set_m128i(quads[6], quads[2]);
    const __m256i r3 = _mm256_set_m128i(quads[7], quads[3]);
    // In each 128-bit half: (a0 b0 a1 b1), (a2 b2 a3 b3) of the pairs, then their halves.
    const __m256i t0 = _mm256_unpacklo_epi32(r0, r1);
    const __m256i t1 = _mm256_unpackhi_epi32(r0, r1);
    const __m256i t2 = _mm256_unpacklo_epi32(r2, r3);
    const __m256i t3 = _mm256_unpackhi_epi32(r2, r3);
    rows[0] = _mm256_unpacklo_epi64(t0, t2);
    rows[1] = _mm256_unpackhi_epi64(t0, t2);
    rows[2] = _mm256_unpacklo_epi64(t1, t3);
    rows[3] = _mm256_unpackhi_epi64(t1, t3);
}

/// sobol_reversed(y, 0) and sobol_reversed(y, 1) (sampling/sampler.h) of each lane, without
/// the tables. With i = reverse_bits(y) the Sobol index: dimension 0's generator matrix is
/// the bit reversal, so sobol(i, 0) = y and sobol_reversed(y, 0) = reverse_bits(y).
/// Dimension 1's (polynomial x + 1, make_sobol_matrices: V_j = V_{j-1} ^ (V_{j-1} >> 1)) is
/// Pascal's triangle mod 2: bit 31 - r of sobol(i, 1) is the xor of the index bits i_j with
/// binom(j, r) odd, which by Lucas's theorem are the j whose binary digits contain r's
/// (j AND r = r). Reversed, bit r of sobol_reversed(y, 1) is the xor of the bits j of
/// z = reverse_bits(y) over the supersets j of r: the superset transform over the five bits
/// of a bit position, one shift-and-xor per position bit b (z ^= (z >> 2^b) where position
/// bit b is 0). Exact integer operations: the tables' values bit for bit
/// (tests/unit/sampling/sobol_lanes_test.cpp, SobolLanes.DimensionsZeroAndOneByBitsEqualTheTables).
[[gnu::always_inline]] inline void sobol_reversed_01_x8(__m256i y, __m256i& dim0, __m256i& dim1) noexcept {
    const __m256i z = reverse_bits_x8(y);
    dim0 = z;
    __m256i x = z;
    x = _mm256_xor_si256(x, _mm256_and_si256(_mm256_srli_epi32(x, 1), _mm256_set1_epi32(0x55555555)));
    x = _mm256_xor_si256(x, _mm256_and_si256(_mm256_srli_epi32(x, 2), _mm256_set1_epi32(0x33333333)));
    x = _mm256_xor_si256(x, _mm256_and_si256(_mm256_srli_epi32(x, 4), _mm256_set1_epi32(0x0f0f0f0f)));
    x = _mm256_xor_si256(x, _mm256_and_si256(_mm256_srli_epi32(x, 8), _mm256_set1_epi32(0x00ff00ff)));
    dim1 = _mm256_xor_si256(x, _mm256_srli_epi32(x, 16));
}

/// mix32 (sampling/sampler.h) on 8 lanes.
[[gnu::always_inline]] inline __m256i mix32_x8(__m256i x) noexcept {
    x = _mm256_xor_si256(x, _mm256_srli_epi32(x, 16));
    x = _mm256_mullo_epi32(x, _mm256_set1_epi32(0x7feb352d));
    x = _mm256_xor_si256(x, _mm256_srli_epi32(x, 15));
    x = _mm256_mullo_epi32(x, _mm256_set1_epi32(static_cast<int>(0x846ca68bu)));
    return _mm256_xor_si256(x, _mm256_srli_epi32(x, 16));
}

/// hash_combine(a, b) on 8 lanes, given mix32(b) + 0x9e3779b9 (wrapping sums: their order
/// does not change the bits).
[[gnu::always_inline]] inline __m256i hash_combine_x8(__m256i a, __m256i mixed_b_plus_golden) noexcept {
    const __m256i sum = _mm256_add_epi32(_mm256_add_epi32(mixed_b_plus_golden, _mm256_slli_epi32(a, 6)),
                                         _mm256_srli_epi32(a, 2));
    return mix32_x8(_mm256_xor_si256(a, sum));
}

/// hash_combine(a, b) on 8 lanes for a constant b (its mix32 made at compile time).
[[gnu::always_inline]] inline __m256i hash_combine_x8(__m256i a, std::uint32_t b) noexcept {
    return hash_combine_x8(a, _mm256_set1_epi32(static_cast<int>(mix32(b) + 0x9e3779b9u)));
}

/// The seeds of pattern `pattern` of each lane's pixel (SobolSampler::make_seeds on 8 lanes):
/// seeds[0] the index shuffle's, seeds[1 + d] component d's (d < Components).
template <int Components>
[[gnu::always_inline]] inline void pattern_seeds_x8(__m256i pixel_seed, __m256i pattern, __m256i (&seeds)[4]) noexcept {
    const __m256i golden = _mm256_set1_epi32(static_cast<int>(0x9e3779b9u));
    const __m256i seed = hash_combine_x8(pixel_seed, _mm256_add_epi32(mix32_x8(pattern), golden));
    seeds[0] = hash_combine_x8(seed, SobolSampler::kShuffleSalt);
    for (int d = 0; d < Components; ++d) seeds[1 + d] = hash_combine_x8(seed, static_cast<std::uint32_t>(d));
}

/// out[d][l] = component d (d < Components <= 3) of the pattern whose seeds (pattern_seeds_x8)
/// are lane l of `seeds`, for the sample whose reversed index is lane l of
/// `sample_index_reversed`: the value sobol_block gives that pattern.
template <int Components>
[[gnu::always_inline]] inline void sobol_lanes(__m256i sample_index_reversed, const __m256i (&seeds)[4],
                                               float (&out)[Components][8]) noexcept {
    static_assert(Components >= 1 && Components <= 3);
    // The index shuffle (Burley 2020, sec. 4), one value per lane.
    const __m256i shuffled = laine_karras_permutation_x8(sample_index_reversed, seeds[0]);
    __m256i sobol[4];
    if constexpr (Components <= 2) {
        sobol_reversed_01_x8(shuffled, sobol[0], sobol[1]);
    } else {
        // sobol_reversed(y, d) for d = 0-3: per lane four 16-byte rows of the interleaved tables.
        const SobolInterleavedTables& tables = kSobolInterleavedTables;
        alignas(32) std::uint32_t y[8];
        _mm256_store_si256(reinterpret_cast<__m256i*>(y), shuffled);
        __m128i quads[8];
        for (int l = 0; l < 8; ++l) {
            const auto row = [&](int b) {
                return _mm_load_si128(reinterpret_cast<const __m128i*>(tables.t[b][(y[l] >> (8 * b)) & 0xffu]));
            };
            quads[l] = _mm_xor_si128(_mm_xor_si128(row(0), row(1)), _mm_xor_si128(row(2), row(3)));
        }
        transpose_quads(quads, sobol);
    }
    for (int d = 0; d < Components; ++d) {
        const __m256i scrambled = reverse_bits_x8(laine_karras_permutation_x8(sobol[d], seeds[1 + d]));
        // to_unit_float: the top 24 bits, exact in a float, times 2^-24.
        _mm256_storeu_ps(out[d], _mm256_mul_ps(_mm256_cvtepi32_ps(_mm256_srli_epi32(scrambled, 8)),
                                               _mm256_set1_ps(0x1p-24f)));
    }
}

/// What the lanes' draws read of their samplers, as rows: lane l of each is sampler l's
/// LaneWords field (idle lanes: zeros).
struct SamplerLaneRows {
    __m256i pixel_seed, sample_index_reversed, pattern;
};

/// A lane that draws nothing reads these (any readable quad).
inline constexpr SobolSampler::LaneWords kIdleLaneWords{0, 0, 0, 0};

/// The lanes' LaneWords as rows, each active sampler read once (one quad) and its next
/// `draws` patterns taken.
[[gnu::always_inline]] inline SamplerLaneRows take_lane_patterns(SobolSampler* const samplers[8], unsigned active,
                                                                 std::uint32_t draws) noexcept {
    __m128i quads[8];
    for (int l = 0; l < 8; ++l) {
        const SobolSampler::LaneWords& w = (active >> l & 1u) ? samplers[l]->lane_words() : kIdleLaneWords;
        quads[l] = _mm_load_si128(reinterpret_cast<const __m128i*>(&w));
    }
    __m256i rows[4];
    transpose_quads(quads, rows);
    for (unsigned rest = active; rest != 0; rest &= rest - 1) samplers[std::countr_zero(rest)]->skip_patterns(draws);
    return {rows[0], rows[1], rows[2]};
}

/// Draw `k` of the lanes' patterns taken by take_lane_patterns (pattern + k of each lane).
template <int Components>
[[gnu::always_inline]] inline void draw_taken_lanes(const SamplerLaneRows& rows, int k,
                                                    float (&out)[Components][8]) noexcept {
    __m256i seeds[4];
    pattern_seeds_x8<Components>(rows.pixel_seed, _mm256_add_epi32(rows.pattern, _mm256_set1_epi32(k)), seeds);
    sobol_lanes<Components>(rows.sample_index_reversed, seeds, out);
}

}  // namespace detail

/// The next Draws draws of samplers[l] for every lane l set in `active` (bit l), Components of
/// each: out[k][c][l] is component c of lane l's k-th draw, what Draws successive calls of
/// draw_lanes would give; lanes not set keep their sampler untouched (and may be null) and
/// get unspecified values. Why several at once: a draw is one dependent chain of about a
/// dozen multiplies (the seeds' hashes, the index shuffle, then the component scramble), so
/// successive draws in one pass overlap their chains, and each lane's sampler is read once.
template <int Components, int Draws>
inline void draw_lanes_run(SobolSampler* const samplers[8], unsigned active,
                           float (&out)[Draws][Components][8]) noexcept {
    const detail::SamplerLaneRows rows = detail::take_lane_patterns(samplers, active, Draws);
    for (int k = 0; k < Draws; ++k) detail::draw_taken_lanes<Components>(rows, k, out[k]);
}

/// The next sizeof...(Components) draws of samplers[l] for every lane l set in `active`, the
/// k-th with the k-th Components and into the k-th `out` (out[c][l]: component c of lane l's
/// draw), as successive draw_lanes calls would give them (a glTF vertex's light pick, light
/// point and BSDF sample: draw_lanes_successive<2, 2, 3>); lanes not set as in draw_lanes_run.
/// Each lane's sampler is read once.
template <int... Components>
inline void draw_lanes_successive(SobolSampler* const samplers[8], unsigned active,
                                  float (&... out)[Components][8]) noexcept {
    const detail::SamplerLaneRows rows = detail::take_lane_patterns(samplers, active, sizeof...(Components));
    int k = 0;
    (detail::draw_taken_lanes<Components>(rows, k++, out), ...);  // left to right: k = 0, 1, ...
}

/// The next draw of samplers[l] for every lane l set in `active` (bit l), Components of it
/// into out[0..Components)[l]; lanes not set keep their sampler untouched (and may be null)
/// and get unspecified values.
template <int Components>
inline void draw_lanes(SobolSampler* const samplers[8], unsigned active, float (&out)[Components][8]) noexcept {
    draw_lanes_run<Components, 1>(samplers, active, reinterpret_cast<float (&)[1][Components][8]>(out));
}

}  // namespace tripla
