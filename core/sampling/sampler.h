#pragma once
/// SobolSampler: the per-pixel sample stream of tripla, an Owen-scrambled Sobol sequence
/// padded to any number of dimensions by hash-based shuffling (Burley 2020, "Practical
/// Hash-based Owen Scrambling", JCGT 9(4), sections 3-5).
///
/// Why this and not a counter-based RNG: the integrator's 2D draws (pixel jitter, BSDF
/// directions, points on lights) get the (0,2)-sequence stratification of Sobol
/// dimensions 0 and 1 in every pixel, so noise falls faster than 1/sqrt(spp) on smooth
/// integrands, and it costs only integer hashing per draw; a counter-based RNG costs the
/// same and has no stratification.
///
/// Determinism: the value of every draw is a pure function of (pixel_index, sample_index,
/// seed, number of draws made before it); there is no shared or global state, so images
/// are bit-identical for any thread count and any tile order.
///
/// Each draw (get_1d, get_2d or get_3d) uses one fresh 4D Sobol "pattern": pattern p has
/// its own Owen-scrambled index shuffle and its own per-dimension Owen scrambling, both
/// seeded by a hash of (pixel, seed, p). Hence:
/// - in every pixel, and for every draw, the points of samples [0, 2^m) form a (0,m,2)-net
///   in the first two components (tests/unit/sampling/sampler_test.cpp,
///   SobolSampler.FirstTwoDimensionsAreZeroTwoNets), and every component alone is
///   stratified in 2^m intervals;
/// - draws of different patterns and different pixels are decorrelated by the hashing.
/// Values are in [0, 1) (24-bit floats, never 1). Not thread safe: one sampler per
/// (pixel, sample), which is cheap to construct (no allocation).
#include <bit>
#include <cstdint>
#include <cstring>

#include "math/vec.h"
#include "math/vec2.h"
#include "sampling/sobol_block.h"

