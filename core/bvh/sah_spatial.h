#pragma once
/// Spatial splits for the SAH builder (build_sah.cpp; Stich, Friedrich & Dietrich 2009,
/// "Spatial Splits in Bounding Volume Hierarchies", HPG, sec. 4): a node may also be split
/// by a plane that cuts the triangles crossing it, each side keeping the piece of the
/// triangle on its side (a reference whose box bounds that piece only). Long and diagonal
/// triangles (CAD models) then stop inflating the boxes of every node above them.
///
/// - Binning (sec. 4.2, "chopped binning"): the node's box is cut into `bins` slabs per
///   axis; a reference's triangle is chopped at every slab plane its box crosses (float
///   cross-sections, an estimate), each slab growing by the piece inside it, within the
///   reference's box; a reference enters the slab of its low end and exits at the slab of
///   its high end.
/// - Cost: the split at slab plane k puts the references entering below k on the left and
///   those exiting at or above k on the right (the straddling ones on both), with the
///   chopped boxes' unions as the children's boxes.
/// - Partition: against the chosen plane itself, so the estimate above only chooses; a
///   reference with its box on one side goes there, one that straddles is split_piece'd and
///   each non-empty piece goes to its side. Every triangle's pieces together still cover
///   the triangle's part of the node (presplit.h, split_piece's contract).
/// Deterministic: unions are exact min/max, counts integer sums, both order-free; the
/// partition runs sequentially in reference order.
#include <tbb/blocked_range.h>
#include <tbb/parallel_reduce.h>

#include <algorithm>
#include <cstdint>
#include <span>
#include <vector>

#include "bvh/presplit.h"
#include "bvh/sah_binning.h"
#include "bvh/sah_prim_ref.h"
#include "geom/triangle.h"

namespace tripla::detail::sah {

/// The slab planes of one node: plane(axis, k) = lo + k * width for k in [1, bins).
struct SpatialGrid {
    float lo[3] = {0, 0, 0};
    float width[3] = {0, 0, 0};
    float inv_width[3] = {0, 0, 0};
    bool usable[3] = {false, false, false};
    int bins = 0;
    /// plane(axis, k) for k in [0, bins], made once per node: binning reads each several times
    /// per reference (the same values as computing them there).
    float planes[3][max_bins + 1] = {};

    SpatialGrid(const Bounds3f& box, int bin_count) : bins(bin_count) {
        for (int a = 0; a < 3; ++a) {
            lo[a] = box.lo[a];
            width[a] = (box.hi[a] - box.lo[a]) / static_cast<float>(bin_count);
            for (int k = 0; k <= bin_count; ++k) planes[a][k] = lo[a] + static_cast<float>(k) * width[a];
            // A flat axis (or one whose slabs round to nothing) has no spatial split.
            usable[a] = width[a] > 0.0f && std::isfinite(width[a]) &&
                        plane(a, 1) > box.lo[a] && plane(a, bin_count - 1) < box.hi[a];
            inv_width[a] = usable[a] ? 1.0f / width[a] : 0.0f;
        }
    }
    float plane(int axis, int k) const noexcept { return planes[axis][k]; }
    /// The slab k with plane(k) <= x < plane(k + 1) (slab 0 and bins - 1 take what is
    /// beyond): an estimate, then corrected against plane() itself, so that binning and the
    /// planes agree exactly.
    int slab(float x, int axis) const noexcept {
        const float f = (x - lo[axis]) * inv_width[axis];
        int k = f >= static_cast<float>(bins - 1) ? bins - 1 : f > 0.0f ? static_cast<int>(f) : 0;
        while (k > 0 && x < plane(axis, k)) --k;
        while (k < bins - 1 && x >= plane(axis, k + 1)) ++k;
        return k;
    }
};

/// Per axis and slab: the union of the chopped pieces, and how many references enter
/// (have their low end) and exit (their high end) there.
struct SpatialBins {
    Box4 box[3][max_bins];
    std::uint32_t enter[3][max_bins];
    std::uint32_t exit[3][max_bins];

