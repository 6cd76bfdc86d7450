// The wide BVH (bvh/collapse_wide.h, bvh/traverse_wide.h): structural invariants of the
// collapse, and the wide traversal against brute force over all records and against the
// binary traversal, for both pack records at both widths, closest and any hit, on random,
// camera, zero-direction-component and grazing rays.
//
// Closest hit: the same hit/miss and a bit-identical t (a pack lane computes exactly the
// scalar record's t, and the box test is the binary one); the same primID unless another
// triangle has exactly the same t (shared edges and vertices), where the traversal order
// decides. Any hit: hit iff brute force hits, and the reported hit is a real hit.
#include <gtest/gtest.h>
#include <tbb/task_arena.h>

#include <algorithm>
#include <cstring>
#include <limits>
#include <vector>

#include "bvh_checks.h"
#include "test_meshes.h"
#include "bvh/build_sah.h"
#include "bvh/collapse_wide.h"
#include "bvh/leaf_records.h"
#include "bvh/brute_force.h"
#include "bvh/traverse.h"
#include "bvh/traverse_wide.h"
#include "support/random_geometry.h"
#include "support/record_types.h"

namespace tripla {
namespace {

using test::Outcome;

template <class C>
class WideBvhSimd : public ::testing::Test {};
using Configs = test::TraversedWideConfigTypes;
TYPED_TEST_SUITE(WideBvhSimd, Configs);

template <class R, int W>
struct Built {
    Bvh bvh;
    LeafRecords<R> leaves;
    WideBvh<W> wide;
    WideLeaves<R, W> wide_leaves;
    std::vector<R> direct;  ///< records in primID order, for brute force
};

template <class R, int W>
Built<R, W> build(const std::vector<Triangle>& tris, const SahBuildOptions& options = {}) {
    Built<R, W> b;
    b.bvh = build_sah(tris, options);
    b.leaves = make_leaf_records<R>(b.bvh, tris);
    b.wide = collapse_wide<W>(b.bvh);
    b.wide_leaves = make_wide_leaves<R, W>(b.wide, b.bvh.tri_ids, tris);
    DegenerateCount degenerate;
    for (const auto& t : tris) b.direct.push_back(R::from_vertices(t.v0, t.v1, t.v2, degenerate));
    return b;
}

template <class R, int W>
void check_rays(const std::vector<Triangle>& tris, const std::vector<Ray>& rays, const char* what,
                Outcome& out, const SahBuildOptions& options = {}) {
    const Built<R, W> b = build<R, W>(tris, options);
    const std::span<const R> all(b.direct);
    for (std::size_t i = 0; i < rays.size(); ++i) {
        const Ray& ray = rays[i];
        TraversalCounters counters;
        TraceHit wide_hit, bin_hit, ref_hit;
        const bool got =
            trace_wide<R, W, Query::Closest, Stats::On>(b.wide, b.wide_leaves, ray, wide_hit, counters);
        const bool bin = trace<R, Query::Closest, Stats::Off>(b.bvh, b.leaves, ray, bin_hit, counters);
        const bool want = trace_brute_force<R, Query::Closest>(all, ray, ref_hit);
        ++out.rays;
        if constexpr (R::widens_edges) {
            if (want && widened_hit_culled(got, wide_hit.t, ref_hit)) {
                ++out.widened_culled;
                continue;
            }
        }
        if constexpr (R::widens_edges) {
            if (want && widened_hit_culled(bin, bin_hit.t, ref_hit)) {
                ++out.widened_culled;
                continue;
            }
        }
        ASSERT_EQ(got, want) << what << " ray " << i << ": " << test::hex(ray);
        ASSERT_EQ(got, bin) << what << " ray " << i << ": " << test::hex(ray);
        if (got) {
            ++out.hits;
            ASSERT_EQ(wide_hit.t, ref_hit.t) << what << " ray " << i << ": " << test::hex(ray);
            ASSERT_EQ(wide_hit.t, bin_hit.t) << what << " ray " << i << ": " << test::hex(ray);
            // The wide traversal names the triangle itself, the binary one its leaf slot.
            ASSERT_LT(wide_hit.id, b.direct.size());
            const std::uint32_t prim = wide_hit.id;
            // The reported hit is that triangle's own hit, bit for bit.
            TriHit own;
            ASSERT_TRUE(b.direct[prim].intersect(R::prepare(ray), ray.t_max, own));
            EXPECT_EQ(own.t, wide_hit.t);
            EXPECT_EQ(own.beta, wide_hit.beta);
            EXPECT_EQ(own.gamma, wide_hit.gamma);
            if (prim != ref_hit.id) ++out.ties;
        }
        TraceHit any_hit;
        const bool any =
            trace_wide<R, W, Query::Any, Stats::Off>(b.wide, b.wide_leaves, ray, any_hit, counters);
        ASSERT_EQ(any, want) << what << " any-hit ray " << i << ": " << test::hex(ray);
        if (any) {
            ASSERT_LT(any_hit.id, b.direct.size());
            const std::uint32_t prim = any_hit.id;
            TriHit own;
            ASSERT_TRUE(b.direct[prim].intersect(R::prepare(ray), ray.t_max, own));
            EXPECT_EQ(own.t, any_hit.t);
        }
    }
    // Culled widened hits are rare edge cases; more would mean the tolerance hides a bug.
    EXPECT_LE(out.widened_culled * 100, out.rays) << what;
}

TYPED_TEST(WideBvhSimd, CollapseKeepsEverySlotOnceAndBoxesNested) {
    using R = typename TypeParam::Record;
    constexpr int W = TypeParam::width;
    for (const std::size_t n : {1u, 7u, 100u, 5000u}) {
        const auto tris = test::random_soup(n, 0.1, n);
        const Built<R, W> b = build<R, W>(tris);
        ASSERT_FALSE(b.wide.empty());
        std::vector<int> seen(b.leaves.records.size(), 0);
        // Walk the wide tree: child boxes contain the children's boxes and lanes' triangles.
        struct Item {
            std::uint32_t node;
            std::uint32_t depth;
        };
        std::vector<Item> stack{{0, 0}};
        std::uint32_t max_depth = 0;
        while (!stack.empty()) {
            const Item it = stack.back();
            stack.pop_back();
            max_depth = std::max(max_depth, it.depth);
            const WideNode<W>& node = b.wide.nodes[it.node];
            for (int i = 0; i < W; ++i) {
                if (node.packs[i] == WideNode<W>::empty_slot) {
                    EXPECT_GT(node.lo_x[i], node.hi_x[i]) << "empty slot with a box";
                    continue;
                }
                const Bounds3f box{{node.lo_x[i], node.lo_y[i], node.lo_z[i]},
                                   {node.hi_x[i], node.hi_y[i], node.hi_z[i]}};
                const auto inside = [&](Vec3f p) {
                    return p.x >= box.lo.x && p.y >= box.lo.y && p.z >= box.lo.z &&
                           p.x <= box.hi.x && p.y <= box.hi.y && p.z <= box.hi.z;
                };
                if (node.packs[i] == 0) {
                    const WideNode<W>& c = b.wide.nodes[node.child[i]];
                    for (int j = 0; j < W; ++j)
                        if (c.packs[j] != WideNode<W>::empty_slot) {
                            EXPECT_TRUE(inside({c.lo_x[j], c.lo_y[j], c.lo_z[j]}));
                            EXPECT_TRUE(inside({c.hi_x[j], c.hi_y[j], c.hi_z[j]}));
                        }
                    stack.push_back({node.child[i], it.depth + 1});
                    continue;
                }
                for (std::uint32_t p = node.child[i]; p < node.child[i] + node.packs[i]; ++p)
                    for (int lane = 0; lane < W; ++lane) {
                        const std::uint32_t slot = b.wide.lane_slots[p * W + lane];
                        if (slot == WideBvh<W>::no_slot) continue;
                        ++seen[slot];
                        const Triangle& t = tris[b.leaves.tri_ids[slot]];
                        EXPECT_TRUE(inside(t.v0) && inside(t.v1) && inside(t.v2));
                        // The lane holds the binary leaf record bit for bit.
                        const R lane_record = b.wide_leaves.packs[p].lane(lane);
                        EXPECT_EQ(std::memcmp(&lane_record, &b.leaves.records[slot], sizeof(R)), 0);
                    }
            }
        }
        for (std::size_t s = 0; s < seen.size(); ++s)
            ASSERT_EQ(seen[s], 1) << "slot " << s << " of " << n << " triangles";
        EXPECT_LE(max_depth, bvh_max_depth);
        // Collapsing must actually widen: far fewer wide nodes than binary inner nodes.
        if (n >= 100) {
            EXPECT_LT(b.wide.nodes.size() * 2, b.bvh.nodes.size() / 2);
        }
    }
}

TYPED_TEST(WideBvhSimd, CollapseIsDeterministic) {
    constexpr int W = TypeParam::width;
    const auto tris = test::random_soup(3000, 0.2, 4);
    const Bvh bvh = build_sah(tris);
    const WideBvh<W> a = collapse_wide<W>(bvh), b = collapse_wide<W>(bvh);
    ASSERT_EQ(a.nodes.size(), b.nodes.size());
    EXPECT_EQ(std::memcmp(a.nodes.data(), b.nodes.data(), a.nodes.size() * sizeof(WideNode<W>)), 0);
    EXPECT_EQ(a.lane_slots, b.lane_slots);
}

TYPED_TEST(WideBvhSimd, CollapseIsTheSameOnAnyThreadCount) {
    // Both passes split into parallel tasks at subtrees of 4096 triangles; 60k triangles
    // give several levels of them. The tree must not depend on the schedule.
    constexpr int W = TypeParam::width;
    const auto tris = test::random_soup(60000, 0.02, 11);
    const Bvh bvh = build_sah(tris);
    tbb::task_arena one(1);
    const WideBvh<W> reference = one.execute([&] { return collapse_wide<W>(bvh); });
    EXPECT_GT(reference.nodes.size(), 1000u);
    for (int threads : {2, 3, 4}) {
        tbb::task_arena arena(threads);
        for (int run = 0; run < 3; ++run) {
            const WideBvh<W> other = arena.execute([&] { return collapse_wide<W>(bvh); });
            ASSERT_EQ(reference.nodes.size(), other.nodes.size()) << threads << " threads";
            EXPECT_EQ(std::memcmp(reference.nodes.data(), other.nodes.data(),
                                  reference.nodes.size() * sizeof(WideNode<W>)), 0)
                << threads << " threads";
            EXPECT_EQ(reference.lane_slots, other.lane_slots) << threads << " threads";
        }
    }
}

TYPED_TEST(WideBvhSimd, MatchesBruteForceAndBinaryOnRandomSoup) {
    using R = typename TypeParam::Record;
    constexpr int W = TypeParam::width;
    Outcome o;
    check_rays<R, W>(test::random_soup(4000, 0.15, 11), test::random_rays(3000, 12), "soup", o);
    EXPECT_GT(o.hits, o.rays / 5);
    EXPECT_LT(o.hits, o.rays);
    // Ties need two triangles at exactly the same t; a soup (no shared edges) has none, so
    // here the primIDs must agree too. (The flat grid below, hit on its edges and vertices
    // by construction, has ties on most rays.)
    EXPECT_EQ(o.ties, 0u);
}

TYPED_TEST(WideBvhSimd, MatchesBruteForceAndBinaryOnSphereCameraRays) {
    using R = typename TypeParam::Record;
    constexpr int W = TypeParam::width;
    const auto sphere = test::uv_sphere(24, 48, 1.0);
    Outcome out;
    check_rays<R, W>(sphere, test::camera_rays({0.3, 0.7, 3.0}, {0, 0, 0}, 0.9, 64, 48),
                     "outside", out);
    EXPECT_GT(out.hits, out.rays / 4);
    EXPECT_LT(out.hits, out.rays);
    Outcome in;
    check_rays<R, W>(sphere, test::camera_rays({0.1, -0.2, 0.05}, {1, 0.3, 0.2}, 2.0, 48, 36),
                     "inside", in);
    EXPECT_EQ(in.hits, in.rays) << "a closed sphere must be hit from inside";
}

TYPED_TEST(WideBvhSimd, MatchesBruteForceWithLargeBinaryLeaves) {
    // Binary leaves of up to 20 triangles become wide leaves of several packs.
    using R = typename TypeParam::Record;
    constexpr int W = TypeParam::width;
    SahBuildOptions options;
    options.max_leaf_size = 20;
    options.triangle_cost = 0.2f;  // cheap triangles: the SAH makes big leaves
    Outcome o;
    check_rays<R, W>(test::random_soup(2000, 0.2, 13), test::random_rays(2000, 14), "big leaves",
                     o, options);
    EXPECT_GT(o.hits, o.rays / 5);
}

TYPED_TEST(WideBvhSimd, MatchesBruteForceWithSpatialSplits) {
    // Long thin triangles across a soup: spatial splits put their pieces in several leaves,
    // which the collapse and the packs must keep as one lane per leaf.
    using R = typename TypeParam::Record;
    constexpr int W = TypeParam::width;
    if constexpr (R::widens_edges) GTEST_SKIP() << "pieces bound the exact triangle only";
    const auto tris = test::slivers_in_soup(1500, 0.1, 300, 0.02, 41);
    SahBuildOptions options;
    options.spatial_splits = 0.5f;
    ASSERT_GT(build_sah(tris, options).tri_ids.size(), tris.size()) << "the slivers must be split";
    Outcome o;
    check_rays<R, W>(tris, test::random_rays(3000, 43), "spatial splits", o, options);
    EXPECT_GT(o.hits, o.rays / 10);
}

TYPED_TEST(WideBvhSimd, ZeroDirectionComponentsOnBoxFaces) {
    // As the binary test: a flat integer grid in z = 0, rays straight down from origins on
    // slab planes (0 * inf in the slab test) and rays lying in the plane z = +-0.
    using R = typename TypeParam::Record;
    constexpr int W = TypeParam::width;
    const int n = 16;
    const auto tris = test::flat_grid(n);
    Outcome o;
    check_rays<R, W>(tris, test::grid_zero_direction_rays(n), "flat grid", o);
    EXPECT_GE(o.hits, 4u * (4 * n + 1) * (4 * n + 1)) << "every vertical ray over the grid hits";
    // The grid as the wall x = 0, crossed along -x (test::grid_as_wall).
    Outcome w;
    check_rays<R, W>(test::grid_as_wall(tris), test::wall_crossing_rays(n), "wall", w);
    EXPECT_EQ(w.hits, w.rays) << "every ray crosses the closed wall";
}

TYPED_TEST(WideBvhSimd, ShadowRaysWithShortTMax) {
    // Any hit with a finite t_max: the segment ends before, at, or after the nearest hit.
    using R = typename TypeParam::Record;
    constexpr int W = TypeParam::width;
    auto rays = test::random_rays(2000, 15);
    test::Rng rng(16);
    for (auto& r : rays) r.t_max = static_cast<float>(rng.uniform(0.0, 3.0));
    Outcome o;
    check_rays<R, W>(test::random_soup(3000, 0.15, 17), rays, "shadow", o);
    EXPECT_GT(o.hits, o.rays / 10);
    EXPECT_LT(o.hits, o.rays * 9 / 10);
}

TEST(WideBoxTest, GrazingRaysTouchingABoxEdgeHit) {
    // The binary test's hard case for the Ize widening, through the 8-wide box test with
    // the box in every lane position: rays touching [0, 1]^3 only at a point of its edge
    // x = 1, y = 0, from 1e3 away, where the rounded entry and exit fall either way.
    WideNode<8> node;
    for (int i = 0; i < 8; ++i) {
        node.lo_x[i] = node.lo_y[i] = node.lo_z[i] = 0.0f;
        node.hi_x[i] = node.hi_y[i] = node.hi_z[i] = 1.0f;
        node.child[i] = 0;
        node.packs[i] = 1;
    }
    test::Rng rng(21);
    int missed = 0;
    for (int i = 0; i < 20000; ++i) {
        const Vec3d p{1.0, 0.0, rng.uniform(0.1, 0.9)};
        const Vec3d dir =
            normalize(Vec3d{-rng.uniform(0.1, 1.0), -rng.uniform(0.1, 1.0), rng.uniform(-1, 1)});
        const Ray ray{test::to_float(p - 1e3 * dir), 0.0f, test::to_float(dir),
                      std::numeric_limits<float>::infinity()};
        const detail::BoxRay box_ray = detail::prepare_box_ray(ray);
        using L = detail::Lanes<8>;
        const L::F o[3] = {L::set1(ray.o.x), L::set1(ray.o.y), L::set1(ray.o.z)};
        const L::F inv[3] = {L::set1(box_ray.inv_d.x), L::set1(box_ray.inv_d.y),
                             L::set1(box_ray.inv_d.z)};
        alignas(32) float entry[8];
        const unsigned mask =
            detail::wide_box_test<8>(node, box_ray, o, inv, L::set1(0.0f), ray.t_max, entry);
        missed += mask != 0xFFu;
        // The same verdict as the binary slab test, lane for lane.
        float t = 0.0f;
        const BvhNode box{{0, 0, 0}, 0, {1, 1, 1}, 1};
        ASSERT_EQ(mask == 0xFFu, detail::slab_test(box, box_ray, 0.0f, ray.t_max, t));
        ASSERT_EQ(entry[3], t);
    }
    EXPECT_EQ(missed, 0);
}

TYPED_TEST(WideBvhSimd, NonFiniteRaysMissAndEmptyBvhIsEmpty) {
    using R = typename TypeParam::Record;
    constexpr int W = TypeParam::width;
    const Built<R, W> b = build<R, W>(test::random_soup(500, 0.3, 18));
    const float nan = std::numeric_limits<float>::quiet_NaN();
    const float inf = std::numeric_limits<float>::infinity();
    TraversalCounters counters;
    for (const Ray& ray : {Ray{{nan, 0, 0}, 0, {1, 0, 0}, inf}, Ray{{0, 0, 0}, 0, {0, nan, 1}, inf},
                           Ray{{inf, 0, 0}, 0, {-1, 0, 0}, inf}, Ray{{0, 0, 0}, nan, {1, 0, 0}, inf},
                           Ray{{0, 0, 0}, 0, {1, 0, 0}, nan}, Ray{{-3, 0, 0}, 0, {inf, 0, 0}, inf}}) {
        TraceHit hit;
        EXPECT_FALSE((trace_wide<R, W, Query::Closest, Stats::Off>(b.wide, b.wide_leaves, ray, hit,
                                                                   counters)))
            << test::hex(ray);
        EXPECT_FALSE((trace_wide<R, W, Query::Any, Stats::Off>(b.wide, b.wide_leaves, ray, hit,
                                                               counters)));
    }
    // Only degenerate triangles: no nodes, no hits.
    const Vec3f a{0, 0, 0};
    const Built<R, W> none = build<R, W>({{a, a, a}});
    EXPECT_TRUE(none.wide.empty());
    TraceHit hit;
    EXPECT_FALSE((trace_wide<R, W, Query::Closest, Stats::Off>(
        none.wide, none.wide_leaves, Ray{{0, 0, -1}, 0, {0, 0, 1}, inf}, hit, counters)));
}

}  // namespace
}  // namespace tripla
