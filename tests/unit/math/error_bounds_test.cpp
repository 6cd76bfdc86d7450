#include "math/error_bounds.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

namespace tripla {
namespace {

TEST(HighamGamma, MatchesDefinition) {
    const double u = std::ldexp(1.0, -24);
    for (int n : {1, 2, 3, 7, 12}) {
        const double expected = n * u / (1.0 - n * u);
        EXPECT_NEAR(static_cast<double>(higham_gamma(n)), expected, expected * 1e-6) << n;
    }
}

// Kahan's difference of products is within 1.5 ulp of the exact value (Jeannerod et al.
// 2013); the exact value of a*b - c*d for floats is representable in double up to one
// rounding, which is far below a float ulp.
TEST(DifferenceOfProducts, WithinOneAndAHalfUlpOnCancellation) {
    std::mt19937 rng(1);
    std::uniform_real_distribution<float> dist(-1.0f, 1.0f);
    int cancelling = 0;
    for (int trial = 0; trial < 100000; ++trial) {
        const float a = dist(rng), b = dist(rng), c = dist(rng);
        const double ad = static_cast<double>(a), bd = static_cast<double>(b),
                     cd = static_cast<double>(c);
        // d chosen so that a*b and c*d nearly cancel: the hard regime for the naive formula.
        const float d = trial % 2 ? static_cast<float>(ad * bd / cd) : dist(rng);
        const double exact = ad * bd - cd * static_cast<double>(d);
        const float got = difference_of_products(a, b, c, d);
        const float rounded = static_cast<float>(exact);
        const double ulp = static_cast<double>(std::abs(std::nextafter(rounded, INFINITY) - rounded));
        if (std::abs(exact) < 1e-3 * std::abs(ad * bd)) ++cancelling;
        ASSERT_LE(std::abs(static_cast<double>(got) - exact), 1.5 * ulp + 1e-45)
            << "seed " << trial << std::hexfloat << " a=" << a << " b=" << b << " c=" << c << " d=" << d;
    }
    EXPECT_GT(cancelling, 10000);  // the hard regime was reached
}

}  // namespace
}  // namespace tripla
