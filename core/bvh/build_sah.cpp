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

/// A sufficient condition for triangle_geometry(v0, v1, v2) to return a value, made of the
/// same double arithmetic as its own first test, so it never gives another verdict: finite
/// vertices, a cross product component beyond its rounding bound (triangle_geometry.cpp
/// derives the 5u), and a finite nonzero squared length. Building and returning the 96-byte
/// optional<TriangleGeometry> for every triangle cost about as much again (elephant,
/// callgrind); the others go through triangle_geometry — tests/unit/bvh/build_sah_test.cpp
/// checks the kept set against it (expect_valid).
bool surely_non_degenerate(Vec3f v0, Vec3f v1, Vec3f v2) noexcept {
    if (!is_finite(v0) || !is_finite(v1) || !is_finite(v2)) return false;
    const Vec3d a(v0);
    const Vec3d e1 = Vec3d(v1) - a;
    const Vec3d e2 = Vec3d(v2) - a;
    const Vec3d n = cross(e1, e2);
    constexpr double bound_scale = 5.0 * std::numeric_limits<double>::epsilon() * 0.5;
    const double bx = bound_scale * (std::abs(e1.y * e2.z) + std::abs(e1.z * e2.y));
    const double by = bound_scale * (std::abs(e1.z * e2.x) + std::abs(e1.x * e2.z));
    const double bz = bound_scale * (std::abs(e1.x * e2.y) + std::abs(e1.y * e2.x));
    const bool surely_nonzero = std::abs(n.x) > bx || std::abs(n.y) > by || std::abs(n.z) > bz;
    const double length2 = dot(n, n);
    return surely_nonzero && is_finite(n) && length2 != 0.0 && std::isfinite(length2);
}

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

/// Per axis and bin: the union of the boxes and the number of primitives. Raw arrays (no
/// default member initialisers) and only the first `used` bins per axis initialised: a
/// std::array of Box4 constructed all 3 x 64 boxes, twice per node with a join, which was
/// ~10 % of fill_bins on stanford-dragon (most binned nodes have few primitives).
struct BinSet {
    __m128 lo[3 * max_bins];
    __m128 hi[3 * max_bins];
    std::uint32_t count[3 * max_bins];
    explicit BinSet(int used) noexcept {
        const Box4 empty;
        for (int a = 0; a < 3; ++a)
            for (int k = 0; k < used; ++k) {
                lo[a * max_bins + k] = empty.lo;
                hi[a * max_bins + k] = empty.hi;
                count[a * max_bins + k] = 0;
            }
    }
    Box4 box(int axis, int k) const noexcept {
        return {lo[axis * max_bins + k], hi[axis * max_bins + k]};
    }
    std::uint32_t n(int axis, int k) const noexcept { return count[axis * max_bins + k]; }
    /// Bins in the box and count of `box`: the union stays lane for lane grow().
    void add(int i, const Box4& b) noexcept {
        lo[i] = _mm_min_ps(b.lo, lo[i]);
        hi[i] = _mm_max_ps(b.hi, hi[i]);
        ++count[i];
    }
    void merge(const BinSet& o, int used) noexcept {
        for (int a = 0; a < 3; ++a)
            for (int k = 0; k < used; ++k) {
                const int i = a * max_bins + k;
                lo[i] = _mm_min_ps(o.lo[i], lo[i]);
                hi[i] = _mm_max_ps(o.hi[i], hi[i]);
                count[i] += o.count[i];
            }
    }
};

