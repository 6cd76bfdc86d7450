#pragma once
/// Sampling a spherical triangle uniformly in solid angle, and its inverse (for the pdf of a
/// sample warped before the mapping), after Arvo 1995, "Stratified Sampling of Spherical
/// Triangles" (SIGGRAPH '95), with a bilinear warp of the unit square that makes the samples
/// follow the cosine at the receiver approximately (the method pbrt-v4 sec. 6.5.4 describes).
///
/// A spherical triangle is given by three unit vectors a, b, c (the directions from the
/// reference point to a planar triangle's vertices). Arvo's map takes u.x to the area of a
/// sub-triangle (a, b, c') with c' on the arc ac, and u.y to the height along the arc from b
/// to c': it preserves area, so its Jacobian is the solid angle and the pdf of a uniform u is
/// 1 / solid angle. The corners of the square go to (u.x, u.y) = (0, 0), (1, 0) -> b,
/// (0, 1) -> a, (1, 1) -> c.
///
/// Precision: the paper's formulas take 1 - cos of small angles, which loses all digits in
/// float once the triangle is a few milliradians across; here every such difference is
/// computed from half-angle sines or from |x - y|^2 / 2 = 1 - x.y for unit x, y (the
/// comments below give the identity). What is left is mostly the rounding of the input
/// directions: against the same map in double, float directions stay within 2e-4 of the
/// triangle's angular size (sqrt of its solid angle) down to 1e-6 sr, where the formulas
/// as printed are off by up to 57 % of it (docs/rendering.md, "Area lights").
///
/// Templated on the scalar so the tests can run the same formulas in double as a
/// reference, and on 8 lanes (math/lanes8.h: F8), so that the batched integrator's light
/// samples are the per-path loop's bit for bit: every branch is a select (both sides are
/// computed; the one not taken is not read), and float's transcendental functions are the
/// polynomials of math/poly_trig.h, double's std's. Pure functions, thread safe.
#include <algorithm>
#include <cmath>

#include "math/lanes8.h"
#include "math/poly_trig.h"
#include "math/vec.h"

