#pragma once
/// 4x4 affine/projective transforms in double, stored column-major like glTF's `matrix`
/// (m[col * 4 + row]), so a glTF matrix is copied element for element.
/// Naming follows the direction of the map: `world_from_object` takes object coordinates to
/// world coordinates and is applied on the left, so a chain reads right to left:
/// `world_from_object = compose(world_from_parent, parent_from_object)`.
/// Normals transform by the inverse transpose (`transform_normal`); the caller passes the
/// inverse it already has, so one inverse serves all normals of a mesh instance.
/// NaN: no checks; NaN entries propagate. `inverse` returns nullopt for a singular matrix
/// (determinant exactly zero or not finite). Values only: thread safe.
#include <array>
#include <cmath>
#include <optional>

#include "math/vec.h"

namespace tripla {

struct Mat4d {
    std::array<double, 16> m{1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1};  // identity

    constexpr double operator()(int row, int col) const noexcept { return m[col * 4 + row]; }
    constexpr double& operator()(int row, int col) noexcept { return m[col * 4 + row]; }
    friend constexpr bool operator==(const Mat4d&, const Mat4d&) = default;

    static constexpr Mat4d identity() noexcept { return {}; }
    static constexpr Mat4d from_column_major(const std::array<double, 16>& v) noexcept {
        return {v};
    }
};

/// a·b: apply b first, then a.
constexpr Mat4d compose(const Mat4d& a, const Mat4d& b) noexcept {
    Mat4d r;
    for (int row = 0; row < 4; ++row) {
        for (int col = 0; col < 4; ++col) {
            double s = 0;
            for (int k = 0; k < 4; ++k) s += a(row, k) * b(k, col);
            r(row, col) = s;
        }
    }
    return r;
}

constexpr Mat4d translation(Vec3d t) noexcept {
    Mat4d r;
    r(0, 3) = t.x;
    r(1, 3) = t.y;
    r(2, 3) = t.z;
    return r;
}

constexpr Mat4d scaling(Vec3d s) noexcept {
    Mat4d r;
    r(0, 0) = s.x;
    r(1, 1) = s.y;
    r(2, 2) = s.z;
    return r;
}

/// Rotation by the quaternion (x, y, z, w) = glTF's `rotation`. The quaternion is
/// normalised first: glTF requires unit quaternions, but files written in float carry
/// ~1e-7 of drift, which would otherwise show up as a scale.
inline Mat4d rotation(double qx, double qy, double qz, double qw) noexcept {
    const double n = std::sqrt(qx * qx + qy * qy + qz * qz + qw * qw);
    if (n > 0) {
        qx /= n;
        qy /= n;
        qz /= n;
        qw /= n;
    }
    Mat4d r;
    r(0, 0) = 1 - 2 * (qy * qy + qz * qz);
    r(0, 1) = 2 * (qx * qy - qz * qw);
    r(0, 2) = 2 * (qx * qz + qy * qw);
    r(1, 0) = 2 * (qx * qy + qz * qw);
    r(1, 1) = 1 - 2 * (qx * qx + qz * qz);
    r(1, 2) = 2 * (qy * qz - qx * qw);
    r(2, 0) = 2 * (qx * qz - qy * qw);
    r(2, 1) = 2 * (qy * qz + qx * qw);
    r(2, 2) = 1 - 2 * (qx * qx + qy * qy);
    return r;
}

/// M·(p, 1), divided by w when the last row is not (0, 0, 0, 1).
constexpr Vec3d transform_point(const Mat4d& a, Vec3d p) noexcept {
    const double x = a(0, 0) * p.x + a(0, 1) * p.y + a(0, 2) * p.z + a(0, 3);
    const double y = a(1, 0) * p.x + a(1, 1) * p.y + a(1, 2) * p.z + a(1, 3);
    const double z = a(2, 0) * p.x + a(2, 1) * p.y + a(2, 2) * p.z + a(2, 3);
    const double w = a(3, 0) * p.x + a(3, 1) * p.y + a(3, 2) * p.z + a(3, 3);
    if (w == 1) return {x, y, z};
    return {x / w, y / w, z / w};
}

/// The upper 3x3 of M applied to v (translation ignored).
constexpr Vec3d transform_vector(const Mat4d& a, Vec3d v) noexcept {
    return {a(0, 0) * v.x + a(0, 1) * v.y + a(0, 2) * v.z,
            a(1, 0) * v.x + a(1, 1) * v.y + a(1, 2) * v.z,
            a(2, 0) * v.x + a(2, 1) * v.y + a(2, 2) * v.z};
}

/// The normal n of an object transformed by M, given object_from_world = M⁻¹: the result is
/// (M⁻¹)ᵀ n, not normalised. Mirrored transforms (det < 0) keep n on the same side of the
/// surface as the transformed geometry.
constexpr Vec3d transform_normal(const Mat4d& object_from_world, Vec3d n) noexcept {
    const Mat4d& a = object_from_world;
    return {a(0, 0) * n.x + a(1, 0) * n.y + a(2, 0) * n.z,
            a(0, 1) * n.x + a(1, 1) * n.y + a(2, 1) * n.z,
            a(0, 2) * n.x + a(1, 2) * n.y + a(2, 2) * n.z};
}

/// Determinant of the upper 3x3 (the orientation and volume scale of an affine map).
constexpr double determinant3(const Mat4d& a) noexcept {
    return a(0, 0) * (a(1, 1) * a(2, 2) - a(1, 2) * a(2, 1)) -
           a(0, 1) * (a(1, 0) * a(2, 2) - a(1, 2) * a(2, 0)) +
           a(0, 2) * (a(1, 0) * a(2, 1) - a(1, 1) * a(2, 0));
}

/// General 4x4 inverse by cofactors (the adjugate over the determinant).
inline std::optional<Mat4d> inverse(const Mat4d& a) noexcept {
    // Cofactor expansion in terms of the 2x2 minors of the top two and bottom two rows
    // (Laplace expansion by complementary minors): 12 minors instead of 16 3x3 determinants.
    const double s0 = a(0, 0) * a(1, 1) - a(1, 0) * a(0, 1);
    const double s1 = a(0, 0) * a(1, 2) - a(1, 0) * a(0, 2);
    const double s2 = a(0, 0) * a(1, 3) - a(1, 0) * a(0, 3);
    const double s3 = a(0, 1) * a(1, 2) - a(1, 1) * a(0, 2);
    const double s4 = a(0, 1) * a(1, 3) - a(1, 1) * a(0, 3);
    const double s5 = a(0, 2) * a(1, 3) - a(1, 2) * a(0, 3);
    const double c5 = a(2, 2) * a(3, 3) - a(3, 2) * a(2, 3);
    const double c4 = a(2, 1) * a(3, 3) - a(3, 1) * a(2, 3);
    const double c3 = a(2, 1) * a(3, 2) - a(3, 1) * a(2, 2);
    const double c2 = a(2, 0) * a(3, 3) - a(3, 0) * a(2, 3);
    const double c1 = a(2, 0) * a(3, 2) - a(3, 0) * a(2, 2);
    const double c0 = a(2, 0) * a(3, 1) - a(3, 0) * a(2, 1);
    const double det = s0 * c5 - s1 * c4 + s2 * c3 + s3 * c2 - s4 * c1 + s5 * c0;
    if (det == 0 || !std::isfinite(det)) return std::nullopt;
    const double k = 1 / det;
    Mat4d r;
    r(0, 0) = (a(1, 1) * c5 - a(1, 2) * c4 + a(1, 3) * c3) * k;
    r(0, 1) = (-a(0, 1) * c5 + a(0, 2) * c4 - a(0, 3) * c3) * k;
    r(0, 2) = (a(3, 1) * s5 - a(3, 2) * s4 + a(3, 3) * s3) * k;
    r(0, 3) = (-a(2, 1) * s5 + a(2, 2) * s4 - a(2, 3) * s3) * k;
    r(1, 0) = (-a(1, 0) * c5 + a(1, 2) * c2 - a(1, 3) * c1) * k;
    r(1, 1) = (a(0, 0) * c5 - a(0, 2) * c2 + a(0, 3) * c1) * k;
    r(1, 2) = (-a(3, 0) * s5 + a(3, 2) * s2 - a(3, 3) * s1) * k;
    r(1, 3) = (a(2, 0) * s5 - a(2, 2) * s2 + a(2, 3) * s1) * k;
    r(2, 0) = (a(1, 0) * c4 - a(1, 1) * c2 + a(1, 3) * c0) * k;
    r(2, 1) = (-a(0, 0) * c4 + a(0, 1) * c2 - a(0, 3) * c0) * k;
    r(2, 2) = (a(3, 0) * s4 - a(3, 1) * s2 + a(3, 3) * s0) * k;
    r(2, 3) = (-a(2, 0) * s4 + a(2, 1) * s2 - a(2, 3) * s0) * k;
    r(3, 0) = (-a(1, 0) * c3 + a(1, 1) * c1 - a(1, 2) * c0) * k;
    r(3, 1) = (a(0, 0) * c3 - a(0, 1) * c1 + a(0, 2) * c0) * k;
    r(3, 2) = (-a(3, 0) * s3 + a(3, 1) * s1 - a(3, 2) * s0) * k;
    r(3, 3) = (a(2, 0) * s3 - a(2, 1) * s1 + a(2, 2) * s0) * k;
    return r;
}

}  // namespace tripla
