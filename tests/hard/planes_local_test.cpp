// Local-origin planes records (core/geom/tri_planes_local.h) stay as accurate far from the
// origin as Moller-Trumbore: on far_origin (offsets 1e3 .. 1e7, unit triangles) and on a real
// mesh translated by 1e3 .. 1e5 times its size with frames per group of 8 triangles, their
// misclassification count is within 2x of Moller-Trumbore's (+ 3 rays, for counts near 0:
// a Poisson count of mean 1 exceeds 3 with probability 2 %, and the seeds are fixed),
// where the global records degrade.
#include <gtest/gtest.h>

#include <cstdio>

#include "case_eval.h"
#include "fetched_mesh.h"
#include "geom/records.h"
#include "geom/tri_planes_local.h"
#include "geom/tri_planes_robust.h"
#include "local_origin_cases.h"

namespace tripla {
namespace {

constexpr std::size_t count_slack = 3;

void print_row(const char* what, const char* param, std::string_view method_name, const hard::PairStats& s) {
    const std::string method(method_name);
    std::printf("%-10s %-14s %-20s misclassified %6zu of %zu (%.4f %%), beta err p99 %.3g\n", what,
                param, method.c_str(), s.misclassified(), s.rays,
                100.0 * static_cast<double>(s.misclassified()) / static_cast<double>(s.rays),
                hard::quantiles(s.beta_err).p99);
}

TEST(PlanesLocalTri, FarOriginMisclassifiesWithinTwiceMoller) {
    std::uint64_t seed = 1200;
    std::size_t global_worse = 0;
    for (double offset : {1e3, 1e4, 1e5, 1e6, 1e7}) {
        const hard::PairCase c = hard::far_origin(offset, 20000, seed++);
        const auto truth = hard::exact_truth(c);
        const auto moller = hard::evaluate<MollerTri>(c, truth);
        const auto global = hard::evaluate<PlanesTri>(c, truth);
        const auto local = hard::evaluate<ScalarForm<PlanesLocalTri>>(c, truth);
        const auto local_robust = hard::evaluate<ScalarForm<PlanesLocalRobustTri>>(c, truth);
        print_row("far_origin", c.param.c_str(), MollerTri::name(), moller);
        print_row("far_origin", c.param.c_str(), PlanesTri::name(), global);
        print_row("far_origin", c.param.c_str(), PlanesLocalTri::name(), local);
        print_row("far_origin", c.param.c_str(), PlanesLocalRobustTri::name(), local_robust);
        EXPECT_LE(local.misclassified(), 2 * moller.misclassified() + count_slack) << c.param;
        EXPECT_EQ(local.nan_results, 0u);
        global_worse += global.misclassified() > 2 * moller.misclassified() + count_slack;
    }
    // The regime is reached: the global record is worse than the bound at some offsets.
    EXPECT_GT(global_worse, 0u);
}

TEST(PlanesLocalTri, NoWorseThanGlobalRecordNearTheOrigin) {
    // Near the origin the local frame changes nothing essential: misclassified rays lie within
    // rounding of an edge (margin 1e-5 relative, case_eval.h) and the beta error quantiles
    // are those of PlanesTri (within 2x: the rounding of O - C and of other coefficients).
    // The maximum is not compared: it is one near-grazing ray whose t error dominates both
    // (0.0043 local vs 0.0018 global for seed 1300), a matter of which rounding wins.
    const hard::PairCase c = hard::random_pairs(20000, 1300);
    const auto truth = hard::exact_truth(c);
    const auto local = hard::evaluate<ScalarForm<PlanesLocalTri>>(c, truth);
    const auto global = hard::evaluate<PlanesTri>(c, truth);
    EXPECT_LE(local.max_misclassified_margin, 1e-5);
    EXPECT_LE(hard::quantiles(local.beta_err).p99, 2.0 * hard::quantiles(global.beta_err).p99);
}

TEST(PlanesLocalTri, TranslatedRealMeshMisclassifiesWithinTwiceMoller) {
    TRIPLA_LOAD_FETCHED_MESH(scene, "armadillo.glb");
    const Vec3d lo_b(scene.bounds.lo), hi_b(scene.bounds.hi);
    const double size = max_component(hi_b - lo_b);
    // Centre the mesh at 0 first, so offset 0 is the best case.
    const auto centred = hard::translated(scene.triangles, -0.5 * (lo_b + hi_b));
    std::uint64_t seed = 1400;
    std::size_t global_worse = 0;
    for (double k : {0.0, 1e3, 1e4, 1e5}) {
        const auto mesh = hard::translated(centred, Vec3d{k * size, 0.5 * k * size, 0.25 * k * size});
        const auto frames = hard::leaf_frames(mesh, 8);
        const hard::GroupedPairs g = hard::mesh_pairs(mesh, frames, 0.5 * size, 20000, seed++);
        const auto truth = hard::exact_truth(g.c);
        char param[32];
        std::snprintf(param, sizeof param, "offset=%gx", k);
        const auto moller = hard::evaluate<MollerTri>(g.c, truth);
        const auto global = hard::evaluate<PlanesTri>(g.c, truth);
        const auto local = hard::evaluate_grouped<PlanesLocalTri>(g, truth);
        const auto local_robust = hard::evaluate_grouped<PlanesLocalRobustTri>(g, truth);
        print_row("armadillo", param, MollerTri::name(), moller);
        print_row("armadillo", param, WatertightTri::name(), hard::evaluate<WatertightTri>(g.c, truth));
        print_row("armadillo", param, PlanesTri::name(), global);
        print_row("armadillo", param, std::string(PlanesLocalTri::name()) + " (leaf 8)", local);
        print_row("armadillo", param, PlanesLocalRobustTri::name(), local_robust);
        EXPECT_LE(local.misclassified(), 2 * moller.misclassified() + count_slack) << param;
        if (k > 0) global_worse += global.misclassified() > 2 * moller.misclassified() + count_slack;
    }
    EXPECT_GT(global_worse, 0u);
}

}  // namespace
}  // namespace tripla
