#pragma once
/// Shape statistics of a built Bvh for the build report: node and leaf counts, depth, leaf
/// sizes, and the SAH cost normalised by the root area (MacDonald & Booth 1990):
///   cost = (C_trav sum_inner A(n) + C_tri sum_leaf A(n) count(n)) / A(root),
/// the expected work of a ray that hits the root box under the uniform-line assumption.
/// Pure function of the Bvh; thread safe.
#include <cstddef>
#include <cstdint>
#include <vector>

#include <tbb/blocked_range.h>
#include <tbb/parallel_reduce.h>

#include "bvh/bvh.h"
#include "math/bounds.h"

namespace tripla {

struct BvhSummary {
    std::size_t nodes = 0;  ///< reachable nodes (the padding slot excluded)
    std::size_t leaves = 0;
    std::uint32_t depth = 0;  ///< deepest leaf, root = 0
    std::uint32_t max_leaf_size = 0;
    double mean_leaf_size = 0.0;
    double sah_cost = 0.0;
};

/// The SAH cost alone (BvhSummary::sah_cost), for the renderer's report: a parallel sum over
/// the node array (every node but the padding slot is reachable, bvh.h), in fixed chunks
/// whose partial sums are added in chunk order, so it is the same for any thread count.
/// summarize() walks the tree on one thread, which costs 2.7 % of a 2-thread
/// stanford-dragon render's start-up (`perf record`; docs/performance.md).
inline double sah_cost(const Bvh& bvh, double traversal_cost, double triangle_cost) {
    if (bvh.empty()) return 0.0;
    const auto node_cost = [&](std::size_t i) {
        const BvhNode& n = bvh.nodes[i];
        const double a = surface_area(static_cast<Bounds3d>(n.bounds()));
        return n.is_leaf() ? triangle_cost * a * n.count : traversal_cost * a;
    };
    const std::size_t count = bvh.nodes.size();
    constexpr std::size_t chunk = 8192;
    const double cost = tbb::parallel_deterministic_reduce(
        tbb::blocked_range<std::size_t>(0, count, chunk), 0.0,
        [&](const tbb::blocked_range<std::size_t>& r, double sum) {
            for (std::size_t i = r.begin(); i < r.end(); ++i)
                if (i != 1) sum += node_cost(i);
            return sum;
        },
        [](double x, double y) { return x + y; });
    const double root_area = surface_area(static_cast<Bounds3d>(bvh.nodes[0].bounds()));
    // A root of zero area (every triangle on one line) has no meaningful normalisation.
    return root_area > 0.0 ? cost / root_area : 0.0;
}

inline BvhSummary summarize(const Bvh& bvh, double traversal_cost, double triangle_cost) {
    BvhSummary s;
    if (bvh.empty()) return s;
    const double root_area = surface_area(static_cast<Bounds3d>(bvh.nodes[0].bounds()));
    double cost = 0.0;
    std::size_t leaf_tris = 0;
    struct Item {
        std::uint32_t node, depth;
    };
    std::vector<Item> stack{{0, 0}};
    while (!stack.empty()) {
        const Item it = stack.back();
        stack.pop_back();
        const BvhNode& n = bvh.nodes[it.node];
        const double a = surface_area(static_cast<Bounds3d>(n.bounds()));
        ++s.nodes;
        if (n.is_leaf()) {
            ++s.leaves;
            leaf_tris += n.count;
            s.depth = it.depth > s.depth ? it.depth : s.depth;
            s.max_leaf_size = n.count > s.max_leaf_size ? n.count : s.max_leaf_size;
            cost += triangle_cost * a * n.count;
        } else {
            cost += traversal_cost * a;
            stack.push_back({n.first, it.depth + 1});
            stack.push_back({n.first + 1, it.depth + 1});
        }
    }
    s.mean_leaf_size = static_cast<double>(leaf_tris) / static_cast<double>(s.leaves);
    // A root of zero area (every triangle on one line) has no meaningful normalisation.
    s.sah_cost = root_area > 0.0 ? cost / root_area : 0.0;
    return s;
}

}  // namespace tripla
