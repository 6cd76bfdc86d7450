// The hole-free planes test (core/geom/tri_planes_robust.h), global and local origin:
// - zero holes on rays aimed exactly at shared edges and vertices of a closed mesh, at the
//   origin, far from it and at tiny scale;
// - the error bound holds: the exact beta, gamma, alpha (tri_exact) lie within the computed
//   bound of the float values, on the edge-aimed rays (where the decision depends on it) and
//   on the pair hard cases (far origin, slivers, tiny, grazing: where the errors are largest);
// - misses do not become hits except within 2 * bound of an edge.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>

#include "case_eval.h"
#include "fetched_mesh.h"
#include "geom/records.h"
#include "geom/tri_planes_local.h"
#include "geom/tri_planes_robust.h"
#include "geom/tri_planes_robust_simd.h"
#include "support/random_geometry.h"
#include "support/record_types.h"

namespace tripla {
namespace {

struct MeshVariant {
    bool vertices;
    double scale, offset;
    int rays;
};
// The shared_edge_test variants, plus offsets where global planes leak most.
const MeshVariant variants[] = {
    {false, 1.0, 0.0, 8000}, {false, 1.0, 1e3, 8000}, {false, 1e-6, 0.0, 8000},
    {true, 1.0, 0.0, 8000},  {true, 1.0, 1e3, 8000},  {true, 1e-6, 0.0, 8000},
    {false, 1.0, 1e4, 3000}, {false, 1.0, 1e5, 3000}, {true, 1.0, 1e5, 3000},
    {true, 1.0, 1e4, 3000}};
constexpr int variant_count = static_cast<int>(std::size(variants));

struct MeshFixture {
    hard::MeshCase c;
    std::vector<ExactResult> truth;
};

const MeshFixture& fixture(int i) {
    static std::vector<MeshFixture> all = [] {
        std::vector<MeshFixture> v;
        std::uint64_t seed = 700;
        for (const MeshVariant& m : variants) {
            MeshFixture f{hard::shared_mesh(m.vertices, m.scale, m.offset, m.rays, seed++), {}};
            f.truth = hard::exact_truth(f.c);
            v.push_back(std::move(f));
        }
        return v;
    }();
    return all[static_cast<std::size_t>(i)];
}

template <class R>
void expect_no_holes(double max_offset) {
    for (int i = 0; i < variant_count; ++i) {
        const MeshFixture& f = fixture(i);
        if (variants[i].offset > max_offset) continue;
        const hard::MeshStats s = hard::evaluate<R>(f.c, f.truth);
        EXPECT_EQ(s.exact_empty, 0u);
        EXPECT_EQ(s.holes, 0u) << R::name() << " " << f.c.name << " " << f.c.param;
        std::printf("%s %s %s: holes %zu, double hits %zu of %zu (%.2f %%), false fan hits %zu\n",
                    R::name().data(), f.c.name.c_str(), f.c.param.c_str(), s.holes, s.double_hits,
                    s.rays, 100.0 * static_cast<double>(s.double_hits) / static_cast<double>(s.rays),
                    s.false_hits);
    }
}

// Global records: up to offset 1e4 (beyond, the bound exceeds robust_bound_cap and the plain
// decision applies: tri_planes_robust.h). Local records: every variant, offset 1e5 included.
TEST(PlanesRobustTri, SharedEdgeAndVertexHaveNoHoles) { expect_no_holes<PlanesRobustTri>(1e4); }
TEST(PlanesLocalRobustTri, SharedEdgeAndVertexHaveNoHoles) {
    expect_no_holes<PlanesLocalRobustOwnTri>(1e5);
}

// The regime is reached: the plain tests on the same records leak on these rays, so the zero
// above is the widening's doing.
TEST(PlanesRobustTri, SameRaysLeakWithoutTheBound) {
    for (int i = 0; i < variant_count; ++i) {
        const MeshFixture& f = fixture(i);
        EXPECT_GT(hard::evaluate<PlanesTri>(f.c, f.truth).holes, 0u) << f.c.name << " " << f.c.param;
        EXPECT_GT(hard::evaluate<PlanesLocalOwnTri>(f.c, f.truth).holes, 0u)
            << f.c.name << " " << f.c.param;
    }
}

/// Checks one bounded test against the exact answer; tracks the largest error / bound.
struct BoundCheck {
    std::size_t checked = 0, violations = 0, far_false_hits = 0, false_hits = 0;
    double max_ratio = 0.0;

