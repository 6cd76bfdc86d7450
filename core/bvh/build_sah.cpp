#include "bvh/build_sah.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/parallel_invoke.h>
#include <tbb/parallel_reduce.h>

#include <algorithm>
#include <array>
#include <atomic>
#include <bit>
#include <chrono>
#include <optional>
#include <stdexcept>
#include <vector>

#include "geom/triangle_geometry.h"
#include "math/assert.h"

namespace tripla {
namespace {

/// A primitive's box and id, 32 bytes so that a partition moves half a cache line.
struct PrimRef {
    Vec3f lo;
    std::uint32_t id;
    Vec3f hi;
    std::uint32_t pad;
};
static_assert(sizeof(PrimRef) == 32);

Vec3f ref_centroid(const PrimRef& r) noexcept { return centroid(Bounds3f{r.lo, r.hi}); }

/// Nodes with at least this many primitives reduce their bounds and bins in parallel and
/// build their two subtrees as parallel tasks; below it a TBB task costs a visible share of
/// the serial work it would split off. Chosen, not tuned (issue #4 follow-up: measure on a
/// quiet machine). Determinism does not depend on it.
constexpr std::uint32_t parallel_threshold = 1u << 14;
/// Primitives per parallel reduction chunk: large enough to amortise one bin-set merge.
constexpr std::size_t reduce_grain = 4096;
/// Upper bound of SahBuildOptions::bins (the bin arrays are fixed size).
constexpr int max_bins = 64;

struct RangeBounds {
    Bounds3f box;
    Bounds3f centroids;
};

RangeBounds join(const RangeBounds& a, const RangeBounds& b) noexcept {
    return {bounds_union(a.box, b.box), bounds_union(a.centroids, b.centroids)};
}

RangeBounds range_bounds(const PrimRef* refs, std::uint32_t begin, std::uint32_t end) {
    const auto serial = [refs](std::uint32_t b, std::uint32_t e, RangeBounds acc) {
        for (std::uint32_t i = b; i < e; ++i) {
            acc.box = bounds_union(acc.box, Bounds3f{refs[i].lo, refs[i].hi});
            acc.centroids = expand(acc.centroids, ref_centroid(refs[i]));
        }
        return acc;
    };
    if (end - begin < parallel_threshold) return serial(begin, end, RangeBounds{});
    // min/max unions are exact and order-free, so the reduction order cannot change bits.
    return tbb::parallel_reduce(
        tbb::blocked_range<std::uint32_t>(begin, end, reduce_grain), RangeBounds{},
        [&](const tbb::blocked_range<std::uint32_t>& r, RangeBounds acc) {
            return serial(r.begin(), r.end(), acc);
        },
        join);
}

/// Maps a centroid coordinate to its bin (Wald 2007, eq. (6)): k = floor(nb (c - cmin) /
/// extent), clamped. The same function bins and partitions, so both agree exactly.
struct Binner {
    Vec3f origin;
    float scale[3] = {0.0f, 0.0f, 0.0f};
    bool usable[3] = {false, false, false};
    int bins = 0;

