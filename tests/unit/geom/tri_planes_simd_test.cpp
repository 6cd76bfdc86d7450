// PlanesDppsTri (the SSE4.1 dpps form) against PlanesTri. Both use the same record and the
// same products; they differ only in the order dpps adds them, (p0 + p1) + (p2 + p3) against
// ((p0 + p1) + p2) + p3. The bounds below follow from that (Higham 2002, sec. 4.2: a sum of
// n terms evaluated in any order has absolute error <= higham_gamma(n - 1) * sum |p_i|).
//
// With S_t = sum |n_i O_i| + |d| and kappa = S_t / |n.O + d| (condition of the numerator):
// - t: the numerators differ by <= (gamma_3 + gamma_2) S_t ~ 5 u kappa |n.O + d|, det is
//   identical (its fourth product is 0), and each quotient rounds once, so
//   ulp_distance(t_dpps, t_scalar) <= 5 kappa + 2. Measured max: 3 kappa.
// - beta, gamma: with S'_beta = sum |nb_i| (|O_i| + |t D_i|) + |d_beta| (the size of every
//   term in P and in nb.P + d_beta), the t difference moves P by <= (10 kappa + 4) u |t D|
//   and the sum order adds 5 u S'_beta, so |beta_dpps - beta_scalar| <= 10 u S'_beta
//   (1 + kappa). Measured max: 1.34 u S'_beta (1 + kappa). ulp_distance is no measure here:
//   beta -> 0 at an edge, where any absolute difference is many ulps.
// - hit/miss: they can differ only when a barycentric lies within that difference of 0
//   (or beta + gamma of 1). Against the exact reference, every disagreement has
//   |edge_distance| <= 16 u (S'_beta + S'_gamma)(1 + kappa) (measured max 0.60), which for
//   this test's triangles (vertices in [-1, 1]^3) is below 1e-4 (measured max 5.2e-5).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>

#include "geom/tri_exact.h"
#include "geom/tri_planes_simd.h"
#include "math/error_bounds.h"
#include "math/float_bits.h"
#include "simd_cases.h"
#include "support/random_geometry.h"