/// Bins [b, e) into `acc`. Every axis is binned, usable or not (an unusable axis has scale 0,
/// so all its primitives land in bin 0, and best_binned_split skips it): no branch per axis.
/// Above `two_sets_from` primitives the odd ones go to a second set merged at the end, so
/// that consecutive primitives in the same bin (the common case: meshes are stored
/// coherently) do not wait on each other's bin store. stanford-dragon, 1 thread, best of 9
/// builds in 3 alternations: 309-318 ms with the second set, 317-325 ms without. 256 keeps
/// the extra set's initialisation and merge (3 x bins boxes) small against the binning;
/// chosen, not tuned.
constexpr std::uint32_t two_sets_from = 256;
void bin_range(const PrimRef* refs, std::uint32_t b, std::uint32_t e, const Binner& binner,
               BinSet& acc) {
    const __m128 top = _mm_set1_ps(static_cast<float>(binner.bins - 1));
    const auto add = [&](BinSet& set, const PrimRef& r) {
        const __m256 ref = _mm256_loadu_ps(&r.lo.x);
        const Box4 box{_mm256_castps256_ps128(ref), _mm256_extractf128_ps(ref, 1)};
        // Binner::indices in registers.
        const __m128 x = _mm_mul_ps(_mm_sub_ps(centroid4(box), binner.origin4), binner.scale4);
        const __m128i k = _mm_cvttps_epi32(_mm_max_ps(_mm_min_ps(x, top), _mm_setzero_ps()));
        set.add(_mm_extract_epi32(k, 0), box);
        set.add(max_bins + _mm_extract_epi32(k, 1), box);
        set.add(2 * max_bins + _mm_extract_epi32(k, 2), box);
    };
    std::uint32_t i = b;
    if (e - b >= two_sets_from) {
        BinSet odd(binner.bins);
        for (; i + 1 < e; i += 2) {
            add(acc, refs[i]);
            add(odd, refs[i + 1]);
        }
        acc.merge(odd, binner.bins);
    }
    for (; i < e; ++i) add(acc, refs[i]);
}

/// Fills `out` (initialised for binner.bins). An output parameter: returning the 13 KB set
/// by value was a copy per binned node (2.5 % of the build's instructions on elephant).
void fill_bins(const PrimRef* refs, std::uint32_t begin, std::uint32_t end,
               const Binner& binner, BinSet& out) {
    if (end - begin < parallel_threshold) return bin_range(refs, begin, end, binner, out);
    out = tbb::parallel_reduce(
        tbb::blocked_range<std::uint32_t>(begin, end, reduce_grain), out,
        [&](const tbb::blocked_range<std::uint32_t>& r, BinSet acc) {
            bin_range(refs, r.begin(), r.end(), binner, acc);
            return acc;
        },
        [&](BinSet a, const BinSet& b) {
            a.merge(b, binner.bins);
            return a;
        });
}

/// A box widened to double (exact), so that the sweep, which takes ~6 areas per primitive
/// and level, converts each box once instead of twice per area. Lane 3 is unused.
struct Box4d {
    __m256d lo, hi;
};
inline Box4d widen(const Box4& b) noexcept { return {_mm256_cvtps_pd(b.lo), _mm256_cvtps_pd(b.hi)}; }
inline Box4d grow(const Box4d& acc, const Box4d& candidate) noexcept {
    // Widening is exact and monotone, so this is the widened float union, bit for bit.
    return {_mm256_min_pd(candidate.lo, acc.lo), _mm256_max_pd(candidate.hi, acc.hi)};
}

/// Half the surface area, in double (float areas overflow for boxes beyond ~1e19): every SAH
/// cost here is a sum of areas times counts compared with another, so the common factor 2
/// (exact) is left out. The three differences in one AVX subtraction of the widened
/// coordinates, then dx dy + dy dz + dz dx in that order, in registers: (dx, dy, dz) times
/// (dy, dz, dx). Spilling the differences to memory and summing them as scalars cost a
/// store-to-load round trip per area. Lane 3 (whatever follows the coordinates) is never
/// summed. No empty-box check: callers only use areas of boxes that hold a primitive.
double half_area(const Box4d& b) noexcept {
    const __m256d d = _mm256_sub_pd(b.hi, b.lo);
    const __m256d p = _mm256_mul_pd(d, _mm256_permute4x64_pd(d, _MM_SHUFFLE(3, 0, 2, 1)));
    const __m128d xy_yz = _mm256_castpd256_pd128(p);
    return _mm_cvtsd_f64(
        _mm_add_sd(_mm_add_sd(xy_yz, _mm_unpackhi_pd(xy_yz, xy_yz)), _mm256_extractf128_pd(p, 1)));
}
double half_area(const Box4& b) noexcept { return half_area(widen(b)); }

