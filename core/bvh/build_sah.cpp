#include "bvh/build_sah.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/parallel_invoke.h>
#include <tbb/parallel_reduce.h>

#include <immintrin.h>

#include <algorithm>
#include <array>
#include <atomic>
#include <limits>
#include <bit>
#include <chrono>
#include <cstring>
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

bool same_point(Vec3f a, Vec3f b) noexcept { return a.x == b.x && a.y == b.y && a.z == b.z; }

Vec3f ref_centroid(const PrimRef& r) noexcept { return centroid(Bounds3f{r.lo, r.hi}); }

/// A box in two SSE registers (x, y, z, unused), so that a union is two instructions instead
/// of six. Lane for lane the operations of bounds.h: union = MINPS/MAXPS with the candidate
/// first, which is `candidate < current ? candidate : current` (min_ignore_nan), and the
/// centroid lo * 0.5 + hi * 0.5, so every box and every split is bit for bit what the
/// scalar Bounds3f code computes (the tree is unchanged: bvh_hash in tools/bench_rays).
/// Lane 3 holds whatever follows the coordinates (a PrimRef's id) and is never read.
struct Box4 {
    __m128 lo = _mm_set1_ps(std::numeric_limits<float>::infinity());
    __m128 hi = _mm_set1_ps(-std::numeric_limits<float>::infinity());
};

inline Box4 load_box(const PrimRef& r) noexcept {
    return {_mm_loadu_ps(&r.lo.x), _mm_loadu_ps(&r.hi.x)};
}
inline Box4 grow(const Box4& acc, const Box4& candidate) noexcept {
    return {_mm_min_ps(candidate.lo, acc.lo), _mm_max_ps(candidate.hi, acc.hi)};
}
inline Box4 grow(const Box4& acc, __m128 point) noexcept {
    return {_mm_min_ps(point, acc.lo), _mm_max_ps(point, acc.hi)};
}
inline __m128 centroid4(const Box4& b) noexcept {
    const __m128 half = _mm_set1_ps(0.5f);
    return _mm_add_ps(_mm_mul_ps(b.lo, half), _mm_mul_ps(b.hi, half));
}
inline Vec3f lanes3(__m128 v) noexcept {
    alignas(16) float f[4];
    _mm_store_ps(f, v);
    return {f[0], f[1], f[2]};
}
inline Bounds3f to_bounds(const Box4& b) noexcept { return {lanes3(b.lo), lanes3(b.hi)}; }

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
    Box4 box;
    Box4 centroids;
};

RangeBounds join(const RangeBounds& a, const RangeBounds& b) noexcept {
    return {grow(a.box, b.box), grow(a.centroids, b.centroids)};
}

