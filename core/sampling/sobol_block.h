#pragma once
/// Two of the sampler's Sobol patterns at once: the eight values of patterns k and k + 1,
/// components 0-3, computed in one pass of AVX2 lanes (lane = 4 x pattern + component). The
/// values are those of the scalar definition bit for bit: every step is the same integer
/// operation on 32-bit lanes (wrapping multiply, xor, add, shifts, table reads), and the
/// final conversion of a value below 2^24 to float is exact
/// (tests/unit/sampling/sampler_test.cpp, SobolSampler.DrawsEqualTheDefinition and
/// SobolBlock.EqualsTheScalarComponents).
///
/// Why: a draw of the scalar form is one dependent chain (index shuffle, four table reads,
/// component scramble, bit reversal), about 55 cycles of latency for 2-3 components, and a
/// path vertex makes four of them; this pass makes two patterns' components in one chain of
/// the same length and a sixth of the instructions (the scalar sampler costs 15-17 % of a
/// Cornell render's cycles; docs/performance.md). Thread safe (pure).
#include <immintrin.h>

#include <cstdint>


namespace tripla::detail {

/// Seeds of two patterns as the sampler stores them: {shuffle, component 0, 1, 2} each.
struct SobolSeedPair {
    std::uint32_t v[8];
};

/// Burley 2020, §3, listing 2: laine_karras_permutation of sampling/sampler.h, repeated here
/// so that this header stands alone (SobolBlock.EqualsTheScalarComponents compares them).
constexpr std::uint32_t laine_karras_scalar(std::uint32_t x, std::uint32_t seed) noexcept {
    x += seed;
    x ^= x * 0x6c50b47cu;
    x ^= x * 0xb82f1e52u;
    x ^= x * 0xc7afe638u;
    x ^= x * 0x8d22f6e6u;
    return x;
}

/// The same on 8 lanes.
inline __m256i laine_karras_permutation_x8(__m256i x, __m256i seed) noexcept {
    x = _mm256_add_epi32(x, seed);
    x = _mm256_xor_si256(x, _mm256_mullo_epi32(x, _mm256_set1_epi32(0x6c50b47c)));
    x = _mm256_xor_si256(x, _mm256_mullo_epi32(x, _mm256_set1_epi32(static_cast<int>(0xb82f1e52u))));
    x = _mm256_xor_si256(x, _mm256_mullo_epi32(x, _mm256_set1_epi32(static_cast<int>(0xc7afe638u))));
    x = _mm256_xor_si256(x, _mm256_mullo_epi32(x, _mm256_set1_epi32(static_cast<int>(0x8d22f6e6u))));
    return x;
}

/// reverse_bits on 8 lanes: each byte's bits through a nibble table, then the bytes of each
/// lane swapped.
inline __m256i reverse_bits_x8(__m256i x) noexcept {
    const __m256i nibble_reversed =
        _mm256_setr_epi8(0x0, 0x8, 0x4, 0xc, 0x2, 0xa, 0x6, 0xe, 0x1, 0x9, 0x5, 0xd, 0x3, 0xb, 0x7, 0xf,
                         0x0, 0x8, 0x4, 0xc, 0x2, 0xa, 0x6, 0xe, 0x1, 0x9, 0x5, 0xd, 0x3, 0xb, 0x7, 0xf);
    const __m256i low_nibbles = _mm256_set1_epi8(0x0f);
    const __m256i lo = _mm256_and_si256(x, low_nibbles);
    const __m256i hi = _mm256_and_si256(_mm256_srli_epi16(x, 4), low_nibbles);
    // A reversed nibble is below 16, so shifting it by 4 within 16-bit lanes stays in its byte.
    const __m256i bytes_reversed = _mm256_or_si256(_mm256_slli_epi16(_mm256_shuffle_epi8(nibble_reversed, lo), 4),
                                                   _mm256_shuffle_epi8(nibble_reversed, hi));
    const __m256i byte_swap = _mm256_setr_epi8(3, 2, 1, 0, 7, 6, 5, 4, 11, 10, 9, 8, 15, 14, 13, 12, 3, 2, 1, 0, 7,
                                               6, 5, 4, 11, 10, 9, 8, 15, 14, 13, 12);
    return _mm256_shuffle_epi8(bytes_reversed, byte_swap);
}

/// SobolReversedTables rearranged for sobol_block: t[b][v] holds the four dimensions' entries
/// for byte b of the index having value v, so one 16-byte read serves all four dimensions.
struct SobolInterleavedTables {
    alignas(64) std::uint32_t t[4][256][4];
};

/// out[4 p + d] = the sampler's component d of pattern k + p (p = 0, 1; d = 0-3), for the
/// sample whose reversed index is `sample_index_reversed` and the patterns' seeds `seeds`:
/// to_unit_float(reverse_bits(LK(sobol_reversed(LK(sample_index_reversed, shuffle), d),
/// component_seed[d]))), with `tables` = SobolReversedTables interleaved by dimension
/// (sampling/sampler.h, kSobolInterleavedTables). Component 3 has no seed of its own (the
/// sampler never returns it) and gets the shuffle seed.
/// `seed_words` points to the eight seed words (the layout of SobolSeedPair): the sampler
/// passes its seed cache's words directly, as a copy to the stack first (a store of four
/// dwords or a rep movs, then one 32-byte load) stalls the load on store forwarding.
inline void sobol_block(std::uint32_t sample_index_reversed, const std::uint32_t* seed_words,
                        const SobolInterleavedTables& tables, float* out) noexcept {
    const __m256i s = _mm256_loadu_si256(reinterpret_cast<const __m256i*>(seed_words));
    const __m256i component_seed = _mm256_permutevar8x32_epi32(s, _mm256_setr_epi32(1, 2, 3, 0, 5, 6, 7, 4));
    // The index shuffle is one value per pattern: two scalar chains side by side.
    const std::uint32_t y[2] = {laine_karras_scalar(sample_index_reversed, seed_words[0]),
                                laine_karras_scalar(sample_index_reversed, seed_words[4])};
    // sobol_reversed(y, d) for d = 0-3 at once: four 16-byte reads per pattern (AVX2 gathers
    // measured slower on Zen 4: 57 % of this function's cycles).
    __m128i x[2];
    for (int p = 0; p < 2; ++p) {
        const auto row = [&](int b) {
            const std::uint32_t v = (y[p] >> (8 * b)) & 0xffu;
            return _mm_load_si128(reinterpret_cast<const __m128i*>(tables.t[b][v]));
        };
        x[p] = _mm_xor_si128(_mm_xor_si128(row(0), row(1)), _mm_xor_si128(row(2), row(3)));
    }
    const __m256i sobol = _mm256_set_m128i(x[1], x[0]);
    const __m256i scrambled = reverse_bits_x8(laine_karras_permutation_x8(sobol, component_seed));
    // to_unit_float: the top 24 bits, exact in a float, times 2^-24.
    const __m256 value =
        _mm256_mul_ps(_mm256_cvtepi32_ps(_mm256_srli_epi32(scrambled, 8)), _mm256_set1_ps(0x1p-24f));
    _mm256_storeu_ps(out, value);
}

inline void sobol_block(std::uint32_t sample_index_reversed, const SobolSeedPair& seeds,
                        const SobolInterleavedTables& tables, float* out) noexcept {
    sobol_block(sample_index_reversed, seeds.v, tables, out);
}

}  // namespace tripla::detail
