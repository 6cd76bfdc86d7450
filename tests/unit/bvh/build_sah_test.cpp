// Invariants of the binned SAH builder: coverage, nesting, layout, depth bound,
// determinism across runs and thread counts.
#include "bvh/build_sah.h"

#include <gtest/gtest.h>
#include <tbb/task_arena.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <cstring>
#include <vector>

#include "bvh/bvh_stats.h"
#include "geom/triangle_geometry.h"
#include "bvh_checks.h"
#include "test_meshes.h"

namespace tripla {
namespace {

using test::inside;
using test::triangle_bounds;

/// Checks every structural invariant; returns the number of failures (each is reported).
void expect_valid(const Bvh& bvh, const std::vector<Triangle>& tris,
                  const SahBuildOptions& options) {
    std::size_t non_degenerate = 0;
    for (const auto& t : tris) non_degenerate += triangle_geometry(t.v0, t.v1, t.v2).has_value();
    ASSERT_EQ(bvh.tri_ids.size(), non_degenerate);
    if (non_degenerate == 0) {
        EXPECT_TRUE(bvh.empty());
        return;
    }
    ASSERT_GE(bvh.nodes.size(), 1u);
    EXPECT_EQ(reinterpret_cast<std::uintptr_t>(bvh.nodes.data()) % 64, 0u);
    // Walk: every slot in exactly one leaf, children inside parents, pairs at even indices.
    std::vector<int> slot_seen(bvh.tri_ids.size(), 0);
    std::vector<int> node_seen(bvh.nodes.size(), 0);
    struct Item {
        std::uint32_t node, depth;
    };
    std::vector<Item> stack{{0, 0}};
    while (!stack.empty()) {
        const Item it = stack.back();
        stack.pop_back();
        ASSERT_LT(it.node, bvh.nodes.size());
        ++node_seen[it.node];
        EXPECT_LE(it.depth, bvh_max_depth);
        const BvhNode& n = bvh.nodes[it.node];
        if (n.is_leaf()) {
            EXPECT_LE(n.count, options.max_leaf_size);
            ASSERT_LE(std::size_t{n.first} + n.count, bvh.tri_ids.size());
            for (std::uint32_t i = n.first; i < n.first + n.count; ++i) {
                ++slot_seen[i];
                EXPECT_TRUE(inside(triangle_bounds(tris[bvh.tri_ids[i]]), n.bounds()))
                    << "slot " << i;
            }
        } else {
            EXPECT_EQ(n.first % 2, 0u) << "sibling pair must share a cache line";
            for (std::uint32_t c = n.first; c < n.first + 2; ++c) {
                ASSERT_LT(c, bvh.nodes.size());
                EXPECT_TRUE(inside(bvh.nodes[c].bounds(), n.bounds())) << "child " << c;
                stack.push_back({c, it.depth + 1});
            }
        }
    }
    for (std::size_t i = 0; i < slot_seen.size(); ++i) ASSERT_EQ(slot_seen[i], 1) << "slot " << i;
    for (std::size_t i = 0; i < node_seen.size(); ++i)
        EXPECT_EQ(node_seen[i], i == 1 ? 0 : 1) << "node " << i << " (1 is the padding slot)";
    std::vector<int> id_seen(tris.size(), 0);
    for (const std::uint32_t id : bvh.tri_ids) ++id_seen[id];
    for (std::size_t i = 0; i < tris.size(); ++i) {
        const bool degenerate = !triangle_geometry(tris[i].v0, tris[i].v1, tris[i].v2);
        EXPECT_EQ(id_seen[i], degenerate ? 0 : 1) << "triangle " << i;
    }
}

bool identical(const Bvh& a, const Bvh& b) {
    return a.nodes.size() == b.nodes.size() && a.tri_ids == b.tri_ids &&
           std::memcmp(a.nodes.data(), b.nodes.data(), a.nodes.size() * sizeof(BvhNode)) == 0;
}

TEST(BuildSah, SoupEveryTriangleInExactlyOneLeaf) {
    const auto tris = test::random_soup(5000, 0.05, 1);
    const SahBuildOptions options;
    expect_valid(build_sah(tris, options), tris, options);
}

TEST(BuildSah, SphereLeavesOutDegeneratePoleTriangles) {
    const auto tris = test::uv_sphere(32, 48, 1.0);
    SahBuildReport report;
    const SahBuildOptions options;
    const Bvh bvh = build_sah(tris, options, &report);
    // Each pole ring has one degenerate triangle per quad: 2 rings x 48 quads.
    EXPECT_EQ(report.degenerate, 2u * 48u);
    EXPECT_EQ(report.triangles, tris.size());
    expect_valid(bvh, tris, options);
}

TEST(BuildSah, FullSweepBottomIsValid) {
    const auto tris = test::random_soup(3000, 0.1, 2);
    SahBuildOptions options;
    options.sweep_below = 64;
    expect_valid(build_sah(tris, options), tris, options);
}

TEST(BuildSah, FlatGridIsValid) {
    const auto tris = test::flat_grid(40);
    const SahBuildOptions options;
    expect_valid(build_sah(tris, options), tris, options);
}

TEST(BuildSah, EmptyAndAllDegenerateGiveEmptyBvh) {
    EXPECT_TRUE(build_sah(std::vector<Triangle>{}).empty());
    const Vec3f p{1, 2, 3};
    const std::vector<Triangle> degenerate(10, Triangle{p, p, p});
    const Bvh bvh = build_sah(degenerate);
    EXPECT_TRUE(bvh.empty());
    EXPECT_TRUE(bvh.tri_ids.empty());
}

TEST(BuildSah, SingleTriangleIsOneLeaf) {
    const std::vector<Triangle> tris{{{0, 0, 0}, {1, 0, 0}, {0, 1, 0}}};
    const Bvh bvh = build_sah(tris);
    ASSERT_EQ(bvh.nodes.size(), 2u);  // root + padding
    EXPECT_TRUE(bvh.nodes[0].is_leaf());
    EXPECT_EQ(bvh.nodes[0].count, 1u);
}

TEST(BuildSah, CoincidentCentroidsKeepDepthBounded) {
    // 20000 copies of one triangle: no SAH split exists, so every split is an object median.
    const Triangle t{{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
    const std::vector<Triangle> tris(20000, t);
    SahBuildReport report;
    SahBuildOptions options;
    const Bvh bvh = build_sah(tris, options, &report);
    expect_valid(bvh, tris, options);
    EXPECT_GT(report.median_splits, 0u);
    // A balanced tree over 20000 / 8 leaves has depth 12.
    EXPECT_LE(summarize(bvh, 1.0, 1.0).depth, 12u);
}

TEST(BuildSah, GeometricallySpacedTrianglesHitTheDepthGuard) {
    // Unit triangles at x = 1.2^i with 2 bins: the upper bin holds only the ~4 farthest
    // triangles (1.2^4 ~ 2), so the SAH peels off ~4 per level and, without the guard, the
    // depth would be ~400 / 4 = 100 > bvh_max_depth.
    std::vector<Triangle> tris;
    for (int i = 0; i < 400; ++i) {
        const auto x = static_cast<float>(std::pow(1.2, i));
        tris.push_back({{x, 0, 0}, {x, 1, 0}, {x, 0, 1}});
    }
    SahBuildOptions options;
    options.max_leaf_size = 1;
    options.bins = 2;
    SahBuildReport report;
    const Bvh bvh = build_sah(tris, options, &report);
    expect_valid(bvh, tris, options);
    const BvhSummary s = summarize(bvh, 1.0, 1.0);
    EXPECT_LE(s.depth, bvh_max_depth);
    EXPECT_GE(s.depth, 40u) << "the construction must drive the build deep (hard regime)";
    EXPECT_GT(report.median_splits, 0u) << "the depth guard must have fired";
}

TEST(BuildSah, ParallelSahCostEqualsTheTreeWalk) {
    // sah_cost() sums the node array in parallel chunks; summarize() walks the tree. The same
    // terms in another order: equal to rounding, and the same bits for any thread count.
    const auto tris = test::random_soup(50000, 0.02, 12);
    const Bvh bvh = build_sah(tris);
    const double walked = summarize(bvh, 1.0, 2.0).sah_cost;
    const double summed = sah_cost(bvh, 1.0, 2.0);
    EXPECT_GT(walked, 1.0);
    EXPECT_NEAR(summed, walked, 1e-12 * walked);
    for (int threads : {1, 2, 3}) {
        tbb::task_arena arena(threads);
        EXPECT_EQ(arena.execute([&] { return sah_cost(bvh, 1.0, 2.0); }), summed) << threads;
    }
    EXPECT_EQ(sah_cost(Bvh{}, 1.0, 1.0), 0.0);
}

TEST(BuildSah, LeafCreationFollowsSahCost) {
    const auto tris = test::random_soup(4000, 0.05, 3);
    SahBuildOptions cheap_nodes;
    cheap_nodes.traversal_cost = 0.1f;
    SahBuildOptions dear_nodes;
    dear_nodes.traversal_cost = 4.0f;
    const BvhSummary a = summarize(build_sah(tris, cheap_nodes), 0.1, 1.0);
    const BvhSummary b = summarize(build_sah(tris, dear_nodes), 4.0, 1.0);
    // Dearer inner nodes must give larger leaves: leaf size is decided by cost, not fixed.
    EXPECT_LT(a.mean_leaf_size, b.mean_leaf_size);
    EXPECT_GT(a.sah_cost, 0.0);
}

TEST(BuildSah, DeterministicAcrossRunsAndThreadCounts) {
    // Large enough that the parallel paths (2^14 refs) run at the top levels.
    const auto tris = test::random_soup(100000, 0.02, 4);
    SahBuildOptions options;
    options.sweep_below = 16;
    const Bvh reference = build_sah(tris, options);
    EXPECT_TRUE(identical(reference, build_sah(tris, options)));
    for (int threads : {1, 2, 3}) {
        tbb::task_arena arena(threads);
        const Bvh other = arena.execute([&] { return build_sah(tris, options); });
        EXPECT_TRUE(identical(reference, other)) << threads << " threads";
    }
    // The task split (subtrees and compact() in parallel) decides the schedule, not the tree.
    for (const std::uint32_t task_min : {64u, 4096u, 1u << 20}) {
        SahBuildOptions split = options;
        split.task_min = task_min;
        tbb::task_arena arena(2);
        const Bvh other = arena.execute([&] { return build_sah(tris, split); });
        EXPECT_TRUE(identical(reference, other)) << "task_min " << task_min;
    }
}

/// Triangles under `node`, in leaf order.
void collect(const Bvh& bvh, std::uint32_t node, std::vector<std::uint32_t>& out) {
    const BvhNode& n = bvh.nodes[node];
    if (n.is_leaf()) {
        for (std::uint32_t i = n.first; i < n.first + n.count; ++i) out.push_back(bvh.tri_ids[i]);
        return;
    }
    collect(bvh, n.first, out);
    collect(bvh, n.first + 1, out);
}

TEST(BuildSah, SmallNodesTakeTheExactSahSplit) {
    // Oracle for the presorted sweep (each sweep subtree sorts once and partitions the
    // orders): every inner node with at most `bins` triangles must split at the minimum of
    // A_left n_left + A_right n_right over all centroid-sorted splits of all three axes,
    // recomputed here from the triangles (ties by id, as the builder orders them).
    const auto tris = test::random_soup(6000, 0.05, 5);
    const SahBuildOptions options;
    const Bvh bvh = build_sah(tris, options);
    std::size_t checked = 0;
    for (std::uint32_t node = 0; node < bvh.nodes.size(); ++node) {
        if (node == 1 || bvh.nodes[node].is_leaf()) continue;
        std::vector<std::uint32_t> ids;
        collect(bvh, node, ids);
        if (ids.size() > static_cast<std::size_t>(options.bins)) continue;
        const std::size_t n = ids.size();
        const auto side_cost = [&](const std::vector<std::uint32_t>& side_ids) {
            Bounds3f box;
            for (const std::uint32_t id : side_ids) box = bounds_union(box, triangle_bounds(tris[id]));
            return surface_area(static_cast<Bounds3d>(box)) * static_cast<double>(side_ids.size());
        };
        std::vector<std::uint32_t> left_ids;
        collect(bvh, bvh.nodes[node].first, left_ids);
        std::vector<std::uint32_t> right_ids;
        collect(bvh, bvh.nodes[node].first + 1, right_ids);
        const double chosen = side_cost(left_ids) + side_cost(right_ids);
        double best = std::numeric_limits<double>::infinity();
        for (int axis = 0; axis < 3; ++axis) {
            std::vector<std::uint32_t> order = ids;
            std::sort(order.begin(), order.end(), [&](std::uint32_t a, std::uint32_t b) {
                const float ca = centroid(triangle_bounds(tris[a]))[axis];
                const float cb = centroid(triangle_bounds(tris[b]))[axis];
                return ca < cb || (ca == cb && a < b);
            });
            for (std::size_t i = 1; i < n; ++i) {
                const std::vector<std::uint32_t> l(order.begin(), order.begin() + static_cast<long>(i));
                const std::vector<std::uint32_t> r(order.begin() + static_cast<long>(i), order.end());
                best = std::min(best, side_cost(l) + side_cost(r));
            }
        }
        // Same sums of exact products up to the order of a few double roundings.
        EXPECT_LE(chosen, best * (1.0 + 1e-12)) << "node " << node << ", " << n << " triangles";
        ++checked;
    }
    EXPECT_GT(checked, 1000u) << "the soup must produce many swept inner nodes";
}

TEST(BuildSah, WholeTreeSweepIsValidAndDeterministic) {
    // sweep_below above n: one sweep subtree from the root, on the heap, with parallel
    // recursion (nodes of >= 2^14 refs) over the shared presorted orders.
    const auto tris = test::random_soup(40000, 0.02, 6);
    SahBuildOptions options;
    options.sweep_below = 1u << 20;
    const Bvh reference = build_sah(tris, options);
    expect_valid(reference, tris, options);
    for (int threads : {1, 2}) {
        tbb::task_arena arena(threads);
        const Bvh other = arena.execute([&] { return build_sah(tris, options); });
        EXPECT_TRUE(identical(reference, other)) << threads << " threads";
    }
}

TEST(BuildSah, LeavesOfBinnedNodesAreValidAndDeterministic) {
    // 2 bins and leaves up to 8: nodes of 3..8 triangles are binned and may become leaves
    // while their refs sit in the spare buffer of the ping-pong partition.
    const auto tris = test::random_soup(30000, 0.05, 7);
    SahBuildOptions options;
    options.bins = 2;
    const Bvh reference = build_sah(tris, options);
    expect_valid(reference, tris, options);
    std::size_t binned_leaves = 0;
    for (const BvhNode& n : reference.nodes) binned_leaves += n.is_leaf() && n.count > 2;
    EXPECT_GT(binned_leaves, 100u) << "the hard regime: leaves of more than `bins` triangles";
    for (int threads : {1, 2}) {
        tbb::task_arena arena(threads);
        const Bvh other = arena.execute([&] { return build_sah(tris, options); });
        EXPECT_TRUE(identical(reference, other)) << threads << " threads";
    }
}

// Equal sweep keys (the boxes overload may repeat an id at one centroid) share a rank in the
// swept subtree's rank sort; the fallback to a stable sort must still place every primitive.
TEST(BuildSah, RepeatedIdsAtOneCentroidKeepEveryPrimitive) {
    const std::vector<Bounds3f> boxes(20, Bounds3f{Vec3f{0, 0, 0}, Vec3f{1, 1, 1}});
    std::vector<std::uint32_t> ids(20, 7);
    ids[3] = 2;
    const Bvh bvh = build_sah(boxes, ids);
    std::vector<std::uint32_t> got(bvh.tri_ids.begin(), bvh.tri_ids.end());
    std::sort(got.begin(), got.end());
    std::vector<std::uint32_t> want = ids;
    std::sort(want.begin(), want.end());
    EXPECT_EQ(got, want);
}

}  // namespace
}  // namespace tripla

