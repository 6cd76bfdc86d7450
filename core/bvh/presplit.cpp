#include "bvh/presplit.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/parallel_reduce.h>

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <cstring>

#include "math/float_bits.h"

namespace tripla::detail::sah {
namespace {

constexpr std::size_t grain = 1u << 14;

/// The scene's dyadic grid: planes lo + k extent / 2^l on each axis, level l >= 1; positions
/// are fixed point with `bits` fraction bits (24: a float's precision).
struct Grid {
    static constexpr int bits = 24;
    double lo[3] = {0, 0, 0};
    double extent[3] = {0, 0, 0};
    double inv_extent[3] = {0, 0, 0};  ///< 0 on an axis of zero extent (no planes)

    std::uint32_t cell(int a, float x) const noexcept {
        const double u = std::clamp((static_cast<double>(x) - lo[a]) * inv_extent[a], 0.0, 1.0);
        const double q = std::floor(std::ldexp(u, bits));
        return static_cast<std::uint32_t>(std::min(q, std::ldexp(1.0, bits) - 1.0));
    }

    /// The coarsest level with a grid plane strictly inside (b_lo, b_hi) on axis a, and (when
    /// `plane` is given) that plane in float, strictly inside too; 0 when there is none. The
    /// top bit where the two ends' cells differ is the coarsest plane between them.
    int coarsest_plane(int a, float b_lo, float b_hi, float* plane) const noexcept {
        if (!(b_hi > b_lo) || inv_extent[a] == 0.0) return 0;
        const std::uint32_t q_lo = cell(a, b_lo), q_hi = cell(a, b_hi);
        const std::uint32_t diff = q_lo ^ q_hi;
        if (diff == 0) return 0;
        const int width = std::bit_width(diff);
        if (plane) {
            // The multiple of 2^(width-1) cells in (q_lo, q_hi]: q_hi with the lower bits cleared.
            const std::uint32_t k = (q_hi >> (width - 1)) << (width - 1);
            const float p = static_cast<float>(lo[a] + std::ldexp(static_cast<double>(k), -bits) * extent[a]);
            if (!(p > b_lo && p < b_hi)) return 0;
            *plane = p;
        }
        return bits - width + 1;
    }
};

double half_area(const Bounds3f& b) noexcept {
    const double dx = static_cast<double>(b.hi.x) - static_cast<double>(b.lo.x);
    const double dy = static_cast<double>(b.hi.y) - static_cast<double>(b.lo.y);
    const double dz = static_cast<double>(b.hi.z) - static_cast<double>(b.lo.z);
    return dx * dy + dy * dz + dz * dx;
}

/// The largest float <= x and the smallest float >= x. round_to_float: GCC 12 at -O3 may
/// compare the unrounded double otherwise (docs/numerics.md, fact 2), which would skip the step.
float round_down(double x) noexcept {
    const float f = round_to_float(x);
    return static_cast<double>(f) > x ? next_float_down(f) : f;
}
float round_up(double x) noexcept {
    const float f = round_to_float(x);
    return static_cast<double>(f) < x ? next_float_up(f) : f;
}

Bounds3f intersect(const Bounds3f& a, const Bounds3f& b) noexcept {
    const Bounds3f r{{std::max(a.lo.x, b.lo.x), std::max(a.lo.y, b.lo.y), std::max(a.lo.z, b.lo.z)},
                     {std::min(a.hi.x, b.hi.x), std::min(a.hi.y, b.hi.y), std::min(a.hi.z, b.hi.z)}};
    return r.lo.x <= r.hi.x && r.lo.y <= r.hi.y && r.lo.z <= r.hi.z ? r : Bounds3f{};
}

float priority(const Grid& grid, const Triangle& t, const PrimRef& r, double scene_half_area) noexcept {
    const Bounds3f box{r.lo, r.hi};
    const Vec3d a(t.v0);
    const Vec3d n = cross(Vec3d(t.v1) - a, Vec3d(t.v2) - a);
    const double area = 0.5 * std::sqrt(dot(n, n));
    const double excess = half_area(box) - 2.0 * area;
    if (!(excess > 0.0)) return 0.0f;
    int level = 0;
    for (int axis = 0; axis < 3; ++axis) {
        const int l = grid.coarsest_plane(axis, box.lo[axis], box.hi[axis], nullptr);
        if (l > 0 && (level == 0 || l < level)) level = l;
    }
    if (level == 0) return 0.0f;  // inside one cell of the finest grid: nothing to cut at
    return static_cast<float>(std::pow(std::ldexp(excess / scene_half_area, -level), 0.25));
}

/// Writes the references of triangle t's piece `box` cut `splits` times to dst; returns how
/// many (at most splits + 1).
std::uint32_t emit(const Grid& grid, const Triangle& t, std::uint32_t id, const Bounds3f& box,
                   std::uint32_t splits, PrimRef* dst) noexcept {
    if (splits == 0) {
        *dst = PrimRef{box.lo, id, box.hi, 0};
        return 1;
    }
    int best_axis = -1, best_level = 0;
    float best_plane = 0.0f;
    const Vec3f extent = box.hi - box.lo;
    for (int axis = 0; axis < 3; ++axis) {
        float plane = 0.0f;
        const int l = grid.coarsest_plane(axis, box.lo[axis], box.hi[axis], &plane);
        if (l == 0) continue;
        if (best_axis < 0 || l < best_level || (l == best_level && extent[axis] > extent[best_axis])) {
            best_axis = axis;
            best_level = l;
            best_plane = plane;
        }
    }
    if (best_axis < 0) return emit(grid, t, id, box, 0, dst);
    Bounds3f left, right;
    split_piece(t, box, best_axis, best_plane, left, right);
    if (is_empty(left) || is_empty(right)) {
        // The piece lies on one side (its box was looser than the triangle): that side's box
        // is smaller along the axis, so the recursion ends.
        if (is_empty(left) && is_empty(right)) return emit(grid, t, id, box, 0, dst);
        return emit(grid, t, id, is_empty(left) ? right : left, splits - 1, dst);
    }
    const double a_left = half_area(left), a_right = half_area(right);
    const std::uint32_t rest = splits - 1;
    std::uint32_t to_left = rest / 2;
    if (a_left + a_right > 0.0)
        to_left = std::min(rest, static_cast<std::uint32_t>(std::llround(rest * a_left / (a_left + a_right))));
    const std::uint32_t k = emit(grid, t, id, left, to_left, dst);
    return k + emit(grid, t, id, right, rest - to_left, dst + k);
}

}  // namespace

void split_piece(const Triangle& t, const Bounds3f& box, int axis, float plane, Bounds3f& left,
                 Bounds3f& right) noexcept {
    left = Bounds3f{};
    right = Bounds3f{};
    const Vec3f v[3] = {t.v0, t.v1, t.v2};
    for (int i = 0; i < 3; ++i) {
        const Vec3f a = v[i], b = v[(i + 1) % 3];
        if (a[axis] <= plane) left = expand(left, a);
        if (a[axis] >= plane) right = expand(right, a);
        if (!((a[axis] < plane && b[axis] > plane) || (a[axis] > plane && b[axis] < plane))) continue;
        // The crossing a + s (b - a), s = (plane - a) / (b - a) in (0, 1), in double: each
        // coordinate is within 6u (|a| + |b|) of the exact one (u = 2^-53: the two differences,
        // the quotient, the product and the sum, each rounded once), so 8u brackets it, and
        // rounding the bracket outward to float keeps the exact point inside.
        const double a_axis = static_cast<double>(a[axis]);
        const double s = (static_cast<double>(plane) - a_axis) / (static_cast<double>(b[axis]) - a_axis);
        Vec3f lo, hi;
        for (int k = 0; k < 3; ++k) {
            if (k == axis) {
                lo[k] = hi[k] = plane;
                continue;
            }
            const double ak = static_cast<double>(a[k]), bk = static_cast<double>(b[k]);
            const double c = ak + s * (bk - ak);
            const double e = 8.0 * std::ldexp(1.0, -53) * (std::abs(ak) + std::abs(bk));
            lo[k] = round_down(c - e);
            hi[k] = round_up(c + e);
        }
        left = expand(expand(left, lo), hi);
        right = expand(expand(right, lo), hi);
    }
    left = intersect(left, box);
    right = intersect(right, box);
    if (!is_empty(left)) left.hi[axis] = std::min(left.hi[axis], plane);
    if (!is_empty(right)) right.lo[axis] = std::max(right.lo[axis], plane);
}

std::vector<PrimRef> presplit(std::span<const Triangle> triangles, std::span<const PrimRef> refs,
                              float budget) {
    const std::size_t n = refs.size();
    const auto unsplit = [&] { return std::vector<PrimRef>(refs.begin(), refs.end()); };
    if (!(budget > 0.0f) || n == 0) return unsplit();

    // The scene box (min/max are exact and order-free, so the reduction is deterministic).
    const Bounds3f scene = tbb::parallel_reduce(
        tbb::blocked_range<std::size_t>(0, n, grain), Bounds3f{},
        [&](const tbb::blocked_range<std::size_t>& r, Bounds3f b) {
            for (std::size_t i = r.begin(); i < r.end(); ++i)
                b = bounds_union(b, Bounds3f{refs[i].lo, refs[i].hi});
            return b;
        },
        [](const Bounds3f& a, const Bounds3f& b) { return bounds_union(a, b); });
    Grid grid;
    for (int a = 0; a < 3; ++a) {
        grid.lo[a] = static_cast<double>(scene.lo[a]);
        grid.extent[a] = static_cast<double>(scene.hi[a]) - static_cast<double>(scene.lo[a]);
        grid.inv_extent[a] = grid.extent[a] > 0.0 ? 1.0 / grid.extent[a] : 0.0;
    }
    const double scene_half_area = half_area(scene);
    if (!(scene_half_area > 0.0) || !std::isfinite(scene_half_area)) return unsplit();

    std::vector<float> p(n);
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, n, grain), [&](const tbb::blocked_range<std::size_t>& r) {
        for (std::size_t i = r.begin(); i < r.end(); ++i)
            p[i] = priority(grid, triangles[refs[i].id], refs[i], scene_half_area);
    });
    const auto splits_of = [&](double d, std::size_t i) {
        const double s = std::floor(d * static_cast<double>(p[i]));
        return s >= max_splits_per_triangle ? max_splits_per_triangle : static_cast<std::uint32_t>(s);
    };
    // Integer sums: exact, so the bisection's path is the same on any thread count.
    const auto total = [&](double d) {
        return tbb::parallel_reduce(
            tbb::blocked_range<std::size_t>(0, n, grain), std::uint64_t{0},
            [&](const tbb::blocked_range<std::size_t>& r, std::uint64_t s) {
                for (std::size_t i = r.begin(); i < r.end(); ++i) s += splits_of(d, i);
                return s;
            },
            [](std::uint64_t a, std::uint64_t b) { return a + b; });
    };
    const auto allowed = static_cast<std::uint64_t>(static_cast<double>(budget) * static_cast<double>(n));
    double sum_p = 0.0;  // in index order: the same on every run
    for (std::size_t i = 0; i < n; ++i) sum_p += static_cast<double>(p[i]);
    if (!(sum_p > 0.0) || allowed == 0) return unsplit();
    // sum floor(D p) <= D sum p, so D = allowed / sum p is within budget; double until it is not.
    double lo = static_cast<double>(allowed) / sum_p, hi = lo;
    for (int i = 0; i < 40 && total(hi) <= allowed; ++i) {
        lo = hi;
        hi *= 2.0;
    }
    if (lo != hi) {
        for (int i = 0; i < 16; ++i) {
            const double mid = 0.5 * (lo + hi);
            (total(mid) <= allowed ? lo : hi) = mid;
        }
    }

    std::vector<std::size_t> offset(n + 1);
    offset[0] = 0;
    for (std::size_t i = 0; i < n; ++i) offset[i + 1] = offset[i] + splits_of(lo, i) + 1;
    // Every slot is written by emit before the compaction below reads it.
    std::vector<PrimRef> out(offset[n]);
    std::vector<std::uint32_t> made(n);
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, n, grain / 4), [&](const tbb::blocked_range<std::size_t>& r) {
        for (std::size_t i = r.begin(); i < r.end(); ++i) {
            const std::uint32_t s = splits_of(lo, i);
            made[i] = emit(grid, triangles[refs[i].id], refs[i].id, Bounds3f{refs[i].lo, refs[i].hi}, s,
                           out.data() + offset[i]);
        }
    });
    // Close the gaps of pieces that made fewer references than their splits allowed.
    std::size_t w = 0;
    for (std::size_t i = 0; i < n; ++i) {
        if (w != offset[i]) std::memmove(out.data() + w, out.data() + offset[i], made[i] * sizeof(PrimRef));
        w += made[i];
    }
    out.resize(w);
    return out;
}

}  // namespace tripla::detail::sah
