#include "bvh/collapse_wide.h"

#include <limits>

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/parallel_invoke.h>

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

/// Subtrees of at least this many triangles are split into parallel tasks, in both passes;
/// below it a task is a few microseconds of work, near TBB's cost of spawning one.
constexpr std::uint32_t parallel_triangles = 4096;

/// The collapse's per-binary-node state. Written bottom-up (a node after everything below
/// it), read top-down.
struct CollapseState {
    const Bvh& bvh;
    std::vector<double> area;               ///< surface area of the node's box
    std::vector<std::uint32_t> tris;        ///< triangles below
    std::vector<double> cost;               ///< SAH cost as chosen, leaf or node
    std::vector<char> as_leaf;              ///< becomes one wide leaf (a run of packs)
    std::vector<std::uint32_t> wide_nodes;  ///< wide nodes its wide subtree takes (0 for a leaf)
    std::vector<std::uint32_t> packs;       ///< packs its wide subtree takes

    explicit CollapseState(const Bvh& b)
        : bvh(b), area(b.nodes.size()), tris(b.nodes.size()), cost(b.nodes.size()),
          as_leaf(b.nodes.size()), wide_nodes(b.nodes.size()), packs(b.nodes.size()) {}
};

/// Triangles below binary node b, from the slots of its leftmost and rightmost leaves: a
/// build_sah subtree holds one contiguous slot range. O(depth); only the parallel split
/// asks it, near the root, and only as a hint (the result never depends on it).
std::uint32_t slot_span(const Bvh& bvh, std::uint32_t b) {
    std::uint32_t lo = b, hi = b;
    while (!bvh.nodes[lo].is_leaf()) lo = bvh.nodes[lo].first;
    while (!bvh.nodes[hi].is_leaf()) hi = bvh.nodes[hi].first + 1;
    const std::uint32_t first = bvh.nodes[lo].first;
    const std::uint32_t end = bvh.nodes[hi].first + bvh.nodes[hi].count;
    return end > first ? end - first : 0;
}

