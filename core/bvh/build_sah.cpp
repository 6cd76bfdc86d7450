#include "bvh/build_sah.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/parallel_invoke.h>
#include <tbb/parallel_reduce.h>

#include <immintrin.h>
#if defined(__linux__)
#include <sys/mman.h>
#endif

#include <algorithm>
#include <array>
#include <atomic>
#include <limits>
#include <bit>
#include <chrono>
#include <cmath>
#include <cstring>
#include <new>
#include <optional>
#include <utility>
#include <stdexcept>
#include <vector>

#include "bvh/raw_array.h"
#include "bvh/sah_binning.h"
#include "bvh/presplit.h"
#include "bvh/sah_partition.h"
#include "bvh/sah_prim_ref.h"
#include "bvh/sah_spatial.h"
#include "bvh/sah_sweep.h"
#include "geom/triangle_geometry.h"
#include "io/elapsed.h"
#include "math/assert.h"

namespace tripla {
namespace {

using namespace detail::sah;

std::uint32_t ceil_log2(std::uint32_t n) noexcept {
    return n <= 1 ? 0u : static_cast<std::uint32_t>(std::bit_width(n - 1));
}

class Builder {
public:
    /// `refs` holds the input and receives the refs in leaf order; `spare` is as long and
    /// takes the other side of each binned partition (ping-pong buffers).
    /// `subtree_nodes` is as long as `slots` and receives, per used slot, the node count of
    /// its subtree (compact() places the subtrees in parallel by it).
    /// With spatial splits (`triangles` non-empty, the refs' ids indexing it), the ref
    /// arrays hold `capacity` refs and the root's range owns all of them: each range
    /// [begin, end) owns [begin, cap_end), and the slack cap_end - end is what spatial splits
    /// below it may add (Stich et al. 2009, sec. 4.4: a reference budget). Splits hand the
    /// slack to the children in proportion to their references; a child's range starts at
    /// the parent's begin plus the capacity of the children before it. Without them,
    /// cap_end == end everywhere and the tree is the one built before they existed.
    Builder(const SahBuildOptions& options, PrimRef* refs, PrimRef* spare, BvhNode* slots,
            std::uint32_t* subtree_nodes, std::span<const Triangle> triangles = {},
            double root_half_area = 0.0)
        : options_(options), refs_(refs), spare_(spare), slots_(slots),
          subtree_nodes_(subtree_nodes), triangles_(triangles),
          min_overlap_(static_cast<double>(options.spatial_alpha) * root_half_area) {}

