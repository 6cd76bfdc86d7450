#include "math/transform.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <numbers>
#include <random>

namespace tripla {
namespace {

TEST(Mat4d, ComposeAppliesRightOperandFirst) {
    const Mat4d t = translation({1, 0, 0});
    const Mat4d s = scaling({2, 2, 2});
    // world_from_object = T·S: scale first, then translate.
    EXPECT_EQ(transform_point(compose(t, s), {1, 1, 1}), (Vec3d{3, 2, 2}));
    EXPECT_EQ(transform_point(compose(s, t), {1, 1, 1}), (Vec3d{4, 2, 2}));
    EXPECT_EQ(transform_vector(compose(t, s), {1, 1, 1}), (Vec3d{2, 2, 2}));
}

TEST(Mat4d, QuaternionRotatesCounterClockwise) {
    // 90° about +z: (x, y, z, w) = (0, 0, sin 45°, cos 45°) takes +x to +y.
    const double h = std::sqrt(0.5);
    const Vec3d p = transform_point(rotation(0, 0, h, h), {1, 0, 0});
    EXPECT_NEAR(p.x, 0, 1e-15);
    EXPECT_NEAR(p.y, 1, 1e-15);
    // A non-unit quaternion is normalised: the same rotation, no scale.
    const Vec3d q = transform_point(rotation(0, 0, 3 * h, 3 * h), {1, 0, 0});
    EXPECT_NEAR(q.y, 1, 1e-15);
}

TEST(Mat4d, InverseOfRandomMatrices) {
    std::uniform_real_distribution<double> u(-2, 2);
    int inverted = 0;
    for (unsigned seed = 0; seed < 200; ++seed) {
        std::mt19937 rng(seed);
        Mat4d a;
        for (double& x : a.m) x = u(rng);
        const std::optional<Mat4d> inv = inverse(a);
        if (!inv) continue;
        ++inverted;
        const Mat4d p = compose(a, *inv);
        for (int r = 0; r < 4; ++r)
            for (int c = 0; c < 4; ++c)
                // Random entries in [-2, 2] are well conditioned enough for 1e-9 absolute.
                ASSERT_NEAR(p(r, c), r == c ? 1.0 : 0.0, 1e-9) << "seed " << seed;
    }
    EXPECT_EQ(inverted, 200);
    Mat4d singular = scaling({1, 0, 1});
    EXPECT_FALSE(inverse(singular).has_value());
}

TEST(Mat4d, NormalsStayPerpendicularUnderNonUniformScale) {
    const Mat4d m = compose(rotation(0.1, 0.2, 0.3, 0.9), scaling({1, 4, 0.5}));
    const Mat4d inv = *inverse(m);
    const Vec3d t1{1, -1, 0}, t2{0, 1, -1}, n = cross(t1, t2);
    const Vec3d nw = transform_normal(inv, n);
    EXPECT_NEAR(dot(nw, transform_vector(m, t1)), 0, 1e-12);
    EXPECT_NEAR(dot(nw, transform_vector(m, t2)), 0, 1e-12);
    // And on the same side as the transformed cross product of the tangents.
    EXPECT_GT(dot(nw, cross(transform_vector(m, t1), transform_vector(m, t2))), 0);
}

}  // namespace
}  // namespace tripla
