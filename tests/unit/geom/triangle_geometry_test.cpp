#include "geom/triangle_geometry.h"

#include <gtest/gtest.h>

#include <limits>

#include "math/float_bits.h"
#include "support/infinity.h"

namespace tripla {
namespace {

using test::inf;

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

TEST(TriangleGeometry, RepeatedVerticesAreCollinearInEveryPosition) {
    // The shortcut before the exact product: each pair, signed zeros (the same real), far
    // from the origin; and a vertex one ulp away from its twin is not a repeat.
    const Vec3f p{1e6f, -3e5f, 7e4f}, q{1e6f + 64.0f, -3e5f, 7e4f - 32.0f};
    EXPECT_TRUE(exactly_collinear(p, p, q));
    EXPECT_TRUE(exactly_collinear(q, p, p));
    EXPECT_TRUE(exactly_collinear(p, q, p));
    EXPECT_TRUE(exactly_collinear(Vec3f{0.0f, 1.0f, 2.0f}, Vec3f{-0.0f, 1.0f, 2.0f}, q));
    EXPECT_FALSE(triangle_geometry(q, p, p).has_value());
    const Vec3f p_next{next_float_up(p.x), p.y, p.z};
    const Vec3f r{1e6f, -3e5f + 128.0f, 7e4f};
    EXPECT_FALSE(exactly_collinear(p, p_next, r));
    EXPECT_TRUE(triangle_geometry(p, p_next, r).has_value());
}

TEST(TriangleGeometry, NonFiniteVerticesAreDegenerate) {
    const float nan = std::numeric_limits<float>::quiet_NaN();
    EXPECT_FALSE(triangle_geometry({0, 0, 0}, {1, 0, 0}, {0, inf, 0}).has_value());
    EXPECT_FALSE(triangle_geometry({nan, 0, 0}, {1, 0, 0}, {0, 1, 0}).has_value());
}

}  // namespace
}  // namespace tripla
