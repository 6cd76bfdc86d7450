// Spatial splits in the SAH build (bvh/sah_spatial.h, SahBuildOptions::spatial_splits): the
// leaves' boxes still cover every point of every triangle, each triangle sits once per leaf,
// the extra references stay within budget, the tree does not depend on the thread count,
// the SAH cost falls where long triangles overlap, and with no node eligible the tree is the
// one built without them.
#include <gtest/gtest.h>
#include <tbb/task_arena.h>

#include <algorithm>
#include <cstring>
#include <set>
#include <vector>

#include "bvh/build_sah.h"
#include "bvh/bvh_stats.h"
#include "geom/triangle_geometry.h"
#include "support/random_geometry.h"
#include "same_tree.h"
#include "bvh_checks.h"
#include "test_meshes.h"

namespace tripla {
namespace {

using test::holds;

/// Long diagonal triangles across a soup of small ones (`slivers` of them).
std::vector<Triangle> slivers_in_soup(std::size_t soup, int slivers, std::uint64_t seed) {
    return test::slivers_in_soup(soup, 0.05, slivers, 0.01, seed);
}

/// Per triangle, the boxes of the leaves that hold it.
std::vector<std::vector<Bounds3f>> leaf_boxes_of(const Bvh& bvh, std::size_t triangles) {
    std::vector<std::vector<Bounds3f>> boxes(triangles);
    for (std::size_t i = 0; i < bvh.nodes.size(); ++i) {
        const BvhNode& n = bvh.nodes[i];
        if (i == 1 || !n.is_leaf()) continue;
        for (std::uint32_t k = n.first; k < n.first + n.count; ++k) boxes[bvh.tri_ids[k]].push_back(n.bounds());
    }
    return boxes;
}

TEST(SpatialSplits, LeavesCoverEveryPointOfEveryTriangleWithinBudget) {
    const auto tris = slivers_in_soup(2000, 200, 7);
    for (const float budget : {0.1f, 0.3f, 1.0f}) {
        SahBuildOptions options;
        options.spatial_splits = budget;
        SahBuildReport report;
        const Bvh bvh = build_sah(tris, options, &report);
        EXPECT_GT(report.spatial_splits, 0u) << budget;
        const std::size_t kept = tris.size() - report.degenerate;
        EXPECT_GT(bvh.tri_ids.size(), kept) << budget;
        EXPECT_LE(bvh.tri_ids.size(),
                  kept + static_cast<std::size_t>(static_cast<double>(budget) * static_cast<double>(kept)))
            << budget;
        // Children inside parents and leaves within max_leaf_size, each triangle once per leaf.
        for (std::size_t i = 0; i < bvh.nodes.size(); ++i) {
            const BvhNode& n = bvh.nodes[i];
            if (i == 1) continue;
            if (n.is_leaf()) {
                EXPECT_LE(n.count, options.max_leaf_size);
                std::set<std::uint32_t> ids(bvh.tri_ids.begin() + n.first, bvh.tri_ids.begin() + n.first + n.count);
                EXPECT_EQ(ids.size(), n.count) << "a triangle twice in leaf " << i;
                continue;
            }
            for (std::uint32_t c = n.first; c < n.first + 2; ++c) {
                const Bounds3f cb = bvh.nodes[c].bounds(), pb = n.bounds();
                EXPECT_TRUE(cb.lo.x >= pb.lo.x && cb.lo.y >= pb.lo.y && cb.lo.z >= pb.lo.z && cb.hi.x <= pb.hi.x &&
                            cb.hi.y <= pb.hi.y && cb.hi.z <= pb.hi.z)
                    << "child " << c;
            }
        }
        // The property a traversal relies on: every point of a triangle (here a barycentric
        // grid, in double) lies in the box of some leaf holding that triangle.
        const auto boxes = leaf_boxes_of(bvh, tris.size());
        std::size_t in_several = 0;
        for (std::size_t t = 0; t < tris.size(); ++t) {
            if (!triangle_geometry(tris[t].v0, tris[t].v1, tris[t].v2)) continue;
            ASSERT_FALSE(boxes[t].empty()) << "triangle " << t << " in no leaf";
            in_several += boxes[t].size() > 1;
            const Vec3d v0(tris[t].v0), v1(tris[t].v1), v2(tris[t].v2);
            constexpr int steps = 24;
            for (int i = 0; i <= steps; ++i)
                for (int j = 0; i + j <= steps; ++j) {
                    const double b = static_cast<double>(i) / steps, g = static_cast<double>(j) / steps;
                    const Vec3d p = (1.0 - b - g) * v0 + b * v1 + g * v2;
                    const bool covered = std::any_of(boxes[t].begin(), boxes[t].end(),
                                                     [&](const Bounds3f& box) { return holds(box, p); });
                    ASSERT_TRUE(covered) << "triangle " << t << " point (" << b << ", " << g << "), budget " << budget;
                }
        }
        EXPECT_GT(in_several, 20u) << "the long triangles are the ones split";
    }
}

TEST(SpatialSplits, LowerTheSahCostOfLongOverlappingTriangles) {
    const auto tris = slivers_in_soup(2000, 200, 9);
    SahBuildOptions options;
    const double without = summarize(build_sah(tris, options), 1.0, 1.0).sah_cost;
    options.spatial_splits = 0.3f;
    const double with = summarize(build_sah(tris, options), 1.0, 1.0).sah_cost;
    EXPECT_LT(with, 0.9 * without) << without << " -> " << with;
}

TEST(SpatialSplits, SameTreeOnAnyThreadCount) {
    // Large enough for the parallel binning (16384 references) and parallel subtrees.
    const auto tris = slivers_in_soup(30000, 2000, 11);
    SahBuildOptions options;
    options.spatial_splits = 0.3f;
    Bvh a;
    test::expect_same_tree_on_one_and_two_threads(tris, options, a);
    if (HasFatalFailure()) return;
    EXPECT_GT(a.tri_ids.size(), tris.size());
}

TEST(SpatialSplits, NoEligibleNodeGivesTheTreeWithout) {
    // alpha = 1: no object split's children overlap by the root's whole area, so no node tries
    // a spatial split; the budget's slack alone must not change the tree.
    const auto tris = slivers_in_soup(3000, 300, 13);
    SahBuildOptions off;
    SahBuildOptions idle;
    idle.spatial_splits = 0.5f;
    idle.spatial_alpha = 1.0f;
    SahBuildReport report;
    const Bvh a = build_sah(tris, off);
    const Bvh b = build_sah(tris, idle, &report);
    EXPECT_EQ(report.spatial_splits, 0u);
    ASSERT_EQ(a.nodes.size(), b.nodes.size());
    ASSERT_EQ(a.tri_ids.size(), b.tri_ids.size());
    for (std::size_t i = 0; i < a.nodes.size(); ++i) {
        if (i == 1) continue;
        const BvhNode &x = a.nodes[i], &y = b.nodes[i];
        ASSERT_EQ(std::memcmp(&x.lo, &y.lo, sizeof x.lo), 0) << "node " << i;
        ASSERT_EQ(std::memcmp(&x.hi, &y.hi, sizeof x.hi), 0) << "node " << i;
        ASSERT_EQ(x.count, y.count) << "node " << i;
        if (!x.is_leaf()) {
            ASSERT_EQ(x.first, y.first) << "node " << i;
            continue;
        }
        // Leaves hold the same triangles in the same order (their slots are renumbered).
        for (std::uint32_t k = 0; k < x.count; ++k)
            ASSERT_EQ(a.tri_ids[x.first + k], b.tri_ids[y.first + k]) << "leaf " << i;
    }
}

}  // namespace
}  // namespace tripla