namespace tripla {

namespace detail {

/// Number of Sobol dimensions implemented: one 4D pattern per draw, as in Burley 2020 §5.
inline constexpr int kSobolDimensions = 4;

struct SobolMatrices {
    std::uint32_t v[kSobolDimensions][32];
};

/// Sobol generator matrices, column j = direction number V_{j+1} = m_{j+1} 2^(32-(j+1)).
/// Dimension 0 is the van der Corput sequence (identity); dimensions 1-3 use the primitive
/// polynomials x+1, x^2+x+1, x^3+x+1 with initial m = (1), (1,3), (1,3,1), the choices of
/// Joe and Kuo 2008 ("Constructing Sobol sequences with better two-dimensional
/// projections", SIAM J. Sci. Comput. 30(5)), dimensions 2-4 of their table. Columns
/// beyond the initial ones follow Bratley and Fox 1988 (ACM TOMS 14(1)), eq. (2) in
/// direction-number form: V_j = V_{j-s} ^ (V_{j-s} >> s) ^ XOR_k a_k V_{j-k}.
/// tests/unit/sampling/sampler_test.cpp pins the (0,1) property of each dimension and the
/// (0,2) property of dimensions 0 and 1.
constexpr SobolMatrices make_sobol_matrices() {
    SobolMatrices m{};
    struct Poly {
        int degree;
        std::uint32_t a;  // a_1 .. a_{s-1}, a_1 in the most significant of s-1 bits
        std::uint32_t m_init[3];
    };
    constexpr Poly polys[kSobolDimensions - 1] = {
        {1, 0, {1, 0, 0}}, {2, 1, {1, 3, 0}}, {3, 1, {1, 3, 1}}};
    for (int j = 0; j < 32; ++j) m.v[0][j] = 1u << (31 - j);
    for (int d = 1; d < kSobolDimensions; ++d) {
        const Poly& p = polys[d - 1];
        for (int j = 0; j < 32; ++j) {
            if (j < p.degree) {
                m.v[d][j] = p.m_init[j] << (31 - j);
                continue;
            }
            std::uint32_t vj = m.v[d][j - p.degree] ^ (m.v[d][j - p.degree] >> p.degree);
            for (int k = 1; k < p.degree; ++k) {
                if ((p.a >> (p.degree - 1 - k)) & 1u) vj ^= m.v[d][j - k];
            }
            m.v[d][j] = vj;
        }
    }
    return m;
}

inline constexpr SobolMatrices kSobolMatrices = make_sobol_matrices();

/// The generator matrices applied a byte of the index at a time: byte_table[d][b][v] is the
/// XOR of the columns 8b .. 8b + 7 of dimension d selected by the bits of v. The scrambled
/// indices the sampler feeds in are full 32-bit numbers, so the bit-serial product costs 32
/// steps per component; four lookups (16 KiB of tables, L1-resident) give the same value —
/// tests/unit/sampling/sampler_test.cpp pins sobol() against the bit-serial definition.
struct SobolByteTables {
    std::uint32_t t[kSobolDimensions][4][256];
};

constexpr SobolByteTables make_sobol_byte_tables() {
    SobolByteTables tables{};
    for (int d = 0; d < kSobolDimensions; ++d)
        for (int b = 0; b < 4; ++b)
            for (int v = 0; v < 256; ++v) {
                std::uint32_t x = 0;
                for (int k = 0; k < 8; ++k)
                    if ((v >> k) & 1) x ^= kSobolMatrices.v[d][8 * b + k];
                tables.t[d][b][v] = x;
            }
    return tables;
}

inline constexpr SobolByteTables kSobolByteTables = make_sobol_byte_tables();

/// Sobol point `index` in dimension `dim`, as a 32-bit binary fraction, by the bit-serial
/// matrix product (the definition).
constexpr std::uint32_t sobol_bit_serial(std::uint32_t index, int dim) noexcept {
    std::uint32_t x = 0;
    for (int j = 0; index != 0; index >>= 1, ++j) {
        if (index & 1u) x ^= kSobolMatrices.v[dim][j];
    }
    return x;
}

/// Sobol point `index` in dimension `dim`: the same value by four table lookups.
constexpr std::uint32_t sobol(std::uint32_t index, int dim) noexcept {
    const auto& t = kSobolByteTables.t[dim];
    return t[0][index & 0xffu] ^ t[1][(index >> 8) & 0xffu] ^ t[2][(index >> 16) & 0xffu] ^
           t[3][index >> 24];
}

/// Bit reversal: a byte swap, then the bits within each byte (three swap steps instead of
/// five; same value).
constexpr std::uint32_t reverse_bits(std::uint32_t x) noexcept {
    x = ((x >> 1) & 0x55555555u) | ((x & 0x55555555u) << 1);
    x = ((x >> 2) & 0x33333333u) | ((x & 0x33333333u) << 2);
    x = ((x >> 4) & 0x0F0F0F0Fu) | ((x & 0x0F0F0F0Fu) << 4);
    return __builtin_bswap32(x);  // std::byteswap is C++23
}

/// The sampler's form of the Sobol product, with both bit reversals of the scrambles folded
/// into the tables: sobol_reversed(y, d) == reverse_bits(sobol(reverse_bits(y), d)). The
/// Owen scrambles around a Sobol point reverse their input and output
/// (nested_uniform_scramble); with the index shuffle's output reversal and the component
/// scramble's input reversal done here, a draw costs one bit reversal per component
/// instead of two, and none for the index shuffle instead of two
/// (tests/unit/sampling/sampler_test.cpp pins the identity and the sampler's values against
/// the definition).
struct SobolReversedTables {
    std::uint32_t t[kSobolDimensions][4][256];
};

constexpr SobolReversedTables make_sobol_reversed_tables() {
    SobolReversedTables tables{};
    for (int d = 0; d < kSobolDimensions; ++d)
        for (int b = 0; b < 4; ++b)
            for (int v = 0; v < 256; ++v) {
                std::uint32_t x = 0;
                // Bit k of byte b of y is bit 31 - (8b + k) of the Sobol index.
                for (int k = 0; k < 8; ++k)
                    if ((v >> k) & 1) x ^= kSobolMatrices.v[d][31 - (8 * b + k)];
                tables.t[d][b][v] = reverse_bits(x);
            }
    return tables;
}

inline constexpr SobolReversedTables kSobolReversedTables = make_sobol_reversed_tables();

constexpr SobolInterleavedTables make_sobol_interleaved_tables() {
    SobolInterleavedTables tables{};
    for (int b = 0; b < 4; ++b)
        for (int v = 0; v < 256; ++v)
            for (int d = 0; d < kSobolDimensions; ++d) tables.t[b][v][d] = kSobolReversedTables.t[d][b][v];
    return tables;
}

inline constexpr SobolInterleavedTables kSobolInterleavedTables = make_sobol_interleaved_tables();

constexpr std::uint32_t sobol_reversed(std::uint32_t y, int dim) noexcept {
    const auto& t = kSobolReversedTables.t[dim];
    return t[0][y & 0xffu] ^ t[1][(y >> 8) & 0xffu] ^ t[2][(y >> 16) & 0xffu] ^ t[3][y >> 24];
}

/// Burley 2020, §3, listing 2 (Laine and Karras 2011's permutation with the constants
/// Burley derived): every step is a bijection in which output bit k depends only on input
/// bits <= k (adding, and xor with a product by an even constant, carry only upwards). On
/// bit-reversed values that is exactly an Owen scramble: each digit is flipped by a
/// function of the more significant digits only, so nets stay nets. (sampling/sobol_block.h
/// holds the same steps as laine_karras_scalar and on 8 lanes.)
constexpr std::uint32_t laine_karras_permutation(std::uint32_t x, std::uint32_t seed) noexcept {
    return laine_karras_scalar(x, seed);
}

/// Owen scrambling of a 32-bit binary fraction (Burley 2020, §3, listing 3).
constexpr std::uint32_t nested_uniform_scramble(std::uint32_t x, std::uint32_t seed) noexcept {
    return reverse_bits(laine_karras_permutation(reverse_bits(x), seed));
}

/// A 32-bit integer mixer with full avalanche ("lowbias32" from Wellons 2018, "Prospecting
/// for hash functions", measured bias 0.17): seeds the scrambles, so that neighbouring
/// pixels and patterns get unrelated permutations.
constexpr std::uint32_t mix32(std::uint32_t x) noexcept {
    x ^= x >> 16;
    x *= 0x7feb352du;
    x ^= x >> 15;
    x *= 0x846ca68bu;
    x ^= x >> 16;
    return x;
}

/// Order-dependent combination of two hashes; the odd constant is 2^32 / golden ratio so
/// that (a, 0) and (0, a) differ.
constexpr std::uint32_t hash_combine(std::uint32_t a, std::uint32_t b) noexcept {
    return mix32(a ^ (mix32(b) + 0x9e3779b9u + (a << 6) + (a >> 2)));
}

/// 32-bit binary fraction -> float in [0, 1): the top 24 bits are exact in a float, so the
/// result never rounds up to 1.
constexpr float to_unit_float(std::uint32_t x) noexcept {
    return static_cast<float>(x >> 8) * 0x1p-24f;
}

}  // namespace detail

class SobolSampler;

/// A memo of the per-draw seeds of one pixel's sample stream. The seeds of draw k (its index
/// shuffle's and its components' scramble seeds) are a function of the pixel's seed and k
/// only, not of the sample index, so all samples of a pixel share them: a renderer that
/// takes a pixel's samples one after another passes one cache to each sampler and hashes
/// each draw's seeds once per pixel instead of once per sample. The values drawn are the
/// same with or without a cache (tests/unit/sampling/sampler_test.cpp,
/// SobolSampler.CacheGivesTheSameDraws). A cache follows whichever pixel last used it (it
/// refills when the pixel seed changes). Not thread safe: one per thread or task.
class SobolSeedCache {
public:
    /// Draws memoised per pixel: a path makes the camera's draw plus at most 4 per vertex
    /// (two for next-event estimation, the BSDF's, Russian roulette's), so at most 33 at the
    /// default --max-depth 8, and 256 covers --max-depth 63. Later draws are hashed each
    /// time.
    static constexpr std::uint32_t capacity = 256;

private:
    friend class SobolSampler;
    struct Seeds {
        std::uint32_t shuffle;
        std::uint32_t component[3];
    };
    std::uint32_t pixel_seed_ = 0;
    std::uint32_t filled_ = 0;
    /// Draw k's Seeds in words 4k .. 4k + 3, as plain words so that a block of patterns
    /// reads its seeds straight from here (sampling/sobol_block.h).
    alignas(32) std::uint32_t words_[4 * capacity];
};

class SobolSampler {
public:
    /// pixel_index: any id unique per pixel (y * width + x); sample_index: the sample number
    /// within the pixel, in [0, 2^32); seed: the render's --seed. `cache` (optional) memoises
    /// the pixel's per-draw seeds across its samples.
    SobolSampler(std::uint64_t pixel_index, std::uint32_t sample_index, std::uint32_t seed,
                 SobolSeedCache* cache = nullptr) noexcept
        : state_{detail::hash_combine(detail::hash_combine(seed, static_cast<std::uint32_t>(pixel_index)),
                                      static_cast<std::uint32_t>(pixel_index >> 32)),
                 detail::reverse_bits(sample_index), 0, kNoBlock},
          cache_(cache) {
        if (cache_ && cache_->pixel_seed_ != state_.pixel_seed) {
            cache_->pixel_seed_ = state_.pixel_seed;
            cache_->filled_ = 0;
        }
    }

