// Distribution2D: pmf = normalised weight, samples follow the pmf (chi-square, with a paired
// check that a wrong pmf is detected), zero cells never drawn, offsets inside the cell, the
// same table for any thread count, and input validation.
#include "sampling/distribution_2d.h"

#include <gtest/gtest.h>
#include <oneapi/tbb/task_arena.h>

#include <bit>
#include <random>
#include <stdexcept>
#include <vector>

#include "unit/sampling/chi_square.h"

namespace tripla {
namespace {

constexpr std::uint32_t kW = 23, kH = 17;

/// Random weights over many magnitudes, with whole zero rows and scattered zero cells.
std::vector<float> test_weights(unsigned seed) {
    std::mt19937 rng(seed);
    std::uniform_real_distribution<float> d(0.0f, 1.0f);
    std::vector<float> w(kW * kH);
    for (std::uint32_t y = 0; y < kH; ++y)
        for (std::uint32_t x = 0; x < kW; ++x) {
            const float v = d(rng);
            w[y * kW + x] = (y == 4 || (x + y) % 7 == 0) ? 0.0f : v * v * v * 10.0f;
        }
    return w;
}

TEST(Distribution2D, PmfIsTheNormalisedWeight) {
    const std::vector<float> w = test_weights(1);
    double sum = 0;
    for (float v : w) sum += static_cast<double>(v);
    const Distribution2D d(kW, kH, w);
    EXPECT_DOUBLE_EQ(d.total(), sum);
    double pmf_sum = 0;
    for (std::uint32_t y = 0; y < kH; ++y)
        for (std::uint32_t x = 0; x < kW; ++x) {
            const double want = static_cast<double>(w[y * kW + x]) / sum;
            // Two CDF differences (each the difference of two roundings, values <= 1) and a
            // product: within 4 ulps of 1 absolute per factor, relative to the factor.
            EXPECT_NEAR(static_cast<double>(d.pmf(x, y)), want, 1e-6 * want + 1e-7)
                << x << "," << y;
            pmf_sum += static_cast<double>(d.pmf(x, y));
        }
    EXPECT_NEAR(pmf_sum, 1.0, 1e-5);
}

// Chi-square of 400k random-u samples against pmf(x, y) itself (the pdf sample() claims),
// and sample().pmf == pmf(cell) for every sample.
TEST(Distribution2D, SamplesFollowThePmf) {
    const Distribution2D d(kW, kH, test_weights(2));
    std::mt19937 rng(3);
    std::uniform_real_distribution<float> u01(0.0f, 1.0f);
    const int n = 400000;
    std::vector<double> observed(kW * kH, 0.0), expected(kW * kH, 0.0);
    for (int i = 0; i < n; ++i) {
        const Distribution2D::Sample s = d.sample({u01(rng), u01(rng)});
        ASSERT_LT(s.x, kW);
        ASSERT_LT(s.y, kH);
        ASSERT_EQ(std::bit_cast<std::uint32_t>(s.pmf),
                  std::bit_cast<std::uint32_t>(d.pmf(s.x, s.y)));
        ASSERT_GE(s.offset.x, 0.0f);
        ASSERT_LT(s.offset.x, 1.0f);
        ASSERT_GE(s.offset.y, 0.0f);
        ASSERT_LT(s.offset.y, 1.0f);
        observed[s.y * kW + s.x] += 1;
    }
    for (std::uint32_t y = 0; y < kH; ++y)
        for (std::uint32_t x = 0; x < kW; ++x)
            expected[y * kW + x] = n * static_cast<double>(d.pmf(x, y));
    const test::ChiSquareResult r = test::chi_square(observed, expected);
    EXPECT_GT(r.dof, 200);
    EXPECT_GT(r.p_value, test::kChiSquareSignificance)
        << "chi2 " << r.statistic << " dof " << r.dof;

    // The test's power: the same samples against a pmf with 5 % moved from odd to even rows.
    std::vector<double> wrong = expected;
    for (std::uint32_t y = 0; y + 1 < kH; y += 2)
        for (std::uint32_t x = 0; x < kW; ++x) {
            const double moved = 0.05 * wrong[(y + 1) * kW + x];
            wrong[(y + 1) * kW + x] -= moved;
            wrong[y * kW + x] += moved;
        }
    EXPECT_LT(test::chi_square(observed, wrong).p_value, test::kChiSquareSignificance);
}

// Offsets are uniform within the cell: the mean offset over many samples of one cell is 1/2.
TEST(Distribution2D, OffsetsAreUniformInTheCell) {
    const Distribution2D d(kW, kH, test_weights(4));
    std::mt19937 rng(5);
    std::uniform_real_distribution<float> u01(0.0f, 1.0f);
    double sx = 0, sy = 0;
    const int n = 200000;
    for (int i = 0; i < n; ++i) {
        const Distribution2D::Sample s = d.sample({u01(rng), u01(rng)});
        sx += static_cast<double>(s.offset.x), sy += static_cast<double>(s.offset.y);
    }
    // Uniform on [0, 1): standard deviation 1/sqrt(12) per sample; 5 standard errors.
    const double tolerance = 5.0 / std::sqrt(12.0 * n);
    EXPECT_NEAR(sx / n, 0.5, tolerance);
    EXPECT_NEAR(sy / n, 0.5, tolerance);
}

TEST(Distribution2D, ZeroCellsAreNeverSampled) {
    std::vector<float> w(64 * 8, 0.0f);
    w[3 * 64 + 10] = 1e-30f;  // tiny but positive: sampled with probability ~1e-30 / 5
    w[5 * 64 + 63] = 3.0f;
    w[0] = 2.0f;
    const Distribution2D d(64, 8, w);
    std::mt19937 rng(6);
    std::uniform_real_distribution<float> u01(0.0f, 1.0f);
    for (int i = 0; i < 100000; ++i) {
        const Distribution2D::Sample s = d.sample({u01(rng), u01(rng)});
        ASSERT_GT(w[s.y * 64 + s.x], 0.0f) << s.x << "," << s.y;
    }
    // The grid's ends and values at and beyond them stay in the positive cells.
    for (const Vec2f u : {Vec2f{0, 0}, Vec2f{0x1.fffffep-1f, 0x1.fffffep-1f}, Vec2f{1, 1},
                          Vec2f{-1, 2}, Vec2f{NAN, NAN}}) {
        const Distribution2D::Sample s = d.sample(u);
        EXPECT_GT(w[s.y * 64 + s.x], 0.0f) << u.x << "," << u.y;
    }
    EXPECT_EQ(d.pmf(1, 0), 0.0f);
    EXPECT_NEAR(d.pmf(63, 5), 0.6f, 1e-6f);
}

TEST(Distribution2D, AllZeroWeightsAreEmpty) {
    EXPECT_TRUE(Distribution2D(4, 3, std::vector<float>(12, 0.0f)).empty());
    EXPECT_FALSE(Distribution2D(4, 3, std::vector<float>(12, 1.0f)).empty());
}

TEST(Distribution2D, SameTableForAnyThreadCount) {
    const std::vector<float> w = test_weights(7);
    const auto build = [&](int threads) {
        tbb::task_arena arena(threads);
        return arena.execute([&] { return Distribution2D(kW, kH, w); });
    };
    const Distribution2D one = build(1), two = build(2);
    for (std::uint32_t y = 0; y < kH; ++y)
        for (std::uint32_t x = 0; x < kW; ++x)
            ASSERT_EQ(std::bit_cast<std::uint32_t>(one.pmf(x, y)),
                      std::bit_cast<std::uint32_t>(two.pmf(x, y)));
}

TEST(Distribution2D, RejectsBadWeights) {
    EXPECT_THROW(Distribution2D(2, 2, std::vector<float>(3, 1.0f)), std::invalid_argument);
    EXPECT_THROW(Distribution2D(0, 2, {}), std::invalid_argument);
    EXPECT_THROW(Distribution2D(2, 1, std::vector<float>{1.0f, -1.0f}), std::invalid_argument);
    EXPECT_THROW(Distribution2D(2, 1, std::vector<float>{1.0f, NAN}), std::invalid_argument);
    EXPECT_THROW(Distribution2D(2, 1, std::vector<float>{INFINITY, 1.0f}), std::invalid_argument);
}

TEST(Distribution2D, BytesAreOneFloatPerCellPlusOnePerRow) {
    const Distribution2D d(kW, kH, test_weights(8));
    EXPECT_EQ(d.bytes(), (kW + 1) * kH * sizeof(float));
}

}  // namespace
}  // namespace tripla
