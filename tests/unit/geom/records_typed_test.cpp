// Typed tests over every triangle record, shipped and yardstick: the record contract of
// core/geom/record_concept.h, checked against the exact reference.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "case_eval.h"
#include "geom/records.h"
#include "math/error_bounds.h"
#include "support/infinity.h"
#include "support/random_geometry.h"
#include "support/record_types.h"

namespace tripla {
namespace {

using test::inf;

template <class R>
class RecordTest : public ::testing::Test {};
// TypeParam: a record of the registry; the intersection tests run its stand-alone form.
using Records = test::RegisteredRecordTypes;
TYPED_TEST_SUITE(RecordTest, Records);

template <class R>
bool intersect(const R& r, const Ray& ray, TriHit& hit) {
    return r.intersect(R::prepare(ray), ray.t_max, hit);
}

template <class R>
R make(const Triangle& t) {
    DegenerateCount degenerate;
    return R::from_vertices(t.v0, t.v1, t.v2, degenerate);
}

TYPED_TEST(RecordTest, HitsTheCentroidWithExactValues) {
    using R = ScalarForm<TypeParam>;
    const Triangle tri{{0, 0, 0}, {4, 0, 0}, {0, 4, 0}};
    TriHit hit;
    ASSERT_TRUE(intersect(make<R>(tri), Ray{{1, 2, 3}, 0.0f, {0, 0, -1}, inf}, hit));
    EXPECT_FLOAT_EQ(hit.t, 3.0f);
    EXPECT_FLOAT_EQ(hit.beta, 0.25f);
    EXPECT_FLOAT_EQ(hit.gamma, 0.5f);
}

TYPED_TEST(RecordTest, IsTwoSided) {
    using R = ScalarForm<TypeParam>;
    const Triangle tri{{0, 0, 0}, {4, 0, 0}, {0, 4, 0}};
    const Triangle flipped{tri.v0, tri.v2, tri.v1};
    TriHit a, b;
    EXPECT_TRUE(intersect(make<R>(tri), Ray{{1, 1, 3}, 0.0f, {0, 0, -1}, inf}, a));
    EXPECT_TRUE(intersect(make<R>(tri), Ray{{1, 1, -3}, 0.0f, {0, 0, 1}, inf}, b));
    EXPECT_TRUE(intersect(make<R>(flipped), Ray{{1, 1, 3}, 0.0f, {0, 0, -1}, inf}, a));
    EXPECT_FLOAT_EQ(a.beta, 0.25f);  // beta now belongs to the old vertex 2
}

TYPED_TEST(RecordTest, WritesTheHitOnlyWhenItReturnsTrue) {
    using R = ScalarForm<TypeParam>;
    const Triangle tri{{0, 0, 0}, {4, 0, 0}, {0, 4, 0}};
    TriHit hit{-7.0f, -7.0f, -7.0f};
    EXPECT_FALSE(intersect(make<R>(tri), Ray{{5, 5, 3}, 0.0f, {0, 0, -1}, inf}, hit));
    EXPECT_EQ(hit.t, -7.0f);
    EXPECT_EQ(hit.beta, -7.0f);
    Ray behind{{1, 1, 3}, 0.0f, {0, 0, 1}, inf};  // the triangle is behind the origin
    EXPECT_FALSE(intersect(make<R>(tri), behind, hit));
    Ray short_ray{{1, 1, 3}, 0.0f, {0, 0, -1}, 2.0f};  // t = 3 > t_max
    EXPECT_FALSE(intersect(make<R>(tri), short_ray, hit));
    EXPECT_EQ(hit.gamma, -7.0f);
}

TYPED_TEST(RecordTest, ParallelRaysMiss) {
    using R = ScalarForm<TypeParam>;
    const Triangle tri{{0, 0, 0}, {4, 0, 0}, {0, 4, 0}};
    TriHit hit;
    EXPECT_FALSE(intersect(make<R>(tri), Ray{{-1, 1, 0}, 0.0f, {1, 0, 0}, inf}, hit));  // in the plane
    EXPECT_FALSE(intersect(make<R>(tri), Ray{{-1, 1, 1}, 0.0f, {1, 0, 0}, inf}, hit));  // above it
    EXPECT_FALSE(intersect(make<R>(tri), Ray{{-1, 1, 0}, 0.0f, {1, 0, 0}, 10.0f}, hit));
}

// Random unit triangles and rays (tests/hard/cases random_pairs: half the rays hit):
// every method misclassifies only rays whose exact answer lies within 16 u (u = 2^-24) of an
// edge or a t-range end, relative to the coordinates' scale (case_eval.h boundary_margin);
// the study measures at most 7 u on all hard cases. Errors: p99 of |beta - beta*| and of the
// relative t error below 3e-5 (the study measures 4e-6 .. 9e-6; random triangles include
// ill-conditioned ones, hence the p99 rather than the max).
TYPED_TEST(RecordTest, MatchesTheExactReferenceOnRandomTriangles) {
    using R = ScalarForm<TypeParam>;
    const hard::PairCase c = hard::random_pairs(20000, 1);
    const auto truth = hard::exact_truth(c);
    const hard::PairStats s = hard::evaluate<R>(c, truth);
    EXPECT_GT(s.exact_hits, 9000u);
    EXPECT_LT(s.exact_hits, 11000u);
    EXPECT_EQ(s.nan_results, 0u);
    EXPECT_LE(s.max_misclassified_margin, 16.0 * static_cast<double>(float_unit_roundoff));
    EXPECT_LT(hard::quantiles(s.beta_err).p99, 3e-5);
    EXPECT_LT(hard::quantiles(s.gamma_err).p99, 3e-5);
    EXPECT_LT(hard::quantiles(s.t_rel_err).p99, 3e-5);
    EXPECT_LT(hard::quantiles(s.beta_err).median, 1e-6);
}

TYPED_TEST(RecordTest, DegenerateTrianglesNeverHitAndAreCounted) {
    using R = ScalarForm<TypeParam>;
    const hard::PairCase c = hard::degenerate(500, 2);
    DegenerateCount degenerate;
    for (std::size_t i = 0; i < c.rays.size(); ++i) {
        const Triangle& t = c.tris[i];
        const R r = R::from_vertices(t.v0, t.v1, t.v2, degenerate);
        TriHit hit;
        EXPECT_FALSE(r.intersect(R::prepare(c.rays[i]), c.rays[i].t_max, hit)) << "case " << i << " " << test::hex(t);
    }
    EXPECT_EQ(degenerate.count, c.rays.size());
}

TYPED_TEST(RecordTest, NonFiniteRaysNeverHit) {
    using R = ScalarForm<TypeParam>;
    const hard::PairCase c = hard::nan_input(30000, 3);
    for (std::size_t i = 0; i < c.rays.size(); ++i) {
        const R r = make<R>(c.tris[i]);
        TriHit hit;
        ASSERT_FALSE(r.intersect(R::prepare(c.rays[i]), c.rays[i].t_max, hit))
            << "ray " << i << " " << test::hex(c.rays[i]) << " " << test::hex(c.tris[i]);
    }
}

// The record as the BVH stores it (a per-pack record without its frame, which is per pack).
TYPED_TEST(RecordTest, ShippedRecordsAreFortyEightAlignedBytes) {
    using R = TypeParam;
    if constexpr (std::is_same_v<R, MollerTri> || std::is_same_v<R, WatertightTri>) {
        EXPECT_EQ(sizeof(R), 36u);  // vertex triples, the memory yardstick
    } else {
        EXPECT_EQ(sizeof(R), 48u);
        EXPECT_EQ(alignof(R), 16u);
    }
    EXPECT_TRUE(std::is_trivially_copyable_v<R>);
}

}  // namespace
}  // namespace tripla
