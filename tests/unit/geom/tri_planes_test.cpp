// The three-plane record's derivation (core/geom/tri_planes.h): the edge planes give beta and
// gamma as signed distances, 0 and 1 at the right vertices. The seed paper's eq. (5) as
// printed (N'/(N'.B), d = N.A) fails this test; ours must pass it.
#include "geom/tri_planes.h"

#include <gtest/gtest.h>

#include <cmath>

#include "support/random_geometry.h"

namespace tripla {
namespace {

double eval(Vec3f n, float d, Vec3d p) { return dot(Vec3d(n), p) + static_cast<double>(d); }

TEST(PlanesTri, EdgePlanesAreBarycentricsAtTheVertices) {
    for (int seed = 0; seed < 1000; ++seed) {
        test::Rng rng(static_cast<std::uint64_t>(seed));
        const Vec3f a = test::to_float(rng.uniform_in_cube(1)), b = test::to_float(rng.uniform_in_cube(1)),
                    c = test::to_float(rng.uniform_in_cube(1));
        DegenerateCount degenerate;
        const PlanesTri r = PlanesTri::from_vertices(a, b, c, degenerate);
        ASSERT_EQ(degenerate.count, 0u);
        // Condition: rounding each coefficient (relative 2^-24) perturbs beta at a vertex by
        // about |n_beta| |vertex| u; allow 64 such units.
        const double tol = 64 * std::ldexp(1.0, -24) *
                           (1.0 + length(Vec3d(r.n_beta)) + length(Vec3d(r.n_gamma))) * 2.0;
        EXPECT_NEAR(eval(r.n_beta, r.d_beta, Vec3d(a)), 0.0, tol) << "seed " << seed;
        EXPECT_NEAR(eval(r.n_beta, r.d_beta, Vec3d(b)), 1.0, tol) << "seed " << seed;
        EXPECT_NEAR(eval(r.n_beta, r.d_beta, Vec3d(c)), 0.0, tol) << "seed " << seed;
        EXPECT_NEAR(eval(r.n_gamma, r.d_gamma, Vec3d(a)), 0.0, tol) << "seed " << seed;
        EXPECT_NEAR(eval(r.n_gamma, r.d_gamma, Vec3d(b)), 0.0, tol) << "seed " << seed;
        EXPECT_NEAR(eval(r.n_gamma, r.d_gamma, Vec3d(c)), 1.0, tol) << "seed " << seed;
        // The triangle plane: unit normal through all three vertices; edge planes orthogonal
        // to it.
        EXPECT_NEAR(length(Vec3d(r.n)), 1.0, 1e-6);
        EXPECT_NEAR(eval(r.n, r.d, Vec3d(a)), 0.0, 1e-6);
        EXPECT_NEAR(dot(Vec3d(r.n), Vec3d(r.n_beta)), 0.0, 1e-6 * length(Vec3d(r.n_beta)));
        EXPECT_NEAR(dot(Vec3d(r.n), Vec3d(r.n_gamma)), 0.0, 1e-6 * length(Vec3d(r.n_gamma)));
    }
}

TEST(PlanesTri, PapersEquationFiveAsPrintedIsWrong) {
    // Havel 2008 eq. (5) as printed: N_beta = N' / (N' . B), d_beta = N . A with
    // N' = (A - C) x N. Away from the origin it does not give beta = 1 at B, which is why
    // the record is derived in tri_planes.h instead.
    const Vec3d a{1, 2, 3}, b{2, 2, 3}, c{1, 3, 3};
    const Vec3d n = normalize(cross(b - a, c - a));
    const Vec3d n_prime = cross(a - c, n);
    const Vec3d n_beta = n_prime / dot(n_prime, b);
    const double d_beta = dot(n, a);
    EXPECT_GT(std::abs(dot(n_beta, b) + d_beta - 1.0), 0.1);
    DegenerateCount degenerate;
    const PlanesTri r = PlanesTri::from_vertices(Vec3f(a), Vec3f(b), Vec3f(c), degenerate);
    EXPECT_NEAR(eval(r.n_beta, r.d_beta, b), 1.0, 1e-6);
}

TEST(PlanesTri, DegenerateGivesTheFiniteNeverHitRecord) {
    DegenerateCount degenerate;
    const PlanesTri r = PlanesTri::from_vertices({1, 1, 1}, {2, 2, 2}, {3, 3, 3}, degenerate);
    EXPECT_EQ(degenerate.count, 1u);
    EXPECT_TRUE(is_finite(r.n) && is_finite(r.n_beta) && is_finite(r.n_gamma));
    EXPECT_TRUE(std::isfinite(r.d) && std::isfinite(r.d_beta) && std::isfinite(r.d_gamma));
    // beta = -1 for every point.
    EXPECT_EQ(eval(r.n_beta, r.d_beta, {5, -7, 9}), -1.0);
}

TEST(PlanesTri, CoefficientOverflowIsDegenerateNotInfinite) {
    // Legs of 1e-40 (subnormal floats): |n_beta| = 1 / leg = 1e40 exceeds the float range,
    // so the record cannot be stored and the triangle counts as degenerate.
    DegenerateCount degenerate;
    const PlanesTri r = PlanesTri::from_vertices({0, 0, 0}, {1e-40f, 0, 0}, {0, 1e-40f, 0}, degenerate);
    EXPECT_TRUE(is_finite(r.n_beta) && std::isfinite(r.d_beta));
    EXPECT_EQ(degenerate.count, 1u);
    // Legs of 1e-20 give |n_beta| = 1e20, which fits: a valid record.
    const PlanesTri ok = PlanesTri::from_vertices({0, 0, 0}, {1e-20f, 0, 0}, {0, 1e-20f, 0}, degenerate);
    EXPECT_EQ(degenerate.count, 1u);
    EXPECT_NEAR(static_cast<double>(ok.n_beta.x), 1e20, 1e14);
}

}  // namespace
}  // namespace tripla
