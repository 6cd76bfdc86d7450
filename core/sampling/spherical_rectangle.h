#pragma once
/// Sampling a planar rectangle uniformly in the solid angle it subtends from a point, and
/// the inverse of that map (for the pdf of a sample warped before it), after Urena, Fajardo
/// and King 2013, "An Area-Preserving Parametrization for Spherical Rectangles" (EGSR).
///
/// The rectangle is corner s plus u ex + v ey, u, v in [0, 1], ex orthogonal to ey. In the
/// frame x = ex / |ex|, y = ey / |ey|, z = x cross y (flipped to point away from the
/// rectangle, so its plane is at z0 <= 0), the rectangle is [x0, x1] x [y0, y1] at height
/// z0. u.x chooses the solid angle of the sub-rectangle [x0, xu] x [y0, y1] (the paper's
/// eq. 16-19: its area is a function of one angle, inverted in closed form), u.y the
/// height along the line x = xu, linear in h = y / sqrt(d^2 + y^2) (the paper's sec. 4.2:
/// the solid angle of [y0, y] along a thin strip is proportional to h). The map preserves
/// area, so a uniform u has pdf 1 / solid angle. Corners: u = (0, 0) -> (x0, y0),
/// (1, 0) -> (x1, y0), (0, 1) -> (x0, y1), (1, 1) -> (x1, y1).
///
/// The solid angle itself is the sum of two spherical triangles by Van Oosterom and
/// Strackee (spherical_triangle.h), which keeps its digits for small rectangles, where the
/// paper's sum of four angles minus 2 pi cancels; the map's angles (k, b0, b1) are the
/// paper's. Pure functions, thread safe; templated on the scalar for double references and
/// on 8 lanes (F8) for the batched integrator, branches as selects, float's acos, sin and
/// cos the polynomials of math/poly_trig.h (spherical_triangle.h says why).
#include <algorithm>
#include <cmath>

#include "math/vec.h"
#include "sampling/spherical_triangle.h"

