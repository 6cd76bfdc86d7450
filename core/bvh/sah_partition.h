#pragma once
/// Partitions of a node's references at a binned split (build_sah.cpp): the split's
/// coordinate found once, then one compare per primitive.

#include <immintrin.h>

#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>

#include "bvh/sah_binning.h"
#include "bvh/sah_sweep.h"
#include "math/assert.h"

namespace tripla::detail::sah {

/// The first centroid coordinate on `axis` that Binner::indices puts in bin `position` or
/// above, for centroids in [lo, hi] with bin(lo) = 0 < position <= bin(hi) (a split with
/// primitives on both sides). The bin is non-decreasing in the coordinate (a subtraction, a
/// multiplication by a positive scale, a clamp and a truncation, each monotone under
/// rounding), so bin(c) < position iff c < this value, and the partition needs one compare
/// instead of the bin arithmetic (9 instructions per primitive). Searched on the ordered bits
/// (sweep_key's order) from the estimate origin + position / scale, which is a few ulps off:
/// doubling steps bracket the answer, then bisection. A plain bisection over [lo, hi] took
/// ~30 bin evaluations per node and ate most of the saving.
inline float first_of_bin(const Binner& binner, int axis, int position, float lo, float hi) {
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
/// mispredicted branch. A Hoare partition in place costs ~20 % of the stanford-dragon
/// build, mostly in its two side branches. Each side's refs are a set function of the input,
/// so the tree does not depend on this order (sweeps sort, bins are order-free, nth_element
/// uses a total order).
/// `left_end` is where the left side must end (null: at `right`, the sides adjacent; a
/// range with spare capacity for spatial splits has a gap between them).
inline std::pair<Box4, Box4> partition(const PrimRef* src, const PrimRef* src_end, PrimRef* left,
                                PrimRef* right, int axis, float threshold, PrimRef* left_end = nullptr) {
    const __m128 t = _mm_set1_ps(threshold);
    [[maybe_unused]] PrimRef* const right_begin = left_end ? left_end : right;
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

}  // namespace tripla::detail::sah