namespace tripla {
namespace {

constexpr double u = static_cast<double>(float_unit_roundoff);

struct Scales {
    double kappa;    ///< condition of n.O + d
    double s_beta;   ///< S'_beta
    double s_gamma;  ///< S'_gamma
};

Scales scales(const PlanesCoefficients& r, const Ray& ray, double t) {
    double s_t = std::abs(static_cast<double>(r.d)), num = static_cast<double>(r.d);
    double s_beta = std::abs(static_cast<double>(r.d_beta));
    double s_gamma = std::abs(static_cast<double>(r.d_gamma));
    for (int i = 0; i < 3; ++i) {
        const double o = static_cast<double>(ray.o[i]), d = static_cast<double>(ray.d[i]);
        s_t += std::abs(static_cast<double>(r.n[i]) * o);
        num += static_cast<double>(r.n[i]) * o;
        const double p_scale = std::abs(o) + std::abs(t * d);
        s_beta += std::abs(static_cast<double>(r.n_beta[i])) * p_scale;
        s_gamma += std::abs(static_cast<double>(r.n_gamma[i])) * p_scale;
    }
    return Scales{s_t / std::abs(num), s_beta, s_gamma};
}

struct Agreement {
    int both_hit = 0;
    int disagree = 0;
    double max_edge_distance = 0.0;  ///< over disagreements, absolute
};

/// Checks one case against every bound in the file comment.
::testing::AssertionResult dpps_agrees(const test::Case& c, std::uint64_t seed, Agreement& agg) {
    DegenerateCount degenerate;
    const PlanesTri scalar = PlanesTri::from_vertices(c.tri.v0, c.tri.v1, c.tri.v2, degenerate);
    const PlanesDppsTri dpps =
        PlanesDppsTri::from_vertices(c.tri.v0, c.tri.v1, c.tri.v2, degenerate);
    TriHit hs, hv;
    const bool scalar_hit = scalar.intersect(PlanesTri::prepare(c.ray), c.ray.t_max, hs);
    const bool dpps_hit = dpps.intersect(PlanesDppsTri::prepare(c.ray), c.ray.t_max, hv);
    auto failure = [&] {
        return ::testing::AssertionFailure() << "seed " << seed << " " << test::hex(c.tri) << " "
                                             << test::hex(c.ray) << ": ";
    };
    if (scalar_hit != dpps_hit) {
        ++agg.disagree;
        const ExactResult e = exact_intersect(c.tri, c.ray);
        const Scales s = scales(scalar, c.ray, e.t);
        const double bound = 16.0 * u * (s.s_beta + s.s_gamma) * (1.0 + s.kappa);
        agg.max_edge_distance = std::max(agg.max_edge_distance, std::abs(e.edge_distance));
        if (!(std::abs(e.edge_distance) <= bound))
            return failure() << "hit/miss differ (scalar " << scalar_hit << ") at edge distance "
                             << e.edge_distance << " > " << bound;
        return ::testing::AssertionSuccess();
    }
    if (!scalar_hit) return ::testing::AssertionSuccess();
    ++agg.both_hit;
    const Scales s = scales(scalar, c.ray, static_cast<double>(hs.t));
    const double t_ulps = 5.0 * s.kappa + 2.0;
    if (!(ulp_distance(hs.t, hv.t) <= t_ulps))
        return failure() << "t " << hs.t << " vs " << hv.t << ": " << ulp_distance(hs.t, hv.t)
                         << " ulps > " << t_ulps;
    const double bary = 10.0 * u * (1.0 + s.kappa);
    if (!(std::abs(static_cast<double>(hs.beta) - static_cast<double>(hv.beta)) <= bary * s.s_beta))
        return failure() << "beta " << hs.beta << " vs " << hv.beta;
    if (!(std::abs(static_cast<double>(hs.gamma) - static_cast<double>(hv.gamma)) <= bary * s.s_gamma))
        return failure() << "gamma " << hs.gamma << " vs " << hv.gamma;
    return ::testing::AssertionSuccess();
}

TEST(PlanesDppsTri, DppsAgreesWithScalarOnRandomCases) {
    Agreement agg;
    constexpr int trials = 100000;
    for (int seed = 0; seed < trials; ++seed)
        ASSERT_TRUE(dpps_agrees(test::random_case(static_cast<std::uint64_t>(seed)),
                                static_cast<std::uint64_t>(seed), agg));
    EXPECT_GT(agg.both_hit, trials / 3);  // about half hit (simd_cases.h)
    EXPECT_LE(agg.max_edge_distance, 1e-4);
}

TEST(PlanesDppsTri, DppsAgreesWithScalarWithZeroDirectionComponents) {
    Agreement agg;
    constexpr int trials = 50000;
    for (int seed = 0; seed < trials; ++seed)
        ASSERT_TRUE(dpps_agrees(test::zero_dir_case(static_cast<std::uint64_t>(seed)),
                                static_cast<std::uint64_t>(seed), agg));
    EXPECT_GT(agg.both_hit, trials / 4);
}

TEST(PlanesDppsTri, DppsAgreesWithScalarNearEdges) {
    // Rays aimed at barycentric distance 1e-9..1e-4 (either side) from one of the three
    // edges: the regime where the two forms can disagree, constructed rather than hoped for.
    Agreement agg;
    constexpr int trials = 40000;
    int near = 0;
    for (int seed = 0; seed < trials; ++seed) {
        test::Rng rng(static_cast<std::uint64_t>(seed));
        test::Case c;
        c.tri = test::random_triangle(rng);
        // Two statements: the order of two draws in one expression is unspecified.
        const double magnitude = std::pow(10.0, rng.uniform(-9.0, -4.0));
        const double delta = magnitude * (rng.uniform() < 0.5 ? -1 : 1);
        const double s = rng.uniform();
        double beta, gamma;
        switch (seed % 3) {
            case 0: beta = delta, gamma = s * (1.0 - delta); break;
            case 1: gamma = delta, beta = s * (1.0 - delta); break;
            default: beta = s * (1.0 - delta), gamma = 1.0 - delta - beta; break;
        }
        const Vec3d a = Vec3d(c.tri.v0);
        const Vec3d target = a + beta * (Vec3d(c.tri.v1) - a) + gamma * (Vec3d(c.tri.v2) - a);
        c.ray = test::ray_towards(rng, target, rng.unit_vector());
        near += std::abs(delta) < 1e-6;
        ASSERT_TRUE(dpps_agrees(c, static_cast<std::uint64_t>(seed), agg));
    }
    EXPECT_GT(near, trials / 2);
    // The forms do disagree here (measured: about 5 % of these rays), so the bound is tested.
    EXPECT_GT(agg.disagree, trials / 100);
    EXPECT_LE(agg.max_edge_distance, 1e-4);
}

TEST(PlanesDppsTri, DetIsBitIdenticalToScalar) {
    // dpps with the fourth product masked out adds (p0 + p1) + (p2 + 0), the scalar order; so
    // t differs only through n.O + d. A ray from the origin (n.O = 0) makes that numerator
    // d in both forms: t must then be bit-identical.
    for (int seed = 0; seed < 20000; ++seed) {
        test::Rng rng(static_cast<std::uint64_t>(seed));
        const Triangle tri = test::random_triangle(rng);
        const Ray ray{{0.0f, 0.0f, 0.0f}, -std::numeric_limits<float>::infinity(),
                      test::to_float(rng.unit_vector()), std::numeric_limits<float>::infinity()};
        DegenerateCount degenerate;
        const PlanesTri scalar = PlanesTri::from_vertices(tri.v0, tri.v1, tri.v2, degenerate);
        const PlanesDppsTri dpps = PlanesDppsTri::from_vertices(tri.v0, tri.v1, tri.v2, degenerate);
        TriHit hs, hv;
        const bool scalar_hit = scalar.intersect(ray, ray.t_max, hs);
        if (dpps.intersect(PlanesDppsTri::prepare(ray), ray.t_max, hv) && scalar_hit) {
            ASSERT_EQ(ulp_distance(hs.t, hv.t), 0u) << "seed " << seed;
        }
    }
}

TEST(PlanesDppsTri, NanInputsReject) {
    const float nan = std::numeric_limits<float>::quiet_NaN();
    int checked = 0;
    for (int seed = 0; seed < 2000; ++seed) {
        const test::Case c = test::random_case(static_cast<std::uint64_t>(seed));
        DegenerateCount degenerate;
        const PlanesDppsTri r = PlanesDppsTri::from_vertices(c.tri.v0, c.tri.v1, c.tri.v2, degenerate);
        TriHit hit;
        if (!r.intersect(PlanesDppsTri::prepare(c.ray), c.ray.t_max, hit)) continue;
        ++checked;
        for (int slot = 0; slot < 8; ++slot) {
            Ray ray = c.ray;
            float t_max = ray.t_max;
            if (slot < 3) ray.o[slot] = nan;
            else if (slot < 6) ray.d[slot - 3] = nan;
            else if (slot == 6) ray.t_min = nan;
            else t_max = nan;
            TriHit untouched{-1.0f, -1.0f, -1.0f};
            EXPECT_FALSE(r.intersect(PlanesDppsTri::prepare(ray), t_max, untouched))
                << "seed " << seed << " slot " << slot;
            EXPECT_EQ(untouched.t, -1.0f);
        }
    }
    EXPECT_GT(checked, 600);
}

TEST(PlanesDppsTri, DegenerateNeverHits) {
    const PlanesDppsTri never{PlanesCoefficients::never_hit()};
    test::Rng rng(5);
    for (int i = 0; i < 5000; ++i) {
        const Ray ray{test::to_float(rng.uniform_in_cube(2.0)),
                      -std::numeric_limits<float>::infinity(), test::to_float(rng.unit_vector()),
                      std::numeric_limits<float>::infinity()};
        TriHit hit;
        EXPECT_FALSE(never.intersect(PlanesDppsTri::prepare(ray), ray.t_max, hit));
    }
    DegenerateCount degenerate;
    const Vec3f a{0.25f, 0.5f, 0.75f};
    (void)PlanesDppsTri::from_vertices(a, a, {1.0f, 0.0f, 0.0f}, degenerate);
    EXPECT_EQ(degenerate.count, 1u);
}

}  // namespace
}  // namespace tripla
