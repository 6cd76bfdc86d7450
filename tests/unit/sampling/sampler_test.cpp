// SobolSampler: the generator matrices, the net properties that Owen scrambling and index
// shuffling must preserve, and determinism. Every property here is exact (counts of points
// per interval, bit equality), so the tests have no tolerances.
#include "sampling/sampler.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdint>
#include <vector>

#include "unit/sampling/chi_square.h"

namespace tripla {
namespace {

// An independent oracle for the direction numbers: the integer recurrence of Bratley and
// Fox 1988, eq. (2), on m_j (m_j = 2 a_1 m_{j-1} ^ 4 a_2 m_{j-2} ^ ... ^ 2^s m_{j-s} ^
// m_{j-s}), which the library writes in shifted direction-number form instead.
std::uint32_t oracle_direction(int dim, int j /* 0-based column */) {
    if (dim == 0) return 1u << (31 - j);
    struct Poly {
        int s;
        int a[2];
        std::uint64_t m[3];
    };
    const Poly polys[3] = {{1, {0, 0}, {1, 0, 0}}, {2, {1, 0}, {1, 3, 0}}, {3, {0, 1}, {1, 3, 1}}};
    const Poly& p = polys[dim - 1];
    std::vector<std::uint64_t> m(32);
    for (int k = 0; k < 32; ++k) {
        if (k < p.s) {
            m[k] = p.m[k];
            continue;
        }
        std::uint64_t v = (m[k - p.s] << p.s) ^ m[k - p.s];
        for (int i = 1; i < p.s; ++i)
            if (p.a[i - 1]) v ^= m[k - i] << i;
        m[k] = v;
    }
    return static_cast<std::uint32_t>(m[j] << (31 - j));
}

TEST(SobolMatrices, MatchIntegerRecurrenceOracle) {
    for (int d = 0; d < detail::kSobolDimensions; ++d)
        for (int j = 0; j < 32; ++j)
            EXPECT_EQ(detail::kSobolMatrices.v[d][j], oracle_direction(d, j))
                << "dim " << d << " column " << j;
}

// sobol() uses byte tables; they must give the bit-serial matrix product for every index
// (the scrambled indices the sampler uses cover all 32 bits).
TEST(SobolMatrices, ByteTablesEqualTheBitSerialProduct) {
    std::uint32_t x = 0x9e3779b9u;
    for (int trial = 0; trial < 200000; ++trial) {
        x = detail::mix32(x + static_cast<std::uint32_t>(trial));
        const std::uint32_t index = trial < 1024 ? static_cast<std::uint32_t>(trial) : x;
        for (int d = 0; d < detail::kSobolDimensions; ++d)
            ASSERT_EQ(detail::sobol(index, d), detail::sobol_bit_serial(index, d))
                << "index " << index << " dim " << d;
    }
}

// The sampler's folded tables: sobol_reversed(y) must be reverse(sobol(reverse(y))) for every
// y in a sweep that sets every byte of the index to every value.
TEST(SobolMatrices, ReversedTablesEqualTheReversedProduct) {
    for (int d = 0; d < detail::kSobolDimensions; ++d)
        for (std::uint32_t b = 0; b < 4; ++b)
            for (std::uint32_t v = 0; v < 256; ++v) {
                const std::uint32_t y = (v << (8 * b)) ^ (0x9e3779b9u * (v + 1) * (b + 1));
                ASSERT_EQ(detail::sobol_reversed(y, d),
                          detail::reverse_bits(detail::sobol(detail::reverse_bits(y), d)))
                    << "dim " << d << " y " << y;
            }
}

TEST(ReverseBits, MatchesBitByBitReversal) {
    for (std::uint32_t i = 0; i < 100000; ++i) {
        const std::uint32_t x = i * 0x9e3779b9u + (i >> 3);
        std::uint32_t r = 0;
        for (int k = 0; k < 32; ++k)
            if ((x >> k) & 1u) r |= 1u << (31 - k);
        ASSERT_EQ(detail::reverse_bits(x), r) << x;
    }
}

// The sampler computes its draws with the reversals folded into tables; its values must be
// those of the definition (Burley 2020: pattern seed, index shuffle, Owen-scrambled Sobol
// component), bit for bit, for 1D, 2D and 3D draws.
TEST(SobolSampler, DrawsEqualTheDefinition) {
    using namespace detail;
    const auto defined = [](std::uint64_t pixel, std::uint32_t sample, std::uint32_t seed,
                            std::uint32_t pattern, int dim) {
        const std::uint32_t pixel_seed =
            hash_combine(hash_combine(seed, static_cast<std::uint32_t>(pixel)),
                         static_cast<std::uint32_t>(pixel >> 32));
        const std::uint32_t p_seed = hash_combine(pixel_seed, pattern);
        const std::uint32_t index =
            nested_uniform_scramble(sample, hash_combine(p_seed, 0xA511E9B3u));
        return to_unit_float(nested_uniform_scramble(
            sobol(index, dim), hash_combine(p_seed, static_cast<std::uint32_t>(dim))));
    };
    int draws = 0;
    for (std::uint64_t pixel : {0ull, 77ull, 123456789ull, (1ull << 33) + 5})
        for (std::uint32_t sample : {0u, 1u, 5u, 1023u, 65537u, 0xfffffffeu})
            for (std::uint32_t seed : {0u, 9u}) {
                SobolSampler s(pixel, sample, seed);
                std::uint32_t pattern = 0;
                for (int k = 0; k < 20; ++k) {
                    if (k % 3 == 0) {
                        EXPECT_EQ(s.get_1d(), defined(pixel, sample, seed, pattern, 0));
                    } else if (k % 3 == 1) {
                        const Vec2f u = s.get_2d();
                        EXPECT_EQ(u.x, defined(pixel, sample, seed, pattern, 0));
                        EXPECT_EQ(u.y, defined(pixel, sample, seed, pattern, 1));
                    } else {
                        const Vec3f u = s.get_3d();
                        EXPECT_EQ(u.x, defined(pixel, sample, seed, pattern, 0));
                        EXPECT_EQ(u.y, defined(pixel, sample, seed, pattern, 1));
                        EXPECT_EQ(u.z, defined(pixel, sample, seed, pattern, 2));
                    }
                    ++pattern;
                    ++draws;
                }
            }
    EXPECT_EQ(draws, 4 * 6 * 2 * 20);
}

// One cache shared by the samples of several pixels, in the renderer's order (all samples of
// a pixel, then the next pixel) and interleaved (the cache refills whenever the pixel
// changes), with paths longer than the cache's capacity: every draw equals the uncached one.
TEST(SobolSampler, CacheGivesTheSameDraws) {
    SobolSeedCache cache;
    int draws = 0, beyond_capacity = 0;
    for (int order = 0; order < 2; ++order)
        for (std::uint32_t k = 0; k < 3 * 40; ++k) {
            const std::uint64_t pixel = order == 0 ? k / 40 : k % 3;
            const std::uint32_t sample = order == 0 ? k % 40 : k / 3;
            SobolSampler cached(pixel, sample, 7, &cache), plain(pixel, sample, 7);
            const std::uint32_t n = sample % 4 == 0 ? SobolSeedCache::capacity + 30 : 50;
            for (std::uint32_t d = 0; d < n; ++d) {
                const Vec3f a = cached.get_3d(), b = plain.get_3d();
                ASSERT_EQ(a.x, b.x) << pixel << " " << sample << " " << d;
                ASSERT_EQ(a.y, b.y) << pixel << " " << sample << " " << d;
                ASSERT_EQ(a.z, b.z) << pixel << " " << sample << " " << d;
                ++draws;
                beyond_capacity += d >= SobolSeedCache::capacity ? 1 : 0;
            }
            ASSERT_EQ(cached.get_1d(), plain.get_1d());
            const Vec2f a = cached.get_2d(), b = plain.get_2d();
            ASSERT_EQ(a.x, b.x);
            ASSERT_EQ(a.y, b.y);
        }
    EXPECT_GT(draws, 10000);
    EXPECT_GT(beyond_capacity, 100);  // draws past the cache were exercised
}

TEST(SobolMatrices, KnownFirstPoints) {
    // Dimension 0 is van der Corput; dimension 1 (polynomial x + 1) has the Pascal matrix mod
    // 2 as generator (column 3 = binomials 1, 2, 1 mod 2 = 0.101b): 0, 1/2, 3/4, 1/4, 5/8.
    const double d0[] = {0, 0.5, 0.25, 0.75, 0.125};
    const double d1[] = {0, 0.5, 0.75, 0.25, 0.625};
    for (std::uint32_t i = 0; i < 5; ++i) {
        EXPECT_EQ(detail::sobol(i, 0) * 0x1p-32, d0[i]);
        EXPECT_EQ(detail::sobol(i, 1) * 0x1p-32, d1[i]);
    }
}

// Counts points of `values` (32-bit fractions) per interval of width 2^-m.
bool one_per_interval(const std::vector<std::uint32_t>& values, int m) {
    std::vector<int> count(std::size_t{1} << m, 0);
    for (std::uint32_t v : values) ++count[m == 0 ? 0 : v >> (32 - m)];
    return std::all_of(count.begin(), count.end(), [](int c) { return c == 1; });
}

// True when the 2^m points are a (0,m,2)-net: one point in every elementary interval
// [a 2^-k, (a+1) 2^-k) x [b 2^-(m-k), (b+1) 2^-(m-k)) for every k in 0..m.
bool is_zero_m_two_net(const std::vector<std::uint32_t>& x, const std::vector<std::uint32_t>& y,
                       int m) {
    for (int k = 0; k <= m; ++k) {
        std::vector<int> count(std::size_t{1} << m, 0);
        for (std::size_t i = 0; i < x.size(); ++i) {
            const std::uint32_t cx = k == 0 ? 0 : x[i] >> (32 - k);
            const std::uint32_t cy = (m - k) == 0 ? 0 : y[i] >> (32 - (m - k));
            ++count[(cx << (m - k)) | cy];
        }
        if (!std::all_of(count.begin(), count.end(), [](int c) { return c == 1; })) return false;
    }
    return true;
}

TEST(SobolMatrices, EveryDimensionIsZeroOneSequence) {
    // Each aligned block of 2^m indices puts one point in each interval of width 2^-m.
    for (int d = 0; d < detail::kSobolDimensions; ++d) {
        for (int m = 0; m <= 12; ++m) {
            for (std::uint32_t block : {0u, 1u, 7u, 1000u}) {
                std::vector<std::uint32_t> v;
                for (std::uint32_t i = 0; i < (1u << m); ++i)
                    v.push_back(detail::sobol((block << m) + i, d));
                EXPECT_TRUE(one_per_interval(v, m)) << "dim " << d << " m " << m;
            }
        }
    }
}

TEST(SobolMatrices, DimensionsZeroAndOneAreZeroTwoSequence) {
    for (int m = 0; m <= 12; ++m) {
        for (std::uint32_t block : {0u, 1u, 5u, 333u}) {
            std::vector<std::uint32_t> x, y;
            for (std::uint32_t i = 0; i < (1u << m); ++i) {
                x.push_back(detail::sobol((block << m) + i, 0));
                y.push_back(detail::sobol((block << m) + i, 1));
            }
            EXPECT_TRUE(is_zero_m_two_net(x, y, m)) << "m " << m << " block " << block;
        }
    }
}

TEST(SobolMatrices, DimensionsZeroAndTwoAreNotZeroTwoSequence) {
    // Guards the net test itself: a pair that is known not to be a (0,2)-sequence (the
    // t-value of Sobol dimensions 1 and 3 is positive) must be rejected for some m.
    bool all_nets = true;
    for (int m = 1; m <= 8; ++m) {
        std::vector<std::uint32_t> x, y;
        for (std::uint32_t i = 0; i < (1u << m); ++i) {
            x.push_back(detail::sobol(i, 0));
            y.push_back(detail::sobol(i, 2));
        }
        all_nets = all_nets && is_zero_m_two_net(x, y, m);
    }
    EXPECT_FALSE(all_nets);
}

TEST(NestedUniformScramble, IsBijectiveAndKeepsPrefixBlocks) {
    // Owen scrambling maps every interval [a 2^-k, (a+1) 2^-k) onto one such interval: the
    // top k output bits depend only on the top k input bits.
    for (std::uint32_t seed : {0u, 1u, 0xdeadbeefu}) {
        std::vector<std::uint32_t> out;
        for (std::uint32_t i = 0; i < (1u << 12); ++i)
            out.push_back(detail::nested_uniform_scramble(i << 20, seed) >> 20);
        std::vector<std::uint32_t> sorted = out;
        std::sort(sorted.begin(), sorted.end());
        for (std::uint32_t i = 0; i < sorted.size(); ++i) ASSERT_EQ(sorted[i], i);
        for (std::uint32_t i = 0; i < (1u << 12); i += 2)  // siblings share their parent
            EXPECT_EQ(out[i] >> 1, out[i + 1] >> 1);
    }
}

std::uint32_t bits_of(float u) { return static_cast<std::uint32_t>(u * 0x1p32f); }

TEST(SobolSampler, FirstTwoDimensionsAreZeroTwoNets) {
    // Scrambling and shuffling must preserve the (0,m,2)-net of samples [0, 2^m) in every
    // pixel and for every draw. Floats keep 24 bits, enough for m <= 12.
    for (std::uint64_t pixel : {0ull, 1ull, 640ull * 480ull - 1ull, 1ull << 40}) {
        for (int draw = 0; draw < 6; ++draw) {
            for (int m : {1, 4, 8, 12}) {
                std::vector<std::uint32_t> x, y;
                for (std::uint32_t s = 0; s < (1u << m); ++s) {
                    SobolSampler sampler(pixel, s, 7);
                    for (int k = 0; k < draw; ++k) sampler.get_1d();
                    const Vec2f u = sampler.get_2d();
                    x.push_back(bits_of(u.x));
                    y.push_back(bits_of(u.y));
                }
                EXPECT_TRUE(is_zero_m_two_net(x, y, m))
                    << "pixel " << pixel << " draw " << draw << " m " << m;
            }
        }
    }
}

TEST(SobolSampler, EveryComponentIsStratified) {
    for (std::uint64_t pixel : {3ull, 12345ull}) {
        for (int m : {2, 6, 10}) {
            std::vector<std::uint32_t> c[3];
            for (std::uint32_t s = 0; s < (1u << m); ++s) {
                SobolSampler sampler(pixel, s, 0);
                sampler.get_2d();
                const Vec3f u = sampler.get_3d();
                c[0].push_back(bits_of(u.x));
                c[1].push_back(bits_of(u.y));
                c[2].push_back(bits_of(u.z));
            }
            for (int d = 0; d < 3; ++d) EXPECT_TRUE(one_per_interval(c[d], m)) << d;
        }
    }
}

TEST(SobolSampler, IsDeterministicAndOrderIndependent) {
    // The same (pixel, sample, seed) gives the same bits whatever was computed before, in
    // any order: what makes images independent of the thread count.
    auto draws = [](std::uint64_t pixel, std::uint32_t s) {
        SobolSampler sampler(pixel, s, 42);
        std::vector<float> v;
        for (int k = 0; k < 20; ++k) {
            const Vec3f u = sampler.get_3d();
            v.insert(v.end(), {u.x, u.y, u.z});
        }
        return v;
    };
    std::vector<std::vector<float>> forward, backward;
    for (std::uint32_t s = 0; s < 64; ++s) forward.push_back(draws(99, s));
    for (std::uint32_t s = 64; s-- > 0;) backward.push_back(draws(99, s));
    std::reverse(backward.begin(), backward.end());
    EXPECT_EQ(forward, backward);
}

TEST(SobolSampler, SeedsAndPixelsGiveDifferentStreams) {
    SobolSampler a(5, 3, 1), b(5, 3, 2), c(6, 3, 1), d(5ull | (1ull << 32), 3, 1);
    const float va = a.get_1d(), vb = b.get_1d(), vc = c.get_1d(), vd = d.get_1d();
    EXPECT_NE(va, vb);
    EXPECT_NE(va, vc);
    EXPECT_NE(va, vd);  // the high 32 bits of the pixel index count
}

TEST(SobolSampler, ValuesInUnitInterval) {
    for (std::uint32_t s = 0; s < 4096; ++s) {
        SobolSampler sampler(s * 31u, s, s);
        for (int k = 0; k < 8; ++k) {
            const float u = sampler.get_1d();
            ASSERT_GE(u, 0.0f);
            ASSERT_LT(u, 1.0f);
        }
    }
}

TEST(SobolSampler, PaddedDrawsAreIndependent) {
    // Draw 0 and draw 1 of the same sample, and the same draw of neighbouring pixels, must
    // look independent: chi-square of their joint 16 x 16 histogram against uniform.
    // Unscrambled Sobol reused across draws would put all points on a line (p ~ 0).
    constexpr int kCells = 16, kSamples = 1 << 14;
    for (int mode = 0; mode < 2; ++mode) {
        std::vector<double> obs(kCells * kCells, 0.0),
            expected(kCells * kCells, static_cast<double>(kSamples) / (kCells * kCells));
        for (std::uint32_t s = 0; s < kSamples; ++s) {
            SobolSampler a(1000, s, 3);
            const float x = a.get_1d();
            float y;
            if (mode == 0) {
                y = a.get_1d();
            } else {
                SobolSampler b(1001, s, 3);
                y = b.get_1d();
            }
            ++obs[static_cast<std::size_t>(static_cast<int>(x * kCells) * kCells +
                                           static_cast<int>(y * kCells))];
        }
        const test::ChiSquareResult r = test::chi_square(obs, expected);
        EXPECT_GT(r.p_value, test::kChiSquareSignificance) << "mode " << mode << " chi2 "
                                                           << r.statistic;
    }
}

// The AVX2 pass (sampling/sobol_block.h) against the scalar steps it replaces, lane by lane,
// component 3 (seeded with the shuffle seed) included, over seeds and indices from a hash.
TEST(SobolBlock, EqualsTheScalarComponents) {
    using namespace detail;
    int lanes = 0;
    for (std::uint32_t trial = 0; trial < 2000; ++trial) {
        SobolSeedPair seeds;
        for (int i = 0; i < 8; ++i) seeds.v[i] = mix32(trial * 8u + static_cast<std::uint32_t>(i));
        const std::uint32_t index_reversed = trial < 40 ? reverse_bits(trial) : mix32(~trial);
        float out[8];
        sobol_block(index_reversed, seeds, kSobolInterleavedTables, out);
        for (int p = 0; p < 2; ++p)
            for (int d = 0; d < 4; ++d) {
                const std::uint32_t shuffle = seeds.v[4 * p];
                const std::uint32_t seed = d < 3 ? seeds.v[4 * p + 1 + d] : shuffle;
                const std::uint32_t y = laine_karras_permutation(index_reversed, shuffle);
                const float expected =
                    to_unit_float(reverse_bits(laine_karras_permutation(sobol_reversed(y, d), seed)));
                ASSERT_EQ(out[4 * p + d], expected) << "trial " << trial << " lane " << 4 * p + d;
                ++lanes;
            }
    }
    EXPECT_EQ(lanes, 2000 * 8);
}

}  // namespace
}  // namespace tripla