struct Split {
    bool found = false;
    int axis = 0;
    int position = 0;         ///< first bin (binned) or first rank (sweep) of the right side
    std::uint32_t left_count = 0;  ///< binned splits only: primitives on the left
    double weighted = 0.0;    ///< (A_left n_left + A_right n_right) / 2 (half_area)
    Box4 left_box, right_box;  ///< the children's boxes (the sweep fills them later)
};

Split best_binned_split(const BinSet& set, const Binner& binner) {
    Split best;
    const int nb = binner.bins;
    // Entries [1, nb) are written before they are read.
    double right_area[max_bins];
    std::uint32_t right_count[max_bins];
    // Most binned nodes are small, so many bins are empty. An empty bin leaves the running
    // box unchanged, so its suffix area is the previous one, and the split after it is the
    // split before it (same sides, same cost, which strict < never takes): both skip the
    // area, the same costs and the same choice with fewer areas (~8 % of the instructions
    // of best_binned_split on elephant were areas of unchanged boxes).
    for (int a = 0; a < 3; ++a) {
        if (!binner.usable[a]) continue;
        Box4 acc;
        std::uint32_t count = 0;
        for (int k = nb - 1; k > 0; --k) {
            const std::uint32_t c = set.n(a, k);
            if (c == 0 && k < nb - 1) {
                right_area[k] = right_area[k + 1];
            } else {
                acc = grow(acc, set.box(a, k));
                right_area[k] = half_area(acc);
            }
            count += c;
            right_count[k] = count;
        }
        acc = Box4{};
        count = 0;
        for (int k = 1; k < nb; ++k) {
            const std::uint32_t c = set.n(a, k - 1);
            if (c == 0 && k > 1) continue;
            acc = grow(acc, set.box(a, k - 1));
            count += c;
            const std::uint32_t rc = right_count[k];
            if (count == 0 || rc == 0) continue;
            const double w = half_area(acc) * count + right_area[k] * rc;
            // Strict < keeps the first minimum: lowest axis, then lowest bin (deterministic).
            if (!best.found || w < best.weighted) best = Split{true, a, k, count, w, acc, {}};
        }
    }
    if (best.found) {
        for (int k = best.position; k < nb; ++k)
            best.right_box = grow(best.right_box, set.box(best.axis, k));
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

/// CentroidLess as one integer: the centroid's bits mapped to an unsigned key of the same
/// order (sign bit set: flip all bits; clear: set the sign bit), -0 first turned into +0
/// (c + 0.0f) because the float compare treats them as equal, then the id below. Centroids
/// are finite (the boxes are), so no NaN needs an order.
std::uint64_t sweep_key(float c, std::uint32_t id) noexcept {
    const std::uint32_t bits = std::bit_cast<std::uint32_t>(c + 0.0f);
    const std::uint32_t ordered = (bits & 0x80000000u) ? ~bits : bits | 0x80000000u;
    return (std::uint64_t{ordered} << 32) | id;
}

/// Working arrays of one exact-sweep subtree (Builder::build_swept), indexed by the position
/// of a primitive in the subtree's copy `loc` ("local index"). Each node owns the entries
/// [s, e) of `ord` and `tmp` and [4 s, 4 e) of `right_area`, so sibling subtrees never share
/// one.
struct SweepState {
    std::uint32_t begin;        ///< the subtree's first ref in Builder::refs_
    const PrimRef* loc;         ///< the subtree's refs, copied once
    const Box4d* wide;          ///< their boxes, widened
    std::uint32_t* ord[3];      ///< per axis: local indices in CentroidLess order
    std::uint8_t* on_left;      ///< per local index: left of the split being applied
    std::uint32_t* tmp;         ///< right sides during the stable partitions
    double* right_area;         ///< suffix areas during a node's sweep, 4 per local index
    const double* prim_area;    ///< per local index: area of the primitive's box
};

/// Exact SAH over every split of the centroid-sorted order on each axis of nodes [s, e) of a
/// sweep subtree. Strict < keeps the first minimum (lowest axis, then lowest rank); among
/// equal costs on one axis the most balanced split wins, which keeps coincident primitives
/// from growing a chain. The children's boxes are left to the caller.
Split best_sweep_split(const SweepState& st, std::uint32_t s, std::uint32_t e) {
    Split best;
    const std::uint32_t n = e - s;
    if (n == 2) {
        // Every axis splits two primitives into the same two singletons, so every axis has
        // the same cost (the sum commutes exactly) and the first, axis 0, wins: the loops
        // below would compute six areas to find this.
        return Split{true, 0, 1, 0,
                     st.prim_area[st.ord[0][s]] * 1 + st.prim_area[st.ord[0][s + 1]] * 1,
                     {}, {}};
    }
    // Suffix areas of the three axes interleaved, [4 i + a] (lane 3 unused): the three axes
    // run in one loop, three independent union chains side by side and their areas and costs
    // in one AVX vector, with each axis's arithmetic and the choice the same as sweeping the
    // axes one after another.
    double* right_area = st.right_area + 4 * std::size_t{s};
    const auto imbalance = [n](std::uint32_t m) { return m > n - m ? 2 * m - n : n - 2 * m; };
    // The counts as doubles by exact increments (integers far below 2^53), so no conversion
    // per candidate; A_left i + A_right (n - i) as before.
    const double dn = n;
    const std::uint32_t* o0 = st.ord[0] + s;
    const std::uint32_t* o1 = st.ord[1] + s;
    const std::uint32_t* o2 = st.ord[2] + s;
    // half_area of three boxes, lane a for box a: the same products and the same sums in the
    // same order, (xy + yz) + zx, after a transpose.
    const auto areas3 = [](const Box4d& b0, const Box4d& b1, const Box4d& b2) {
        const __m256d d0 = _mm256_sub_pd(b0.hi, b0.lo);
        const __m256d d1 = _mm256_sub_pd(b1.hi, b1.lo);
        const __m256d d2 = _mm256_sub_pd(b2.hi, b2.lo);
        const __m256d p0 = _mm256_mul_pd(d0, _mm256_permute4x64_pd(d0, _MM_SHUFFLE(3, 0, 2, 1)));
        const __m256d p1 = _mm256_mul_pd(d1, _mm256_permute4x64_pd(d1, _MM_SHUFFLE(3, 0, 2, 1)));
        const __m256d p2 = _mm256_mul_pd(d2, _mm256_permute4x64_pd(d2, _MM_SHUFFLE(3, 0, 2, 1)));
        const __m256d t0 = _mm256_unpacklo_pd(p0, p1);  // xy0 xy1 zx0 zx1
        const __m256d t1 = _mm256_unpackhi_pd(p0, p1);  // yz0 yz1 .. ..
        const __m256d t2 = _mm256_unpacklo_pd(p2, p2);  // xy2 xy2 zx2 zx2
        const __m256d t3 = _mm256_unpackhi_pd(p2, p2);  // yz2 yz2 .. ..
        const __m256d xy = _mm256_permute2f128_pd(t0, t2, 0x20);
        const __m256d yz = _mm256_permute2f128_pd(t1, t3, 0x20);
        const __m256d zx = _mm256_permute2f128_pd(t0, t2, 0x31);
        return _mm256_add_pd(_mm256_add_pd(xy, yz), zx);
    };
    // A one-primitive side's area is the primitive's, computed once per subtree: with the
    // small nodes of a sweep subtree (n = 3 needs four areas per axis) that is a large share
    // of the areas.
    Box4d acc0 = st.wide[o0[n - 1]], acc1 = st.wide[o1[n - 1]], acc2 = st.wide[o2[n - 1]];
    _mm256_storeu_pd(right_area + 4 * (n - 1),
                    _mm256_setr_pd(st.prim_area[o0[n - 1]], st.prim_area[o1[n - 1]],
                                   st.prim_area[o2[n - 1]], 0.0));
    for (std::uint32_t i = n - 1; i-- > 1;) {
        acc0 = grow(acc0, st.wide[o0[i]]);
        acc1 = grow(acc1, st.wide[o1[i]]);
        acc2 = grow(acc2, st.wide[o2[i]]);
        _mm256_storeu_pd(right_area + 4 * i, areas3(acc0, acc1, acc2));
    }
    // Each axis keeps its own best (strict <, equal costs to the more balanced split); the
    // first candidate of an axis always takes its slot. Then a later axis wins only with a
    // strictly lower cost: the same choice as one best updated axis after axis, since an
    // axis's candidates take over from an earlier axis exactly at its first strictly lower
    // cost, from which on both follow the same rule.
    const double w0 = st.prim_area[o0[0]] * 1.0 + right_area[4 + 0] * (dn - 1.0);
    const double w1 = st.prim_area[o1[0]] * 1.0 + right_area[4 + 1] * (dn - 1.0);
    const double w2 = st.prim_area[o2[0]] * 1.0 + right_area[4 + 2] * (dn - 1.0);
    __m256d bw = _mm256_setr_pd(w0, w1, w2, 0.0);
    __m256d bpos = _mm256_set1_pd(1.0);
    __m256d bimb = _mm256_set1_pd(static_cast<double>(imbalance(1)));
    acc0 = st.wide[o0[0]];
    acc1 = st.wide[o1[0]];
    acc2 = st.wide[o2[0]];
    double di = 2.0;
    for (std::uint32_t i = 2; i < n; ++i, di += 1.0) {
        acc0 = grow(acc0, st.wide[o0[i - 1]]);
        acc1 = grow(acc1, st.wide[o1[i - 1]]);
        acc2 = grow(acc2, st.wide[o2[i - 1]]);
        const __m256d c = _mm256_add_pd(
            _mm256_mul_pd(areas3(acc0, acc1, acc2), _mm256_set1_pd(di)),
            _mm256_mul_pd(_mm256_loadu_pd(right_area + 4 * i), _mm256_set1_pd(dn - di)));
        const __m256d imb = _mm256_set1_pd(static_cast<double>(imbalance(i)));
        // Selects, not branches: the winner is data dependent and mispredicts.
        const __m256d better = _mm256_or_pd(
            _mm256_cmp_pd(c, bw, _CMP_LT_OQ),
            _mm256_and_pd(_mm256_cmp_pd(c, bw, _CMP_EQ_OQ), _mm256_cmp_pd(imb, bimb, _CMP_LT_OQ)));
        bw = _mm256_blendv_pd(bw, c, better);
        bpos = _mm256_blendv_pd(bpos, _mm256_set1_pd(di), better);
        bimb = _mm256_blendv_pd(bimb, imb, better);
    }
    alignas(32) double w[4], pos[4];
    _mm256_store_pd(w, bw);
    _mm256_store_pd(pos, bpos);
    best.found = true;
    best.axis = 0;
    best.position = static_cast<int>(pos[0]);
    best.weighted = w[0];
    for (int a = 1; a < 3; ++a) {
        if (w[a] < best.weighted) {
            best.axis = a;
            best.position = static_cast<int>(pos[a]);
            best.weighted = w[a];
        }
    }
    return best;
}

/// The first centroid coordinate on `axis` that Binner::indices puts in bin `position` or
/// above, for centroids in [lo, hi] with bin(lo) = 0 < position <= bin(hi) (a split with
/// primitives on both sides). The bin is non-decreasing in the coordinate (a subtraction, a
/// multiplication by a positive scale, a clamp and a truncation, each monotone under
/// rounding), so bin(c) < position iff c < this value, and the partition needs one compare
/// instead of the bin arithmetic (9 instructions per primitive). Searched on the ordered bits
/// (sweep_key's order) from the estimate origin + position / scale, which is a few ulps off:
/// doubling steps bracket the answer, then bisection. A plain bisection over [lo, hi] took
/// ~30 bin evaluations per node and ate most of the saving.
float first_of_bin(const Binner& binner, int axis, int position, float lo, float hi) {
    const auto bin = [&](float c) {
        int k[4];
        binner.indices(_mm_set1_ps(c), k);
        return k[axis];
    };
    const auto ordered = [](float f) {
        const std::uint32_t bits = std::bit_cast<std::uint32_t>(f + 0.0f);
        return (bits & 0x80000000u) ? ~bits : bits | 0x80000000u;
    };
    const auto from_ordered = [](std::uint32_t o) {
        return std::bit_cast<float>((o & 0x80000000u) ? o & 0x7fffffffu : ~o);
    };
    TRIPLA_ASSERT(bin(lo) < position && bin(hi) >= position);
    const std::uint32_t lo_bits = ordered(lo), hi_bits = ordered(hi);
    float estimate = binner.origin[axis] + static_cast<float>(position) / binner.scale[axis];
    estimate = std::clamp(estimate, lo, hi);  // also catches an estimate rounded out of range
    std::uint32_t below, at;  // invariant: bin(below) < position <= bin(at)
    std::uint32_t step = 1;
    if (bin(estimate) >= position) {
        at = ordered(estimate);
        for (;; step *= 2) {
            if (at - lo_bits <= step) {
                below = lo_bits;
                break;
            }
            if (bin(from_ordered(at - step)) < position) {
                below = at - step;
                break;
            }
            at -= step;
        }
    } else {
        below = ordered(estimate);
        for (;; step *= 2) {
            if (hi_bits - below <= step) {
                at = hi_bits;
                break;
            }
            if (bin(from_ordered(below + step)) >= position) {
                at = below + step;
                break;
            }
            below += step;
        }
    }
    while (at - below > 1) {
        const std::uint32_t mid = below + (at - below) / 2;
        if (bin(from_ordered(mid)) < position)
            below = mid;
        else
            at = mid;
    }
    return from_ordered(at);
}

/// Moves [src, src_end) to the left side at `left` (centroid on `axis` below `threshold`,
/// see first_of_bin) and the right side at `right`, both in input order, and returns each
/// side's centroid bounds. Out of place and branch-free: the side picks the destination
/// pointer and the centroid bounds through a blend, so a hard-to-predict side costs no
/// mispredicted branch. The Hoare partition it replaced was ~20 % of the stanford-dragon
/// build, mostly in its two side branches. Each side's refs are a set function of the input,
/// so the tree does not depend on this order (sweeps sort, bins are order-free, nth_element
/// uses a total order).
std::pair<Box4, Box4> partition(const PrimRef* src, const PrimRef* src_end, PrimRef* left,
                                PrimRef* right, int axis, float threshold) {
    const __m128 t = _mm_set1_ps(threshold);
    [[maybe_unused]] PrimRef* const right_begin = right;
    Box4 left_c, right_c;
    for (; src < src_end; ++src) {
        const __m256 ref = _mm256_loadu_ps(&src->lo.x);
        const __m128 c = centroid4({_mm256_castps256_ps128(ref), _mm256_extractf128_ps(ref, 1)});
        const int goes_left = (_mm_movemask_ps(_mm_cmplt_ps(c, t)) >> axis) & 1;
        PrimRef* to = goes_left ? left : right;
        _mm256_storeu_ps(&to->lo.x, ref);
        left += goes_left;
        right += 1 - goes_left;
        const __m128 m = _mm_castsi128_ps(_mm_set1_epi32(-goes_left));
        // grow() on the chosen side, min/max of an accumulator with itself on the other.
        left_c.lo = _mm_min_ps(_mm_blendv_ps(left_c.lo, c, m), left_c.lo);
        left_c.hi = _mm_max_ps(_mm_blendv_ps(left_c.hi, c, m), left_c.hi);
        right_c.lo = _mm_min_ps(_mm_blendv_ps(c, right_c.lo, m), right_c.lo);
        right_c.hi = _mm_max_ps(_mm_blendv_ps(c, right_c.hi, m), right_c.hi);
    }
    // The left count came from the bins: the sides must meet exactly.
    TRIPLA_ASSERT(left == right_begin);
    return {left_c, right_c};
}

std::uint32_t ceil_log2(std::uint32_t n) noexcept {
    return n <= 1 ? 0u : static_cast<std::uint32_t>(std::bit_width(n - 1));
}

/// Uninitialised storage for `n` objects of an implicit-lifetime type, 64-byte aligned.
/// std::vector value-initialises: for stanford-dragon the refs, the spare refs and the node
/// slots are 140 MB, and clearing them (with the page faults it triggers for slots never
/// used) was ~5 % of the build. Arrays of 2 MiB or more are 2 MiB aligned and asked to be
/// backed by transparent huge pages (Linux, THP in "madvise" mode as on Debian): the memory
/// is fresh on every build (glibc maps and unmaps such blocks), and faulting it in 4 KiB
/// pages cost ~50 ms of system time per stanford-dragon build (23k faults; /usr/bin/time).
template <class T>
class RawArray {
public:
    explicit RawArray(std::size_t n) {
        const std::size_t bytes = std::max<std::size_t>(n, 1) * sizeof(T);
        if (bytes >= huge_page) {
            align_ = huge_page;
            bytes_ = (bytes + huge_page - 1) / huge_page * huge_page;
        } else {
            align_ = 64;
            bytes_ = bytes;
        }
        data_ = static_cast<T*>(::operator new(bytes_, std::align_val_t{align_}));
#if defined(__linux__) && defined(MADV_HUGEPAGE)
        // Only advice: without THP the pages are simply 4 KiB, so the result is ignored.
        if (align_ == huge_page) (void)madvise(data_, bytes_, MADV_HUGEPAGE);
#endif
    }
    ~RawArray() { ::operator delete(data_, bytes_, std::align_val_t{align_}); }
    RawArray(const RawArray&) = delete;
    RawArray& operator=(const RawArray&) = delete;
    T* get() const noexcept { return data_; }

private:
    static constexpr std::size_t huge_page = std::size_t{2} << 20;
    T* data_ = nullptr;
    std::size_t bytes_ = 0, align_ = 64;
};

class Builder {
public:
    /// `refs` holds the input and receives the refs in leaf order; `spare` is as long and
    /// takes the other side of each binned partition (ping-pong buffers).
    Builder(const SahBuildOptions& options, PrimRef* refs, PrimRef* spare, BvhNode* slots)
        : options_(options), refs_(refs), spare_(spare), slots_(slots) {}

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
            const double leaf_cost = double{options_.triangle_cost} * n * a;
            const double split_cost = double{options_.traversal_cost} * a +
                                      double{options_.triangle_cost} * best.weighted;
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
        if (n >= parallel_threshold) {
            tbb::parallel_invoke(
                [&] { left_nodes = build(left, left_desc, begin, mid, depth + 1, dst, lb); },
                [&] {
                    right_nodes = build(left + 1, right_desc, mid, end, depth + 1, dst, rbp);
                });
        } else {
            left_nodes = build(left, left_desc, begin, mid, depth + 1, dst, lb);
            right_nodes = build(left + 1, right_desc, mid, end, depth + 1, dst, rbp);
        }
        return 1 + left_nodes + right_nodes;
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
        const double leaf_cost = double{options_.triangle_cost} * n * a;
        const double split_cost =
            double{options_.traversal_cost} * a + double{options_.triangle_cost} * best.weighted;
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
        if (n >= parallel_threshold) {
            tbb::parallel_invoke(build_left, build_right);
        } else {
            build_left();
            build_right();
        }
        return 1 + left_nodes + right_nodes;
    }

    std::size_t median_splits() const noexcept { return median_splits_.load(); }

private:
    /// A leaf over [begin, begin + n); its refs are copied to refs_ if `src` is the spare.
    std::uint32_t make_leaf(BvhNode& out, std::uint32_t begin, std::uint32_t n,
                            const PrimRef* src) const noexcept {
        if (src != refs_) std::memcpy(refs_ + begin, src + begin, n * sizeof(PrimRef));
        out.first = begin;
        out.count = n;
        return 1;
    }

    PrimRef* other(const PrimRef* src) const noexcept { return src == refs_ ? spare_ : refs_; }

    const SahBuildOptions& options_;
    PrimRef* refs_;
    PrimRef* spare_;
    BvhNode* slots_;
    std::atomic<std::size_t> median_splits_{0};
};

/// Copies the used slots into depth-first order of sibling pairs after the root and one
/// padding node (bvh.h layout).
CacheAlignedVector<BvhNode> compact(const BvhNode* slots, std::uint32_t node_count) {
    CacheAlignedVector<BvhNode> nodes;
    nodes.reserve(std::size_t{node_count} + 1);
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
    TRIPLA_ASSERT(nodes.size() == std::size_t{node_count} + 1);
    return nodes;
}

/// Builds over refs[0, n) (the array is reordered into leaf order).
Bvh build_from_refs(const RawArray<PrimRef>& refs_array, std::size_t count,
                    const SahBuildOptions& options, SahBuildReport* report) {
    if (options.bins < 2 || options.bins > max_bins)
        throw std::invalid_argument("SahBuildOptions::bins must be in [2, 64]");
    if (options.max_leaf_size < 1) throw std::invalid_argument("max_leaf_size must be >= 1");
    if (count >= (std::size_t{1} << 31))
        throw std::invalid_argument("BVH: more than 2^31 triangles");
    Bvh bvh;
    if (count == 0) return bvh;
    const auto n = static_cast<std::uint32_t>(count);
    PrimRef* refs = refs_array.get();
    // Uninitialised: only the used slots are written and read, and the spare refs are
    // written before they are read.
    const RawArray<BvhNode> slots(2 * std::size_t{n});
    const RawArray<PrimRef> spare(n);
    Builder builder(options, refs, spare.get(), slots.get());
    const std::uint32_t node_count = builder.build(0, 2, 0, n, 0, refs);
    bvh.nodes = compact(slots.get(), node_count);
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
    const RawArray<PrimRef> refs(boxes.size());
    for (std::size_t i = 0; i < boxes.size(); ++i) {
        TRIPLA_ASSERT(!is_empty(boxes[i]) && is_finite(boxes[i].lo) && is_finite(boxes[i].hi));
        refs.get()[i] = PrimRef{boxes[i].lo, ids[i], boxes[i].hi, 0};
    }
    if (report) *report = SahBuildReport{0.0, ms_since(start), boxes.size(), 0, 0};
    Bvh bvh = build_from_refs(refs, boxes.size(), options, report);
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
                              keep[i] = surely_non_degenerate(t.v0, t.v1, t.v2) ||
                                        (!(same_point(t.v0, t.v1) || same_point(t.v1, t.v2) ||
                                           same_point(t.v0, t.v2)) &&
                                         triangle_geometry(t.v0, t.v1, t.v2).has_value());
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
    if (report) *report = SahBuildReport{0.0, ms_since(start), n, n - kept, 0};
    Bvh bvh = build_from_refs(refs, kept, options, report);
    if (report) report->build_ms = ms_since(start);
    return bvh;
}

}  // namespace tripla
