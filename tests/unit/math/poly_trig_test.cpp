// The float polynomials of math/poly_trig.h: their error against std's functions in double
// over the light sampler's domains (the bound the header states), and the 8-lane form equal
// to the scalar one bit for bit, special values included.
#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <cstdint>
#include <limits>
#include <random>
#include <vector>

#include "math/poly_trig.h"

namespace tripla {
namespace poly_trig_test {

/// The error of a float result against a double reference: within `rel` of |reference| or
/// `abs` absolute (near a zero of the function a relative bound means nothing).
double excess(float got, double want, double rel, double abs_bound) {
    const double err = std::abs(static_cast<double>(got) - want);
    return err / std::max(rel * std::abs(want), abs_bound);
}

/// 2 ulp of a float near v, as a relative measure: 2 * 2^-23.
constexpr double kTwoUlp = 2.0 * 0x1p-23;

TEST(PolyTrig, SinCosWithinTwoUlpOfStd) {
    double worst_sin = 0, worst_cos = 0;
    // 2^21 points evenly over [-16, 16], small values of both signs down to 1e-30, and the
    // multiples of pi/4 (the reduction's seams) with their neighbouring floats.
    std::vector<float> xs;
    for (int i = 0; i <= (1 << 21); ++i) xs.push_back(-16.0f + 32.0f * static_cast<float>(i) / (1 << 21));
    for (float v = 1e-30f; v < 1.0f; v *= 1.001f) {
        xs.push_back(v);
        xs.push_back(-v);
    }
    for (float x : xs) {
        const SinCos<float> sc = poly_sincos(x);
        const double xd = static_cast<double>(x);
        worst_sin = std::max(worst_sin, excess(sc.sin, std::sin(xd), kTwoUlp, 6e-8));
        worst_cos = std::max(worst_cos, excess(sc.cos, std::cos(xd), kTwoUlp, 6e-8));
    }
    for (int k = -20; k <= 20; ++k)
        for (int d = -4; d <= 4; ++d) {
            float x = static_cast<float>(k * 0.78539816339744830962);
            for (int i = 0; i < std::abs(d); ++i) x = std::nextafter(x, d < 0 ? -100.0f : 100.0f);
            const SinCos<float> sc = poly_sincos(x);
            worst_sin = std::max(worst_sin, excess(sc.sin, std::sin(static_cast<double>(x)), kTwoUlp, 6e-8));
            worst_cos = std::max(worst_cos, excess(sc.cos, std::cos(static_cast<double>(x)), kTwoUlp, 6e-8));
        }
    EXPECT_LE(worst_sin, 1.0);
    EXPECT_LE(worst_cos, 1.0);
    EXPECT_EQ(std::bit_cast<std::uint32_t>(poly_sincos(-0.0f).sin), std::bit_cast<std::uint32_t>(-0.0f));
    EXPECT_EQ(poly_sincos(0.0f).cos, 1.0f);
}

TEST(PolyTrig, AcosWithinBoundOfStd) {
    double worst = 0;
    for (int i = 0; i <= (1 << 21); ++i) {
        const float x = -1.0f + 2.0f * static_cast<float>(i) / (1 << 21);
        worst = std::max(worst, excess(poly_acos(x), std::acos(static_cast<double>(x)), 3e-7, 1.2e-7));
    }
    for (float v = 1e-30f; v < 1.0f; v *= 1.001f)
        for (float x : {v, -v})
            worst = std::max(worst, excess(poly_acos(x), std::acos(static_cast<double>(x)), 3e-7, 1.2e-7));
    // The ends, where acos is steepest, float by float.
    for (float x = 1.0f, y = -1.0f; x > 0.999f; x = std::nextafter(x, 0.0f), y = -x) {
        worst = std::max(worst, excess(poly_acos(x), std::acos(static_cast<double>(x)), 3e-7, 1.2e-7));
        worst = std::max(worst, excess(poly_acos(y), std::acos(static_cast<double>(y)), 3e-7, 1.2e-7));
    }
    EXPECT_LE(worst, 1.0);
    EXPECT_EQ(poly_acos(1.0f), 0.0f);
    EXPECT_TRUE(std::isnan(poly_acos(1.5f)));
}

TEST(PolyTrig, Atan2WithinBoundOfStdInEveryQuadrant) {
    std::mt19937 rng(7);
    std::uniform_real_distribution<float> angle(-3.2f, 3.2f), scale(-30.0f, 30.0f);
    double worst = 0;
    for (int i = 0; i < 400000; ++i) {
        const float r = std::exp2(scale(rng)), a = angle(rng);
        const float y = r * std::sin(a), x = r * std::cos(a);
        worst = std::max(worst, excess(poly_atan2(y, x), std::atan2(static_cast<double>(y), static_cast<double>(x)),
                                       3e-7, 1.2e-7));
    }
    // The solid angle's use: a tiny triple product over a denominator near 4, and its ratio
    // at the reduction's seam tan(pi / 8).
    for (float y = 1e-30f; y < 8.0f; y *= 1.01f)
        for (float x : {4.0f, 1.0f, -1.0f, 2.414213562f, 0.4142135623f, -1e-20f})
            worst = std::max(worst, excess(poly_atan2(y, x),
                                           std::atan2(static_cast<double>(y), static_cast<double>(x)), 3e-7, 1.2e-7));
    EXPECT_LE(worst, 1.0);
    EXPECT_EQ(poly_atan2(0.0f, 0.0f), 0.0f);
    EXPECT_EQ(poly_atan2(0.0f, 1.0f), 0.0f);
    EXPECT_FLOAT_EQ(poly_atan2(1.0f, 0.0f), 1.5707964f);
    EXPECT_FLOAT_EQ(poly_atan2(0.0f, -1.0f), 3.1415927f);
}

/// Every lane of the 8-lane form against the scalar form on the same inputs, bit for bit.
TEST(PolyTrig, EightLanesEqualTheScalarFormBitForBit) {
    std::mt19937 rng(11);
    std::uniform_real_distribution<float> wide(-20.0f, 20.0f), unit(-1.0f, 1.0f);
    std::vector<float> xs = {0.0f, -0.0f, 1.0f, -1.0f, 0.5f, -0.5f, 0.78539816f, 1e-30f, -1e-40f,
                             std::numeric_limits<float>::infinity(), std::numeric_limits<float>::quiet_NaN()};
    for (int i = 0; i < 20000; ++i) xs.push_back(i % 2 ? wide(rng) : unit(rng));
    const auto same = [](float a, float b) {
        return std::bit_cast<std::uint32_t>(a) == std::bit_cast<std::uint32_t>(b) || (std::isnan(a) && std::isnan(b));
    };
    int mismatches = 0;
    for (std::size_t i = 0; i + 16 <= xs.size(); i += 8) {
        const F8 x = F8::load(&xs[i]), y = F8::load(&xs[i + 8]);
        alignas(32) float s[8], c[8], ac[8], at[8];
        const SinCos<F8> sc = poly_sincos(x);
        sc.sin.store(s);
        sc.cos.store(c);
        poly_acos(x).store(ac);
        poly_atan2(y, x).store(at);
        for (int l = 0; l < 8; ++l) {
            const SinCos<float> one = poly_sincos(xs[i + l]);
            mismatches += !same(s[l], one.sin) + !same(c[l], one.cos) + !same(ac[l], poly_acos(xs[i + l])) +
                          !same(at[l], poly_atan2(xs[i + 8 + l], xs[i + l]));
        }
    }
    EXPECT_EQ(mismatches, 0);
}

}  // namespace poly_trig_test
}  // namespace tripla
