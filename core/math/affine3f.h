#pragma once
/// A 3x4 affine map in float, row-major (48 bytes): the form an instance's transforms take
/// in the hot path (the ray enters an instance through object_from_world, render/accel.h)
/// and at shading (the hit leaves through world_from_object, render/surface.cpp). Built
/// from the loader's double Mat4d by rounding each entry once.
///
/// Error bounds (pbrt-v4, Pharr, Jakob & Humphreys, sec. 6.8.3, eq. (6.24)-(6.25)): each
/// output component of M p is a sum of three products and a translation, four roundings
/// deep, so its absolute error is at most gamma_3 (|m0| |p.x| + |m1| |p.y| + |m2| |p.z| +
/// |t|) (the products and the first two additions; pbrt counts the same three). A point that
/// already carries an error e maps with (1 + gamma_3) |M| e on top
/// (`transform_point_error`). tests/unit/math/affine3f_test.cpp checks both bounds against
/// the exact (double) image at magnitudes 1e-6 to 1e6.
/// NaN: none checked; NaN entries propagate. Values only: thread safe.
#include <cmath>
#include <optional>

#include "math/error_bounds.h"
#include "math/transform.h"
#include "math/vec.h"

namespace tripla {

struct Affine3f {
    float m[3][4] = {{1, 0, 0, 0}, {0, 1, 0, 0}, {0, 0, 1, 0}};  // identity

    static Affine3f from(const Mat4d& a) noexcept {
        Affine3f r;
        for (int row = 0; row < 3; ++row)
            for (int col = 0; col < 4; ++col) r.m[row][col] = static_cast<float>(a(row, col));
        return r;
    }
    friend constexpr bool operator==(const Affine3f&, const Affine3f&) = default;
};
static_assert(sizeof(Affine3f) == 48);

/// M (p, 1). Written out so that -ffp-contract=off keeps the rounding the bound counts.
inline Vec3f transform_point(const Affine3f& a, Vec3f p) noexcept {
    const auto& m = a.m;
    return {m[0][0] * p.x + m[0][1] * p.y + m[0][2] * p.z + m[0][3],
            m[1][0] * p.x + m[1][1] * p.y + m[1][2] * p.z + m[1][3],
            m[2][0] * p.x + m[2][1] * p.y + m[2][2] * p.z + m[2][3]};
}

/// The linear part of M applied to v.
inline Vec3f transform_vector(const Affine3f& a, Vec3f v) noexcept {
    const auto& m = a.m;
    return {m[0][0] * v.x + m[0][1] * v.y + m[0][2] * v.z,
            m[1][0] * v.x + m[1][1] * v.y + m[1][2] * v.z,
            m[2][0] * v.x + m[2][1] * v.y + m[2][2] * v.z};
}

/// (M⁻¹)ᵀ n given object_from_world = M⁻¹ (scene/instances.h stores both), not normalised.
inline Vec3f transform_normal(const Affine3f& object_from_world, Vec3f n) noexcept {
    const auto& m = object_from_world.m;
    return {m[0][0] * n.x + m[1][0] * n.y + m[2][0] * n.z,
            m[0][1] * n.x + m[1][1] * n.y + m[2][1] * n.z,
            m[0][2] * n.x + m[1][2] * n.y + m[2][2] * n.z};
}

/// |M| (|p|, 1): the magnitude the rounding of transform_point(a, p) is relative to.
inline Vec3f transform_magnitude(const Affine3f& a, Vec3f p) noexcept {
    const auto& m = a.m;
    const Vec3f q = abs(p);
    Vec3f r;
    for (int row = 0; row < 3; ++row)
        r[row] = std::abs(m[row][0]) * q.x + std::abs(m[row][1]) * q.y + std::abs(m[row][2]) * q.z +
                 std::abs(m[row][3]);
    return r;
}

/// The error bound of transform_point(a, p) for a p known within +-e per component
/// (pbrt-v4 eq. (6.25)): (1 + gamma_3) |M| e + gamma_3 |M| (|p|, 1). The sums themselves
/// round, so the result is padded by one more gamma_3 factor.
inline Vec3f transform_point_error(const Affine3f& a, Vec3f p, Vec3f e) noexcept {
    const auto& m = a.m;
    Vec3f carried;
    for (int row = 0; row < 3; ++row)
        carried[row] =
            std::abs(m[row][0]) * e.x + std::abs(m[row][1]) * e.y + std::abs(m[row][2]) * e.z;
    const float g = higham_gamma(3);
    return (1.0f + g) * ((1.0f + g) * carried + g * transform_magnitude(a, p));
}

/// Determinant of the linear part, in double (its sign decides the winding, glTF 2.0
/// sec. 3.7.2.1).
inline double determinant3(const Affine3f& a) noexcept {
    const auto d = [&](int r, int c) { return static_cast<double>(a.m[r][c]); };
    return d(0, 0) * (d(1, 1) * d(2, 2) - d(1, 2) * d(2, 1)) -
           d(0, 1) * (d(1, 0) * d(2, 2) - d(1, 2) * d(2, 0)) +
           d(0, 2) * (d(1, 0) * d(2, 1) - d(1, 1) * d(2, 0));
}

}  // namespace tripla