    /// Builds the subtree of `node` over refs [begin, end). Its descendants take the slots
    /// [desc_base, desc_base + 2 (end - begin) - 2): a subtree over n primitives has at most
    /// 2n - 1 nodes, so every range owns its slots and no two tasks share one.
    /// `known` holds the range's bounds when the parent already has them (binned splits
    /// get the boxes from the bins and the centroid bounds from the partition pass, which
    /// saves one pass over the primitives per level); otherwise they are computed here.
    /// `src` (refs_ or spare_) holds the range's refs; leaves are always written to refs_.
    /// Returns the number of nodes of the subtree (compact() allocates exactly that).
    /// `cap_end` (0: end) ends the refs the range owns (see the constructor); its
    /// descendants' slots are [desc_base, desc_base + 2 (cap_end - begin) - 2).
    std::uint32_t build(std::uint32_t node, std::uint32_t desc_base, std::uint32_t begin,
               std::uint32_t end, std::uint32_t depth, PrimRef* src,
               const RangeBounds* known = nullptr, std::uint32_t cap_end = 0) {
        const std::uint32_t n = end - begin;
        if (cap_end < end) cap_end = end;
        const RangeBounds rb = known ? *known : range_bounds(src, begin, end);
        BvhNode& out = slots_[node];
        out.lo = lanes3(rb.box.lo);
        out.hi = lanes3(rb.box.hi);
        if (n == 1) return make_leaf(out, begin, n, src);

        // Depth guard: a balanced split from here needs ceil_log2(n) more levels.
        const bool forced = depth + ceil_log2(n) >= bvh_max_depth;
        std::uint32_t mid = begin;
        bool split = false;
        PrimRef* dst = src;  // where the children's refs are
        std::optional<RangeBounds> left_bounds, right_bounds;
        // The right child's refs start at right_begin and end at right_end; both children
        // own their capacity (left: [begin, right_begin), right: [right_begin, cap_end)).
        std::uint32_t right_begin = 0, right_end = end;
        if (!forced) {
            // A node with no more primitives than bins is swept exactly: n - 1 candidate
            // splits per axis instead of bins - 1, so the sweep is both exact and cheaper.
            // Its children are smaller, so the whole subtree is swept.
            if (n <= options_.sweep_below || n <= static_cast<std::uint32_t>(options_.bins))
                return build_swept(node, desc_base, begin, end, depth, src, rb.box);
            const Binner binner(to_bounds(rb.centroids), options_.bins);
            BinSet bins(binner.bins);
            fill_bins(src, begin, end, binner, bins);
            const Split best = best_binned_split(bins, binner);
            // Leaf iff C_tri n <= C_trav + C_tri w / A (Wald 2007, eq. (2)), multiplied by A
            // so that a zero-area node (all triangles on one line) needs no division (A and w
            // are both half areas; the factor 2 cancels exactly).
            const double a = half_area(rb.box);
            const double leaf_cost = static_cast<double>(options_.triangle_cost) * n * a;
            const bool leaf_ok = n <= options_.max_leaf_size;
            // A spatial split is tried only where the object split's children overlap by
            // more than spatial_alpha of the root's area (Stich et al. 2009, sec. 4.5, their
            // lambda > alpha SA(root)), and only with slack left for the pieces.
            SpatialSplit spatial;
            if (!triangles_.empty() && cap_end > end && best.found &&
                half_area_of_overlap(best.left_box, best.right_box) > min_overlap_) {
                const SpatialGrid grid(to_bounds(rb.box), options_.bins);
                SpatialBins sbins(grid.bins);
                fill_spatial_bins(triangles_, src, begin, end, grid, sbins);
                spatial = best_spatial_split(sbins, grid);
                if (spatial.found && !(spatial.weighted < best.weighted)) spatial.found = false;
            }
            const double best_weighted = spatial.found ? spatial.weighted : best.weighted;
            const double split_cost = static_cast<double>(options_.traversal_cost) * a +
                                      static_cast<double>(options_.triangle_cost) * best_weighted;
            if (leaf_ok && (!best.found || leaf_cost <= split_cost))
                return make_leaf(out, begin, n, src);
            if (spatial.found && split_spatially(spatial, begin, end, cap_end, src, mid, right_begin, right_end)) {
                split = true;
                dst = other(src);
                spatial_splits_.fetch_add(1, std::memory_order_relaxed);
            } else if (best.found) {
                split = true;
                dst = other(src);
                mid = begin + best.left_count;
                right_begin = begin + share_of_capacity(best.left_count, n, cap_end - begin);
                right_end = right_begin + (n - best.left_count);
                const Bounds3f cb = to_bounds(rb.centroids);
                const float threshold = first_of_bin(binner, best.axis, best.position,
                                                     cb.lo[best.axis], cb.hi[best.axis]);
                const auto [left_c, right_c] =
                    partition(src + begin, src + end, dst + begin, dst + right_begin, best.axis, threshold, dst + mid);
                left_bounds = RangeBounds{best.left_box, left_c};
                right_bounds = RangeBounds{best.right_box, right_c};
            }
        }
        if (!split) {
            if (n <= options_.max_leaf_size) return make_leaf(out, begin, n, src);
            // Object median on the widest centroid axis: halves n, so the depth stays within
            // bvh_max_depth and coincident centroids terminate —
            // tests/unit/bvh/build_sah_test.cpp, CoincidentCentroidsKeepDepthBounded.
            // (The right child keeps all the slack.)
            mid = begin + n / 2;
            right_begin = mid;
            right_end = end;
            const int axis = max_extent_axis(to_bounds(rb.centroids));
            std::nth_element(src + begin, src + mid, src + end, CentroidLess{axis});
            median_splits_.fetch_add(1, std::memory_order_relaxed);
        }
        TRIPLA_ASSERT(mid > begin && right_begin >= mid && right_end > right_begin && right_end <= cap_end);
        const std::uint32_t left = desc_base;
        out.first = left;
        out.count = 0;
        const std::uint32_t left_desc = desc_base + 2;
        const std::uint32_t right_desc = left_desc + 2 * (right_begin - begin) - 2;
        const RangeBounds* lb = left_bounds ? &*left_bounds : nullptr;
        const RangeBounds* rbp = right_bounds ? &*right_bounds : nullptr;
        std::uint32_t left_nodes = 0, right_nodes = 0;
        const auto build_left = [&] {
            left_nodes = build(left, left_desc, begin, mid, depth + 1, dst, lb, right_begin);
        };
        const auto build_right = [&] {
            right_nodes = build(left + 1, right_desc, right_begin, right_end, depth + 1, dst, rbp, cap_end);
        };
        if (n >= options_.task_min) {
            tbb::parallel_invoke(build_left, build_right);
        } else {
            build_left();
            build_right();
        }
        return subtree_nodes_[node] = 1 + left_nodes + right_nodes;
    }

