#include "geom/triangle_geometry.h"

#include <gtest/gtest.h>

#include <limits>

#include "math/float_bits.h"

namespace tripla {
namespace {

TEST(TriangleGeometry, ExactlyCollinearFloatVerticesAreDegenerate) {
    // Collinear in float, with products that do not cancel exactly in double.
    const Vec3f a{0.1f, 0.2f, 0.3f};
    const Vec3f b{0.1f + 1.0f, 0.2f + 2.0f, 0.3f + 3.0f};
    const Vec3f c{0.1f + 0.5f, 0.2f + 1.0f, 0.3f + 1.5f};
    EXPECT_EQ(exactly_collinear(a, b, c), !triangle_geometry(a, b, c).has_value());
    const Vec3f p{3.0f, 5.0f, 7.0f}, q{1.0f, 2.0f, 4.0f};
    EXPECT_FALSE(triangle_geometry(p, q, Vec3f{-1.0f, -1.0f, 1.0f}).has_value());  // q + (q - p)
    EXPECT_FALSE(triangle_geometry(p, p, q).has_value());
    EXPECT_FALSE(triangle_geometry(p, p, p).has_value());
}

TEST(TriangleGeometry, NearlyCollinearIsNotDegenerate) {
    const Vec3f p{3.0f, 5.0f, 7.0f}, q{1.0f, 2.0f, 4.0f};
    const Vec3f r{-1.0f, -1.0f, next_float_up(1.0f)};  // one ulp off the line
    ASSERT_FALSE(exactly_collinear(p, q, r));
    EXPECT_TRUE(triangle_geometry(p, q, r).has_value());
}

TEST(TriangleGeometry, NonFiniteVerticesAreDegenerate) {
    const float inf = std::numeric_limits<float>::infinity();
    const float nan = std::numeric_limits<float>::quiet_NaN();
    EXPECT_FALSE(triangle_geometry({0, 0, 0}, {1, 0, 0}, {0, inf, 0}).has_value());
    EXPECT_FALSE(triangle_geometry({nan, 0, 0}, {1, 0, 0}, {0, 1, 0}).has_value());
}

}  // namespace
}  // namespace tripla
