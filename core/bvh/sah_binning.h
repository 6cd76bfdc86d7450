#pragma once
/// Binned SAH (Wald 2007) for the builder (build_sah.cpp): range bounds, the binner, the
/// per-axis bin sets and the best binned split.

#include <tbb/blocked_range.h>
#include <tbb/parallel_reduce.h>

#include <immintrin.h>

#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>

#include "bvh/sah_prim_ref.h"
#include "math/assert.h"

namespace tripla::detail::sah {

/// Nodes with at least this many primitives reduce their bounds and bins in parallel; below
/// it one chunk's bin-set merge costs a visible share of the pass. Determinism does not
/// depend on it.
constexpr std::uint32_t parallel_threshold = 1u << 14;
/// Primitives per parallel reduction chunk: large enough to amortise one bin-set merge.
constexpr std::size_t reduce_grain = 4096;
/// Upper bound of SahBuildOptions::bins (the bin arrays are fixed size).
constexpr int max_bins = 64;

struct RangeBounds {
    Box4 box;
    Box4 centroids;
};

inline RangeBounds join(const RangeBounds& a, const RangeBounds& b) noexcept {
    return {grow(a.box, b.box), grow(a.centroids, b.centroids)};
}

inline RangeBounds range_bounds(const PrimRef* refs, std::uint32_t begin, std::uint32_t end) {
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

/// Per axis and bin: the union of the boxes and the number of primitives. A bin's box is one
/// AVX register (lo.x, lo.y, lo.z, -, -hi.x, -hi.y, -hi.z, -), so that a union is one MINPS
/// instead of a MINPS and a MAXPS on two registers (one load and one store per bin update
/// instead of two): max(a, b) = -min(-a, -b) exactly, and with the operands in grow()'s order
/// (candidate first) MINPS returns the same operand as MAXPS does for equal values (+0 and
/// -0 included), so every box is bit for bit grow()'s. Lanes 3 and 7 hold whatever follows
/// the coordinates and are never read. Raw arrays (no default member initialisers) and only
/// the first `used` bins per axis initialised: a std::array of Box4 constructs all 3 x 64
/// boxes, twice per node with a join, ~10 % of fill_bins on stanford-dragon (most binned
/// nodes have few primitives).
struct BinSet {
    __m256 box_lo_neg_hi[3 * max_bins];
    std::uint32_t count[3 * max_bins];
    explicit BinSet(int used) noexcept {
        const __m256 empty = _mm256_set1_ps(std::numeric_limits<float>::infinity());
        for (int a = 0; a < 3; ++a)
            for (int k = 0; k < used; ++k) {
                box_lo_neg_hi[a * max_bins + k] = empty;
                count[a * max_bins + k] = 0;
            }
    }
    Box4 box(int axis, int k) const noexcept {
        const __m256 b = box_lo_neg_hi[axis * max_bins + k];
        return {_mm256_castps256_ps128(b),
                _mm_xor_ps(_mm256_extractf128_ps(b, 1), _mm_set1_ps(-0.0f))};
    }
    std::uint32_t n(int axis, int k) const noexcept { return count[axis * max_bins + k]; }
    /// Bins `lo_neg_hi` (a box in this set's form) into bin i.
    void add(int i, __m256 lo_neg_hi) noexcept {
        box_lo_neg_hi[i] = _mm256_min_ps(lo_neg_hi, box_lo_neg_hi[i]);
        ++count[i];
    }
    void merge(const BinSet& o, int used) noexcept {
        for (int a = 0; a < 3; ++a)
            for (int k = 0; k < used; ++k) {
                const int i = a * max_bins + k;
                box_lo_neg_hi[i] = _mm256_min_ps(o.box_lo_neg_hi[i], box_lo_neg_hi[i]);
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
inline void bin_range(const PrimRef* refs, std::uint32_t b, std::uint32_t e, const Binner& binner,
               BinSet& acc) {
    const __m128 top = _mm_set1_ps(static_cast<float>(binner.bins - 1));
    // Flips the sign of the upper half (hi) of a PrimRef: the BinSet form of its box.
    const __m256 negate_hi = _mm256_setr_ps(0.0f, 0.0f, 0.0f, 0.0f, -0.0f, -0.0f, -0.0f, -0.0f);
    const auto add = [&](BinSet& set, const PrimRef& r) {
        const __m256 ref = _mm256_loadu_ps(&r.lo.x);
        const Box4 box{_mm256_castps256_ps128(ref), _mm256_extractf128_ps(ref, 1)};
        const __m256 lo_neg_hi = _mm256_xor_ps(ref, negate_hi);
        // Binner::indices in registers.
        const __m128 x = _mm_mul_ps(_mm_sub_ps(centroid4(box), binner.origin4), binner.scale4);
        const __m128i k = _mm_cvttps_epi32(_mm_max_ps(_mm_min_ps(x, top), _mm_setzero_ps()));
        set.add(_mm_extract_epi32(k, 0), lo_neg_hi);
        set.add(max_bins + _mm_extract_epi32(k, 1), lo_neg_hi);
        set.add(2 * max_bins + _mm_extract_epi32(k, 2), lo_neg_hi);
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
/// by value costs a copy per binned node (2.5 % of the build's instructions on elephant).
inline void fill_bins(const PrimRef* refs, std::uint32_t begin, std::uint32_t end,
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
inline double half_area(const Box4d& b) noexcept {
    const __m256d d = _mm256_sub_pd(b.hi, b.lo);
    const __m256d p = _mm256_mul_pd(d, _mm256_permute4x64_pd(d, _MM_SHUFFLE(3, 0, 2, 1)));
    const __m128d xy_yz = _mm256_castpd256_pd128(p);
    return _mm_cvtsd_f64(
        _mm_add_sd(_mm_add_sd(xy_yz, _mm_unpackhi_pd(xy_yz, xy_yz)), _mm256_extractf128_pd(p, 1)));
}
inline double half_area(const Box4& b) noexcept { return half_area(widen(b)); }

struct Split {
    bool found = false;
    int axis = 0;
    int position = 0;         ///< first bin (binned) or first rank (sweep) of the right side
    std::uint32_t left_count = 0;  ///< binned splits only: primitives on the left
    double weighted = 0.0;    ///< (A_left n_left + A_right n_right) / 2 (half_area)
    Box4 left_box, right_box;  ///< the children's boxes (the sweep fills them later)
};

inline Split best_binned_split(const BinSet& set, const Binner& binner) {
    Split best;
    const int nb = binner.bins;
    // Entries [1, nb) are written before they are read.
    double right_area[max_bins];
    std::uint32_t right_count[max_bins];
    // Most binned nodes are small, so many bins are empty. An empty bin leaves the running
    // box unchanged, so its suffix area is the previous one, and the split after it is the
    // split before it (same sides, same cost, which strict < never takes): both skip the
    // area, the same costs and the same choice with fewer areas (~8 % of the instructions
    // of best_binned_split on elephant would be areas of unchanged boxes).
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

}  // namespace tripla::detail::sah