RangeBounds range_bounds(const PrimRef* refs, std::uint32_t begin, std::uint32_t end) {
    const auto serial = [refs](std::uint32_t b, std::uint32_t e, RangeBounds acc) {
        for (std::uint32_t i = b; i < e; ++i) {
            const Box4 box = load_box(refs[i]);
            acc.box = grow(acc.box, box);
            acc.centroids = grow(acc.centroids, centroid4(box));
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

    __m128 origin4, scale4;

    Binner(const Bounds3f& centroids, int bin_count) : origin(centroids.lo), bins(bin_count) {
        for (int a = 0; a < 3; ++a) {
            const float extent = centroids.hi[a] - centroids.lo[a];
            const float s = static_cast<float>(bin_count) / extent;
            // A zero (or denormal) extent gives an infinite scale: no split on that axis.
            usable[a] = extent > 0.0f && std::isfinite(s);
            scale[a] = usable[a] ? s : 0.0f;
        }
        origin4 = _mm_setr_ps(origin.x, origin.y, origin.z, 0.0f);
        scale4 = _mm_setr_ps(scale[0], scale[1], scale[2], 0.0f);
    }
    int index(float c, int axis) const noexcept {
        const float x = (c - origin[axis]) * scale[axis];
        // Written so that inf or NaN (an overflowing difference) lands in a valid bin.
        if (!(x < static_cast<float>(bins))) return bins - 1;
        if (!(x > 0.0f)) return 0;
        return static_cast<int>(x);
    }
    /// index() for the three axes at once: min(x, bins - 1) with x first maps NaN and
    /// anything >= bins - 1 to bins - 1 (MINPS returns its second operand for a NaN), then
    /// max(x, 0) maps x <= 0 to 0, and truncation floors the rest, as the branches above.
    void indices(__m128 c, int out[4]) const noexcept {
        const __m128 x = _mm_mul_ps(_mm_sub_ps(c, origin4), scale4);
        const __m128 clamped =
            _mm_max_ps(_mm_min_ps(x, _mm_set1_ps(static_cast<float>(bins - 1))), _mm_setzero_ps());
        _mm_storeu_si128(reinterpret_cast<__m128i*>(out), _mm_cvttps_epi32(clamped));
    }
};

struct Bin {
    Box4 box;
    std::uint32_t count;
};

/// Only the first `bins` entries per axis are initialised and used: a node with few
/// primitives would otherwise pay for clearing all 3 x 64.
struct BinSet {
    std::array<Bin, 3 * max_bins> bins;
    explicit BinSet(int used) noexcept {
        for (int a = 0; a < 3; ++a)
            for (int k = 0; k < used; ++k) at(a, k) = Bin{Box4{}, 0};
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
            out.at(ax, k) = Bin{grow(a.at(ax, k).box, b.at(ax, k).box),
                                a.at(ax, k).count + b.at(ax, k).count};
    return out;
}

BinSet fill_bins(const PrimRef* refs, std::uint32_t begin, std::uint32_t end,
                 const Binner& binner) {
    const auto serial = [&](std::uint32_t b, std::uint32_t e, BinSet& acc) {
        int k[4];
        for (std::uint32_t i = b; i < e; ++i) {
            const Box4 box = load_box(refs[i]);
            binner.indices(centroid4(box), k);
            for (int a = 0; a < 3; ++a) {
                if (!binner.usable[a]) continue;
                Bin& bin = acc.at(a, k[a]);
                bin.box = grow(bin.box, box);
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
double area(const Box4& b) noexcept {
    // The three differences in one AVX subtraction of the widened coordinates (exact, as
    // double{hi} - double{lo} is), then the same sum in the same order as before.
    alignas(32) double d[4];
    _mm256_store_pd(d, _mm256_sub_pd(_mm256_cvtps_pd(b.hi), _mm256_cvtps_pd(b.lo)));
    const double dx = d[0], dy = d[1], dz = d[2];
    return 2.0 * (dx * dy + dy * dz + dz * dx);
}

struct Split {
    bool found = false;
    int axis = 0;
    int position = 0;         ///< first bin (binned) or first rank (sweep) of the right side
    double weighted = 0.0;    ///< A_left n_left + A_right n_right
    Box4 left_box, right_box;  ///< binned splits only: the children's boxes
};

Split best_binned_split(const BinSet& set, const Binner& binner) {
    Split best;
    const int nb = binner.bins;
    std::array<double, max_bins> right_area{};
    std::array<std::uint32_t, max_bins> right_count{};
    for (int a = 0; a < 3; ++a) {
        if (!binner.usable[a]) continue;
        Box4 acc;
        std::uint32_t count = 0;
        for (int k = nb - 1; k > 0; --k) {
            acc = grow(acc, set.at(a, k).box);
            count += set.at(a, k).count;
            right_area[static_cast<std::size_t>(k)] = area(acc);
            right_count[static_cast<std::size_t>(k)] = count;
        }
        acc = Box4{};
        count = 0;
        for (int k = 1; k < nb; ++k) {
            acc = grow(acc, set.at(a, k - 1).box);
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
            best.right_box = grow(best.right_box, set.at(best.axis, k).box);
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

/// Exact SAH over every split of the centroid-sorted order on each axis; leaves refs
/// [begin, end) in the order of the best axis (unique: CentroidLess breaks ties by id).
/// The centroid keys are computed once and an index array is sorted per axis (insertion sort
/// for the small nodes that make up almost every call, std::sort beyond), so a
/// comparison reads one float and one id instead of recomputing two centroids; the refs
/// move once, at the end. Same costs and order as sorting the refs by CentroidLess on each
/// axis, so the tree is unchanged by this form (bvh_hash in tools/bench_rays).
Split best_sweep_split(PrimRef* refs, std::uint32_t begin, std::uint32_t end) {
    Split best;
    const std::uint32_t n = end - begin;
    // Small nodes (the common case) keep the keys, the order and the suffix areas on the stack.
    constexpr std::uint32_t stack_n = 64;
    std::uint64_t key_local[3 * stack_n];
    std::uint32_t order_local[3 * stack_n];
    double area_local[stack_n];
    std::vector<std::uint64_t> key_heap;
    std::vector<std::uint32_t> order_heap;
    std::vector<double> area_heap;
    const bool small = n <= stack_n;
    if (!small) {
        key_heap.resize(3 * std::size_t{n});
        order_heap.resize(3 * std::size_t{n});
        area_heap.resize(n);
    }
    std::uint64_t* key = small ? key_local : key_heap.data();
    std::uint32_t* order = small ? order_local : order_heap.data();
    double* right_area = small ? area_local : area_heap.data();
    const PrimRef* r = refs + begin;
    // CentroidLess as one integer compare: the centroid's bits mapped to an unsigned key of
    // the same order (sign bit set: flip all bits; clear: set the sign bit), -0 first turned
    // into +0 (c + 0.0f) because the float compare treats them as equal, then the id below.
    // Centroids are finite (the boxes are), so no NaN needs an order.
    for (std::uint32_t i = 0; i < n; ++i) {
        const Vec3f c = ref_centroid(r[i]);
        for (int a = 0; a < 3; ++a) {
            const std::uint32_t bits = std::bit_cast<std::uint32_t>(c[a] + 0.0f);
            const std::uint32_t ordered = (bits & 0x80000000u) ? ~bits : bits | 0x80000000u;
            key[a * n + i] = (std::uint64_t{ordered} << 32) | r[i].id;
        }
    }
    for (int a = 0; a < 3; ++a) {
        const std::uint64_t* k = key + a * n;
        std::uint32_t* o = order + a * n;
        const auto less = [k](std::uint32_t x, std::uint32_t y) { return k[x] < k[y]; };
        for (std::uint32_t i = 0; i < n; ++i) o[i] = i;
        if (n <= 32) {
            for (std::uint32_t i = 1; i < n; ++i) {
                const std::uint32_t x = o[i];
                std::uint32_t j = i;
                for (; j > 0 && less(x, o[j - 1]); --j) o[j] = o[j - 1];
                o[j] = x;
            }
        } else {
            std::sort(o, o + n, less);
        }
        Box4 acc;
        for (std::uint32_t i = n; i-- > 1;) {
            acc = grow(acc, load_box(r[o[i]]));
            right_area[i] = area(acc);
        }
        acc = Box4{};
        for (std::uint32_t i = 1; i < n; ++i) {
            acc = grow(acc, load_box(r[o[i - 1]]));
            const double w = area(acc) * i + right_area[i] * (n - i);
            // Among equal costs (e.g. identical boxes) the most balanced split wins, which
            // keeps coincident primitives from growing a chain.
            const auto imbalance = [n](std::uint32_t m) { return m > n - m ? 2 * m - n : n - 2 * m; };
            if (!best.found || w < best.weighted ||
                (w == best.weighted && best.axis == a &&
                 imbalance(i) < imbalance(static_cast<std::uint32_t>(best.position))))
                best = Split{true, a, static_cast<int>(i), w, {}, {}};
        }
    }
    // Leave the refs in the order of the best axis (axis 2 when no split exists).
    const std::uint32_t* o = order + (best.found ? best.axis : 2) * n;
    // Raw storage: value-initialising 64 PrimRefs per call was a visible share of the sweep.
    alignas(PrimRef) unsigned char moved_local[stack_n * sizeof(PrimRef)];
    std::vector<PrimRef> moved_heap;
    if (!small) moved_heap.resize(n);
    auto* moved = small ? reinterpret_cast<PrimRef*>(moved_local) : moved_heap.data();
    for (std::uint32_t i = 0; i < n; ++i) std::memcpy(&moved[i], &r[o[i]], sizeof(PrimRef));
    std::memcpy(refs + begin, moved, n * sizeof(PrimRef));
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
        out.lo = lanes3(rb.box.lo);
        out.hi = lanes3(rb.box.hi);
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
                binner.emplace(to_bounds(rb.centroids), options_.bins);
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
                    // The centroid once per test: its bin (Binner::indices, as in fill_bins)
                    // decides the side, and it grows that side's centroid bounds.
                    __m128 c;
                    const auto goes_left = [&](const PrimRef& r) {
                        c = centroid4(load_box(r));
                        int k[4];
                        b.indices(c, k);
                        return k[axis] < position;
                    };
                    // Hoare partition that also gathers each side's centroid bounds. It is
                    // sequential, so its result is the same on every run.
                    Box4 left_c, right_c;
                    PrimRef* l = refs_ + begin;
                    PrimRef* r = refs_ + end;
                    for (;;) {
                        for (; l < r && goes_left(*l); ++l) left_c = grow(left_c, c);
                        for (; l < r && !goes_left(*(r - 1)); --r) right_c = grow(right_c, c);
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
            const int axis = max_extent_axis(to_bounds(rb.centroids));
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
                              // A repeated vertex makes the cross product exactly zero, the
                              // verdict triangle_geometry reaches only through its exact (GMP)
                              // path; on 2CylinderEngine.glb most of the 11,160 degenerate
                              // triangles are of this kind.
                              keep[i] = !(same_point(t.v0, t.v1) || same_point(t.v1, t.v2) ||
                                          same_point(t.v0, t.v2)) &&
                                        triangle_geometry(t.v0, t.v1, t.v2).has_value();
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