    /// Builds the exact-sweep subtree over refs [begin, end) (box known). The centroid keys
    /// are computed and the three axis orders sorted once, here; below, each split keeps
    /// them sorted by partitioning the two other orders stably by side (the presorted sweep
    /// of Wald 2007, sec. 2), and the refs move once, when a leaf is written. Re-keying and
    /// re-sorting the three axes at every node of the subtree instead costs 23 % of the build
    /// on stanford-dragon. Same splits, leaves and leaf order as sweeping each node
    /// on its own (a node's refs are in its parent's split-axis order, a leaf's in its own).
    std::uint32_t build_swept(std::uint32_t node, std::uint32_t desc_base, std::uint32_t begin,
                     std::uint32_t end, std::uint32_t depth, const PrimRef* src,
                     const Box4& box) {
        const std::uint32_t n = end - begin;
        // Small subtrees (the common case: n <= bins) keep everything on the stack; raw
        // storage, since value-initialising the arrays was a visible share of small sweeps.
        constexpr std::uint32_t stack_n = 64;
        alignas(PrimRef) unsigned char loc_local[stack_n * sizeof(PrimRef)];
        std::uint64_t key_local[3 * stack_n];
        std::uint32_t ord_local[3 * stack_n], tmp_local[stack_n];
        std::uint8_t left_local[stack_n];
        double area_local[4 * stack_n];
        double prim_area_local[stack_n];
        alignas(Box4d) unsigned char wide_local[stack_n * sizeof(Box4d)];
        std::vector<PrimRef> loc_heap;
        std::vector<std::uint64_t> key_heap;
        std::vector<std::uint32_t> ord_heap, tmp_heap;
        std::vector<std::uint8_t> left_heap;
        std::vector<double> area_heap, prim_area_heap;
        std::vector<Box4d> wide_heap;
        const bool small = n <= stack_n;
        if (!small) {
            loc_heap.resize(n);
            key_heap.resize(3 * std::size_t{n});
            ord_heap.resize(3 * std::size_t{n});
            tmp_heap.resize(n);
            left_heap.resize(n);
            area_heap.resize(4 * std::size_t{n});
            prim_area_heap.resize(n);
            wide_heap.resize(n);
        }
        auto* loc = small ? reinterpret_cast<PrimRef*>(loc_local) : loc_heap.data();
        std::uint64_t* key = small ? key_local : key_heap.data();
        std::uint32_t* ord = small ? ord_local : ord_heap.data();
        std::memcpy(loc, src + begin, n * sizeof(PrimRef));
        double* prim_area = small ? prim_area_local : prim_area_heap.data();
        auto* wide = small ? reinterpret_cast<Box4d*>(wide_local) : wide_heap.data();
        for (std::uint32_t i = 0; i < n; ++i) {
            wide[i] = widen(load_box(loc[i]));
            prim_area[i] = half_area(wide[i]);
            const Vec3f c = ref_centroid(loc[i]);
            for (int a = 0; a < 3; ++a) key[a * n + i] = sweep_key(c[a], loc[i].id);
        }
        for (int a = 0; a < 3; ++a) {
            const std::uint64_t* k = key + a * n;
            std::uint32_t* o = ord + a * n;
            const auto less = [k](std::uint32_t x, std::uint32_t y) { return k[x] < k[y]; };
            constexpr std::uint32_t rank_sort_max = 32;
            if (n <= rank_sort_max) {
                // Rank sort: each key's rank is the number of smaller keys, so o[rank] = i
                // places it. Branch-free and vectorised, where an insertion sort mispredicts
                // the exit of every inner loop; the rank sort makes the whole build 1.03-1.06x
                // faster on the four fetched meshes (1 thread, 15 alternated build pairs in
                // one process, median time ratio). Equal keys (a repeated id from the boxes
                // overload at one centroid) would share a rank and leave a hole: then the
                // stable sort below gives an insertion sort's order. 32 is chosen, not tuned
                // (swept subtrees have <= bins = 16 primitives).
                constexpr std::uint32_t hole = ~0u;
                for (std::uint32_t i = 0; i < n; ++i) o[i] = hole;
                for (std::uint32_t i = 0; i < n; ++i) {
                    const std::uint64_t ki = k[i];
                    std::uint32_t rank = 0;
                    for (std::uint32_t j = 0; j < n; ++j) rank += k[j] < ki ? 1u : 0u;
                    o[rank] = i;
                }
                std::uint32_t holes = 0;
                for (std::uint32_t i = 0; i < n; ++i) holes |= o[i] == hole ? 1u : 0u;
                if (holes != 0) {
                    for (std::uint32_t i = 0; i < n; ++i) o[i] = i;
                    std::stable_sort(o, o + n, less);
                }
            } else {
                for (std::uint32_t i = 0; i < n; ++i) o[i] = i;
                std::sort(o, o + n, less);
            }
        }
        const SweepState st{begin,
                            loc,
                            wide,
                            {ord, ord + n, ord + 2 * n},
                            small ? left_local : left_heap.data(),
                            small ? tmp_local : tmp_heap.data(),
                            small ? area_local : area_heap.data(),
                            prim_area};
        return sweep_node(st, node, desc_base, 0, n, depth, box, 2);
    }

