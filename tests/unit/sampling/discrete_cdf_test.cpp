// DiscreteCdf: the pick is monotone in u (what keeps stratified numbers stratified over the
// lights), exact probabilities on a grid of u, sample() returns pmf(index), frequencies
// under random u (chi-square), zero weights never picked, and input validation.
#include "sampling/discrete_cdf.h"

#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <cstdint>
#include <random>
#include <stdexcept>
#include <vector>

#include "unit/sampling/chi_square.h"

namespace tripla {
namespace {

std::vector<double> random_weights(unsigned seed, int count, int zero_every) {
    std::vector<double> w;
    std::mt19937 rng(seed);
    std::uniform_real_distribution<double> d(0.0, 1.0);
    for (int i = 0; i < count; ++i) w.push_back(i % zero_every == 0 ? 0.0 : d(rng) * d(rng) * d(rng));
    return w;
}

TEST(DiscreteCdf, PmfIsNormalisedWeight) {
    const std::vector<double> w = {1, 2, 0, 5, 0.25};
    const DiscreteCdf t(w);
    ASSERT_EQ(t.size(), 5u);
    double sum = 0;
    for (std::uint32_t i = 0; i < t.size(); ++i) {
        // One rounding of w_i / sum to float: within half an ulp, i.e. 2^-24 relative.
        EXPECT_NEAR(static_cast<double>(t.pmf(i)), w[i] / 8.25, w[i] / 8.25 * 0x1p-24) << i;
        sum += static_cast<double>(t.pmf(i));
    }
    EXPECT_NEAR(sum, 1.0, 5 * 0x1p-24);
    EXPECT_EQ(t.cdf(0), 0.0);
    EXPECT_EQ(t.cdf(5), 1.0);
}

TEST(DiscreteCdf, PickIsMonotoneInU) {
    // u < u' gives index <= index': the strata of u map to runs of consecutive indices.
    const DiscreteCdf t(random_weights(21, 300, 7));
    std::uint32_t previous = 0;
    constexpr int kSteps = 1 << 16;
    for (int k = 0; k < kSteps; ++k) {
        const std::uint32_t i = t.sample((k + 0.5) / kSteps).index;
        ASSERT_LE(previous, i) << "u = " << (k + 0.5) / kSteps;
        previous = i;
    }
}

TEST(DiscreteCdf, PickInvertsTheCdf) {
    // Every u lands in the index whose step holds it: cdf(i) <= u < cdf(i + 1), also at the
    // steps' ends, where the guide table's buckets change.
    const DiscreteCdf t(random_weights(22, 129, 4));
    std::mt19937 rng(23);
    std::uniform_real_distribution<double> d(0.0, 1.0);
    std::vector<double> us;
    for (int k = 0; k < 20000; ++k) us.push_back(d(rng));
    for (std::uint32_t i = 0; i <= t.size(); ++i)
        for (double e : {t.cdf(i), std::nextafter(t.cdf(i), 0.0), std::nextafter(t.cdf(i), 1.0)})
            if (e < 1.0) us.push_back(e);
    for (std::uint32_t j = 0; j < t.size(); ++j) us.push_back(j / static_cast<double>(t.size()));
    for (double u : us) {
        const DiscreteCdf::Sample s = t.sample(u);
        ASSERT_LT(s.index, t.size());
        EXPECT_LE(t.cdf(s.index), u) << u;
        EXPECT_LT(u, t.cdf(s.index + 1)) << u;
        EXPECT_EQ(s.pmf, t.pmf(s.index));
    }
}

TEST(DiscreteCdf, ExactProbabilitiesOnUniformGrid) {
    // A grid of 2^16 u values measures each probability to within 2^-16 (each step's two
    // ends cut the grid once each).
    const DiscreteCdf t(random_weights(11, 37, 5));
    const std::uint32_t n = t.size();
    constexpr int kGrid = 1 << 16;
    std::vector<double> freq(n, 0.0);
    for (int k = 0; k < kGrid; ++k) {
        const DiscreteCdf::Sample s = t.sample((k + 0.5) / kGrid);
        ASSERT_LT(s.index, n);
        EXPECT_EQ(s.pmf, t.pmf(s.index));
        freq[s.index] += 1.0 / kGrid;
    }
    for (std::uint32_t i = 0; i < n; ++i) EXPECT_NEAR(freq[i], t.pmf(i), 0x1p-15) << i;
}

TEST(DiscreteCdf, ZeroWeightsAreNeverSampled) {
    std::vector<double> w(1000, 0.0);
    w[0] = 1e-30;  // tiny but positive: must still be sampled correctly
    w[999] = 3.0;
    w[500] = 1.0;
    const DiscreteCdf t(w);
    std::mt19937 rng(12);
    std::uniform_real_distribution<double> u(0.0, 1.0);
    for (int i = 0; i < 200000; ++i) {
        const std::uint32_t k = t.sample(u(rng)).index;
        ASSERT_TRUE(k == 0 || k == 500 || k == 999) << k;
    }
    // u at and beyond the ends, and at the steps' edges.
    for (double e : {0.0, -1.0, std::nextafter(1.0, 0.0), 1.0, 2.0, t.cdf(1), t.cdf(500), t.cdf(501)}) {
        const std::uint32_t k = t.sample(e).index;
        EXPECT_TRUE(k == 0 || k == 500 || k == 999) << k << " at u = " << e;
    }
    // Trailing zeros: u next to 1 picks the last positive weight.
    const std::vector<double> trailing = {1, 2, 0, 0};
    EXPECT_EQ(DiscreteCdf(trailing).sample(std::nextafter(1.0, 0.0)).index, 1u);
}

TEST(DiscreteCdf, FrequenciesMatchPmf) {
    std::vector<double> w;
    std::mt19937 rng(13);
    std::exponential_distribution<double> e(1.0);
    for (int i = 0; i < 200; ++i) w.push_back(e(rng));
    const DiscreteCdf t(w);
    constexpr int kN = 1000000;
    std::vector<double> obs(t.size(), 0.0), expected(t.size());
    std::uniform_real_distribution<double> u(0.0, 1.0);
    for (int i = 0; i < kN; ++i) ++obs[t.sample(u(rng)).index];
    for (std::uint32_t i = 0; i < t.size(); ++i) expected[i] = static_cast<double>(t.pmf(i)) * kN;
    EXPECT_GT(test::chi_square(obs, expected).p_value, test::kChiSquareSignificance);

    // Power check: the same counts against uniform probabilities must be rejected.
    std::vector<double> uniform(t.size(), double(kN) / t.size());
    EXPECT_LT(test::chi_square(obs, uniform).p_value, test::kChiSquareSignificance);
}

TEST(DiscreteCdf, SingleEntry) {
    const std::vector<double> w = {2.5};
    const DiscreteCdf t(w);
    EXPECT_EQ(t.sample(0.99).index, 0u);
    EXPECT_EQ(t.sample(0.0).index, 0u);
    EXPECT_EQ(t.pmf(0), 1.0f);
}

TEST(DiscreteCdf, RejectsInvalidWeights) {
    using V = std::vector<double>;
    EXPECT_THROW(DiscreteCdf(V{}), std::invalid_argument);
    EXPECT_THROW(DiscreteCdf(V{0, 0}), std::invalid_argument);
    EXPECT_THROW(DiscreteCdf(V{1, -1}), std::invalid_argument);
    EXPECT_THROW(DiscreteCdf(V{1, static_cast<double>(NAN)}), std::invalid_argument);
    EXPECT_THROW(DiscreteCdf(V{1, static_cast<double>(INFINITY)}), std::invalid_argument);
    EXPECT_THROW(DiscreteCdf(V{1e308, 1e308}), std::invalid_argument);  // sum overflows
}

}  // namespace
}  // namespace tripla

