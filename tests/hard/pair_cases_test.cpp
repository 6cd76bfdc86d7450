// The pair hard cases (sliver, far_origin, tiny, grazing, zero_dir_component, t_range_ends,
// degenerate, nan_input) run through every record against the exact reference.
#include <gtest/gtest.h>

#include <functional>
#include <string>

#include "case_eval.h"
#include "geom/records.h"
#include "math/error_bounds.h"
#include "support/record_types.h"

namespace tripla {
namespace {

struct PairFixture {
    hard::PairCase c;
    std::vector<ExactResult> truth;
};

const std::vector<PairFixture>& cases() {
    static std::vector<PairFixture> all = [] {
        std::vector<hard::PairCase> list = hard::named_pair_cases(2000, 200);
        std::vector<PairFixture> out;
        for (auto& c : list) {
            auto truth = hard::exact_truth(c);
            out.push_back({std::move(c), std::move(truth)});
        }
        return out;
    }();
    return all;
}

const PairFixture& find(const std::string& name, const std::string& param) {
    for (const auto& f : cases())
        if (f.c.name == name && f.c.param == param) return f;
    throw std::runtime_error("no case " + name + " " + param);
}

// TypeParam: a record of the registry; the cases run its stand-alone form (ScalarForm).
template <class R>
class PairCaseTest : public ::testing::Test {};
using Records = test::RegisteredRecordTypes;
TYPED_TEST_SUITE(PairCaseTest, Records);

// No method returns a non-finite hit, and every misclassification lies within 16 u of a
// classification boundary relative to the coordinates (case_eval.h boundary_margin): the
// errors are rounding errors of the stated size, not a formula or sign mistake (those give
// margins of 1e-3 .. 1). A record that widens its edges by an error bound (R::widens_edges)
// accepts exact misses within that bound: for it the claim is on false misses, and
// tests/hard/planes_robust_test.cpp (FalseHitsLieWithinTwiceTheBoundOfAnEdge) bounds its
// false hits by its own bound.
TYPED_TEST(PairCaseTest, MisclassifiesOnlyWithinSixteenUlpsOfABoundary) {
    using R = ScalarForm<TypeParam>;
    for (const auto& f : cases()) {
        const hard::PairStats s = hard::evaluate<R>(f.c, f.truth);
        EXPECT_EQ(s.nan_results, 0u) << f.c.name << " " << f.c.param;
        const double margin = R::widens_edges ? s.max_false_miss_margin : s.max_misclassified_margin;
        EXPECT_LE(margin, 16.0 * static_cast<double>(float_unit_roundoff))
            << f.c.name << " " << f.c.param << ": " << s.misclassified() << " misclassified";
    }
}

TYPED_TEST(PairCaseTest, ExactlyDecidableCasesAreNeverMisclassified) {
    using R = ScalarForm<TypeParam>;
    // Well-conditioned: axis-aligned with zero direction components, tiny at the origin
    // (pure scaling), moderate slivers and angles, degenerate and non-finite input. A record
    // that widens its edges may accept exact misses within its bound, so for it the claim is
    // on false misses (its false hits: planes_robust_test.cpp); on grazing angle=1e-02, rays
    // drawn in another order gave planes-local-robust one such false hit, 0.014 outside an
    // edge with a bound of 0.016 (case_determinism_test.cpp).
    for (const auto& [name, param] :
         {std::pair{"zero_dir_component", "axis-aligned"}, {"tiny", "size=1e-06,at=0"}, {"sliver", "aspect=1e+02"},
          {"grazing", "angle=1e-02"}, {"degenerate", "all kinds"}, {"nan_input", "rays"}}) {
        const PairFixture& f = find(name, param);
        const hard::PairStats s = hard::evaluate<R>(f.c, f.truth);
        EXPECT_EQ(R::widens_edges ? s.false_misses : s.misclassified(), 0u) << name << " " << param;
    }
}

TYPED_TEST(PairCaseTest, TRangeEndsAreDecidedWithinAFewUlps) {
    using R = ScalarForm<TypeParam>;
    const PairFixture& f = find("t_range_ends", "ulps=0..3");
    const hard::PairStats s = hard::evaluate<R>(f.c, f.truth);
    // The regime is reached: rays end within 0..3 ulps of their hit, so some are decided
    // wrongly by every float method...
    EXPECT_GT(s.misclassified(), 50u);
    // ...but only within 16 u of the end (checked above); rays 3 ulps or more off are
    // never wrong: 16 u relative is about 8 ulps of t, so this bounds the count instead.
    EXPECT_LT(s.misclassified(), f.c.rays.size() / 3);
}

// Far from the origin: the records precomputed in world space store offsets d = -n.A whose
// rounding error grows with |A| / size, while the vertex-based tests subtract
// O - A first, and the per-pack records store their offsets relative to a frame near the
// triangle (here a frame per triangle, OwnFrame).
TYPED_TEST(PairCaseTest, FarFromOriginErrorGrowsOnlyForPrecomputedRecords) {
    using R = ScalarForm<TypeParam>;
    const PairFixture& f = find("far_origin", "offset=1e+04");
    const hard::PairStats s = hard::evaluate<R>(f.c, f.truth);
    const double p99 = hard::quantiles(s.beta_err).p99;
    constexpr bool vertex_based = std::is_same_v<R, MollerTri> || std::is_same_v<R, WatertightTri>;
    if constexpr (vertex_based || TypeParam::frame == RecordFrame::per_pack) {
        EXPECT_LT(p99, 1e-5);
        // A widening record also accepts exact misses within its bound (see above).
        EXPECT_EQ(R::widens_edges ? s.false_misses : s.misclassified(), 0u);
    } else {
        EXPECT_GT(p99, 1e-3);  // measured 4e-3 .. 5e-3: about 1e4 * 2^-24 * |n_beta| |A|
    }
}

}  // namespace
}  // namespace tripla