/// Greedy opening (header comment): starting from b's two children, replace the inner child
/// of largest area that is not a chosen leaf by its two children, until W children. Ties go
/// to the lowest position, so the result depends on the Bvh alone.
template <int W>
ChildSet<W> open_children(const CollapseState& st, std::uint32_t b) {
    const Bvh& bvh = st.bvh;
    ChildSet<W> set;
    set.node[set.size++] = bvh.nodes[b].first;
    set.node[set.size++] = bvh.nodes[b].first + 1;
    while (set.size < W) {
        int best = -1;
        double best_area = -1.0;
        for (int i = 0; i < set.size; ++i) {
            const std::uint32_t x = set.node[i];
            if (bvh.nodes[x].is_leaf() || st.as_leaf[x]) continue;
            const double a = st.area[x];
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

template <int W>
constexpr std::uint32_t packs_for(std::uint32_t n) {
    return (n + W - 1) / W;
}

/// Bottom-up over the subtree of b: triangle count, SAH cost, the leaf decision, and the
/// wide nodes and packs of its wide subtree. A node reads only nodes below it, so the two
/// subtrees of a node are independent tasks and the result does not depend on the schedule.
template <int W>
void cost_subtree(CollapseState& st, const WideCollapseOptions& options, std::uint32_t b,
                  bool parallel) {
    const BvhNode& node = st.bvh.nodes[b];
    const double a = st.area[b];
    if (node.is_leaf()) {
        st.tris[b] = node.count;
        st.cost[b] = options.pack_cost * a * packs_for<W>(node.count);
        st.as_leaf[b] = 1;
        st.packs[b] = packs_for<W>(node.count);
        return;
    }
    const std::uint32_t left = node.first, right = node.first + 1;
    if (parallel && slot_span(st.bvh, b) >= parallel_triangles) {
        tbb::parallel_invoke([&] { cost_subtree<W>(st, options, left, true); },
                             [&] { cost_subtree<W>(st, options, right, true); });
    } else {
        cost_subtree<W>(st, options, left, false);
        cost_subtree<W>(st, options, right, false);
    }
    const std::uint32_t tris = st.tris[left] + st.tris[right];
    st.tris[b] = tris;
    const ChildSet<W> set = open_children<W>(st, b);
    double node_cost = options.node_cost * a;
    for (int i = 0; i < set.size; ++i) node_cost += st.cost[set.node[i]];
    const std::uint32_t max_leaf_tris = options.max_leaf_packs * static_cast<std::uint32_t>(W);
    const double leaf_cost = tris <= max_leaf_tris ? options.pack_cost * a * packs_for<W>(tris)
                                                   : std::numeric_limits<double>::infinity();
    const bool leaf = leaf_cost <= node_cost;
    st.as_leaf[b] = leaf;
    st.cost[b] = leaf ? leaf_cost : node_cost;
    if (leaf) {
        st.wide_nodes[b] = 0;
        st.packs[b] = packs_for<W>(tris);
        return;
    }
    std::uint32_t nodes = 1, packs = 0;
    for (int i = 0; i < set.size; ++i) {
        nodes += st.wide_nodes[set.node[i]];
        packs += st.packs[set.node[i]];
    }
    st.wide_nodes[b] = nodes;
    st.packs[b] = packs;
}

/// The wide tree's arrays, sized by the bottom-up pass and written top-down by disjoint
/// tasks at precomputed offsets.
template <int W>
struct Layout {
    const CollapseState& st;
    WideBvh<W>& wide;

    /// Lanes of the leaf made from binary node b, from pack `first_pack` on: its binary
    /// leaves' slots in depth-first order (left first), padded to whole packs.
    void emit_leaf(std::uint32_t b, std::uint32_t first_pack) const {
        std::uint32_t* lane = wide.lane_slots.data() + std::size_t{first_pack} * W;
        std::uint32_t stack[2 * bvh_max_depth + 2];
        int top = 0;
        stack[top++] = b;
        std::uint32_t lanes = 0;
        while (top > 0) {
            const BvhNode& n = st.bvh.nodes[stack[--top]];
            if (n.is_leaf()) {
                for (std::uint32_t s = n.first; s < n.first + n.count; ++s) lane[lanes++] = s;
            } else {
                stack[top++] = n.first + 1;
                stack[top++] = n.first;
            }
        }
        TRIPLA_ASSERT(lanes == st.tris[b]);
        for (; lanes % W != 0; ++lanes) lane[lanes] = WideBvh<W>::no_slot;
    }

    void set_child(std::uint32_t w, int i, const BvhNode& box, std::uint32_t child,
                   std::uint32_t packs) const {
        wide.nodes[w].set_child(i, box.lo, box.hi, child, packs);
    }

    /// Wide node w for the inner binary node b. Its inner children take the wide nodes
    /// [next_node, next_node + k) and its leaf children the packs from next_pack on, in child
    /// order; then the subtrees follow, the last child's first. That is the order of the
    /// sequential depth-first layout this replaced (a stack of nodes to expand, each node's
    /// children allocated when it is expanded), so the tree is the same bit for bit.
    void lay_out(std::uint32_t b, std::uint32_t w, std::uint32_t next_node,
                 std::uint32_t next_pack, bool parallel) const {
        WideNode<W>& node = wide.nodes[w];
        node.clear();
        const ChildSet<W> set = open_children<W>(st, b);
        struct Sub {
            std::uint32_t binary, wide, first_node, first_pack;
        };
        Sub subs[W];
        int inner = 0;
        for (int i = 0; i < set.size; ++i) {
            const std::uint32_t c = set.node[i];
            if (st.as_leaf[c]) {
                emit_leaf(c, next_pack);
                set_child(w, i, st.bvh.nodes[c], next_pack, st.packs[c]);
                next_pack += st.packs[c];
            } else {
                set_child(w, i, st.bvh.nodes[c], next_node, 0);
                subs[inner++] = {c, next_node++, 0, 0};
            }
        }
        for (int j = inner - 1; j >= 0; --j) {
            subs[j].first_node = next_node;
            subs[j].first_pack = next_pack;
            next_node += st.wide_nodes[subs[j].binary] - 1;
            next_pack += st.packs[subs[j].binary];
        }
        const auto expand = [&](const Sub& s, bool in_parallel) {
            lay_out(s.binary, s.wide, s.first_node, s.first_pack, in_parallel);
        };
        if (parallel && st.tris[b] >= parallel_triangles) {
            tbb::parallel_for(0, inner, [&](int j) {
                expand(subs[j], st.tris[subs[j].binary] >= parallel_triangles);
            });
        } else {
            for (int j = inner - 1; j >= 0; --j) expand(subs[j], false);
        }
    }
};

}  // namespace

template <int W>
WideBvh<W> collapse_wide(const Bvh& bvh, const WideCollapseOptions& options) {
    WideBvh<W> wide;
    if (bvh.empty()) return wide;
    const std::size_t n_nodes = bvh.nodes.size();
    CollapseState st(bvh);
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, n_nodes, 4096),
                      [&](const tbb::blocked_range<std::size_t>& r) {
                          for (std::size_t i = r.begin(); i < r.end(); ++i)
                              st.area[i] = surface_area(static_cast<Bounds3d>(bvh.nodes[i].bounds()));
                      });
    cost_subtree<W>(st, options, 0, true);

    const Layout<W> layout{st, wide};
    if (st.as_leaf[0]) {
        wide.nodes.resize(1);
        wide.lane_slots.resize(std::size_t{st.packs[0]} * W);
        wide.nodes[0].clear();
        layout.emit_leaf(0, 0);
        layout.set_child(0, 0, bvh.nodes[0], 0, st.packs[0]);
        return wide;
    }
    wide.nodes.resize(st.wide_nodes[0]);
    wide.lane_slots.resize(std::size_t{st.packs[0]} * W);
    layout.lay_out(0, 0, 1, 0, true);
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