    /// The draws are inlined by force: GCC calls them out of line from the integrator's
    /// large `radiance` otherwise, a call and its register spills around a body of a compare
    /// and two or three loads (fill_block, the slow path, stays a call). The image is the
    /// same either way (measured in docs/performance.md).
    [[gnu::always_inline]] float get_1d() noexcept { return draw()[0]; }
    [[gnu::always_inline]] Vec2f get_2d() noexcept {
        const float* v = draw();
        return {v[0], v[1]};
    }
    /// Components 0 and 1 are the (0,2)-stratified pair (put the 2D part of a 3D draw, such
    /// as a BSDF direction, there, and the 1D lobe choice in z).
    [[gnu::always_inline]] Vec3f get_3d() noexcept {
        const float* v = draw();
        return {v[0], v[1], v[2]};
    }

    /// Number of draws made so far (the next draw uses pattern `patterns_used()`).
    std::uint32_t patterns_used() const noexcept { return state_.pattern; }

    /// What a draw of several samplers at once (sampling/sobol_lanes.h) reads of each: the
    /// pixel seed, the reversed sample index and the next pattern, in the first three words
    /// of one aligned quad, so that the 8 lanes' are 8 loads and a transpose. (The fourth
    /// word is the block's first pattern, which the lanes do not read.)
    struct alignas(16) LaneWords {
        std::uint32_t pixel_seed;
        std::uint32_t sample_index_reversed;  ///< the index shuffle's input reversal, done once
        std::uint32_t pattern;
        /// Components 0-3 of patterns block_first and block_first + 1 are in block_. Initially
        /// none: kNoBlock puts every pattern below it outside the block (k - block_first wraps
        /// to k + 2), also the patterns a sampler reaches by skip_patterns without filling it.
        std::uint32_t block_first;
    };
    const LaneWords& lane_words() const noexcept { return state_; }
    /// Pattern k's seeds are hash_combine(hash_combine(pixel_seed, k), b) with b = kShuffleSalt
    /// for the index shuffle and b = d for component d (make_seeds). Any constant differing
    /// from the dimension numbers 0-3 keeps the index shuffle seed independent of the
    /// component scramble seeds.
    static constexpr std::uint32_t kShuffleSalt = 0xA511E9B3u;
    /// The next `count` draws taken by their caller, who computes their values from
    /// lane_words() (the seeds hashed as seeds_of would make them: the values do not depend
    /// on the cache).
    void skip_patterns(std::uint32_t count) noexcept { state_.pattern += count; }

private:
    using Seeds = SobolSeedCache::Seeds;
    static_assert(sizeof(Seeds) == 16 && sizeof(detail::SobolSeedPair) == 2 * sizeof(Seeds));