    explicit SpatialBins(int used) noexcept {
        for (int a = 0; a < 3; ++a)
            for (int k = 0; k < used; ++k) {
                box[a][k] = Box4{};
                enter[a][k] = exit[a][k] = 0;
            }
    }
    void merge(const SpatialBins& o, int used) noexcept {
        for (int a = 0; a < 3; ++a)
            for (int k = 0; k < used; ++k) {
                box[a][k] = grow(box[a][k], o.box[a][k]);
                enter[a][k] += o.enter[a][k];
                exit[a][k] += o.exit[a][k];
            }
    }
};

inline Box4 to_box4(const Bounds3f& b) noexcept {
    return {_mm_setr_ps(b.lo.x, b.lo.y, b.lo.z, 0.0f), _mm_setr_ps(b.hi.x, b.hi.y, b.hi.z, 0.0f)};
}

/// The last slab a reference's box reaches into: the largest k with plane(k) < hi (a box
/// that only touches a plane from below does not cross it), at least `first`.
inline int last_slab(const SpatialGrid& grid, int axis, int first, float hi) noexcept {
    int k = grid.slab(hi, axis);
    while (k > first && !(grid.plane(axis, k) < hi)) --k;
    return std::max(k, first);
}

/// The triangle's cross-section with the plane x = c on `axis` (sorted: lo[axis] <=
/// mid[axis] <= hi[axis]) adds to `box`: a segment between the long edge lo-hi and one of
/// the short ones, in float. For the binning's estimate only: the partition clips exactly.
inline void add_cross_section(Bounds3f& box, const Vec3f& lo, const Vec3f& mid, const Vec3f& hi, int axis,
                              float c) noexcept {
    if (!(c > lo[axis])) {
        box = expand(box, lo);
        return;
    }
    if (!(c < hi[axis])) {
        box = expand(box, hi);
        return;
    }
    const auto lerp_at = [&](const Vec3f& a, const Vec3f& b) {
        const float s = (c - a[axis]) / (b[axis] - a[axis]);
        Vec3f p = a + s * (b - a);
        p[axis] = c;
        return p;
    };
    box = expand(box, lerp_at(lo, hi));
    if (c < mid[axis])
        box = expand(box, lerp_at(lo, mid));
    else if (c > mid[axis])
        box = expand(box, lerp_at(mid, hi));
    else
        box = expand(box, mid);
}

inline void spatial_bin_range(std::span<const Triangle> triangles, const PrimRef* refs, std::uint32_t b,
                              std::uint32_t e, const SpatialGrid& grid, SpatialBins& acc) {
    for (std::uint32_t i = b; i < e; ++i) {
        const PrimRef& r = refs[i];
        const Triangle& t = triangles[r.id];
        for (int a = 0; a < 3; ++a) {
            if (!grid.usable[a]) continue;
            const int first = grid.slab(r.lo[a], a);
            const int last = last_slab(grid, a, first, r.hi[a]);
            ++acc.enter[a][first];
            ++acc.exit[a][last];
            if (first == last) {
                acc.box[a][first] = grow(acc.box[a][first], load_box(r));
                continue;
            }
            // Chopped binning with float cross-sections (split_piece's exact clip at every
            // slab costs 65 % of the build on 2CylinderEngine): each slab gets the box of the
            // triangle's part between its planes, within the reference's box.
            Vec3f v[3] = {t.v0, t.v1, t.v2};
            if (v[1][a] < v[0][a]) std::swap(v[0], v[1]);
            if (v[2][a] < v[1][a]) std::swap(v[1], v[2]);
            if (v[1][a] < v[0][a]) std::swap(v[0], v[1]);
            const Bounds3f ref_box{r.lo, r.hi};
            // Each interior plane bounds two slabs: its cross-section is made once, as the
            // upper face of slab k and then the lower face of slab k + 1 (box unions are exact
            // min / max, so the pieces are those of making it twice).
            Bounds3f lower_face;
            add_cross_section(lower_face, v[0], v[1], v[2], a, r.lo[a]);
            for (int k = first; k <= last; ++k) {
                const float slab_lo = k == first ? r.lo[a] : grid.plane(a, k);
                const float slab_hi = k == last ? r.hi[a] : grid.plane(a, k + 1);
                Bounds3f upper_face;
                add_cross_section(upper_face, v[0], v[1], v[2], a, slab_hi);
                Bounds3f piece = bounds_union(lower_face, upper_face);
                lower_face = upper_face;
                for (const Vec3f& p : v)
                    if (p[a] > slab_lo && p[a] < slab_hi) piece = expand(piece, p);
                for (int d = 0; d < 3; ++d) {
                    piece.lo[d] = std::max(piece.lo[d], ref_box.lo[d]);
                    piece.hi[d] = std::min(piece.hi[d], ref_box.hi[d]);
                }
                if (!is_empty(piece)) acc.box[a][k] = grow(acc.box[a][k], to_box4(piece));
            }
        }
    }
}

inline void fill_spatial_bins(std::span<const Triangle> triangles, const PrimRef* refs, std::uint32_t begin,
                              std::uint32_t end, const SpatialGrid& grid, SpatialBins& out) {
    if (end - begin < parallel_threshold) return spatial_bin_range(triangles, refs, begin, end, grid, out);
    out = tbb::parallel_reduce(
        tbb::blocked_range<std::uint32_t>(begin, end, reduce_grain), out,
        [&](const tbb::blocked_range<std::uint32_t>& r, SpatialBins acc) {
            spatial_bin_range(triangles, refs, r.begin(), r.end(), grid, acc);
            return acc;
        },
        [&](SpatialBins x, const SpatialBins& y) {
            x.merge(y, grid.bins);
            return x;
        });
}

struct SpatialSplit {
    bool found = false;
    int axis = 0;
    float plane = 0.0f;
    std::uint32_t left_count = 0, right_count = 0;  ///< the estimate (straddlers on both)
    double weighted = 0.0;                          ///< (A_left n_left + A_right n_right) / 2
};

inline SpatialSplit best_spatial_split(const SpatialBins& bins, const SpatialGrid& grid) {
    SpatialSplit best;
    const int nb = grid.bins;
    double right_area[max_bins];
    std::uint32_t right_count[max_bins];
    for (int a = 0; a < 3; ++a) {
        if (!grid.usable[a]) continue;
        Box4 acc;
        std::uint32_t count = 0;
        for (int k = nb - 1; k > 0; --k) {
            acc = grow(acc, bins.box[a][k]);
            count += bins.exit[a][k];
            right_count[k] = count;
            right_area[k] = count ? half_area(acc) : 0.0;
        }
        acc = Box4{};
        count = 0;
        for (int k = 1; k < nb; ++k) {
            acc = grow(acc, bins.box[a][k - 1]);
            count += bins.enter[a][k - 1];
            if (count == 0 || right_count[k] == 0) continue;
            const double w = half_area(acc) * count + right_area[k] * right_count[k];
            if (!best.found || w < best.weighted) best = {true, a, grid.plane(a, k), count, right_count[k], w};
        }
    }
    return best;
}

/// Splits refs [begin, end) of `src` at the split's plane: the left references to `left`
/// (in order), the right ones to `right` (cleared first). Returns false, writing nothing
/// useful, when either side would be empty.
inline bool spatial_partition(std::span<const Triangle> triangles, const PrimRef* src, std::uint32_t begin,
                              std::uint32_t end, const SpatialSplit& split, std::vector<PrimRef>& left,
                              std::vector<PrimRef>& right) {
    left.clear();
    right.clear();
    const int a = split.axis;
    const float p = split.plane;
    for (std::uint32_t i = begin; i < end; ++i) {
        const PrimRef& r = src[i];
        if (r.hi[a] <= p) {
            left.push_back(r);
        } else if (r.lo[a] >= p) {
            right.push_back(r);
        } else {
            Bounds3f l, h;
            split_piece(triangles[r.id], Bounds3f{r.lo, r.hi}, a, p, l, h);
            if (is_empty(l) && is_empty(h)) {
                left.push_back(r);  // cannot happen for a box holding part of its triangle; keep it whole
                continue;
            }
            if (!is_empty(l)) left.push_back(PrimRef{l.lo, r.id, l.hi, 0});
            if (!is_empty(h)) right.push_back(PrimRef{h.lo, r.id, h.hi, 0});
        }
    }
    return !left.empty() && !right.empty();
}

}  // namespace tripla::detail::sah
