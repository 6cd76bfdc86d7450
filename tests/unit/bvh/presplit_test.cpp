// Triangle pre-splitting (bvh/presplit.h): each piece box holds its side of the triangle,
// exactly, also for slivers and far from the origin; the references stay within budget,
// inside their triangle's box, cover every triangle, and do not depend on the thread count;
// the tree built over them keeps each triangle once per leaf.
#include "bvh/presplit.h"

#include <gtest/gtest.h>
#include <tbb/task_arena.h>

#include <algorithm>
#include <cstring>
#include <vector>

#include "bvh/build_sah.h"
#include "support/random_geometry.h"
#include "same_tree.h"
#include "bvh_checks.h"
#include "test_meshes.h"

namespace tripla {
namespace {

using test::holds;
using test::inside;
using test::triangle_bounds;

using detail::sah::PrimRef;

/// Points of t (in double, barycentric grid plus the edges' crossings of the plane, computed
/// exactly enough in long double) on each side of the plane must lie in that side's box.
void expect_pieces_hold_triangle(const Triangle& t, int axis, float plane, const char* what) {
    const Bounds3f box = triangle_bounds(t);
    Bounds3f left, right;
    detail::sah::split_piece(t, box, axis, plane, left, right);
    ASSERT_FALSE(is_empty(left)) << what;
    ASSERT_FALSE(is_empty(right)) << what;
    EXPECT_TRUE(inside(left, box)) << what;
    EXPECT_TRUE(inside(right, box)) << what;
    EXPECT_LE(left.hi[axis], plane) << what;
    EXPECT_GE(right.lo[axis], plane) << what;
    const Vec3d v[3] = {Vec3d(t.v0), Vec3d(t.v1), Vec3d(t.v2)};
    const double p = static_cast<double>(plane);
    constexpr int steps = 64;
    for (int i = 0; i <= steps; ++i)
        for (int j = 0; i + j <= steps; ++j) {
            const double b = static_cast<double>(i) / steps, g = static_cast<double>(j) / steps;
            const Vec3d q = (1.0 - b - g) * v[0] + b * v[1] + g * v[2];
            if (q[axis] < p) {
                EXPECT_TRUE(holds(left, q)) << what << " point " << i << "," << j;
            }
            if (q[axis] > p) {
                EXPECT_TRUE(holds(right, q)) << what << " point " << i << "," << j;
            }
        }
    // The crossings themselves, the points the boxes are made of, in long double.
    for (int e = 0; e < 3; ++e) {
        const Vec3d a = v[e], c = v[(e + 1) % 3];
        if (!((a[axis] < p && c[axis] > p) || (a[axis] > p && c[axis] < p))) continue;
        const auto wide = [](double x) { return static_cast<long double>(x); };
        const long double s = (wide(p) - wide(a[axis])) / (wide(c[axis]) - wide(a[axis]));
        for (int k = 0; k < 3; ++k) {
            if (k == axis) continue;
            const long double x = wide(a[k]) + s * (wide(c[k]) - wide(a[k]));
            EXPECT_LE(static_cast<long double>(left.lo[k]), x) << what << " edge " << e;
            EXPECT_GE(static_cast<long double>(left.hi[k]), x) << what << " edge " << e;
            EXPECT_LE(static_cast<long double>(right.lo[k]), x) << what << " edge " << e;
            EXPECT_GE(static_cast<long double>(right.hi[k]), x) << what << " edge " << e;
        }
    }
}

TEST(Presplit, PiecesHoldTheirSideOfTheTriangle) {
    test::Rng rng(3);
    for (int i = 0; i < 200; ++i) {
        const Vec3d offset = i % 2 ? Vec3d{0, 0, 0} : Vec3d{1e6, -3e5, 7e4};  // far from the origin too
        const double size = i % 3 == 0 ? 1e-3 : 1.0;                          // and tiny
        Triangle t{test::to_float(offset + rng.uniform_in_cube(size)), test::to_float(offset + rng.uniform_in_cube(size)),
                   test::to_float(offset + rng.uniform_in_cube(size))};
        if (i % 5 == 0) t.v2 = test::to_float(0.5 * (Vec3d(t.v0) + Vec3d(t.v1)) + rng.uniform_in_cube(1e-4 * size));  // sliver
        const int axis = i % 3;
        const Bounds3f b = triangle_bounds(t);
        const float plane = static_cast<float>(rng.uniform(static_cast<double>(b.lo[axis]), static_cast<double>(b.hi[axis])));
        if (!(plane > b.lo[axis] && plane < b.hi[axis])) continue;
        expect_pieces_hold_triangle(t, axis, plane, "random");
    }
}

TEST(Presplit, PlaneThroughAVertex) {
    // The plane meets vertex v1 exactly: it belongs to both sides, and only one edge crosses.
    const Triangle t{{0, 0, 0}, {1, 2, 0.5f}, {3, 0.25f, 1}};
    expect_pieces_hold_triangle(t, 0, 1.0f, "through v1");
}

std::vector<PrimRef> refs_of(const std::vector<Triangle>& tris) {
    std::vector<PrimRef> refs;
    for (std::uint32_t i = 0; i < tris.size(); ++i) {
        const Bounds3f b = triangle_bounds(tris[i]);
        refs.push_back(PrimRef{b.lo, i, b.hi, 0});
    }
    return refs;
}

/// Long diagonal triangles in a soup of small ones.
std::vector<Triangle> slivers_in_soup() { return test::slivers_in_soup(2000, 0.05, 200, 0.01, 7); }

TEST(Presplit, WithinBudgetInsideTheTriangleBoxAndCoveringEveryTriangle) {
    const auto tris = slivers_in_soup();
    const auto refs = refs_of(tris);
    for (const float budget : {0.0f, 0.1f, 0.5f}) {
        const std::vector<PrimRef> out = detail::sah::presplit(tris, refs, budget);
        EXPECT_LE(out.size(), refs.size() + static_cast<std::size_t>(budget * static_cast<float>(refs.size())));
        if (budget > 0.0f) {
            EXPECT_GT(out.size(), refs.size() + refs.size() / 20) << budget;
        }
        std::vector<int> seen(tris.size(), 0);
        double area_before = 0, area_after = 0;
        for (const PrimRef& r : refs) area_before += static_cast<double>(surface_area(Bounds3f{r.lo, r.hi}));
        for (const PrimRef& r : out) {
            ASSERT_LT(r.id, tris.size());
            ++seen[r.id];
            const Bounds3f b{r.lo, r.hi};
            EXPECT_FALSE(is_empty(b));
            EXPECT_TRUE(inside(b, triangle_bounds(tris[r.id]))) << "triangle " << r.id;
            area_after += static_cast<double>(surface_area(b));
        }
        for (std::size_t i = 0; i < tris.size(); ++i) EXPECT_GE(seen[i], 1) << "triangle " << i;
        // The point of it: the long triangles' pieces bound far less than their boxes did.
        if (budget > 0.0f) {
            EXPECT_LT(area_after, 0.8 * area_before) << budget;
        }
    }
}

TEST(Presplit, SameOnAnyThreadCountAndOncePerLeaf) {
    const auto tris = slivers_in_soup();
    SahBuildOptions options;
    options.presplit = 0.3f;
    Bvh a;
    test::expect_same_tree_on_one_and_two_threads(tris, options, a);
    if (HasFatalFailure()) return;
    EXPECT_GT(a.tri_ids.size(), tris.size());
    std::vector<int> in_leaves(tris.size(), 0);
    for (std::size_t i = 0; i < a.nodes.size(); ++i) {
        const BvhNode& n = a.nodes[i];
        if (i == 1 || !n.is_leaf()) continue;
        std::vector<std::uint32_t> ids(a.tri_ids.begin() + n.first, a.tri_ids.begin() + n.first + n.count);
        for (std::uint32_t id : ids) ++in_leaves[id];
        std::sort(ids.begin(), ids.end());
        EXPECT_EQ(std::adjacent_find(ids.begin(), ids.end()), ids.end()) << "a triangle twice in leaf " << i;
    }
    for (std::size_t i = 0; i < tris.size(); ++i) EXPECT_GE(in_leaves[i], 1) << "triangle " << i;
}

}  // namespace
}  // namespace tripla