    [[gnu::always_inline]] Seeds make_seeds(std::uint32_t pattern) const noexcept {
        const std::uint32_t seed = detail::hash_combine(state_.pixel_seed, pattern);
        Seeds s;
        s.shuffle = detail::hash_combine(seed, kShuffleSalt);
        for (int d = 0; d < 3; ++d)
            s.component[d] = detail::hash_combine(seed, static_cast<std::uint32_t>(d));
        return s;
    }

    /// Pattern k's seeds: from the cache, or hashed (and memoised when k is the cache's next).
    Seeds seeds_of(std::uint32_t k) noexcept {
        Seeds s;
        if (cache_ && k < cache_->filled_) {
            std::memcpy(&s, &cache_->words_[4 * k], sizeof s);
            return s;
        }
        s = make_seeds(k);
        if (cache_ && k == cache_->filled_ && k < SobolSeedCache::capacity) {
            std::memcpy(&cache_->words_[4 * k], &s, sizeof s);
            ++cache_->filled_;
        }
        return s;
    }

    /// The components of the next pattern. Patterns are made two at a time
    /// (sampling/sobol_block.h); a draw's values depend only on its pattern number, so making
    /// one ahead changes none of them. (Four at a time, two passes side by side, is no
    /// faster on Cornell or engine-lit; docs/performance.md.)
    [[gnu::always_inline]] const float* draw() noexcept {
        const std::uint32_t k = state_.pattern++;
        if (k - state_.block_first >= 2u) fill_block(k);  // unsigned: also k < state_.block_first
        return &block_[4 * (k - state_.block_first)];
    }

    void fill_block(std::uint32_t k) noexcept {
        // The seed words of patterns k and k + 1: read in the cache when it has both (the
        // pixel's later samples), else made (and memoised, in order).
        alignas(32) std::uint32_t made[8];
        const std::uint32_t* words = made;
        if (cache_ && k + 1 < cache_->filled_) {
            words = &cache_->words_[4 * k];  // adjacent in the cache
        } else {
            const Seeds both[2] = {seeds_of(k), seeds_of(k + 1)};
            std::memcpy(made, both, sizeof made);
        }
        // Burley 2020, §4: the sample index is Owen-scrambled too, which shuffles the order
        // of the points within every aligned block of 2^m samples, so the first 2^m samples
        // are still a net, while each pattern visits them in its own order (padding). The
        // index shuffle's output reversal and the component scramble's input reversal are
        // folded into sobol_reversed.
        detail::sobol_block(state_.sample_index_reversed, words, detail::kSobolInterleavedTables, block_);
        state_.block_first = k;
    }

    static constexpr std::uint32_t kNoBlock = 0xfffffffeu;

    LaneWords state_;
    SobolSeedCache* cache_;
    alignas(32) float block_[8];
};

}  // namespace tripla
