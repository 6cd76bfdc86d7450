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
#include "bvh/sah_sweep.h"
#include "geom/triangle_geometry.h"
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
    Builder(const SahBuildOptions& options, PrimRef* refs, PrimRef* spare, BvhNode* slots,
            std::uint32_t* subtree_nodes)
        : options_(options), refs_(refs), spare_(spare), slots_(slots),
          subtree_nodes_(subtree_nodes) {}

    /// Builds the subtree of `node` over refs [begin, end). Its descendants take the slots
    /// [desc_base, desc_base + 2 (end - begin) - 2): a subtree over n primitives has at most
    /// 2n - 1 nodes, so every range owns its slots and no two tasks share one.
    /// `known` holds the range's bounds when the parent already has them (binned splits
    /// get the boxes from the bins and the centroid bounds from the partition pass, which
    /// saves one pass over the primitives per level); otherwise they are computed here.
    /// `src` (refs_ or spare_) holds the range's refs; leaves are always written to refs_.
    /// Returns the number of nodes of the subtree (compact() allocates exactly that).
    std::uint32_t build(std::uint32_t node, std::uint32_t desc_base, std::uint32_t begin,
               std::uint32_t end, std::uint32_t depth, PrimRef* src,
               const RangeBounds* known = nullptr) {
        const std::uint32_t n = end - begin;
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
            const double split_cost = static_cast<double>(options_.traversal_cost) * a +
                                      static_cast<double>(options_.triangle_cost) * best.weighted;
            const bool leaf_ok = n <= options_.max_leaf_size;
            if (leaf_ok && (!best.found || leaf_cost <= split_cost))
                return make_leaf(out, begin, n, src);
            if (best.found) {
                split = true;
                dst = other(src);
                mid = begin + best.left_count;
                const Bounds3f cb = to_bounds(rb.centroids);
                const float threshold = first_of_bin(binner, best.axis, best.position,
                                                     cb.lo[best.axis], cb.hi[best.axis]);
                const auto [left_c, right_c] =
                    partition(src + begin, src + end, dst + begin, dst + mid, best.axis, threshold);
                left_bounds = RangeBounds{best.left_box, left_c};
                right_bounds = RangeBounds{best.right_box, right_c};
            }
        }
        if (!split) {
            if (n <= options_.max_leaf_size) return make_leaf(out, begin, n, src);
            // Object median on the widest centroid axis: halves n, so the depth stays within
            // bvh_max_depth and coincident centroids terminate —
            // tests/unit/bvh/build_sah_test.cpp, CoincidentCentroidsKeepDepthBounded.
            mid = begin + n / 2;
            const int axis = max_extent_axis(to_bounds(rb.centroids));
            std::nth_element(src + begin, src + mid, src + end, CentroidLess{axis});
            median_splits_.fetch_add(1, std::memory_order_relaxed);
        }
        TRIPLA_ASSERT(mid > begin && mid < end);
        const std::uint32_t left = desc_base;
        out.first = left;
        out.count = 0;
        const std::uint32_t left_desc = desc_base + 2;
        const std::uint32_t right_desc = left_desc + 2 * (mid - begin) - 2;
        const RangeBounds* lb = left_bounds ? &*left_bounds : nullptr;
        const RangeBounds* rbp = right_bounds ? &*right_bounds : nullptr;
        std::uint32_t left_nodes = 0, right_nodes = 0;
        if (n >= options_.task_min) {
            tbb::parallel_invoke(
                [&] { left_nodes = build(left, left_desc, begin, mid, depth + 1, dst, lb); },
                [&] {
                    right_nodes = build(left + 1, right_desc, mid, end, depth + 1, dst, rbp);
                });
        } else {
            left_nodes = build(left, left_desc, begin, mid, depth + 1, dst, lb);
            right_nodes = build(left + 1, right_desc, mid, end, depth + 1, dst, rbp);
        }
        return subtree_nodes_[node] = 1 + left_nodes + right_nodes;
    }

    /// Builds the exact-sweep subtree over refs [begin, end) (box known). The centroid keys
    /// are computed and the three axis orders sorted once, here; below, each split keeps
    /// them sorted by partitioning the two other orders stably by side (the presorted sweep
    /// of Wald 2007, sec. 2), and the refs move once, when a leaf is written. This replaced
    /// re-keying and re-sorting the three axes at every node of the subtree, which was 23 % of
    /// the build on stanford-dragon. Same splits, leaves and leaf order as sweeping each node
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
                // places it. Branch-free and vectorised, where the insertion sort it replaced
                // mispredicted the exit of every inner loop: whole build 1.03-1.06x faster on
                // the four fetched meshes (1 thread, 15 alternated build pairs in one process,
                // median time ratio). Equal keys (a repeated id from the boxes overload at
                // one centroid) would share a rank and leave a hole: then the stable sort
                // below gives the insertion sort's order. 32 is the insertion sort's old
                // bound, chosen, not tuned (swept subtrees have <= bins = 16 primitives).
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

