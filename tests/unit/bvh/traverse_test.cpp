// The traversal against brute force over all records (built directly from the triangles in
// primID order, without the BVH), typed over every record, for closest and any hit; rays
// with zero direction components and rays in the planes of box faces.
#include "bvh/brute_force.h"
#include "bvh/traverse.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "bvh/build_sah.h"
#include "bvh/leaf_records.h"
#include "geom/records.h"
#include "scene/gltf_load.h"
#include "bvh_checks.h"
#include "test_meshes.h"
#include "support/record_types.h"

namespace tripla {
namespace {

using test::Outcome;

template <class R>
class Traverse : public ::testing::Test {};
using TraversedRecords = test::TraversedRecordTypes;
TYPED_TEST_SUITE(Traverse, TraversedRecords);

template <class R>
std::vector<R> direct_records(const std::vector<Triangle>& tris) {
    std::vector<R> records;
    DegenerateCount degenerate;
    for (const auto& t : tris) records.push_back(R::from_vertices(t.v0, t.v1, t.v2, degenerate));
    return records;
}

/// Closest: same hit/miss and bit-identical t; the same primID unless another triangle has
/// exactly the same t (a shared edge or vertex), which brute force and the BVH may order
/// differently. Any: hit iff brute force hits, and the reported hit is a real hit.
template <class R>
void check_against_brute_force(const std::vector<Triangle>& tris, const std::vector<Ray>& rays,
                               const char* what, const SahBuildOptions& options,
                               Outcome& out) {
    const Bvh bvh = build_sah(tris, options);
    const LeafRecords<R> leaves = make_leaf_records<R>(bvh, tris);
    const std::vector<R> direct = direct_records<R>(tris);
    const std::span<const R> all(direct);
    for (std::size_t i = 0; i < rays.size(); ++i) {
        const Ray& ray = rays[i];
        TraversalCounters counters;
        TraceHit bvh_hit, ref_hit;
        const bool got = trace<R, Query::Closest, Stats::On>(bvh, leaves, ray, bvh_hit, counters);
        const bool want = trace_brute_force<R, Query::Closest>(all, ray, ref_hit);
        ++out.rays;
        if constexpr (R::widens_edges) {
            if (want && widened_hit_culled(got, bvh_hit.t, ref_hit)) {
                ++out.widened_culled;
                continue;
            }
        }
        ASSERT_EQ(got, want) << what << " ray " << i << ": " << test::hex(ray);
        if (got) {
            ++out.hits;
            ASSERT_EQ(bvh_hit.t, ref_hit.t) << what << " ray " << i << ": " << test::hex(ray);
            const std::uint32_t prim = leaves.tri_ids[bvh_hit.id];
            if (prim != ref_hit.id) {
                ++out.ties;
                TriHit h;
                ASSERT_TRUE(direct[prim].intersect(R::prepare(ray), ray.t_max, h));
                ASSERT_EQ(h.t, ref_hit.t) << what << " ray " << i;
            } else {
                EXPECT_EQ(bvh_hit.beta, ref_hit.beta);
                EXPECT_EQ(bvh_hit.gamma, ref_hit.gamma);
            }
        }
        TraceHit any_hit;
        const bool any = trace<R, Query::Any, Stats::Off>(bvh, leaves, ray, any_hit, counters);
        ASSERT_EQ(any, want) << what << " any-hit ray " << i << ": " << test::hex(ray);
        if (any) {
            TriHit h;
            EXPECT_TRUE(leaves.records[any_hit.id].intersect(R::prepare(ray), ray.t_max, h));
        }
    }
}

template <class R>
Outcome expect_matches_brute_force(const std::vector<Triangle>& tris,
                                   const std::vector<Ray>& rays, const char* what,
                                   const SahBuildOptions& options = {}) {
    Outcome out;
    check_against_brute_force<R>(tris, rays, what, options, out);
    // Culled widened hits are rare edge cases (one ray in 432 on 2CylinderEngine.glb's
    // slivers); more would mean the tolerance hides a traversal bug.
    EXPECT_LE(out.widened_culled * 100, out.rays) << what;
    return out;
}

TYPED_TEST(Traverse, MatchesBruteForceOnRandomSoup) {
    const auto tris = test::random_soup(3000, 0.15, 11);
    const auto rays = test::random_rays(3000, 12);
    const Outcome o = expect_matches_brute_force<TypeParam>(tris, rays, "soup");
    EXPECT_GT(o.hits, o.rays / 5) << "a fair share of random rays must hit the soup";
    EXPECT_LT(o.hits, o.rays) << "some must miss";
}

TYPED_TEST(Traverse, MatchesBruteForceOnSphereCameraRays) {
    const auto tris = test::uv_sphere(40, 64, 1.0);
    // Outside, framing the sphere (hits and misses), and inside (every ray hits).
    const auto outside = test::camera_rays({0.3, 0.7, 3.0}, {0, 0, 0}, 0.9, 64, 48);
    const Outcome o = expect_matches_brute_force<TypeParam>(tris, outside, "sphere outside");
    EXPECT_GT(o.hits, o.rays / 4);
    EXPECT_LT(o.hits, o.rays);
    const auto inside = test::camera_rays({0.1, -0.2, 0.05}, {1, 0.3, 0.2}, 2.0, 48, 36);
    const Outcome in = expect_matches_brute_force<TypeParam>(tris, inside, "sphere inside");
    EXPECT_EQ(in.hits, in.rays) << "a closed sphere must be hit from inside";
}

TYPED_TEST(Traverse, MatchesBruteForceWithFullSweepAndLargeLeaves) {
    const auto tris = test::random_soup(2000, 0.1, 13);
    const auto rays = test::random_rays(2000, 14);
    SahBuildOptions options;
    options.sweep_below = 64;
    options.traversal_cost = 4.0f;
    options.max_leaf_size = 16;
    expect_matches_brute_force<TypeParam>(tris, rays, "sweep", options);
}

/// Long thin triangles across the scene (the case pre-splitting is for), with a soup of small
/// ones around them.
std::vector<Triangle> slivers_and_soup(std::uint64_t seed) { return test::slivers_in_soup(1500, 0.1, 300, 0.02, seed); }

/// The same check on the scene and rays moved far from the origin, where the pieces' outward
/// rounding works at large coordinates.
template <class R>
void expect_matches_brute_force_far_away(std::vector<Triangle> tris, std::vector<Ray> rays, const char* what,
                                         const SahBuildOptions& options) {
    const Vec3f offset{4096.0f, -2048.0f, 1024.0f};
    for (Triangle& t : tris)
        for (Vec3f* v : {&t.v0, &t.v1, &t.v2}) *v = *v + offset;
    for (Ray& r : rays) r.o = r.o + offset;
    expect_matches_brute_force<R>(tris, rays, what, options);
}

TYPED_TEST(Traverse, MatchesBruteForceWithPresplitTriangles) {
    // A widening record may accept a hit just outside its triangle; pieces bound only the
    // triangle itself, so such hits may be culled there (bvh/presplit.h).
    if constexpr (TypeParam::widens_edges) GTEST_SKIP() << "pieces bound the exact triangle only";
    SahBuildOptions options;
    options.presplit = 0.5f;
    const auto tris = slivers_and_soup(21);
    const Bvh bvh = build_sah(tris, options);
    ASSERT_GT(bvh.tri_ids.size(), tris.size() + tris.size() / 10) << "the slivers must be split";
    const auto rays = test::random_rays(3000, 22);
    const Outcome o = expect_matches_brute_force<TypeParam>(tris, rays, "slivers", options);
    EXPECT_GT(o.hits, o.rays / 10) << "a fair share of random rays must hit";
    expect_matches_brute_force_far_away<TypeParam>(tris, rays, "slivers far from the origin", options);
}

TYPED_TEST(Traverse, MatchesBruteForceWithSpatialSplits) {
    // As with pre-splitting, a widening record's hit just outside its triangle may be culled
    // where a piece ends (bvh/sah_spatial.h clips with split_piece).
    if constexpr (TypeParam::widens_edges) GTEST_SKIP() << "pieces bound the exact triangle only";
    SahBuildOptions options;
    options.spatial_splits = 0.5f;
    const auto tris = slivers_and_soup(31);
    SahBuildReport report;
    const Bvh bvh = build_sah(tris, options, &report);
    ASSERT_GT(report.spatial_splits, 0u) << "the slivers must be split";
    ASSERT_GT(bvh.tri_ids.size(), tris.size()) << "split triangles sit in several leaves";
    const auto rays = test::random_rays(3000, 32);
    const Outcome o = expect_matches_brute_force<TypeParam>(tris, rays, "spatial slivers", options);
    EXPECT_GT(o.hits, o.rays / 10) << "a fair share of random rays must hit";
    expect_matches_brute_force_far_away<TypeParam>(tris, rays, "spatial slivers far from the origin", options);
}

TYPED_TEST(Traverse, ZeroDirectionComponentsOnBoxFaces) {
    // A flat grid in z = 0 with integer vertices: every leaf box is flat in z and has faces
    // on integer x and y planes. Rays straight down (d = (+-0, +-0, -1)) from origins on
    // those planes put 0 * inf into the slab test; rays in the plane z = 0 itself
    // (d_z = +-0) graze every flat box.
    const int n = 16;
    const auto tris = test::flat_grid(n);
    const std::vector<Ray> rays = test::grid_zero_direction_rays(n);
    // Four vertical rays per grid point; most points lie on slab planes (an integer x or y).
    std::size_t on_planes = 0;
    for (const Ray& r : rays)
        on_planes += r.d.z != 0.0f && (std::floor(r.o.x) == r.o.x || std::floor(r.o.y) == r.o.y);
    ASSERT_GT(on_planes / 4, 4u * n * n / 2) << "most origins must lie on slab planes";
    const Outcome o = expect_matches_brute_force<TypeParam>(tris, rays, "flat grid");
    // Every vertical ray over the grid must hit: x, y in [0, n] lie in the closed grid.
    EXPECT_GE(o.hits, 4u * (4 * n + 1) * (4 * n + 1));

    // The same grid as the wall x = 0, crossed along -x (test::grid_as_wall).
    const Outcome w = expect_matches_brute_force<TypeParam>(test::grid_as_wall(tris),
                                                            test::wall_crossing_rays(n), "wall");
    EXPECT_EQ(w.hits, w.rays) << "every ray crosses the closed wall";
}

TYPED_TEST(Traverse, MatchesBruteForceOnRealMesh) {
    // 2CylinderEngine.glb (121,496 triangles, 11,160 of them degenerate), from Debian's
    // assimp-testmodels (tools/install_deps.sh installs it) or fetched by
    // tools/fetch_scenes.sh; camera rays from its own camera framing, subsampled.
    std::filesystem::path file =
        "/usr/share/assimp/models/glTF2/2CylinderEngine-glTF-Binary/2CylinderEngine.glb";
    if (!std::filesystem::exists(file))
        file = std::filesystem::path(TRIPLA_SOURCE_DIR) / "scenes/fetched/2CylinderEngine.glb";
    if (!std::filesystem::exists(file))
        GTEST_SKIP() << file << " is missing: run tools/install_deps.sh or tools/fetch_scenes.sh";
    LoadOptions lo;
    lo.load_textures = false;
    const Scene scene = load_gltf(file, lo);
    const Bounds3d b(scene.bounds);
    const Vec3d c = 0.5 * (b.lo + b.hi);
    const double r = 0.5 * length(diagonal(b));
    const auto rays = test::camera_rays(c + Vec3d{0.4 * r, 0.5 * r, 1.4 * r}, c, 0.8, 24, 18);
    const Outcome o = expect_matches_brute_force<TypeParam>(scene.triangles, rays, "engine");
    EXPECT_GT(o.hits, o.rays / 4) << "the camera must see the engine";
}

TEST(SlabTest, RaysInFacePlanesAndZeroComponents) {
    const BvhNode box{{0, 0, 0}, 0, {1, 1, 1}, 1};
    const float inf = std::numeric_limits<float>::infinity();
    float t = 0.0f;
    const auto hits = [&](Vec3f o, Vec3f d) {
        const Ray ray{o, 0.0f, d, inf};
        return detail::slab_test(box, detail::prepare_box_ray(ray), 0.0f, inf, t);
    };
    // On the face planes x = 0 and x = 1, moving along them: inside the closed box.
    EXPECT_TRUE(hits({0, 0.5f, -1}, {0, 0, 1}));
    EXPECT_TRUE(hits({1, 0.5f, -1}, {-0.0f, 0, 1}));
    EXPECT_TRUE(hits({0, 0, -1}, {0, 0, 1}));  // along an edge
    EXPECT_TRUE(hits({1, 1, 2}, {-0.0f, -0.0f, -1}));
    // A ray moving along axis b inside the face plane of axis a (origin on that plane,
    // d_a = +-0): inside the closed box, for every axis order, so a NaN from 0 * inf in any
    // position of the slab loop must be absorbed.
    for (int a = 0; a < 3; ++a)
        for (int b = 0; b < 3; ++b) {
            if (a == b) continue;
            for (const float face : {0.0f, 1.0f})
                for (const float zero : {0.0f, -0.0f}) {
                    Vec3f o{0.5f, 0.5f, 0.5f};
                    Vec3f d{0.0f, 0.0f, 0.0f};
                    o[a] = face;
                    d[a] = zero;
                    o[b] = -1.0f;
                    d[b] = 1.0f;
                    EXPECT_TRUE(hits(o, d)) << "axis " << a << " face " << face << " along " << b;
                }
        }
    // Just outside those planes: must miss (the test can fail).
    EXPECT_FALSE(hits({-1e-7f, 0.5f, -1}, {0, 0, 1}));
    EXPECT_FALSE(hits({std::nextafter(1.0f, 2.0f), 0.5f, -1}, {-0.0f, 0, 1}));
    // Pointing away, and a box behind the origin.
    EXPECT_FALSE(hits({0.5f, 0.5f, -1}, {0, 0, -1}));
    EXPECT_TRUE(hits({0.5f, 0.5f, 0.5f}, {0, 0, -1}));  // origin inside
    EXPECT_EQ(t, 0.0f);
}

TEST(SlabTest, RaysTouchingABoxEdgeHit) {
    // Rays that touch the closed box [0, 1]^3 only at a point p of its edge x = 1, y = 0:
    // before p they are in x > 1, after it in y < 0. The exact entry and exit distances are
    // equal, so the rounded ones (origins 1e3 away) fall either way; without the
    // (1 + 2 gamma_3) widening 6344 of these 20000 rays miss (measured).
    const BvhNode box{{0, 0, 0}, 0, {1, 1, 1}, 1};
    test::Rng rng(21);
    int missed = 0;
    const int trials = 20000;
    for (int i = 0; i < trials; ++i) {
        const Vec3d p{1.0, 0.0, rng.uniform(0.1, 0.9)};
        const Vec3d dir =
            normalize(Vec3d{-rng.uniform(0.1, 1.0), -rng.uniform(0.1, 1.0), rng.uniform(-1, 1)});
        const Ray ray{test::to_float(p - 1e3 * dir), 0.0f, test::to_float(dir),
                      std::numeric_limits<float>::infinity()};
        float t = 0.0f;
        if (!detail::slab_test(box, detail::prepare_box_ray(ray), 0.0f, ray.t_max, t)) {
            ++missed;
            if (missed < 5) ADD_FAILURE() << "seed trial " << i << ": " << test::hex(ray);
        }
    }
    EXPECT_EQ(missed, 0) << "of " << trials;
}

}  // namespace
}  // namespace tripla
