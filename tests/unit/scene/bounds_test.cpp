#include "math/bounds.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

namespace tripla {
namespace {

TEST(Bounds3, DefaultIsEmptyAndUnionIdentity) {
    const Bounds3f e;
    EXPECT_TRUE(is_empty(e));
    EXPECT_EQ(surface_area(e), 0.0f);
    EXPECT_EQ(diagonal(e), (Vec3f{0, 0, 0}));
    const Bounds3f b({-1, 0, 2}, {1, 3, 4});
    EXPECT_EQ(bounds_union(e, b), b);
    EXPECT_EQ(bounds_union(b, e), b);
    EXPECT_EQ(expand(e, Vec3f{1, 2, 3}), Bounds3f(Vec3f{1, 2, 3}));
}

TEST(Bounds3, MeasuresOfABox) {
    const Bounds3d b({-1, 0, 2}, {1, 3, 6});
    EXPECT_EQ(diagonal(b), (Vec3d{2, 3, 4}));
    EXPECT_EQ(surface_area(b), 2.0 * (6 + 12 + 8));
    EXPECT_EQ(centroid(b), (Vec3d{0, 1.5, 4}));
    EXPECT_EQ(max_extent_axis(b), 2);
    EXPECT_TRUE(contains(b, Vec3d{1, 3, 6}));
    EXPECT_FALSE(contains(b, Vec3d{1, 3, 6.0000001}));
    // A flat box has the area of its two faces.
    EXPECT_EQ(surface_area(Bounds3d({0, 0, 0}, {2, 3, 0})), 12.0);
}

TEST(Bounds3, NanCoordinatesAreIgnored) {
    const float nan = std::numeric_limits<float>::quiet_NaN();
    const Bounds3f b({0, 0, 0}, {1, 1, 1});
    EXPECT_EQ(expand(b, Vec3f{nan, 2, nan}), Bounds3f({0, 0, 0}, {1, 2, 1}));
    EXPECT_EQ(bounds_union(b, Bounds3f({nan, nan, nan}, {nan, nan, nan})), b);
    EXPECT_FALSE(contains(b, Vec3f{nan, 0.5f, 0.5f}));
}

TEST(Bounds3, CentroidDoesNotOverflowNearFloatMax) {
    const float big = std::numeric_limits<float>::max();
    const Vec3f c = centroid(Bounds3f({big, big, -big}, {big, big, big}));
    EXPECT_EQ(c.x, big);
    EXPECT_EQ(c.z, 0.0f);
}

}  // namespace
}  // namespace tripla
