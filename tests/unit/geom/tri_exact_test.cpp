#include "geom/tri_exact.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "math/float_bits.h"
#include "support/infinity.h"
#include "support/random_geometry.h"

namespace tripla {
namespace {

using test::inf;
const Triangle unit_right{{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};

Ray down_at(float x, float y) { return Ray{{x, y, 1.0f}, 0.0f, {0, 0, -1}, inf}; }

TEST(ExactIntersect, KnownValues) {
    const ExactResult r = exact_intersect(unit_right, down_at(0.25f, 0.5f));
    EXPECT_TRUE(r.hit);
    EXPECT_EQ(r.t, 1.0);
    EXPECT_EQ(r.beta, 0.25);
    EXPECT_EQ(r.gamma, 0.5);
    EXPECT_EQ(r.edge_distance, 0.25);
}

TEST(ExactIntersect, ClosedTriangleBoundaryIsExact) {
    EXPECT_TRUE(exact_intersect(unit_right, down_at(0.0f, 0.5f)).hit);           // on an edge
    EXPECT_TRUE(exact_intersect(unit_right, down_at(0.5f, 0.5f)).hit);           // hypotenuse
    EXPECT_TRUE(exact_intersect(unit_right, down_at(0.0f, 0.0f)).hit);           // vertex
    EXPECT_FALSE(exact_intersect(unit_right, down_at(-1e-45f, 0.5f)).hit);       // one subnormal out
    EXPECT_FALSE(exact_intersect(unit_right, down_at(0.5f, next_float_up(0.5f))).hit);
    EXPECT_TRUE(exact_intersect(unit_right, down_at(0.5f, next_float_down(0.5f))).hit);
}

TEST(ExactIntersect, TRangeIsClosedAndExact) {
    Ray ray = down_at(0.25f, 0.25f);
    ray.t_max = 1.0f;
    EXPECT_TRUE(exact_intersect(unit_right, ray).hit);
    ray.t_max = next_float_down(1.0f);
    EXPECT_FALSE(exact_intersect(unit_right, ray).hit);
    ray.t_max = inf;
    ray.t_min = 1.0f;
    EXPECT_TRUE(exact_intersect(unit_right, ray).hit);
    ray.t_min = next_float_up(1.0f);
    EXPECT_FALSE(exact_intersect(unit_right, ray).hit);
}

TEST(ExactIntersect, ParallelAndNonFiniteAreMisses) {
    const Ray in_plane{{-1, 0.25f, 0}, 0.0f, {1, 0, 0}, inf};
    EXPECT_TRUE(exact_intersect(unit_right, in_plane).parallel);
    EXPECT_FALSE(exact_intersect(unit_right, in_plane).hit);
    Ray nan_ray = down_at(0.25f, 0.25f);
    nan_ray.o.x = std::numeric_limits<float>::quiet_NaN();
    EXPECT_FALSE(exact_intersect(unit_right, nan_ray).hit);
}

TEST(ExactIntersect, SubnormalAndHugeCoordinatesStayExact) {
    // The 2^149 scaling must handle the smallest subnormal and the largest float alike.
    const float s = 1e-45f;
    const Triangle tiny{{0, 0, 0}, {8 * s, 0, 0}, {0, 8 * s, 0}};
    const ExactResult r = exact_intersect(tiny, Ray{{2 * s, 2 * s, 1.0f}, 0.0f, {0, 0, -1}, inf});
    EXPECT_TRUE(r.hit);
    EXPECT_EQ(r.beta, 0.25);
    const float big = 1e38f;
    const Triangle huge{{-big, -big, 0}, {big, -big, 0}, {-big, big, 0}};
    const ExactResult h = exact_intersect(huge, Ray{{0, 0, big}, 0.0f, {0, 0, -1}, inf});
    EXPECT_TRUE(h.hit);
    EXPECT_EQ(h.t, static_cast<double>(big));
    EXPECT_EQ(h.beta, 0.5);
}

// On well-conditioned random cases, double arithmetic is accurate to ~1e-15 relative, far
// below float errors; the exact reference must agree with it to that level.
TEST(ExactIntersect, AgreesWithDoubleOnWellConditionedCases) {
    int compared = 0;
    for (int seed = 0; seed < 2000; ++seed) {
        test::Rng rng(static_cast<std::uint64_t>(seed));
        const Triangle tri{test::to_float(rng.uniform_in_cube(1)), test::to_float(rng.uniform_in_cube(1)),
                           test::to_float(rng.uniform_in_cube(1))};
        const Ray ray{test::to_float(rng.uniform_in_cube(3)), 0.0f, test::to_float(rng.unit_vector()), inf};
        const Vec3d a(tri.v0), e1 = Vec3d(tri.v1) - a, e2 = Vec3d(tri.v2) - a;
        const Vec3d o(ray.o), d(ray.d), s = o - a, p = cross(d, e2), q = cross(s, e1);
        const double det = dot(e1, p);
        if (std::abs(det) < 0.1) continue;  // keep to well-conditioned cases
        const ExactResult r = exact_intersect(tri, ray);
        EXPECT_NEAR(r.beta, dot(s, p) / det, 1e-13) << "seed " << seed;
        EXPECT_NEAR(r.gamma, dot(d, q) / det, 1e-13) << "seed " << seed;
        EXPECT_NEAR(r.t, dot(e2, q) / det, 1e-13 * std::abs(r.t) + 1e-13) << "seed " << seed;
        ++compared;
    }
    EXPECT_GT(compared, 500);
}

}  // namespace
}  // namespace tripla
