#include "bvh/collapse_wide.h"

#include <limits>

#include "math/assert.h"
#include "math/bounds.h"

namespace tripla {

namespace {

/// Up to W binary node indices: the children a wide node gets for binary node b.
template <int W>
struct ChildSet {
    std::uint32_t node[W];
    int size = 0;
};

double area(const BvhNode& n) { return surface_area(static_cast<Bounds3d>(n.bounds())); }

/// Greedy opening (header comment): starting from b's two children, replace the inner child
/// of largest area that is not a chosen leaf by its two children, until W children. Ties go
/// to the lowest position, so the result depends on the Bvh alone.
template <int W>
ChildSet<W> open_children(const Bvh& bvh, const std::vector<char>& as_leaf, std::uint32_t b) {
    ChildSet<W> set;
    set.node[set.size++] = bvh.nodes[b].first;
    set.node[set.size++] = bvh.nodes[b].first + 1;
    while (set.size < W) {
        int best = -1;
        double best_area = -1.0;
        for (int i = 0; i < set.size; ++i) {
            const std::uint32_t x = set.node[i];
            if (bvh.nodes[x].is_leaf() || as_leaf[x]) continue;
            const double a = area(bvh.nodes[x]);
            if (a > best_area) {
                best = i;
                best_area = a;
            }
        }
        if (best < 0) break;
        const std::uint32_t x = set.node[best];
        set.node[best] = bvh.nodes[x].first;
        set.node[set.size++] = bvh.nodes[x].first + 1;
    }
    return set;
}

}  // namespace

template <int W>
WideBvh<W> collapse_wide(const Bvh& bvh, const WideCollapseOptions& options) {
    WideBvh<W> wide;
    if (bvh.empty()) return wide;
    const std::size_t n_nodes = bvh.nodes.size();

    // Pre-order list of reachable binary nodes; reversed, it visits children before parents.
    std::vector<std::uint32_t> order;
    order.reserve(n_nodes);
    {
        std::vector<std::uint32_t> stack{0};
        while (!stack.empty()) {
            const std::uint32_t b = stack.back();
            stack.pop_back();
            order.push_back(b);
            if (!bvh.nodes[b].is_leaf()) {
                stack.push_back(bvh.nodes[b].first + 1);
                stack.push_back(bvh.nodes[b].first);
            }
        }
    }

    // Bottom-up: triangle count, SAH cost and the leaf decision of every binary node.
    std::vector<std::uint32_t> tris(n_nodes, 0);
    std::vector<double> cost(n_nodes, 0.0);
    std::vector<char> as_leaf(n_nodes, 0);
    const auto packs_for = [](std::uint32_t n) { return (n + W - 1) / W; };
    const std::uint32_t max_leaf_tris = options.max_leaf_packs * static_cast<std::uint32_t>(W);
    for (auto it = order.rbegin(); it != order.rend(); ++it) {
        const std::uint32_t b = *it;
        const BvhNode& node = bvh.nodes[b];
        const double a = area(node);
        if (node.is_leaf()) {
            tris[b] = node.count;
            cost[b] = options.pack_cost * a * packs_for(node.count);
            as_leaf[b] = 1;
            continue;
        }
        tris[b] = tris[node.first] + tris[node.first + 1];
        const ChildSet<W> set = open_children<W>(bvh, as_leaf, b);
        double node_cost = options.node_cost * a;
        for (int i = 0; i < set.size; ++i) node_cost += cost[set.node[i]];
        const double leaf_cost = tris[b] <= max_leaf_tris
                                     ? options.pack_cost * a * packs_for(tris[b])
                                     : std::numeric_limits<double>::infinity();
        as_leaf[b] = leaf_cost <= node_cost;
        cost[b] = as_leaf[b] ? leaf_cost : node_cost;
    }

    // Top down: lay out wide nodes depth first; leaves append their packs in visit order.
    const auto make_node = [&wide]() {
        WideNode<W> n;
        for (int i = 0; i < W; ++i) {
            n.lo_x[i] = n.lo_y[i] = n.lo_z[i] = std::numeric_limits<float>::infinity();
            n.hi_x[i] = n.hi_y[i] = n.hi_z[i] = -std::numeric_limits<float>::infinity();
            n.child[i] = 0;
            n.packs[i] = WideNode<W>::empty_slot;
        }
        wide.nodes.push_back(n);
        return static_cast<std::uint32_t>(wide.nodes.size() - 1);
    };
    std::vector<std::uint32_t> stack;  // reused by every leaf: one allocation, not one per leaf
    const auto emit_leaf = [&](std::uint32_t b, std::uint32_t& first_pack) {
        first_pack = static_cast<std::uint32_t>(wide.pack_count());
        stack.assign(1, b);
        std::uint32_t lanes = 0;
        while (!stack.empty()) {
            const BvhNode& n = bvh.nodes[stack.back()];
            stack.pop_back();
            if (n.is_leaf()) {
                for (std::uint32_t s = n.first; s < n.first + n.count; ++s, ++lanes)
                    wide.lane_slots.push_back(s);
            } else {
                stack.push_back(n.first + 1);
                stack.push_back(n.first);
            }
        }
        while (wide.lane_slots.size() % W != 0) wide.lane_slots.push_back(WideBvh<W>::no_slot);
        TRIPLA_ASSERT(lanes == tris[b]);
        return static_cast<std::uint32_t>(wide.pack_count() - first_pack);
    };
    const auto set_child = [&wide](std::uint32_t w, int i, const BvhNode& box,
                                   std::uint32_t child, std::uint32_t packs) {
        WideNode<W>& n = wide.nodes[w];
        n.lo_x[i] = box.lo.x;
        n.lo_y[i] = box.lo.y;
        n.lo_z[i] = box.lo.z;
        n.hi_x[i] = box.hi.x;
        n.hi_y[i] = box.hi.y;
        n.hi_z[i] = box.hi.z;
        n.child[i] = child;
        n.packs[i] = packs;
    };

    const std::uint32_t root = make_node();
    if (as_leaf[0]) {
        std::uint32_t first = 0;
        const std::uint32_t packs = emit_leaf(0, first);
        set_child(root, 0, bvh.nodes[0], first, packs);
        return wide;
    }
    struct Work {
        std::uint32_t binary, wide;
    };
    std::vector<Work> work{{0, root}};
    while (!work.empty()) {
        const Work job = work.back();
        work.pop_back();
        const ChildSet<W> set = open_children<W>(bvh, as_leaf, job.binary);
        for (int i = 0; i < set.size; ++i) {
            const std::uint32_t c = set.node[i];
            if (as_leaf[c]) {
                std::uint32_t first = 0;
                const std::uint32_t packs = emit_leaf(c, first);
                set_child(job.wide, i, bvh.nodes[c], first, packs);
            } else {
                const std::uint32_t w = make_node();
                set_child(job.wide, i, bvh.nodes[c], w, 0);
                work.push_back({c, w});
            }
        }
    }
    return wide;
}

template <int W>
WideSummary summarize_wide(const WideBvh<W>& wide, const WideCollapseOptions& options) {
    WideSummary s;
    if (wide.empty()) return s;
    const auto child_area = [&](const WideNode<W>& n, int i) {
        const Bounds3f b{{n.lo_x[i], n.lo_y[i], n.lo_z[i]}, {n.hi_x[i], n.hi_y[i], n.hi_z[i]}};
        return surface_area(static_cast<Bounds3d>(b));
    };
    Bounds3f root;
    const WideNode<W>& r = wide.nodes[0];
    for (int i = 0; i < W; ++i)
        if (r.packs[i] != WideNode<W>::empty_slot)
            root = bounds_union(root, Bounds3f{{r.lo_x[i], r.lo_y[i], r.lo_z[i]},
                                               {r.hi_x[i], r.hi_y[i], r.hi_z[i]}});
    const double root_area = surface_area(static_cast<Bounds3d>(root));
    double cost = options.node_cost * root_area;
    std::size_t children = 0;
    for (const WideNode<W>& n : wide.nodes) {
        ++s.nodes;
        for (int i = 0; i < W; ++i) {
            if (n.packs[i] == WideNode<W>::empty_slot) continue;
            ++children;
            const double a = child_area(n, i);
            if (n.packs[i] == 0) {
                cost += options.node_cost * a;
            } else {
                ++s.leaves;
                cost += options.pack_cost * a * n.packs[i];
            }
        }
    }
    s.packs = wide.pack_count();
    std::size_t filled = 0;
    for (const std::uint32_t slot : wide.lane_slots) filled += slot != WideBvh<W>::no_slot;
    s.mean_children = static_cast<double>(children) / static_cast<double>(s.nodes);
    s.mean_lanes_filled =
        s.packs ? static_cast<double>(filled) / static_cast<double>(s.packs) : 0.0;
    // A root of zero area (every triangle on one line) has no meaningful normalisation.
    s.sah_cost = root_area > 0.0 ? cost / root_area : 0.0;
    return s;
}

template WideBvh<4> collapse_wide<4>(const Bvh&, const WideCollapseOptions&);
template WideBvh<8> collapse_wide<8>(const Bvh&, const WideCollapseOptions&);
template WideSummary summarize_wide<4>(const WideBvh<4>&, const WideCollapseOptions&);
template WideSummary summarize_wide<8>(const WideBvh<8>&, const WideCollapseOptions&);

}  // namespace tripla
