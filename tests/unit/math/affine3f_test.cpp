// math/affine3f.h: the float 3x4 transform of instances and its error bounds, checked
// against the exact image computed in double (a 3x4 float product with float inputs is
// exact in double up to one rounding of a 4-term sum, far below the float bound).
#include "math/affine3f.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <random>

namespace tripla {
namespace {

Vec3d exact_point(const Affine3f& a, Vec3d p) {
    const auto& m = a.m;
    Vec3d r;
    for (int row = 0; row < 3; ++row)
        r[row] = static_cast<double>(m[row][0]) * p.x + static_cast<double>(m[row][1]) * p.y +
                 static_cast<double>(m[row][2]) * p.z + static_cast<double>(m[row][3]);
    return r;
}

// A random rotation-scale-translation with components of magnitude up to `offset` and
// scale factors 10^[-4, 4], mirrored for odd seeds.
Affine3f random_affine(std::mt19937& rng, double offset, bool mirrored) {
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    std::uniform_real_distribution<double> e(-4.0, 4.0);
    const Mat4d r = rotation(u(rng), u(rng), u(rng), u(rng) + 1.5);
    const double s = std::pow(10.0, e(rng));
    const Mat4d m = compose(translation({offset * u(rng), offset * u(rng), offset * u(rng)}),
                            compose(r, scaling({mirrored ? -s : s, s * 0.5, s})));
    return Affine3f::from(m);
}

TEST(Affine3f, TransformPointErrorBoundHoldsAtAllMagnitudes) {
    int trials = 0, mirrored = 0;
    for (const double offset : {0.0, 1e2, 1e4, 1e6}) {
        for (int seed = 0; seed < 2000; ++seed) {
            std::mt19937 rng(static_cast<unsigned>(seed));
            const bool mirror = seed % 2 == 1;
            const Affine3f a = random_affine(rng, offset, mirror);
            if (mirror) {
                EXPECT_LT(determinant3(a), 0.0);
                ++mirrored;
            }
            std::uniform_real_distribution<float> u(-1.0f, 1.0f);
            const float mag = std::pow(10.0f, 3.0f * u(rng));
            const Vec3f p{mag * u(rng), mag * u(rng), mag * u(rng)};
            // A point known within +-e: the worst case is at a corner of its box.
            const Vec3f e = 1e-6f * abs(p);
            const Vec3f q = transform_point(a, p);
            const Vec3f bound = transform_point_error(a, p, e);
            for (int corner = 0; corner < 8; ++corner) {
                const Vec3d pc{static_cast<double>(p.x) +
                                   ((corner & 1) ? 1.0 : -1.0) * static_cast<double>(e.x),
                               static_cast<double>(p.y) +
                                   ((corner & 2) ? 1.0 : -1.0) * static_cast<double>(e.y),
                               static_cast<double>(p.z) +
                                   ((corner & 4) ? 1.0 : -1.0) * static_cast<double>(e.z)};
                const Vec3d exact = exact_point(a, pc);
                for (int k = 0; k < 3; ++k)
                    ASSERT_LE(std::abs(static_cast<double>(q[k]) - exact[k]),
                              static_cast<double>(bound[k]))
                        << "seed " << seed << " offset " << offset << " axis " << k;
            }
            ++trials;
        }
    }
    EXPECT_EQ(trials, 8000);
    EXPECT_EQ(mirrored, 4000);
}

TEST(Affine3f, InverseTransposeKeepsNormalsPerpendicular) {
    std::mt19937 rng(5);
    for (int seed = 0; seed < 500; ++seed) {
        const Mat4d m = compose(rotation(0.3, -0.2, 0.5, 0.8), scaling({-2.0, 0.25, 7.0}));
        const Affine3f w = Affine3f::from(m);
        const Affine3f o = Affine3f::from(*inverse(m));
        std::uniform_real_distribution<float> u(-1.0f, 1.0f);
        const Vec3f a{u(rng), u(rng), u(rng)}, b{u(rng), u(rng), u(rng)};
        const Vec3f n = normalize(cross(a, b));
        const Vec3f nw = normalize(transform_normal(o, n));
        EXPECT_NEAR(dot(nw, normalize(transform_vector(w, a))), 0.0f, 1e-5f) << seed;
        EXPECT_NEAR(dot(nw, normalize(transform_vector(w, b))), 0.0f, 1e-5f) << seed;
    }
}

}  // namespace
}  // namespace tripla