namespace tripla {

template <class T>
struct SphericalUv {
    T x{}, y{};
};

/// x / |x| as one division and three products (normalize divides three times).
template <class T>
inline Vec3<T> unit_direction(Vec3<T> x) noexcept {
    return x * (T(1) / lane_sqrt(dot(x, x)));
}

namespace spherical_detail {

template <class T>
inline T safe_sqrt_t(T x) noexcept { return lane_sqrt(lane_max(x, T(0))); }

/// 1 - dot(x, y) for unit x and y, as |x - y|^2 / 2: no cancellation when x is near y.
template <class T>
inline T one_minus_dot(Vec3<T> x, Vec3<T> y) noexcept {
    const Vec3<T> d = x - y;
    return T(0.5) * dot(d, d);
}

/// The unit vector along x's part orthogonal to unit y: x - (x.y) y written as
/// (x - y) + (1 - x.y) y, so a short arc keeps its digits.
template <class T>
inline Vec3<T> orthogonal_direction(Vec3<T> x, Vec3<T> y) noexcept {
    return unit_direction((x - y) + one_minus_dot(x, y) * y);
}

}  // namespace spherical_detail

/// The two terms of Van Oosterom and Strackee's formula (1983) for the solid angle of the
/// spherical triangle with unit vertices a, b, c: tan(omega / 2) = triple / den with
/// triple = |a.(b x c)| and den = 1 + a.b + b.c + c.a. The triple product is taken as
/// a.((b - a) x (c - a)) (the same in exact arithmetic): for a small triangle the differences
/// are exact and small, where b x c would be a difference of products near 1.
template <class T>
struct SolidAngleTerms {
    T triple, den;
};

template <class T>
inline SolidAngleTerms<T> spherical_triangle_solid_angle_terms(Vec3<T> a, Vec3<T> b, Vec3<T> c) noexcept {
    return {lane_abs(dot(a, cross(b - a, c - a))), T(1) + dot(a, b) + dot(b, c) + dot(c, a)};
}

/// The solid angle itself, 2 atan2(triple, den): unlike Girard's alpha + beta + gamma - pi
/// it keeps its relative precision for small triangles, and atan2 covers omega > pi
/// (den below 0).
template <class T>
inline T spherical_triangle_solid_angle(Vec3<T> a, Vec3<T> b, Vec3<T> c) noexcept {
    const SolidAngleTerms<T> t = spherical_triangle_solid_angle_terms(a, b, c);
    return T(2) * trig_atan2(t.triple, t.den);
}

/// Arvo's map from u in [0,1]^2 to a direction in the triangle (a, b, c); `area` is its
/// solid angle (spherical_triangle_solid_angle). Uniform u gives pdf 1 / area. The direction
/// is unit to a few ulps (not renormalised: the light sampler intersects it with the plane).
template <class T>
inline Vec3<T> sample_spherical_triangle(Vec3<T> a, Vec3<T> b, Vec3<T> c, T area, SphericalUv<T> u) noexcept {
    using namespace spherical_detail;
    // The angle alpha at vertex a, between the arcs ab and ac: (a x b).(a x c) = b.c -
    // (a.b)(a.c) and |(a x b) x (a x c)| = |a.(b x c)|; a x b is taken as a x (b - a).
    const Vec3<T> n_ab = cross(a, b - a), n_ac = cross(a, c - a);
    const T norms2 = dot(n_ab, n_ab) * dot(n_ac, n_ac);
    const auto degenerate = !(norms2 > T(0));  // then b
    const T inv_norms = T(1) / lane_sqrt(norms2);
    const T cos_alpha = lane_clamp(dot(n_ab, n_ac) * inv_norms, T(-1), T(1));
    const T sin_alpha = lane_abs(dot(a, cross(b - a, c - a))) * inv_norms;
    const T one_minus_cos_c = one_minus_dot(a, b);  // c: the side ab, opposite vertex c

    // Arvo's Fig. 2: with A' = u.x area, s = sin(A' - alpha), t = cos(A' - alpha),
    // u_ = t - cos alpha, v = s + sin alpha cos c, the arc b' from a to c' has
    //   cos b' = q = ((v t - u_ s) cos alpha - v) / ((v s + u_ t) sin alpha).
    // Here u_ = 2 sin(A'/2) sin(alpha - A'/2) and v = 2 sin(A'/2) cos(A'/2 - alpha) -
    // sin alpha (1 - cos c) (sum-to-product), and the numerator of 1 - q simplifies
    // (s sin alpha - t cos alpha = -cos A') to v (1 - cos A') + u_ sin A', with
    // 1 - cos A' = 2 sin^2(A'/2): so 1 - q, the quantity that matters for a short arc,
    // carries no difference of nearly equal terms. Every angle is expanded from h = A'/2
    // and alpha's sine and cosine (alpha > A'/2 in any spherical triangle), so one sincos
    // is the only transcendental call.
    const T half = T(0.5) * u.x * area;
    const T sin_half = trig_sin(half), cos_half = trig_cos(half);
    const T sin_ah = sin_alpha * cos_half - cos_alpha * sin_half;  // sin(alpha - h)
    const T cos_ah = cos_alpha * cos_half + sin_alpha * sin_half;  // cos(alpha - h)
    const T s = sin_half * cos_ah - cos_half * sin_ah;             // sin(A' - alpha)
    const T t = cos_half * cos_ah + sin_half * sin_ah;             // cos(A' - alpha)
    const T u_ = T(2) * sin_half * sin_ah;
    const T v = T(2) * sin_half * cos_ah - sin_alpha * one_minus_cos_c;
    const T den = (v * s + u_ * t) * sin_alpha;
    const T one_minus_q_num = v * T(2) * sin_half * sin_half + u_ * (T(2) * sin_half * cos_half);
    const T one_minus_q = lane_select(den != T(0), lane_clamp(one_minus_q_num / den, T(0), T(2)), T(0));
    const T q = T(1) - one_minus_q;
    const T sin_b = safe_sqrt_t(one_minus_q * (T(2) - one_minus_q));
    const Vec3<T> c_prime = q * a + sin_b * orthogonal_direction(c, a);

    // Then z = cos of the arc from b to the sample, uniform between 1 and c'.b:
    // 1 - z = u.y (1 - c'.b), and sin = sqrt((1 - z)(1 + z)).
    const T one_minus_z = u.y * one_minus_dot(c_prime, b);
    const T z = T(1) - one_minus_z;
    const T sin_z = safe_sqrt_t(one_minus_z * (T(2) - one_minus_z));
    // Unit to rounding: the sum of orthogonal unit vectors weighted by a cosine and a sine.
    const Vec3<T> w = z * b + sin_z * orthogonal_direction(c_prime, b);
    return {lane_select(degenerate, b.x, w.x), lane_select(degenerate, b.y, w.y), lane_select(degenerate, b.z, w.z)};
}

/// The inverse of sample_spherical_triangle: the u that maps to unit direction w inside
/// the triangle (clamped to [0,1]^2 for a w just outside). c' is where the great circle
/// through b and w meets the arc ac; u.x is the area of (a, b, c') over the whole, u.y is
/// (1 - w.b) / (1 - c'.b).
template <class T>
inline SphericalUv<T> invert_spherical_triangle_sample(Vec3<T> a, Vec3<T> b, Vec3<T> c, T area,
                                                       Vec3<T> w) noexcept {
    using namespace spherical_detail;
    Vec3<T> c_prime = cross(cross(b, w - b), cross(a, c - a));
    const T len = length(c_prime);
    if (!(len > T(0)) || !(area > T(0))) return {T(0), T(0)};
    c_prime = c_prime / len;
    if (dot(c_prime, a + c) < T(0)) c_prime = -c_prime;
    const T ux = spherical_triangle_solid_angle(a, b, c_prime) / area;
    const T den = one_minus_dot(c_prime, b);
    const T uy = den > T(0) ? one_minus_dot(w, b) / den : T(0);
    return {std::clamp(ux, T(0), T(1)), std::clamp(uy, T(0), T(1))};
}

/// Density on [0,1]^2 proportional to the bilinear interpolation of corner weights
/// w00 (u = (0,0)), w10 ((1,0)), w01 ((0,1)), w11 ((1,1)), all >= 0 with a positive sum.
template <class T>
struct BilinearWeights {
    T w00, w10, w01, w11;
};

template <class T>
inline T bilinear_pdf(const BilinearWeights<T>& w, SphericalUv<T> u) noexcept {
    const T sum = w.w00 + w.w10 + w.w01 + w.w11;
    const T value = (T(1) - u.x) * (T(1) - u.y) * w.w00 + u.x * (T(1) - u.y) * w.w10 +
                    (T(1) - u.x) * u.y * w.w01 + u.x * u.y * w.w11;
    return T(4) * value / sum;
}

namespace spherical_detail {

/// Inverse CDF of the density proportional to (1 - x) a + x b on [0,1]: the root of
/// x (2a + (b - a) x) = xi (a + b), in the form xi (a + b) / (a + sqrt((1 - xi) a^2 + xi b^2))
/// that has no division by b - a.
template <class T>
inline T sample_linear(T xi, T a, T b) noexcept {
    const T den = a + lane_sqrt((T(1) - xi) * a * a + xi * b * b);
    return lane_select(!(den > T(0)), xi, lane_min(xi * (a + b) / den, T(1)));
}

/// Its CDF: x ((2 - x) a + x b) / (a + b).
template <class T>
inline T linear_cdf(T x, T a, T b) noexcept {
    const T sum = a + b;
    if (!(sum > T(0))) return x;
    return x * ((T(2) - x) * a + x * b) / sum;
}

}  // namespace spherical_detail

/// Warps uniform xi to the bilinear density: u.y from its marginal, then u.x given u.y.
template <class T>
inline SphericalUv<T> sample_bilinear(const BilinearWeights<T>& w, SphericalUv<T> xi) noexcept {
    using namespace spherical_detail;
    const T y = sample_linear(xi.y, w.w00 + w.w10, w.w01 + w.w11);
    const T x = sample_linear(xi.x, (T(1) - y) * w.w00 + y * w.w01, (T(1) - y) * w.w10 + y * w.w11);
    return {x, y};
}

/// The inverse of sample_bilinear.
template <class T>
inline SphericalUv<T> invert_bilinear(const BilinearWeights<T>& w, SphericalUv<T> u) noexcept {
    using namespace spherical_detail;
    return {linear_cdf(u.x, (T(1) - u.y) * w.w00 + u.y * w.w01, (T(1) - u.y) * w.w10 + u.y * w.w11),
            linear_cdf(u.y, w.w00 + w.w10, w.w01 + w.w11)};
}

}  // namespace tripla