namespace tripla {

template <class T>
struct SphericalRectangle {
    Vec3<T> x, y, z;  ///< the frame
    T x0{}, x1{}, y0{}, y1{}, z0{};
    T b0{}, b1{}, k{};    ///< the paper's n0.z, n2.z and 2 pi - gamma2 - gamma3
    T solid_angle{};
};

namespace spherical_rectangle_detail {

/// Solid angle of [x0, x1] x [y0, y1] at height z0 seen from the origin: two triangles.
template <class T>
inline T local_solid_angle(T x0, T x1, T y0, T y1, T z0) noexcept {
    const Vec3<T> v00 = unit_direction(Vec3<T>{x0, y0, z0}), v10 = unit_direction(Vec3<T>{x1, y0, z0});
    const Vec3<T> v01 = unit_direction(Vec3<T>{x0, y1, z0}), v11 = unit_direction(Vec3<T>{x1, y1, z0});
    return spherical_triangle_solid_angle(v00, v10, v11) + spherical_triangle_solid_angle(v00, v11, v01);
}

template <class T>
inline T clamp_unit(T x) noexcept { return lane_clamp(x, T(-1), T(1)); }

/// normalize(x) (math/vec.h) with the lanes' square root: the same three divisions.
template <class T>
inline Vec3<T> unit(Vec3<T> x) noexcept {
    return x / lane_sqrt(dot(x, x));
}

template <class T>
inline Vec3<T> select3(lane_mask_t<T> c, Vec3<T> a, Vec3<T> b) noexcept {
    return {lane_select(c, a.x, b.x), lane_select(c, a.y, b.y), lane_select(c, a.z, b.z)};
}

}  // namespace spherical_rectangle_detail

/// The rectangle s + [0, 1] ex + [0, 1] ey as seen from p (ex, ey orthogonal, nonzero).
template <class T>
inline SphericalRectangle<T> spherical_rectangle(Vec3<T> p, Vec3<T> s, Vec3<T> ex, Vec3<T> ey) noexcept {
    using namespace spherical_rectangle_detail;
    SphericalRectangle<T> r;
    const T ex_len = lane_sqrt(dot(ex, ex)), ey_len = lane_sqrt(dot(ey, ey));
    r.x = ex / ex_len;
    r.y = ey / ey_len;
    r.z = cross(r.x, r.y);
    const Vec3<T> d = s - p;
    r.z0 = dot(d, r.z);
    const auto flip = r.z0 > T(0);
    r.z = select3(flip, -r.z, r.z);
    r.z0 = lane_select(flip, -r.z0, r.z0);
    r.x0 = dot(d, r.x);
    r.y0 = dot(d, r.y);
    r.x1 = r.x0 + ex_len;
    r.y1 = r.y0 + ey_len;
    const Vec3<T> v00{r.x0, r.y0, r.z0}, v01{r.x0, r.y1, r.z0}, v10{r.x1, r.y0, r.z0}, v11{r.x1, r.y1, r.z0};
    // The planes through the origin and each edge (the paper's eq. 7-8).
    // (n1, through v10 and v11, enters only the paper's gamma1, which the stable solid angle
    // below replaces.)
    const Vec3<T> n0 = unit(cross(v00, v10));
    const Vec3<T> n2 = unit(cross(v11, v01)), n3 = unit(cross(v01, v00));
    const T g2 = trig_acos(clamp_unit(-dot(n2, n3))), g3 = trig_acos(clamp_unit(-dot(n3, n0)));
    r.b0 = n0.z;
    r.b1 = n2.z;
    r.k = T(2) * T(3.14159265358979323846) - g2 - g3;
    r.solid_angle = local_solid_angle(r.x0, r.x1, r.y0, r.y1, r.z0);
    return r;
}

/// The local (x, y) of the point u maps to (the paper's Algorithm 1); the world point is
/// p + x r.x + y r.y + z0 r.z.
template <class T>
inline SphericalUv<T> sample_spherical_rectangle(const SphericalRectangle<T>& r, SphericalUv<T> u) noexcept {
    // Eq. 17-19: the angle au of the sub-rectangle's solid angle, then its x.
    using namespace spherical_rectangle_detail;
    const T au = u.x * r.solid_angle + r.k;
    const T fu = (trig_cos(au) * r.b0 - r.b1) / trig_sin(au);
    T cu = T(1) / lane_sqrt(fu * fu + r.b0 * r.b0);
    cu = lane_select(!(fu > T(0)), -cu, cu);
    cu = clamp_unit(cu);
    T xu = -(cu * r.z0) / lane_sqrt(lane_max(T(1) - cu * cu, T(1e-30)));
    xu = lane_clamp(xu, r.x0, r.x1);
    // Sec. 4.2: h = y / sqrt(d^2 + y^2) is linear in the solid angle along the strip at xu.
    const T dd = xu * xu + r.z0 * r.z0;
    const T h0 = r.y0 / lane_sqrt(dd + r.y0 * r.y0), h1 = r.y1 / lane_sqrt(dd + r.y1 * r.y1);
    const T hv = h0 + u.y * (h1 - h0), hv2 = hv * hv;
    const T yv = lane_select(hv2 < T(1), hv * lane_sqrt(dd) / lane_sqrt(T(1) - hv2), r.y1);
    return {xu, lane_clamp(yv, r.y0, r.y1)};
}

/// The u that sample_spherical_rectangle maps to local point (x, y) of the rectangle.
template <class T>
inline SphericalUv<T> invert_spherical_rectangle_sample(const SphericalRectangle<T>& r, T x, T y) noexcept {
    using namespace spherical_rectangle_detail;
    x = std::clamp(x, r.x0, r.x1);
    y = std::clamp(y, r.y0, r.y1);
    const T ux = x > r.x0 ? local_solid_angle(r.x0, x, r.y0, r.y1, r.z0) / r.solid_angle : T(0);
    const T dd = x * x + r.z0 * r.z0;
    const T h0 = r.y0 / std::sqrt(dd + r.y0 * r.y0), h1 = r.y1 / std::sqrt(dd + r.y1 * r.y1);
    const T h = y / std::sqrt(dd + y * y);
    const T uy = h1 > h0 ? (h - h0) / (h1 - h0) : T(0);
    return {std::clamp(ux, T(0), T(1)), std::clamp(uy, T(0), T(1))};
}

}  // namespace tripla