    /// One node [s, e) of a sweep subtree; `order_axis` is the axis whose order the original
    /// per-node sweep would have left the refs in (the parent's split axis).
    std::uint32_t sweep_node(const SweepState& st, std::uint32_t node, std::uint32_t desc_base,
                    std::uint32_t s, std::uint32_t e, std::uint32_t depth, const Box4& box,
                    int order_axis) {
        const std::uint32_t n = e - s;
        BvhNode& out = slots_[node];
        out.lo = lanes3(box.lo);
        out.hi = lanes3(box.hi);
        const auto place = [&](int axis) {
            const std::uint32_t* o = st.ord[axis] + s;
            PrimRef* dst = refs_ + st.begin + s;
            for (std::uint32_t i = 0; i < n; ++i) dst[i] = st.loc[o[i]];
        };
        if (n == 1) {
            place(0);
            return make_leaf(out, st.begin + s, 1, refs_);
        }
        if (depth + ceil_log2(n) >= bvh_max_depth) {
            // The depth guard's median split lives in build(); it gets the refs in the
            // order it would have seen without the presorting.
            place(order_axis);
            return build(node, desc_base, st.begin + s, st.begin + e, depth, refs_);
        }
        Split best = best_sweep_split(st, s, e);
        // The leaf test of build() (Wald 2007, eq. (2), multiplied by A).
        const double a = half_area(box);
        const double leaf_cost = static_cast<double>(options_.triangle_cost) * n * a;
        const double split_cost = static_cast<double>(options_.traversal_cost) * a +
                                  static_cast<double>(options_.triangle_cost) * best.weighted;
        if (n <= options_.max_leaf_size && leaf_cost <= split_cost) {
            place(best.axis);
            return make_leaf(out, st.begin + s, n, refs_);
        }
        const int axis = best.axis;
        const auto m = static_cast<std::uint32_t>(best.position);
        const std::uint32_t* ob = st.ord[axis] + s;
        for (std::uint32_t i = 0; i < m; ++i) {
            st.on_left[ob[i]] = 1;
            best.left_box = grow(best.left_box, load_box(st.loc[ob[i]]));
        }
        for (std::uint32_t i = m; i < n; ++i) {
            st.on_left[ob[i]] = 0;
            best.right_box = grow(best.right_box, load_box(st.loc[ob[i]]));
        }
        // Stable partition of the other two orders, branch-free: a left entry moves down to
        // slot l <= i (already read), a right one goes to tmp, which then follows the lefts.
        std::uint32_t* tmp = st.tmp + s;
        for (int other = 0; other < 3; ++other) {
            if (other == axis) continue;
            std::uint32_t* o = st.ord[other] + s;
            std::uint32_t l = 0, r = 0;
            for (std::uint32_t i = 0; i < n; ++i) {
                const std::uint32_t x = o[i];
                const std::uint32_t left = st.on_left[x];
                o[l] = x;
                tmp[r] = x;
                l += left;
                r += 1 - left;
            }
            std::memcpy(o + m, tmp, (n - m) * sizeof(std::uint32_t));
        }
        const std::uint32_t left = desc_base;
        out.first = left;
        out.count = 0;
        const std::uint32_t left_desc = desc_base + 2;
        const std::uint32_t right_desc = left_desc + 2 * m - 2;
        const Box4 left_box = best.left_box, right_box = best.right_box;
        std::uint32_t left_nodes = 0, right_nodes = 0;
        const auto build_left = [&] {
            left_nodes = sweep_node(st, left, left_desc, s, s + m, depth + 1, left_box, axis);
        };
        const auto build_right = [&] {
            right_nodes = sweep_node(st, left + 1, right_desc, s + m, e, depth + 1, right_box, axis);
        };
        if (n >= options_.task_min) {
            tbb::parallel_invoke(build_left, build_right);
        } else {
            build_left();
            build_right();
        }
        return subtree_nodes_[node] = 1 + left_nodes + right_nodes;
    }

