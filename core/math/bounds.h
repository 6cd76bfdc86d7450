#pragma once
/// Axis-aligned boxes for float (BVH nodes, scene bounds) and double (precompute, oracles).
/// A default-constructed box is empty: lo = +inf, hi = -inf, so that the union with any box
/// or point gives that box or point without a special case. A box is empty when lo > hi on
/// any axis; the measures of an empty box (diagonal, surface_area) are zero.
/// NaN: `expand` and `bounds_union` ignore NaN coordinates (the comparison is written so
/// that a NaN operand loses), so one NaN vertex cannot poison a whole scene's bounds. The
/// caller decides what a NaN vertex means (the scene loader rejects them).
/// Plain aggregates, values only: thread safe.
#include <limits>

#include "math/vec.h"

namespace tripla {

template <class T>
struct Bounds3 {
    Vec3<T> lo{std::numeric_limits<T>::infinity(), std::numeric_limits<T>::infinity(),
               std::numeric_limits<T>::infinity()};
    Vec3<T> hi{-std::numeric_limits<T>::infinity(), -std::numeric_limits<T>::infinity(),
               -std::numeric_limits<T>::infinity()};

    constexpr Bounds3() noexcept = default;
    constexpr explicit Bounds3(Vec3<T> p) noexcept : lo(p), hi(p) {}
    constexpr Bounds3(Vec3<T> lo_, Vec3<T> hi_) noexcept : lo(lo_), hi(hi_) {}

    template <class U>
    constexpr explicit operator Bounds3<U>() const noexcept {
        return {static_cast<Vec3<U>>(lo), static_cast<Vec3<U>>(hi)};
    }
    friend constexpr bool operator==(const Bounds3&, const Bounds3&) = default;
};

using Bounds3f = Bounds3<float>;
using Bounds3d = Bounds3<double>;

namespace detail {
// `a < b ? a : b` returns b when either is NaN, so the NaN must be passed as `a` to lose:
// with the new value first, a NaN coordinate leaves the box unchanged.
template <class T>
constexpr T min_ignore_nan(T candidate, T current) noexcept {
    return candidate < current ? candidate : current;
}
template <class T>
constexpr T max_ignore_nan(T candidate, T current) noexcept {
    return candidate > current ? candidate : current;
}
}  // namespace detail

template <class T>
constexpr bool is_empty(const Bounds3<T>& b) noexcept {
    return !(b.lo.x <= b.hi.x && b.lo.y <= b.hi.y && b.lo.z <= b.hi.z);
}

/// The smallest box containing b and p (NaN coordinates of p are ignored).
template <class T>
constexpr Bounds3<T> expand(const Bounds3<T>& b, Vec3<T> p) noexcept {
    return {{detail::min_ignore_nan(p.x, b.lo.x), detail::min_ignore_nan(p.y, b.lo.y),
             detail::min_ignore_nan(p.z, b.lo.z)},
            {detail::max_ignore_nan(p.x, b.hi.x), detail::max_ignore_nan(p.y, b.hi.y),
             detail::max_ignore_nan(p.z, b.hi.z)}};
}

/// The smallest box containing a and b. The union with an empty box is the other box.
template <class T>
constexpr Bounds3<T> bounds_union(const Bounds3<T>& a, const Bounds3<T>& b) noexcept {
    return {{detail::min_ignore_nan(b.lo.x, a.lo.x), detail::min_ignore_nan(b.lo.y, a.lo.y),
             detail::min_ignore_nan(b.lo.z, a.lo.z)},
            {detail::max_ignore_nan(b.hi.x, a.hi.x), detail::max_ignore_nan(b.hi.y, a.hi.y),
             detail::max_ignore_nan(b.hi.z, a.hi.z)}};
}

/// hi - lo, or the zero vector for an empty box.
template <class T>
constexpr Vec3<T> diagonal(const Bounds3<T>& b) noexcept {
    if (is_empty(b)) return {T(0), T(0), T(0)};
    return b.hi - b.lo;
}

/// 2(xy + yz + zx) of the diagonal; 0 for an empty box. A flat box has the area of its two
/// faces, so a BVH of planar geometry still gets a meaningful SAH cost.
template <class T>
constexpr T surface_area(const Bounds3<T>& b) noexcept {
    const Vec3<T> d = diagonal(b);
    return T(2) * (d.x * d.y + d.y * d.z + d.z * d.x);
}

/// (lo + hi) / 2, computed as lo/2 + hi/2 so that boxes near the float range cannot
/// overflow to inf. Meaningless (inf/NaN) for an empty box.
template <class T>
constexpr Vec3<T> centroid(const Bounds3<T>& b) noexcept {
    return b.lo * T(0.5) + b.hi * T(0.5);
}

/// Axis (0, 1, 2) of the longest diagonal component; ties go to the lower axis.
template <class T>
constexpr int max_extent_axis(const Bounds3<T>& b) noexcept {
    return max_dimension(diagonal(b));
}

/// True when p lies in the closed box [lo, hi]; false for any NaN coordinate.
template <class T>
constexpr bool contains(const Bounds3<T>& b, Vec3<T> p) noexcept {
    return p.x >= b.lo.x && p.x <= b.hi.x && p.y >= b.lo.y && p.y <= b.hi.y && p.z >= b.lo.z &&
           p.z <= b.hi.z;
}

}  // namespace tripla