namespace tripla {
namespace {

/// sample_lanes against sample(), bit for bit, over the numbers in `us`, 8 at a time, each
/// number in every lane position (the lanes' neighbours differ between the rounds).
void expect_lanes_equal_scalar(const DiscreteCdf& t, const std::vector<double>& us) {
    for (std::size_t start = 0; start < us.size(); ++start) {
        double u[8];
        for (int l = 0; l < 8; ++l) u[l] = us[(start + static_cast<std::size_t>(l) * 7) % us.size()];
        std::uint32_t index[8];
        float pmf[8];
        t.sample_lanes(u, index, pmf);
        for (int l = 0; l < 8; ++l) {
            const DiscreteCdf::Sample s = t.sample(u[l]);
            ASSERT_EQ(index[l], s.index) << "lane " << l << " u = " << u[l] << " of " << t.size() << " entries";
            ASSERT_EQ(std::bit_cast<std::uint32_t>(pmf[l]), std::bit_cast<std::uint32_t>(s.pmf)) << "lane " << l;
        }
    }
}

/// The edge numbers: 0, 1 - 2^-53 (the last double below 1), 1, outside [0, 1), every step's
/// end and its neighbours, the buckets' bounds j / n and their neighbours, and random ones.
std::vector<double> edge_and_random_numbers(const DiscreteCdf& t, unsigned seed) {
    std::vector<double> us = {0.0, 0x1.fffffffffffffp-1, 1.0, -0.5, 2.0, 0x1p-60};
    for (std::uint32_t i = 0; i <= t.size(); ++i) {
        const double c = t.cdf(i);
        us.insert(us.end(), {c, std::nextafter(c, 0.0), std::nextafter(c, 2.0)});
        const double b = static_cast<double>(i) / t.size();
        us.insert(us.end(), {b, std::nextafter(b, 0.0), std::nextafter(b, 2.0)});
    }
    std::mt19937 rng(seed);
    std::uniform_real_distribution<double> d(0.0, 1.0);
    for (int i = 0; i < 2000; ++i) us.push_back(d(rng));
    return us;
}

TEST(DiscreteCdf, LanesEqualTheScalarSample) {
    // One entry, a few, zero-weight runs (leading, inside, trailing), a 960-entry emitter
    // like the furnace's, a skewed table whose buckets span many steps, and tiny weights.
    std::vector<std::vector<double>> tables = {{2.5}, {1, 2}, {0, 0, 3, 0}, {1, 0, 0, 0, 0, 2, 0, 0}};
    tables.push_back(random_weights(21, 960, 7));
    tables.push_back(random_weights(22, 333, 2));
    std::vector<double> skewed(500, 1e-9);
    skewed[3] = 1.0, skewed[250] = 1e6, skewed[499] = 0.0;
    tables.push_back(skewed);
    std::vector<double> sparse(1000, 0.0);
    sparse[0] = 1e-30, sparse[500] = 1.0, sparse[998] = 3.0;
    tables.push_back(sparse);
    for (std::size_t k = 0; k < tables.size(); ++k) {
        const DiscreteCdf t(tables[k]);
        SCOPED_TRACE(k);
        expect_lanes_equal_scalar(t, edge_and_random_numbers(t, static_cast<unsigned>(30 + k)));
    }
}

TEST(DiscreteCdf, LanesMapNanToTheAnswerOfZero) {
    const std::vector<double> w = {0, 0, 1, 2};
    const DiscreteCdf t(w);
    const double u[8] = {std::nan(""), 0.5, 0.0, std::nan(""), 0.99, 0.25, 0.75, 0.1};
    std::uint32_t index[8];
    float pmf[8];
    t.sample_lanes(u, index, pmf);
    EXPECT_EQ(index[0], t.sample(0.0).index);
    EXPECT_EQ(index[3], t.sample(0.0).index);
    EXPECT_EQ(index[1], t.sample(0.5).index);
    EXPECT_EQ(pmf[3], t.pmf(index[3]));
}

}  // namespace
}  // namespace tripla
