// AliasTable: exact sampling probabilities (measured on a deterministic grid of u),
// frequencies under random u (chi-square), zero weights, and input validation.
#include "sampling/alias_table.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <stdexcept>
#include <vector>

#include "unit/sampling/chi_square.h"

namespace tripla {
namespace {

TEST(AliasTable, PmfIsNormalisedWeight) {
    const std::vector<double> w = {1, 2, 0, 5, 0.25};
    const AliasTable t(w);
    ASSERT_EQ(t.size(), 5u);
    double sum = 0;
    for (std::uint32_t i = 0; i < t.size(); ++i) {
        // One rounding of w_i / sum to float: within half an ulp, i.e. 2^-24 relative.
        EXPECT_NEAR(static_cast<double>(t.pmf(i)), w[i] / 8.25, w[i] / 8.25 * 0x1p-24) << i;
        sum += static_cast<double>(t.pmf(i));
    }
    EXPECT_NEAR(sum, 1.0, 5 * 0x1p-24);
}

TEST(AliasTable, ExactProbabilitiesOnUniformGrid) {
    // u.x picks the bin and u.y the side, so a grid of 2^12 u.y values per bin measures
    // each probability to within n * 2^-12 / n = 2^-12 (each bin's threshold is cut by
    // the grid at most once).
    std::vector<double> w;
    std::mt19937 rng(11);
    std::uniform_real_distribution<double> d(0.0, 1.0);
    for (int i = 0; i < 37; ++i) w.push_back(i % 5 == 0 ? 0.0 : d(rng) * d(rng));
    const AliasTable t(w);
    const std::uint32_t n = t.size();
    constexpr int kGrid = 1 << 12;
    std::vector<double> freq(n, 0.0);
    for (std::uint32_t b = 0; b < n; ++b)
        for (int k = 0; k < kGrid; ++k) {
            const Vec2f u{(static_cast<float>(b) + 0.5f) / static_cast<float>(n),
                          (static_cast<float>(k) + 0.5f) / kGrid};
            const AliasTable::Sample s = t.sample(u);
            ASSERT_LT(s.index, n);
            EXPECT_EQ(s.pmf, t.pmf(s.index));
            freq[s.index] += 1.0 / (static_cast<double>(n) * kGrid);
        }
    for (std::uint32_t i = 0; i < n; ++i) EXPECT_NEAR(freq[i], t.pmf(i), 0x1p-12) << i;
}

TEST(AliasTable, ZeroWeightsAreNeverSampled) {
    std::vector<float> w(1000, 0.0f);
    w[0] = 1e-30f;  // tiny but positive: must still be sampled correctly
    w[999] = 3.0f;
    w[500] = 1.0f;
    const AliasTable t(w);
    std::mt19937 rng(12);
    std::uniform_real_distribution<float> u(0.0f, 1.0f);
    for (int i = 0; i < 200000; ++i) {
        const std::uint32_t k = t.sample({u(rng), u(rng)}).index;
        ASSERT_TRUE(k == 0 || k == 500 || k == 999) << k;
    }
    // u next to 1 and exactly 0 in both coordinates.
    const float one_minus = std::nextafter(1.0f, 0.0f);
    for (Vec2f e : {Vec2f{0, 0}, Vec2f{one_minus, one_minus}, Vec2f{0, one_minus},
                    Vec2f{one_minus, 0}}) {
        const std::uint32_t k = t.sample(e).index;
        EXPECT_TRUE(k == 0 || k == 500 || k == 999) << k;
    }
}

TEST(AliasTable, FrequenciesMatchPmf) {
    std::vector<double> w;
    std::mt19937 rng(13);
    std::exponential_distribution<double> e(1.0);
    for (int i = 0; i < 200; ++i) w.push_back(e(rng));
    const AliasTable t(w);
    constexpr int kN = 1000000;
    std::vector<double> obs(t.size(), 0.0), expected(t.size());
    std::uniform_real_distribution<float> u(0.0f, 1.0f);
    for (int i = 0; i < kN; ++i) ++obs[t.sample({u(rng), u(rng)}).index];
    for (std::uint32_t i = 0; i < t.size(); ++i) expected[i] = static_cast<double>(t.pmf(i) * kN);
    EXPECT_GT(test::chi_square(obs, expected).p_value, test::kChiSquareSignificance);

    // Power check: the same counts against uniform probabilities must be rejected.
    std::vector<double> uniform(t.size(), double(kN) / t.size());
    EXPECT_LT(test::chi_square(obs, uniform).p_value, test::kChiSquareSignificance);
}

TEST(AliasTable, SingleEntry) {
    const std::vector<double> w = {2.5};
    const AliasTable t(w);
    EXPECT_EQ(t.sample({0.99f, 0.99f}).index, 0u);
    EXPECT_EQ(t.pmf(0), 1.0f);
}

TEST(AliasTable, RejectsInvalidWeights) {
    using V = std::vector<double>;
    EXPECT_THROW(AliasTable(V{}), std::invalid_argument);
    EXPECT_THROW(AliasTable(V{0, 0}), std::invalid_argument);
    EXPECT_THROW(AliasTable(V{1, -1}), std::invalid_argument);
    EXPECT_THROW(AliasTable(V{1, static_cast<double>(NAN)}), std::invalid_argument);
    EXPECT_THROW(AliasTable(V{1, static_cast<double>(INFINITY)}), std::invalid_argument);
    EXPECT_THROW(AliasTable(V{1e308, 1e308}), std::invalid_argument);  // sum overflows
}

}  // namespace
}  // namespace tripla
