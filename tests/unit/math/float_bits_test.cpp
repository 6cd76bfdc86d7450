#include "math/float_bits.h"

#include <gtest/gtest.h>

#include <cmath>
#include <bit>
#include <cstdint>
#include <limits>
#include <vector>

namespace tripla {
namespace {

TEST(NextFloat, MatchesNextafter) {
    for (float v : {0.0f, -0.0f, 1.0f, -1.0f, 1e-38f, 3.4e38f, 1e-45f}) {
        EXPECT_EQ(next_float_up(v), std::nextafter(v, INFINITY)) << v;
        EXPECT_EQ(next_float_down(v), std::nextafter(v, -INFINITY)) << v;
    }
    EXPECT_EQ(next_float_up(INFINITY), INFINITY);
}

// Bit for bit (so -0 and +0 differ) over every sign, both zeros, subnormals, the ends of
// the range, the infinities and a sweep of bit patterns across all exponents.
TEST(NextFloat, EqualsNextafterBitForBit) {
    std::vector<float> values = {0.0f, -0.0f, 1e-45f, -1e-45f, 1.1754942e-38f, -1.1754942e-38f,
                                 3.4028235e38f, -3.4028235e38f, INFINITY, -INFINITY};
    for (std::uint32_t i = 0; i < 200000; ++i) {
        const float v = std::bit_cast<float>(i * 21475u + (i >> 5));
        if (!std::isnan(v)) values.push_back(v);
    }
    int negative = 0;
    for (float v : values) {
        negative += std::signbit(v) ? 1 : 0;
        ASSERT_EQ(std::bit_cast<std::uint32_t>(next_float_up(v)),
                  std::bit_cast<std::uint32_t>(std::nextafter(v, INFINITY))) << std::hexfloat << v;
        ASSERT_EQ(std::bit_cast<std::uint32_t>(next_float_down(v)),
                  std::bit_cast<std::uint32_t>(std::nextafter(v, -INFINITY))) << std::hexfloat << v;
    }
    EXPECT_GT(negative, 1000);  // the sweep reaches negative floats too
    EXPECT_TRUE(std::isnan(next_float_up(NAN)));
    EXPECT_TRUE(std::isnan(next_float_down(NAN)));
}

TEST(UlpDistance, CountsRepresentableFloats) {
    EXPECT_EQ(ulp_distance(1.0f, 1.0f), 0u);
    EXPECT_EQ(ulp_distance(0.0f, -0.0f), 0u);
    EXPECT_EQ(ulp_distance(1.0f, next_float_up(1.0f)), 1u);
    EXPECT_EQ(ulp_distance(next_float_up(0.0f), next_float_down(0.0f)), 2u);  // across zero
    EXPECT_EQ(ulp_distance(1.0f, std::numeric_limits<float>::quiet_NaN()),
              std::numeric_limits<std::uint32_t>::max());
}

// The pattern GCC 12 miscompiles (docs/numerics.md, fact 2): a deliberate rounding to float
// reused in double arithmetic, three lanes at a time. GCC 12.2 -O3 without the barrier in
// round_to_float uses the unrounded doubles for some lanes.
struct alignas(32) RoundedRay {
    float o[3];
    float pad;
    float d[3];
    float pad2;
};

__attribute__((noinline)) RoundedRay make_rounded(const double* q, const double* u, double r,
                                                  double* diff) {
    RoundedRay ray{};
    double o[3];
    for (int i = 0; i < 3; ++i)
        ray.o[i] = round_to_float(q[i] + r * u[i]), o[i] = static_cast<double>(ray.o[i]);
    for (int i = 0; i < 3; ++i) diff[i] = q[i] - o[i];
    for (int i = 0; i < 3; ++i) ray.d[i] = static_cast<float>(diff[i]);
    return ray;
}

TEST(RoundToFloat, SurvivesReuseAsDouble) {
    const double q[3] = {10000.1, 10000.2, 10000.3}, u[3] = {0.3, 0.4, 0.5};
    double diff[3];
    const RoundedRay ray = make_rounded(q, u, 0.5, diff);
    for (int i = 0; i < 3; ++i) EXPECT_EQ(diff[i], q[i] - static_cast<double>(ray.o[i])) << "lane " << i;
}

}  // namespace
}  // namespace tripla