    std::size_t median_splits() const noexcept { return median_splits_.load(); }
    std::size_t spatial_splits() const noexcept { return spatial_splits_.load(); }

private:
    /// The capacity of a child with `count` of the parent's `n` refs: its refs plus its
    /// share of the slack, rounded down (so the other child's share is at least its own).
    static std::uint32_t share_of_capacity(std::uint32_t count, std::uint32_t n, std::uint32_t capacity) noexcept {
        const std::uint64_t slack = capacity - n;
        return count + static_cast<std::uint32_t>(slack * count / n);
    }

    static double half_area_of_overlap(const Box4& a, const Box4& b) noexcept {
        const Box4 o{_mm_max_ps(a.lo, b.lo), _mm_min_ps(a.hi, b.hi)};
        alignas(16) float lo[4], hi[4];
        _mm_store_ps(lo, o.lo);
        _mm_store_ps(hi, o.hi);
        for (int k = 0; k < 3; ++k)
            if (!(lo[k] <= hi[k])) return 0.0;
        return half_area(o);
    }

    /// Partitions [begin, end) of `src` at `split` into the other buffer: the left refs from
    /// begin (ending at mid), the right ones from right_begin (ending at right_end), with
    /// the slack left after the pieces shared between the two. False (nothing changed) when
    /// the pieces would not fit the range's capacity or a side would be empty.
    bool split_spatially(const SpatialSplit& split, std::uint32_t begin, std::uint32_t end, std::uint32_t cap_end,
                         const PrimRef* src, std::uint32_t& mid, std::uint32_t& right_begin,
                         std::uint32_t& right_end) {
        std::vector<PrimRef> left, right;
        if (!spatial_partition(triangles_, src, begin, end, split, left, right)) return false;
        const std::size_t total = left.size() + right.size();
        if (total > cap_end - begin) return false;
        const auto nl = static_cast<std::uint32_t>(left.size()), nr = static_cast<std::uint32_t>(right.size());
        const auto count = static_cast<std::uint32_t>(total);
        // The slack after the split, shared as share_of_capacity shares it.
        const std::uint32_t capacity = cap_end - begin;
        const std::uint32_t left_capacity = nl + static_cast<std::uint32_t>(
                                                     std::uint64_t{capacity - count} * nl / count);
        PrimRef* dst = other(src);
        mid = begin + nl;
        right_begin = begin + left_capacity;
        right_end = right_begin + nr;
        std::memcpy(dst + begin, left.data(), nl * sizeof(PrimRef));
        std::memcpy(dst + right_begin, right.data(), nr * sizeof(PrimRef));
        return true;
    }