    Binner(const Bounds3f& centroids, int bin_count) : origin(centroids.lo), bins(bin_count) {
        for (int a = 0; a < 3; ++a) {
            const float extent = centroids.hi[a] - centroids.lo[a];
            const float s = static_cast<float>(bin_count) / extent;
            // A zero (or denormal) extent gives an infinite scale: no split on that axis.
            usable[a] = extent > 0.0f && std::isfinite(s);
            scale[a] = usable[a] ? s : 0.0f;
        }
    }
    int index(float c, int axis) const noexcept {
        const float x = (c - origin[axis]) * scale[axis];
        // Written so that inf or NaN (an overflowing difference) lands in a valid bin.
        if (!(x < static_cast<float>(bins))) return bins - 1;
        if (!(x > 0.0f)) return 0;
        return static_cast<int>(x);
    }
};

struct Bin {
    Bounds3f box;
    std::uint32_t count;
};

/// Only the first `bins` entries per axis are initialised and used: a node with few
/// primitives would otherwise pay for clearing all 3 x 64.
struct BinSet {
    std::array<Bin, 3 * max_bins> bins;
    explicit BinSet(int used) noexcept {
        for (int a = 0; a < 3; ++a)
            for (int k = 0; k < used; ++k) at(a, k) = Bin{Bounds3f{}, 0};
    }
    Bin& at(int axis, int k) noexcept { return bins[static_cast<std::size_t>(axis * max_bins + k)]; }
    const Bin& at(int axis, int k) const noexcept {
        return bins[static_cast<std::size_t>(axis * max_bins + k)];
    }
};

BinSet join(const BinSet& a, const BinSet& b, int used) noexcept {
    BinSet out(0);
    for (int ax = 0; ax < 3; ++ax)
        for (int k = 0; k < used; ++k)
            out.at(ax, k) = Bin{bounds_union(a.at(ax, k).box, b.at(ax, k).box),
                                a.at(ax, k).count + b.at(ax, k).count};
    return out;
}

BinSet fill_bins(const PrimRef* refs, std::uint32_t begin, std::uint32_t end,
                 const Binner& binner) {
    const auto serial = [&](std::uint32_t b, std::uint32_t e, BinSet& acc) {
        for (std::uint32_t i = b; i < e; ++i) {
            const Vec3f c = ref_centroid(refs[i]);
            const Bounds3f box{refs[i].lo, refs[i].hi};
            for (int a = 0; a < 3; ++a) {
                if (!binner.usable[a]) continue;
                Bin& bin = acc.at(a, binner.index(c[a], a));
                bin.box = bounds_union(bin.box, box);
                ++bin.count;
            }
        }
    };
    if (end - begin < parallel_threshold) {
        BinSet acc(binner.bins);
        serial(begin, end, acc);
        return acc;
    }
    return tbb::parallel_reduce(
        tbb::blocked_range<std::uint32_t>(begin, end, reduce_grain), BinSet(binner.bins),
        [&](const tbb::blocked_range<std::uint32_t>& r, BinSet acc) {
            serial(r.begin(), r.end(), acc);
            return acc;
        },
        [&](const BinSet& a, const BinSet& b) { return join(a, b, binner.bins); });
}

/// Surface area in double (float areas overflow for boxes beyond ~1e19). No empty-box
/// check: callers only use areas of boxes that hold at least one primitive.
double area(const Bounds3f& b) noexcept {
    const double dx = double{b.hi.x} - double{b.lo.x};
    const double dy = double{b.hi.y} - double{b.lo.y};
    const double dz = double{b.hi.z} - double{b.lo.z};
    return 2.0 * (dx * dy + dy * dz + dz * dx);
}

struct Split {
    bool found = false;
    int axis = 0;
    int position = 0;         ///< first bin (binned) or first rank (sweep) of the right side
    double weighted = 0.0;    ///< A_left n_left + A_right n_right
    Bounds3f left_box, right_box;  ///< binned splits only: the children's boxes
};

Split best_binned_split(const BinSet& set, const Binner& binner) {
    Split best;
    const int nb = binner.bins;
    std::array<double, max_bins> right_area{};
    std::array<std::uint32_t, max_bins> right_count{};
    for (int a = 0; a < 3; ++a) {
        if (!binner.usable[a]) continue;
        Bounds3f acc;
        std::uint32_t count = 0;
        for (int k = nb - 1; k > 0; --k) {
            acc = bounds_union(acc, set.at(a, k).box);
            count += set.at(a, k).count;
            right_area[static_cast<std::size_t>(k)] = area(acc);
            right_count[static_cast<std::size_t>(k)] = count;
        }
        acc = Bounds3f{};
        count = 0;
        for (int k = 1; k < nb; ++k) {
            acc = bounds_union(acc, set.at(a, k - 1).box);
            count += set.at(a, k - 1).count;
            const std::uint32_t rc = right_count[static_cast<std::size_t>(k)];
            if (count == 0 || rc == 0) continue;
            const double w = area(acc) * count + right_area[static_cast<std::size_t>(k)] * rc;
            // Strict < keeps the first minimum: lowest axis, then lowest bin (deterministic).
            if (!best.found || w < best.weighted) best = Split{true, a, k, w, acc, {}};
        }
    }
    if (best.found) {
        for (int k = best.position; k < nb; ++k)
            best.right_box = bounds_union(best.right_box, set.at(best.axis, k).box);
    }
    return best;
}

/// Orders by centroid on `axis`, ties by primitive id, so that the order is unique.
struct CentroidLess {
    int axis;
    bool operator()(const PrimRef& a, const PrimRef& b) const noexcept {
        const float ca = ref_centroid(a)[axis];
        const float cb = ref_centroid(b)[axis];
        return ca < cb || (ca == cb && a.id < b.id);
    }
};

/// Exact SAH over every split of the centroid-sorted order on each axis.
Split best_sweep_split(PrimRef* refs, std::uint32_t begin, std::uint32_t end) {
    Split best;
    const std::uint32_t n = end - begin;
    // Small nodes (the common case) keep the suffix areas on the stack.
    constexpr std::uint32_t stack_areas = 64;
    double local[stack_areas];
    std::vector<double> heap;
    if (n > stack_areas) heap.resize(n);
    double* right_area = n > stack_areas ? heap.data() : local;
    for (int a = 0; a < 3; ++a) {
        std::sort(refs + begin, refs + end, CentroidLess{a});
        Bounds3f acc;
        for (std::uint32_t i = n; i-- > 1;) {
            acc = bounds_union(acc, Bounds3f{refs[begin + i].lo, refs[begin + i].hi});
            right_area[i] = area(acc);
        }
        acc = Bounds3f{};
        for (std::uint32_t i = 1; i < n; ++i) {
            acc = bounds_union(acc, Bounds3f{refs[begin + i - 1].lo, refs[begin + i - 1].hi});
            const double w = area(acc) * i + right_area[i] * (n - i);
            // Among equal costs (e.g. identical boxes) the most balanced split wins, which
            // keeps coincident primitives from growing a chain.
            const auto imbalance = [n](std::uint32_t k) { return k > n - k ? 2 * k - n : n - 2 * k; };
            if (!best.found || w < best.weighted ||
                (w == best.weighted && best.axis == a &&
                 imbalance(i) < imbalance(static_cast<std::uint32_t>(best.position))))
                best = Split{true, a, static_cast<int>(i), w, {}, {}};
        }
    }
    if (best.found && best.axis != 2) std::sort(refs + begin, refs + end, CentroidLess{best.axis});
    return best;
}

std::uint32_t ceil_log2(std::uint32_t n) noexcept {
    return n <= 1 ? 0u : static_cast<std::uint32_t>(std::bit_width(n - 1));
}

class Builder {
public:
    Builder(const SahBuildOptions& options, std::vector<PrimRef>& refs,
            std::vector<BvhNode>& slots)
        : options_(options), refs_(refs.data()), slots_(slots.data()) {}