    void add(const PlanesBounded& b, const ExactResult& e, const Triangle& tri, const Ray& ray,
             const char* what) {
        if (!b.t_in_range || e.parallel || !(b.beta_bound > 0.0f)) return;
        ++checked;
        const double exact[3] = {e.beta, e.gamma, 1.0 - e.beta - e.gamma};
        const float got[3] = {b.beta, b.gamma, b.alpha};
        const float bound[3] = {b.beta_bound, b.gamma_bound, b.alpha_bound};
        bool bad = false;
        for (int k = 0; k < 3; ++k) {
            // e.beta, e.gamma are rounded once to double (and alpha* from them, 2 more
            // roundings): 2^-50 relative covers that, far below the float bound.
            const double err = std::abs(static_cast<double>(got[k]) - exact[k]);
            const double allowed = static_cast<double>(bound[k]) + 0x1p-50 * (1.0 + std::abs(exact[k]));
            max_ratio = std::max(max_ratio, err / static_cast<double>(bound[k]));
            bad |= !(err <= allowed);
        }
        TriHit hit;
        if (accept_bounded(b, hit) && !e.hit && e.t >= static_cast<double>(ray.t_min) &&
            e.t <= static_cast<double>(ray.t_max)) {
            ++false_hits;
            for (int k = 0; k < 3; ++k)
                if (exact[k] < -2.0 * static_cast<double>(bound[k])) ++far_false_hits;
        }
        if (bad) {
            ++violations;
            if (violations <= 5)
                ADD_FAILURE() << what << ": bound violated for " << test::hex(tri) << " / "
                              << test::hex(ray) << " beta " << b.beta << " vs " << e.beta
                              << " (bound " << b.beta_bound << "), gamma " << b.gamma << " vs "
                              << e.gamma << " (bound " << b.gamma_bound << "), alpha " << b.alpha
                              << " (bound " << b.alpha_bound << ")";
        }
    }
};

template <class Local>
PlanesBounded local_bounded(const Triangle& t, const Ray& ray) {
    DegenerateCount deg;
    const LocalFrame f = LocalFrame::around(t.v0, t.v1, t.v2);
    const Local r = Local::in_frame(t.v0, t.v1, t.v2, f, deg);
    return r.bounded(Local::prepare(f.enter(ray)), ray.t_max);
}
PlanesBounded global_bounded(const Triangle& t, const Ray& ray) {
    DegenerateCount deg;
    return PlanesRobustTri::from_vertices(t.v0, t.v1, t.v2, deg)
        .bounded(PlanesRobustTri::prepare(ray), ray.t_max);
}

void check_mesh_bounds(BoundCheck& g, BoundCheck& l) {
    for (int i = 0; i < variant_count; ++i) {
        const MeshFixture& f = fixture(i);
        std::size_t k = 0;
        for (std::size_t r = 0; r < f.c.rays.size(); ++r)
            for (std::uint32_t j = f.c.fan_begin[r]; j < f.c.fan_begin[r + 1]; ++j, ++k) {
                const Triangle& tri = f.c.tris[f.c.fan_tris[j]];
                g.add(global_bounded(tri, f.c.rays[r]), f.truth[k], tri, f.c.rays[r], f.c.param.c_str());
                l.add(local_bounded<PlanesLocalRobustTri>(tri, f.c.rays[r]), f.truth[k], tri,
                      f.c.rays[r], f.c.param.c_str());
            }
    }
}

std::vector<hard::PairCase> pair_cases() {
    std::vector<hard::PairCase> v;
    std::uint64_t s = 900;
    v.push_back(hard::random_pairs(20000, s++));
    for (double off : {1e3, 1e4, 1e5, 1e6, 1e7}) v.push_back(hard::far_origin(off, 4000, s++));
    for (double aspect : {1e2, 1e4, 1e6}) v.push_back(hard::sliver(aspect, 4000, s++));
    v.push_back(hard::tiny(1e-6, false, 4000, s++));
    v.push_back(hard::tiny(1e-6, true, 4000, s++));
    for (double angle : {1e-2, 1e-4, 1e-6}) v.push_back(hard::grazing(angle, 4000, s++));
    v.push_back(hard::zero_dir_component(4000, s++));
    return v;
}

TEST(PlanesRobustTri, ExactBarycentricsLieWithinTheBound) {
    BoundCheck g, l;
    check_mesh_bounds(g, l);
    std::printf("edge-aimed rays: global %zu checked, max err/bound %.3g; local %zu, %.3g\n",
                g.checked, g.max_ratio, l.checked, l.max_ratio);
    for (const hard::PairCase& c : pair_cases()) {
        const auto truth = hard::exact_truth(c);
        BoundCheck pg, pl;
        for (std::size_t i = 0; i < c.rays.size(); ++i) {
            pg.add(global_bounded(c.tris[i], c.rays[i]), truth[i], c.tris[i], c.rays[i], c.param.c_str());
            pl.add(local_bounded<PlanesLocalRobustTri>(c.tris[i], c.rays[i]), truth[i], c.tris[i],
                   c.rays[i], c.param.c_str());
        }
        std::printf("%s %s: global max err/bound %.3g (%zu checked), local %.3g (%zu)\n",
                    c.name.c_str(), c.param.c_str(), pg.max_ratio, pg.checked, pl.max_ratio,
                    pl.checked);
        EXPECT_EQ(pg.violations, 0u) << c.name << " " << c.param;
        EXPECT_EQ(pl.violations, 0u) << c.name << " " << c.param;
        g.max_ratio = std::max(g.max_ratio, pg.max_ratio);
        l.max_ratio = std::max(l.max_ratio, pl.max_ratio);
    }
    EXPECT_EQ(g.violations, 0u);
    EXPECT_EQ(l.violations, 0u);
    // The bound is not vacuous: somewhere the actual error reaches a fair part of it (the
    // measured maximum is printed above; a bound 1000x too loose would fail here).
    EXPECT_GT(g.max_ratio, 1e-3);
    EXPECT_GT(l.max_ratio, 1e-3);
}

TEST(PlanesRobustTri, FalseHitsLieWithinTwiceTheBoundOfAnEdge) {
    std::size_t false_hits = 0;
    for (const hard::PairCase& c : pair_cases()) {
        const auto truth = hard::exact_truth(c);
        BoundCheck pg, pl;
        for (std::size_t i = 0; i < c.rays.size(); ++i) {
            pg.add(global_bounded(c.tris[i], c.rays[i]), truth[i], c.tris[i], c.rays[i], c.param.c_str());
            pl.add(local_bounded<PlanesLocalRobustTri>(c.tris[i], c.rays[i]), truth[i], c.tris[i],
                   c.rays[i], c.param.c_str());
        }
        EXPECT_EQ(pg.far_false_hits, 0u) << c.name << " " << c.param;
        EXPECT_EQ(pl.far_false_hits, 0u) << c.name << " " << c.param;
        false_hits += pg.false_hits + pl.false_hits;
    }
    BoundCheck g, l;
    check_mesh_bounds(g, l);
    EXPECT_EQ(g.far_false_hits, 0u);
    EXPECT_EQ(l.far_false_hits, 0u);
    // The regime is reached: the widening does accept exact misses (next to edges).
    EXPECT_GT(false_hits + g.false_hits + l.false_hits, 0u);
}

// On the random pairs, misses farther than 1e-4 (barycentric) from every edge stay misses when
// the ray meets the plane at more than asin(0.1) (the bound grows as 1/|cos| towards grazing
// incidence, where t itself becomes uncertain: the previous test covers those rays relative to
// their bound). Prints the bound's median and p99 for the report.
TEST(PlanesRobustTri, MissesFarFromEdgesStayMisses) {
    const hard::PairCase c = hard::random_pairs(20000, 31);
    const auto truth = hard::exact_truth(c);
    DegenerateCount deg;
    std::size_t far = 0;
    std::vector<double> bounds;
    for (std::size_t i = 0; i < c.rays.size(); ++i) {
        const Triangle& tri = c.tris[i];
        const auto r = PlanesRobustTri::from_vertices(tri.v0, tri.v1, tri.v2, deg);
        const PlanesBounded b = r.bounded(PlanesRobustTri::prepare(c.rays[i]), c.rays[i].t_max);
        if (b.t_in_range) bounds.push_back(static_cast<double>(b.alpha_bound));
        const Vec3d n = normalize(cross(Vec3d(tri.v1) - Vec3d(tri.v0), Vec3d(tri.v2) - Vec3d(tri.v0)));
        const double cos_n = std::abs(dot(n, normalize(Vec3d(c.rays[i].d))));
        if (std::abs(truth[i].edge_distance) < 1e-4 || cos_n < 0.1) continue;
        ++far;
        TriHit hit;
        EXPECT_EQ(r.intersect(PlanesRobustTri::prepare(c.rays[i]), c.rays[i].t_max, hit), truth[i].hit)
            << "seed 31, ray " << i << " " << test::hex(tri) << " / " << test::hex(c.rays[i]);
    }
    const hard::Quantiles q = hard::quantiles(bounds);
    std::printf("random pairs: alpha bound median %.3g, p99 %.3g, max %.3g\n", q.median, q.p99, q.max);
    EXPECT_GT(far, c.rays.size() * 8 / 10);
}

// intersect() skips the bounds when the plain test accepts; it must decide exactly as the
// full bounded test on every ray of the hard cases (edge-aimed and pairs).
TEST(PlanesRobustTri, FastPathDecidesAsTheFullTest) {
    std::size_t tests = 0, widened = 0;
    const auto check = [&](const Triangle& tri, const Ray& ray) {
        DegenerateCount deg;
        const auto r = PlanesRobustTri::from_vertices(tri.v0, tri.v1, tri.v2, deg);
        TriHit fast, full;
        const bool got_fast = r.intersect(PlanesRobustTri::prepare(ray), ray.t_max, fast);
        const PlanesBounded b = r.bounded(PlanesRobustTri::prepare(ray), ray.t_max);
        const bool got_full = accept_bounded(b, full);
        ++tests;
        widened += got_full && !(b.beta >= 0.0f && b.gamma >= 0.0f && b.alpha >= 0.0f);
        EXPECT_EQ(got_fast, got_full) << test::hex(tri) << " / " << test::hex(ray);
        if (got_fast && got_full) {
            EXPECT_EQ(fast.t, full.t);
            EXPECT_EQ(fast.beta, full.beta);
            EXPECT_EQ(fast.gamma, full.gamma);
        }
    };
    for (const hard::PairCase& c : pair_cases())
        for (std::size_t i = 0; i < c.rays.size(); ++i) check(c.tris[i], c.rays[i]);
    for (int i = 0; i < variant_count; ++i) {
        const MeshFixture& f = fixture(i);
        for (std::size_t r = 0; r < f.c.rays.size(); ++r)
            for (std::uint32_t j = f.c.fan_begin[r]; j < f.c.fan_begin[r + 1]; ++j)
                check(f.c.tris[f.c.fan_tris[j]], f.c.rays[r]);
    }
    // Both paths are exercised: some accepts come only from the widening.
    EXPECT_GT(widened, tests / 100);
}

// Every lane of every pack (the registry's, test::PackTypeList) decides as its scalar record
// and returns its t, beta, gamma bit for bit, on the edge-aimed rays (fans of up to W
// triangles in one pack: for the robust pack, the widened path) and on the pair cases (each
// triangle in every lane position across packs). tests/unit/geom/pack_simd_test.cpp checks
// the same on random and constructed single cases.
template <class Pack>
class PackOnHardCases : public ::testing::Test {};
TYPED_TEST_SUITE(PackOnHardCases, test::PackTypeList);

TYPED_TEST(PackOnHardCases, LanesMatchScalar) {
    using Pack = TypeParam;
    using R = typename Pack::Record;
    constexpr int W = Pack::width;
    std::size_t lanes_checked = 0;
    const auto check = [&](std::span<const Triangle> tris, const Ray& ray) {
        DegenerateCount deg;
        std::vector<R> records;
        for (const Triangle& t : tris) records.push_back(R::from_vertices(t.v0, t.v1, t.v2, deg));
        for (std::size_t first = 0; first < records.size(); first += W) {
            const std::size_t n = std::min<std::size_t>(W, records.size() - first);
            const auto pack = Pack::from_records(std::span<const R>(records).subspan(first, n));
            PackHits<W> lanes;
            const unsigned mask = pack.intersect_lanes(Pack::prepare(ray), ray.t_max, lanes);
            for (std::size_t i = 0; i < n; ++i) {
                TriHit hit;
                const bool scalar = records[first + i].intersect(R::prepare(ray), ray.t_max, hit);
                ++lanes_checked;
                ASSERT_EQ(((mask >> i) & 1u) != 0, scalar) << test::hex(tris[first + i]) << " / " << test::hex(ray);
                if (scalar) {
                    ASSERT_EQ(lanes.t[i], hit.t);
                    ASSERT_EQ(lanes.beta[i], hit.beta);
                    ASSERT_EQ(lanes.gamma[i], hit.gamma);
                }
            }
            for (std::size_t i = n; i < W; ++i) ASSERT_EQ((mask >> i) & 1u, 0u) << "padding lane";
        }
    };
    for (int v = 0; v < variant_count; ++v) {
        const MeshFixture& f = fixture(v);
        for (std::size_t r = 0; r < f.c.rays.size(); ++r) {
            std::vector<Triangle> fan;
            for (std::uint32_t j = f.c.fan_begin[r]; j < f.c.fan_begin[r + 1]; ++j) fan.push_back(f.c.tris[f.c.fan_tris[j]]);
            check(fan, f.c.rays[r]);
        }
    }
    for (const hard::PairCase& c : pair_cases())
        for (std::size_t i = 0; i + W <= c.rays.size(); i += W)
            for (std::size_t k = 0; k < W; ++k) check(std::span(c.tris).subspan(i, W), c.rays[i + k]);
    EXPECT_GT(lanes_checked, 100000u);
}

// Before robust_bound_cap, these nearly parallel armadillo rays (tools/bench_rays primary
// rays 3840 and 29376 from the default camera, diffuse ray 4909) were accepted by triangles
// they pass far away, at t ~ 1e7 .. 1e8 (the bounds were ~1e6): the brute-force check of the
// benchmark caught it. Every accepted triangle must now lie within 2 * cap of the exact
// crossing (barycentric), and no hit may lie beyond the mesh.
TEST(PlanesRobustTri, NearlyParallelRaysDoNotHitFarTriangles) {
    TRIPLA_LOAD_FETCHED_MESH(scene, "armadillo.glb");
    const float inf = std::numeric_limits<float>::infinity();
    const Ray rays[] = {
        {{0x1.19dp-7f, 0x1.573f12p+4f, 0x1.2af3bap+8f}, 0.0f, {0x1.fbd60cp-3f, 0x1.78ab7ep-2f, -0x1.cadcf4p-1f}, inf},
        {{0x1.19dp-7f, 0x1.573f12p+4f, 0x1.2af3bap+8f}, 0.0f, {0x1.85cea2p-3f, 0x1.67f056p-2f, -0x1.d55112p-1f}, inf},
        {{-0x1.8bae72p+0f, 0x1.21d44p+6f, 0x1.27f8eap+5f}, 0.0f, {0x1.d1949cp-1f, 0x1.5eb368p-3f, 0x1.8449aap-2f}, inf}};
    const Vec3d extent = Vec3d(scene.bounds.hi) - Vec3d(scene.bounds.lo);
    const double reach = 4.0 * (length(extent) + 400.0);  // far beyond the camera and the mesh
    DegenerateCount deg;
    std::size_t accepted = 0;
    for (const Ray& ray : rays)
        for (const Triangle& t : scene.triangles) {
            const auto r = PlanesRobustTri::from_vertices(t.v0, t.v1, t.v2, deg);
            TriHit hit;
            if (!r.intersect(PlanesRobustTri::prepare(ray), ray.t_max, hit)) continue;
            ++accepted;
            const ExactResult e = exact_intersect(t, ray);
            EXPECT_LT(static_cast<double>(hit.t), reach) << test::hex(t) << " / " << test::hex(ray);
            EXPECT_GE(e.edge_distance, -2.0 * static_cast<double>(detail::robust_bound_cap))
                << test::hex(t) << " / " << test::hex(ray);
        }
    std::printf("armadillo nearly parallel rays: %zu accepted triangles\n", accepted);
}

}  // namespace
}  // namespace tripla
