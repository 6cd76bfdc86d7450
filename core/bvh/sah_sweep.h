#pragma once
/// The exact sweep SAH for small nodes (build_sah.cpp): the unique centroid order and the
/// best split over all positions on the three axes.

#include <immintrin.h>

#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>

#include "bvh/sah_binning.h"
#include "math/assert.h"

namespace tripla::detail::sah {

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
inline std::uint64_t sweep_key(float c, std::uint32_t id) noexcept {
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
inline Split best_sweep_split(const SweepState& st, std::uint32_t s, std::uint32_t e) {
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

}  // namespace tripla::detail::sah