private:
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
    std::atomic<std::size_t> median_splits_{0};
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

/// Builds over refs[0, n) (the array is reordered into leaf order).
Bvh build_from_refs(PrimRef* refs, std::size_t count, const SahBuildOptions& options,
                    SahBuildReport* report) {
    if (options.bins < 2 || options.bins > max_bins)
        throw std::invalid_argument("SahBuildOptions::bins must be in [2, 64]");
    if (options.max_leaf_size < 1) throw std::invalid_argument("max_leaf_size must be >= 1");
    if (count >= (std::size_t{1} << 31))
        throw std::invalid_argument("BVH: more than 2^31 triangles");
    Bvh bvh;
    if (count == 0) return bvh;
    const auto n = static_cast<std::uint32_t>(count);
    // Uninitialised: only the used slots are written and read, and the spare refs are
    // written before they are read.
    const RawArray<BvhNode> slots(2 * std::size_t{n});
    const RawArray<PrimRef> spare(n);
    const RawArray<std::uint32_t> subtree_nodes(2 * std::size_t{n});
    Builder builder(options, refs, spare.get(), slots.get(), subtree_nodes.get());
    const std::uint32_t node_count = builder.build(0, 2, 0, n, 0, refs);
    bvh.nodes = compact(slots.get(), subtree_nodes.get(), node_count, std::max(options.task_min, 2u));
    bvh.tri_ids.resize(n);
    tbb::parallel_for(tbb::blocked_range<std::uint32_t>(0, n, reduce_grain),
                      [&](const tbb::blocked_range<std::uint32_t>& r) {
                          for (std::uint32_t i = r.begin(); i < r.end(); ++i) bvh.tri_ids[i] = refs[i].id;
                      });
    if (report) report->median_splits = builder.median_splits();
    return bvh;
}

/// Pre-split references of one triangle that fell into the same leaf are one lane there:
/// each leaf keeps the first occurrence of each id (leaves hold at most max_leaf_size), and
/// tri_ids is rewritten without the repeats, leaves in node order.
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

double ms_since(std::chrono::steady_clock::time_point start) {
    return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start)
        .count();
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
        Bvh bvh = build_from_refs(refs.get(), kept, options, report);
        if (report) report->build_ms = ms_since(start);
        return bvh;
    }
    const auto split_start = std::chrono::steady_clock::now();
    std::vector<PrimRef> split = presplit(triangles, std::span<const PrimRef>(refs.get(), kept), options.presplit);
    if (report) {
        report->presplit_ms = ms_since(split_start);
        report->references = split.size();
    }
    Bvh bvh = build_from_refs(split.data(), split.size(), options, report);
    remove_repeats_in_leaves(bvh);
    if (report) report->build_ms = ms_since(start);
    return bvh;
}

}  // namespace tripla