    /// Builds the subtree of `node` over refs [begin, end). Its descendants take the slots
    /// [desc_base, desc_base + 2 (end - begin) - 2): a subtree over n primitives has at most
    /// 2n - 1 nodes, so every range owns its slots and no two tasks share one.
    /// `known` holds the range's bounds when the parent already has them (binned splits
    /// get the boxes from the bins and the centroid bounds from the partition pass, which
    /// saves one pass over the primitives per level); otherwise they are computed here.
    void build(std::uint32_t node, std::uint32_t desc_base, std::uint32_t begin,
               std::uint32_t end, std::uint32_t depth, const RangeBounds* known = nullptr) {
        const std::uint32_t n = end - begin;
        const RangeBounds rb = known ? *known : range_bounds(refs_, begin, end);
        BvhNode& out = slots_[node];
        out.lo = rb.box.lo;
        out.hi = rb.box.hi;
        if (n == 1) return make_leaf(out, begin, n);

        // Depth guard: a balanced split from here needs ceil_log2(n) more levels.
        const bool forced = depth + ceil_log2(n) >= bvh_max_depth;
        std::uint32_t mid = begin;
        bool split = false;
        std::optional<RangeBounds> left_bounds, right_bounds;
        if (!forced) {
            // A node with no more primitives than bins is swept exactly: n - 1 candidate
            // splits per axis instead of bins - 1, so the sweep is both exact and cheaper.
            const bool sweep =
                n <= options_.sweep_below || n <= static_cast<std::uint32_t>(options_.bins);
            Split best;
            std::optional<Binner> binner;
            if (sweep) {
                best = best_sweep_split(refs_, begin, end);
            } else {
                binner.emplace(rb.centroids, options_.bins);
                best = best_binned_split(fill_bins(refs_, begin, end, *binner), *binner);
            }
            // Leaf iff C_tri n <= C_trav + C_tri w / A (Wald 2007, eq. (2)), multiplied by A
            // so that a zero-area node (all triangles on one line) needs no division.
            const double a = area(rb.box);
            const double leaf_cost = double{options_.triangle_cost} * n * a;
            const double split_cost = double{options_.traversal_cost} * a +
                                      double{options_.triangle_cost} * best.weighted;
            const bool leaf_ok = n <= options_.max_leaf_size;
            if (leaf_ok && (!best.found || leaf_cost <= split_cost)) return make_leaf(out, begin, n);
            if (best.found) {
                split = true;
                if (sweep) {
                    mid = begin + static_cast<std::uint32_t>(best.position);
                } else {
                    const int axis = best.axis;
                    const int position = best.position;
                    const Binner& b = *binner;
                    const auto goes_left = [&](const PrimRef& r) {
                        return b.index(ref_centroid(r)[axis], axis) < position;
                    };
                    // Hoare partition that also gathers each side's centroid bounds. It is
                    // sequential, so its result is the same on every run.
                    Bounds3f left_c, right_c;
                    PrimRef* l = refs_ + begin;
                    PrimRef* r = refs_ + end;
                    for (;;) {
                        while (l < r && goes_left(*l)) left_c = expand(left_c, ref_centroid(*l++));
                        while (l < r && !goes_left(*(r - 1))) right_c = expand(right_c, ref_centroid(*--r));
                        if (l >= r) break;
                        std::swap(*l, *(r - 1));
                    }
                    mid = static_cast<std::uint32_t>(l - refs_);
                    left_bounds = RangeBounds{best.left_box, left_c};
                    right_bounds = RangeBounds{best.right_box, right_c};
                }
            }
        }
        if (!split) {
            if (n <= options_.max_leaf_size) return make_leaf(out, begin, n);
            // Object median on the widest centroid axis: halves n, so the depth stays within
            // bvh_max_depth and coincident centroids terminate —
            // tests/unit/bvh/build_sah_test.cpp, CoincidentCentroidsKeepDepthBounded.
            mid = begin + n / 2;
            const int axis = max_extent_axis(rb.centroids);
            std::nth_element(refs_ + begin, refs_ + mid, refs_ + end, CentroidLess{axis});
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
        if (n >= parallel_threshold) {
            tbb::parallel_invoke([&] { build(left, left_desc, begin, mid, depth + 1, lb); },
                                 [&] { build(left + 1, right_desc, mid, end, depth + 1, rbp); });
        } else {
            build(left, left_desc, begin, mid, depth + 1, lb);
            build(left + 1, right_desc, mid, end, depth + 1, rbp);
        }
    }

    std::size_t median_splits() const noexcept { return median_splits_.load(); }

private:
    static void make_leaf(BvhNode& out, std::uint32_t begin, std::uint32_t n) noexcept {
        out.first = begin;
        out.count = n;
    }

    const SahBuildOptions& options_;
    PrimRef* refs_;
    BvhNode* slots_;
    std::atomic<std::size_t> median_splits_{0};
};

/// Copies the used slots into depth-first order of sibling pairs after the root and one
/// padding node (bvh.h layout).
CacheAlignedVector<BvhNode> compact(const std::vector<BvhNode>& slots) {
    CacheAlignedVector<BvhNode> nodes;
    nodes.reserve(slots.size());
    nodes.push_back(slots[0]);
    nodes.push_back(BvhNode{{0, 0, 0}, 0, {0, 0, 0}, 0});
    struct Pending {
        std::uint32_t out, slot;
    };
    std::vector<Pending> stack{{0, 0}};
    while (!stack.empty()) {
        const Pending p = stack.back();
        stack.pop_back();
        const BvhNode& s = slots[p.slot];
        if (s.is_leaf()) continue;
        const auto child = static_cast<std::uint32_t>(nodes.size());
        nodes.push_back(slots[s.first]);
        nodes.push_back(slots[s.first + 1]);
        nodes[p.out].first = child;
        stack.push_back({child + 1, s.first + 1});
        stack.push_back({child, s.first});
    }
    nodes.shrink_to_fit();
    return nodes;
}

Bvh build_from_refs(std::vector<PrimRef> refs, const SahBuildOptions& options,
                    SahBuildReport* report) {
    if (options.bins < 2 || options.bins > max_bins)
        throw std::invalid_argument("SahBuildOptions::bins must be in [2, 64]");
    if (options.max_leaf_size < 1) throw std::invalid_argument("max_leaf_size must be >= 1");
    if (refs.size() >= (std::size_t{1} << 31))
        throw std::invalid_argument("BVH: more than 2^31 triangles");
    Bvh bvh;
    if (refs.empty()) return bvh;
    const auto n = static_cast<std::uint32_t>(refs.size());
    std::vector<BvhNode> slots(2 * std::size_t{n});
    Builder builder(options, refs, slots);
    builder.build(0, 2, 0, n, 0);
    bvh.nodes = compact(slots);
    bvh.tri_ids.resize(n);
    for (std::uint32_t i = 0; i < n; ++i) bvh.tri_ids[i] = refs[i].id;
    if (report) report->median_splits = builder.median_splits();
    return bvh;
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
    std::vector<PrimRef> refs(boxes.size());
    for (std::size_t i = 0; i < boxes.size(); ++i) {
        TRIPLA_ASSERT(!is_empty(boxes[i]) && is_finite(boxes[i].lo) && is_finite(boxes[i].hi));
        refs[i] = PrimRef{boxes[i].lo, ids[i], boxes[i].hi, 0};
    }
    if (report) *report = SahBuildReport{0.0, ms_since(start), boxes.size(), 0, 0};
    Bvh bvh = build_from_refs(std::move(refs), options, report);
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
                              keep[i] = triangle_geometry(t.v0, t.v1, t.v2).has_value();
                          }
                      });
    std::vector<PrimRef> refs;
    refs.reserve(n);
    for (std::size_t i = 0; i < n; ++i) {
        if (!keep[i]) continue;
        const Triangle& t = triangles[i];
        const Bounds3f box = bounds_union(Bounds3f{t.v0}, bounds_union(Bounds3f{t.v1},
                                                                        Bounds3f{t.v2}));
        refs.push_back(PrimRef{box.lo, static_cast<std::uint32_t>(i), box.hi, 0});
    }
    if (report) *report = SahBuildReport{0.0, ms_since(start), n, n - refs.size(), 0};
    Bvh bvh = build_from_refs(std::move(refs), options, report);
    if (report) report->build_ms = ms_since(start);
    return bvh;
}

}  // namespace tripla
