#include "geom/tri_exact.h"

#include <gmpxx.h>
#include <mpfr.h>

#include <cmath>

#include "geom/triangle_geometry.h"

namespace tripla {
namespace {

// Every float is an integer multiple of 2^-149 (the smallest subnormal), so f * 2^149 is an
// integer. All coordinates of one test share that scale, and every quantity below is a ratio
// of two degree-3 polynomials in them, so the scale cancels.
constexpr int float_scale_log2 = 149;

mpz_class scaled_integer(float f) {
    mpz_class z;
    if (f == 0.0f) return z;
    int e = 0;
    const double m = std::frexp(static_cast<double>(f), &e);  // f = m 2^e, 0.5 <= |m| < 1
    z = static_cast<long>(std::ldexp(m, 24));                 // exact: 24-bit significand
    const int shift = e - 24 + float_scale_log2;
    if (shift >= 0)
        mpz_mul_2exp(z.get_mpz_t(), z.get_mpz_t(), static_cast<mp_bitcnt_t>(shift));
    else  // subnormal: the significand has at least -shift trailing zero bits
        mpz_tdiv_q_2exp(z.get_mpz_t(), z.get_mpz_t(), static_cast<mp_bitcnt_t>(-shift));
    return z;
}

struct ZVec {
    mpz_class x, y, z;
};
ZVec scaled(Vec3f v) { return {scaled_integer(v.x), scaled_integer(v.y), scaled_integer(v.z)}; }
ZVec sub(const ZVec& a, const ZVec& b) { return {a.x - b.x, a.y - b.y, a.z - b.z}; }
ZVec cross(const ZVec& a, const ZVec& b) {
    return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x};
}
mpz_class dot(const ZVec& a, const ZVec& b) { return a.x * b.x + a.y * b.y + a.z * b.z; }

double rounded_ratio(const mpz_class& num, const mpz_class& den) {
    mpq_class q(num, den);
    q.canonicalize();
    mpfr_t r;
    mpfr_init2(r, 53);
    mpfr_set_q(r, q.get_mpq_t(), MPFR_RNDN);
    const double v = mpfr_get_d(r, MPFR_RNDN);
    mpfr_clear(r);
    return v;
}

}  // namespace

bool exactly_collinear(Vec3f v0, Vec3f v1, Vec3f v2) {
    // A repeated vertex makes the product exactly zero without it: the most common degenerate
    // triangle of real meshes (most of 2CylinderEngine.glb's 11,160), whose GMP product would
    // take about a fifth of that scene's load. (== compares reals: -0 == +0.)
    const auto same = [](Vec3f a, Vec3f b) { return a.x == b.x && a.y == b.y && a.z == b.z; };
    if (same(v0, v1) || same(v1, v2) || same(v0, v2)) return true;
    const ZVec a = scaled(v0);
    const ZVec n = cross(sub(scaled(v1), a), sub(scaled(v2), a));
    return n.x == 0 && n.y == 0 && n.z == 0;
}

ExactResult exact_intersect(const Triangle& tri, const Ray& ray) {
    ExactResult r;
    if (!is_finite(tri.v0) || !is_finite(tri.v1) || !is_finite(tri.v2) || !is_finite(ray.o) ||
        !is_finite(ray.d)) {
        r.parallel = true;  // no defined crossing: a miss for every method
        return r;
    }
    const ZVec a = scaled(tri.v0);
    const ZVec e1 = sub(scaled(tri.v1), a);
    const ZVec e2 = sub(scaled(tri.v2), a);
    const ZVec s = sub(scaled(ray.o), a);
    const ZVec d = scaled(ray.d);
    // Cramer's rule for O + tD = A + beta e1 + gamma e2 (the Moller-Trumbore arrangement).
    const ZVec p = cross(d, e2);
    const mpz_class det = dot(e1, p);
    if (det == 0) {
        r.parallel = true;
        return r;
    }
    const ZVec q = cross(s, e1);
    const mpz_class beta_num = dot(s, p);
    const mpz_class gamma_num = dot(d, q);
    const mpz_class t_num = dot(e2, q);
    const mpz_class alpha_num = det - beta_num - gamma_num;

    r.t = rounded_ratio(t_num, det);
    r.beta = rounded_ratio(beta_num, det);
    r.gamma = rounded_ratio(gamma_num, det);
    const mpz_class& min_num =
        (beta_num * sgn(det) <= gamma_num * sgn(det))
            ? ((beta_num * sgn(det) <= alpha_num * sgn(det)) ? beta_num : alpha_num)
            : ((gamma_num * sgn(det) <= alpha_num * sgn(det)) ? gamma_num : alpha_num);
    r.edge_distance = rounded_ratio(min_num, det);

    const int sign = sgn(det);
    const mpz_class abs_det = abs(det);
    const bool inside = beta_num * sign >= 0 && gamma_num * sign >= 0 && alpha_num * sign >= 0;
    // t >= t_min  <=>  t_num sign 2^149 >= t_min_int |det|  (t_min = t_min_int 2^-149).
    mpz_class t_lhs = t_num * sign;
    mpz_mul_2exp(t_lhs.get_mpz_t(), t_lhs.get_mpz_t(), float_scale_log2);
    bool in_range = !std::isnan(ray.t_min) && !std::isnan(ray.t_max);
    if (std::isfinite(ray.t_min)) in_range = in_range && t_lhs >= scaled_integer(ray.t_min) * abs_det;
    else in_range = in_range && ray.t_min < 0.0f;  // -inf accepts every t; +inf none
    if (std::isfinite(ray.t_max)) in_range = in_range && t_lhs <= scaled_integer(ray.t_max) * abs_det;
    else in_range = in_range && ray.t_max > 0.0f;
    r.hit = inside && in_range;
    return r;
}

ExactTri ExactTri::from_vertices(Vec3f a, Vec3f b, Vec3f c, DegenerateCount& degenerate) {
    if (!triangle_geometry(a, b, c)) ++degenerate.count;
    return ExactTri{Triangle{a, b, c}};
}

bool ExactTri::intersect(const Ray& ray, float t_max, TriHit& hit) const noexcept {
    Ray clipped = ray;
    clipped.t_max = t_max;
    const ExactResult r = exact_intersect(tri, clipped);
    if (!r.hit) return false;
    hit = TriHit{static_cast<float>(r.t), static_cast<float>(r.beta), static_cast<float>(r.gamma)};
    return true;
}

}  // namespace tripla
