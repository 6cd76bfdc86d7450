// poly_sincos_quarter (math/poly_trig.h), the concentric disk map's sincos: its error
// against double std::sin / std::cos over its whole domain, and its 8-lane form equal to the
// scalar one bit for bit.
#include "math/poly_trig.h"

#include <gtest/gtest.h>

#include <immintrin.h>

#include <bit>
#include <cmath>
#include <cstdint>
#include <random>

namespace tripla {
namespace {

constexpr float kQuarter = 0.785398185f;  // float(pi / 4), rounded up: the domain's end

// The distance in units of the last place between a float and a double, taken at the
// double's float neighbourhood (the error a correctly rounded result would have is <= 0.5).
double sincos_ulps(float got, double want) {
    const float w = static_cast<float>(want);
    const double ulp = static_cast<double>(std::nextafter(std::fabs(w), INFINITY)) - static_cast<double>(std::fabs(w));
    return std::fabs(static_cast<double>(got) - want) / ulp;
}

TEST(PolySincosQuarter, ErrorAgainstDoubleOverTheQuarterTurn) {
    // Every 1021st float of [0, pi/4] (both signs: the polynomials are odd and even), the
    // ends and the smallest values included.
    const std::uint32_t end = std::bit_cast<std::uint32_t>(kQuarter);
    double worst_abs = 0.0, worst_sin_ulps = 0.0, worst_cos_ulps = 0.0;
    const auto check = [&](float x) {
        for (const float v : {x, -x}) {
            const SinCos<float> k = poly_sincos_quarter(v);
            const float s = k.sin, c = k.cos;
            const double ds = std::sin(static_cast<double>(v)), dc = std::cos(static_cast<double>(v));
            worst_abs = std::fmax(worst_abs, std::fmax(std::fabs(static_cast<double>(s) - ds),
                                                       std::fabs(static_cast<double>(c) - dc)));
            if (v != 0.0f) worst_sin_ulps = std::fmax(worst_sin_ulps, sincos_ulps(s, ds));
            worst_cos_ulps = std::fmax(worst_cos_ulps, sincos_ulps(c, dc));
            if (v != 0.0f) {
                ASSERT_EQ(std::signbit(s), std::signbit(v)) << v;
            }
        }
    };
    for (std::uint32_t b = 0; b < end; b += 1021) check(std::bit_cast<float>(b));
    check(kQuarter);
    check(std::nextafter(kQuarter, 0.0f));
    // Measured (GCC 12, no contraction): 5.7e-8 absolute, 0.69 ulp of sin, 0.96 ulp of cos.
    EXPECT_LT(worst_abs, 7.5e-8) << worst_abs;
    EXPECT_LT(worst_sin_ulps, 1.5) << worst_sin_ulps;
    EXPECT_LT(worst_cos_ulps, 1.5) << worst_cos_ulps;
    const SinCos<float> zero = poly_sincos_quarter(0.0f);
    EXPECT_EQ(zero.sin, 0.0f);
    EXPECT_EQ(zero.cos, 1.0f);
}

TEST(PolySincosQuarter, EightLanesEqualTheScalarForm) {
    std::mt19937 rng(7);
    std::uniform_real_distribution<float> angle(-kQuarter, kQuarter);
    alignas(32) float x[8], s8[8], c8[8];
    for (int round = 0; round < 4000; ++round) {
        for (float& v : x) v = angle(rng);
        if (round == 0) {
            x[0] = 0.0f, x[1] = -0.0f, x[2] = kQuarter, x[3] = -kQuarter, x[4] = NAN, x[5] = 1e-30f;
            x[6] = std::bit_cast<float>(1u), x[7] = INFINITY;
        }
        const SinCos<F8> k = poly_sincos_quarter(F8::load(x));
        k.sin.store(s8);
        k.cos.store(c8);
        for (int l = 0; l < 8; ++l) {
            const SinCos<float> one = poly_sincos_quarter(x[l]);
            const float ss = one.sin, cs = one.cos;
            ASSERT_EQ(std::bit_cast<std::uint32_t>(s8[l]), std::bit_cast<std::uint32_t>(ss)) << x[l];
            ASSERT_EQ(std::bit_cast<std::uint32_t>(c8[l]), std::bit_cast<std::uint32_t>(cs)) << x[l];
        }
    }
}

}  // namespace
}  // namespace tripla