    /// A leaf over [begin, begin + n); its refs are copied to refs_ if `src` is the spare.
    std::uint32_t make_leaf(BvhNode& out, std::uint32_t begin, std::uint32_t n,
                            const PrimRef* src) noexcept {
        if (src != refs_) std::memcpy(refs_ + begin, src + begin, n * sizeof(PrimRef));
        out.first = begin;
        out.count = n;
        subtree_nodes_[&out - slots_] = 1;
        return 1;
    }

    PrimRef* other(const PrimRef* src) const noexcept { return src == refs_ ? spare_ : refs_; }

    const SahBuildOptions& options_;
    PrimRef* refs_;
    PrimRef* spare_;
    BvhNode* slots_;
    std::uint32_t* subtree_nodes_;
    std::span<const Triangle> triangles_;  ///< empty: no spatial splits
    double min_overlap_ = 0.0;
    std::atomic<std::size_t> median_splits_{0};
    std::atomic<std::size_t> spatial_splits_{0};
};

/// Copies the used slots into depth-first order of sibling pairs after the root and one
/// padding node (bvh.h layout): the pair of a node's children first, then the left child's
/// descendants, then the right child's. `subtree_nodes[slot]` (from Builder) sizes each
/// region, so the two subtrees of a large node are copied by parallel tasks into regions
/// known in advance; the layout is the depth-first one whatever the schedule.
void compact_into(const BvhNode* slots, const std::uint32_t* subtree_nodes, BvhNode* nodes,
                  std::uint32_t out, std::uint32_t slot, std::uint32_t region,
                  std::uint32_t task_min) {
    for (;;) {
        const BvhNode& s = slots[slot];
        if (s.is_leaf()) return;
        const std::uint32_t left = s.first, right = s.first + 1;
        nodes[out].first = region;
        nodes[region] = slots[left];
        nodes[region + 1] = slots[right];
        const std::uint32_t left_region = region + 2;
        const std::uint32_t right_region = left_region + subtree_nodes[left] - 1;
        if (subtree_nodes[slot] >= 2 * task_min) {
            tbb::parallel_invoke(
                [&] { compact_into(slots, subtree_nodes, nodes, region, left, left_region, task_min); },
                [&] { compact_into(slots, subtree_nodes, nodes, region + 1, right, right_region, task_min); });
            return;
        }
        compact_into(slots, subtree_nodes, nodes, region, left, left_region, task_min);
        out = region + 1;  // the right subtree in this loop: no recursion for it
        slot = right;
        region = right_region;
    }
}

CacheAlignedVector<BvhNode> compact(const BvhNode* slots, const std::uint32_t* subtree_nodes,
                                    std::uint32_t node_count, std::uint32_t task_min) {
    CacheAlignedVector<BvhNode> nodes(std::size_t{node_count} + 1);
    nodes[0] = slots[0];
    nodes[1] = BvhNode{{0, 0, 0}, 0, {0, 0, 0}, 0};
    compact_into(slots, subtree_nodes, nodes.data(), 0, 0, 2, task_min);
    return nodes;
}

void remove_repeats_in_leaves(Bvh& bvh);

/// Builds over refs[0, n) (the array is reordered into leaf order). With `triangles` (the
/// refs' ids index it) and options.spatial_splits > 0, spatial splits may add up to
/// spatial_splits x n references; each leaf then keeps one lane per triangle.
Bvh build_from_refs(PrimRef* refs, std::size_t count, const SahBuildOptions& options,
                    SahBuildReport* report, std::span<const Triangle> triangles = {}) {
    if (options.bins < 2 || options.bins > max_bins)
        throw std::invalid_argument("SahBuildOptions::bins must be in [2, 64]");
    if (options.max_leaf_size < 1) throw std::invalid_argument("max_leaf_size must be >= 1");
    if (count >= (std::size_t{1} << 31))
        throw std::invalid_argument("BVH: more than 2^31 triangles");
    Bvh bvh;
    if (count == 0) return bvh;
    const auto n = static_cast<std::uint32_t>(count);
    const bool spatial = !triangles.empty() && options.spatial_splits > 0.0f;
    if (options.spatial_splits < 0.0f || !(options.spatial_splits <= 4.0f))
        throw std::invalid_argument("SahBuildOptions::spatial_splits must be in [0, 4]");
    // With spatial splits the refs live in a buffer of the budget's capacity (zeroed: the
    // ranges' unused tails are read by the tri_ids copy below, never by a leaf).
    const std::size_t capacity =
        spatial ? std::min<std::size_t>(count + static_cast<std::size_t>(static_cast<double>(options.spatial_splits) *
                                                                         static_cast<double>(count)),
                                        (std::size_t{1} << 31) - 1)
                : count;
    std::vector<PrimRef> wide_refs;
    if (spatial) {
        wide_refs.resize(capacity);
        std::memcpy(wide_refs.data(), refs, count * sizeof(PrimRef));
        refs = wide_refs.data();
    }
    const auto cap = static_cast<std::uint32_t>(capacity);
    // Uninitialised: only the used slots are written and read, and the spare refs are
    // written before they are read.
    const RawArray<BvhNode> slots(2 * std::size_t{cap});
    const RawArray<PrimRef> spare(cap);
    const RawArray<std::uint32_t> subtree_nodes(2 * std::size_t{cap});
    const double root_area = spatial ? half_area(range_bounds(refs, 0, n).box) : 0.0;
    Builder builder(options, refs, spare.get(), slots.get(), subtree_nodes.get(),
                    spatial ? triangles : std::span<const Triangle>{}, root_area);
    const std::uint32_t node_count = builder.build(0, 2, 0, n, 0, refs, nullptr, cap);
    bvh.nodes = compact(slots.get(), subtree_nodes.get(), node_count, std::max(options.task_min, 2u));
    if (spatial) {
        bvh.tri_ids.resize(capacity);
        for (std::size_t i = 0; i < capacity; ++i) bvh.tri_ids[i] = refs[i].id;
        remove_repeats_in_leaves(bvh);
        if (report) {
            report->median_splits = builder.median_splits();
            report->spatial_splits = builder.spatial_splits();
        }
        return bvh;
    }
    bvh.tri_ids.resize(n);
    tbb::parallel_for(tbb::blocked_range<std::uint32_t>(0, n, reduce_grain),
                      [&](const tbb::blocked_range<std::uint32_t>& r) {
                          for (std::uint32_t i = r.begin(); i < r.end(); ++i) bvh.tri_ids[i] = refs[i].id;
                      });
    if (report) report->median_splits = builder.median_splits();
    return bvh;
}

/// Pre-split (or spatially split) references of one triangle that fell into the same leaf
/// are one lane there: each leaf keeps the first occurrence of each id (leaves hold at most
/// max_leaf_size), and tri_ids is rewritten without the repeats, leaves in node order.
void remove_repeats_in_leaves(Bvh& bvh) {
    std::vector<std::uint32_t> ids;
    ids.reserve(bvh.tri_ids.size());
    for (std::size_t i = 0; i < bvh.nodes.size(); ++i) {
        BvhNode& node = bvh.nodes[i];
        if (i == 1 || !node.is_leaf()) continue;  // nodes[1] is padding (bvh.h)
        const std::size_t first = ids.size();
        for (std::uint32_t k = node.first; k < node.first + node.count; ++k) {
            const std::uint32_t id = bvh.tri_ids[k];
            if (std::find(ids.begin() + static_cast<std::ptrdiff_t>(first), ids.end(), id) == ids.end())
                ids.push_back(id);
        }
        node.first = static_cast<std::uint32_t>(first);
        node.count = static_cast<std::uint32_t>(ids.size() - first);
    }
    bvh.tri_ids = std::move(ids);
}

}  // namespace

Bvh build_sah(std::span<const Bounds3f> boxes, std::span<const std::uint32_t> ids,
              const SahBuildOptions& options, SahBuildReport* report) {
    const auto start = std::chrono::steady_clock::now();
    if (boxes.size() != ids.size()) throw std::invalid_argument("build_sah: boxes != ids");
    const RawArray<PrimRef> refs(boxes.size());
    for (std::size_t i = 0; i < boxes.size(); ++i) {
        TRIPLA_ASSERT(!is_empty(boxes[i]) && is_finite(boxes[i].lo) && is_finite(boxes[i].hi));
        refs.get()[i] = PrimRef{boxes[i].lo, ids[i], boxes[i].hi, 0};
    }
    if (report) *report = SahBuildReport{0.0, ms_since(start), boxes.size(), 0, 0, boxes.size()};
    Bvh bvh = build_from_refs(refs.get(), boxes.size(), options, report);
    if (report) report->build_ms = ms_since(start);
    return bvh;
}

Bvh build_sah(std::span<const Triangle> triangles, const SahBuildOptions& options,
              SahBuildReport* report) {
    const auto start = std::chrono::steady_clock::now();
    const std::size_t n = triangles.size();
    // The degeneracy test may fall back to exact arithmetic, so it runs in parallel; the
    // compaction after it is sequential and keeps primID order.
    std::vector<std::uint8_t> keep(n);
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, n, reduce_grain),
                      [&](const tbb::blocked_range<std::size_t>& r) {
                          for (std::size_t i = r.begin(); i < r.end(); ++i) {
                              const Triangle& t = triangles[i];
                              keep[i] = surely_non_degenerate(t.v0, t.v1, t.v2) ||
                                        triangle_geometry(t.v0, t.v1, t.v2).has_value();
                          }
                      });
    const RawArray<PrimRef> refs(n);
    std::size_t kept = 0;
    for (std::size_t i = 0; i < n; ++i) {
        if (!keep[i]) continue;
        const Triangle& t = triangles[i];
        const Bounds3f box = bounds_union(Bounds3f{t.v0}, bounds_union(Bounds3f{t.v1},
                                                                        Bounds3f{t.v2}));
        refs.get()[kept++] = PrimRef{box.lo, static_cast<std::uint32_t>(i), box.hi, 0};
    }
    if (report) *report = SahBuildReport{0.0, ms_since(start), n, n - kept, 0, kept};
    if (!(options.presplit > 0.0f)) {
        Bvh bvh = build_from_refs(refs.get(), kept, options, report, triangles);
        if (report) report->build_ms = ms_since(start);
        return bvh;
    }
    const auto split_start = std::chrono::steady_clock::now();
    std::vector<PrimRef> split = presplit(triangles, std::span<const PrimRef>(refs.get(), kept), options.presplit);
    if (report) {
        report->presplit_ms = ms_since(split_start);
        report->references = split.size();
    }
    Bvh bvh = build_from_refs(split.data(), split.size(), options, report, triangles);
    if (!(options.spatial_splits > 0.0f)) remove_repeats_in_leaves(bvh);
    if (report) report->build_ms = ms_since(start);
    return bvh;
}

}  // namespace tripla
