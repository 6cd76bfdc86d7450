#pragma once
/// The hole-free three-plane test ("planes-robust"): the 48-byte PlanesTri record and its
/// operations (tri_planes.h; Havel 2008, sec. 3.1, eqs. (1), (2)), but beta, gamma and
/// alpha = 1 - beta - gamma are accepted when each is >= -bound, where bound is a rigorous
/// upper bound on the rounding error of that value, computed per test from magnitudes the
/// test already has (pbrt-v4 sec. 6.8's style of gamma_n bounds; tri_watertight.h uses the
/// same for t). If the exact crossing point lies in the closed triangle, every computed
/// barycentric is >= -bound, so the triangle accepts: a ray through a shared edge or vertex
/// is accepted by at least one triangle of its fan (no holes) —
/// tests/hard/planes_robust_test.cpp. The price: rays within 2 * bound of an edge may be
/// accepted by both neighbours (double hits), and a false hit always lies within 2 * bound
/// (barycentric units, bound <= 1; median 4.5e-5 on random unit pairs) of an edge of the
/// triangle it hits.
///
/// Error bound (ours). u = 2^-24, gamma_n = higham_gamma(n) = n u / (1 - n u), and for
/// vectors |a|.|b| = sum_i |a_i| |b_i|. Starred values are exact (the true triangle's plane
/// and barycentric functions, the true ray); the rest are what the float code computes.
/// The test evaluates, in this order (no FMA: -ffp-contract=off):
///   det = n.D                      3 products, 2 sums            -> 3 roundings
///   num = -(n.O + d)               3 products, 3 sums (negation exact) -> 4 roundings
///   t   = num / det                1 rounding
///   P_i = O_i + t D_i              2 roundings per component
///   beta = nb.P + d_beta           4 roundings (same for gamma)
///   alpha = (1 - beta) - gamma     2 roundings
/// Every stored coefficient differs from its exact value by at most 2 u relative to the
/// magnitude it is multiplied into (1/2 ulp from the single rounding to float, tri_planes.cpp,
/// plus the double precompute, below 2^-40 relative for triangles of aspect < 1e8); and a
/// local-origin record (tri_planes_local.h) sees O' = fl(O - C), 1 more rounding of O.
/// With M = |O| + |t| |D| (componentwise):
///   E_num = gamma_7 (|n|.|O| + |d|)      4 evaluation + 2 coefficient + 1 origin roundings
///   E_det = gamma_5 |n|.|D|              3 evaluation + 2 coefficient
///   |t - t*| <= dt = gamma_1 |t| + (E_num + (1 + gamma_1) |t| E_det) / (|det| - E_det)
///          (from (t/(1+delta)) (det* + e_det) = num* + e_num, |det*| >= |det| - E_det)
///   |beta - beta*| <= gamma_11 (|nb|.M + |d_beta|) + dt |nb|.|D|
///          (4 evaluation + 2 coefficient roundings on |nb|.|P| + |d_beta| with
///           |P| <= (1 + gamma_2) M, plus 2 for P and 1 for the origin shift on |nb|.M:
///           (gamma_6 (1 + gamma_2) + gamma_3 <= gamma_11); the dt term moves P along D)
///   |alpha - alpha*| <= bound_beta + bound_gamma + gamma_2 (1 + |beta| + |gamma|)
/// Cheaper, still rigorous, forms of the magnitudes (Hoelder; measured 2.3x cheaper bound
/// code in the packs than the componentwise sums): |n_i| <= 1 (unit normal, rounded), so
/// |n|.|O| <= |O|_1 and |n|.|D| <= |D|_1, per-ray constants; |nb|.M <= |nb|_1 |M|_inf with
/// |M|_inf <= |O|_inf + |t| |D|_inf, and |nb|.|D| <= |nb|_1 |D|_inf. So, with
/// den = |det| - E_det (the denominator of dt),
///   E_num = gamma_7 (|O|_1 + |d|),  E_det = gamma_5 |D|_1,
///   bound_beta = gamma_11 |d_beta| + |nb|_1 k,  k = gamma_11 (|O|_inf + |t| |D|_inf) + dt |D|_inf.
/// No division: the test compares den * beta with den * bound_beta (den > 0), and den * k
/// regroups without 1 / den (the same real number):
///   den k = den (gamma_11 |O|_inf + |t| (gamma_11 + gamma_1) |D|_inf)
///           + |D|_inf (E_num + |t| (1 + gamma_1) E_det).
/// The per-ray factors (gamma_11 |O|_inf, (gamma_11 + gamma_1) |D|_inf, gamma_7 |D|_inf,
/// (1 + gamma_1) E_det |D|_inf, each times -bound_slack) are made once per ray
/// (PlanesRobustRay), and each floor -slack den bound is evaluated as x0 + |t| x1 with
/// x0, x1 from det alone (computed while t's division runs, so that one product and one sum
/// wait for t): no division (a 1 / den form costs a second division per pack) and a
/// decision that is ready almost as soon as the plain test's (docs/performance.md).
/// alpha's own term gamma_2 (1 + |beta| + |gamma|) is taken as 5 gamma_2: a crossing inside
/// the triangle has beta*, gamma* <= 1, so with bounds <= robust_bound_cap = 1 the computed
/// |beta|, |gamma| <= 2; where they are larger, beta's or gamma's own test already decides
/// (the crossing is not inside), so only the hole-free guarantee matters and it holds.
/// The bounds are themselves evaluated in float, every term of one sign (they are formed
/// negated, the floors -bound): at most 18 roundings along the longest chain (|D|_1 ->
/// E_det -> (1 + gamma_1) E_det -> times -slack, |D|_inf -> k1 -> |nb|_1 k1 -> alpha1 ->
/// times |t| -> the last sum: 12; den's rounding and E_det's against their real values: 4;
/// fl(den beta): 1; the rounded -slack: 1), each rounding toward zero at worst (den >= |det| / 2 keeps its
/// relative error within 2 u), so the bound is scaled by bound_slack = 1 + gamma_24 (covers
/// (1 - u)^-22 and the rounding of the gamma constants themselves).
/// A ray within rounding of parallel to the plane (|det| <= 2 E_det, i.e. |cos| below
/// 10 u |D|_1 / |D|_2 <= 1.1e-6), and any test whose alpha bound exceeds robust_bound_cap =
/// 1, gets bound 0, i.e. the plain planes decision: no guarantee there (holes possible),
/// but no false hit farther than 2 (barycentric) from an edge either. Global records reach
/// the cap beyond ~1e4 x the mesh size from the origin (shared-mesh cases); local records
/// do not.
///
/// Any-hit and closest-hit queries: a double hit is two accepted triangles of the same fan at
/// (within rounding) the same t, so the closest hit is one of them either way, and an
/// any-hit (shadow) query only needs one: both answers stay correct, only the counts of
/// accepted triangles change. What the widening can change is a miss within 2 * bound of an
/// edge becoming a hit (a shadow ray grazing past a silhouette edge by less than that).
///
/// NaN: every comparison is ordered, so a NaN in the ray, t or any bound rejects.
/// Thread safety: records are immutable values.
#include <cmath>
#include <string_view>

#include "geom/hit.h"
#include "geom/ray.h"
#include "geom/record_concept.h"
#include "geom/tri_planes.h"
#include "geom/triangle.h"
#include "math/error_bounds.h"
#include "math/vec.h"

namespace tripla {

/// The SoA pack form (tri_*_simd.h), declared here for the record's Pack trait.
template <int W>
struct PlanesRobustPack;

namespace detail {

/// See the header comment for every constant.
inline constexpr float robust_bound_slack = 1.0f + higham_gamma(24);
inline constexpr float robust_neg_slack = -robust_bound_slack;
inline constexpr float robust_g11_plus_g1 = higham_gamma(11) + higham_gamma(1);
/// -slack gamma_11 (|d_beta|'s factor, and |O|_inf's), -slack 5 gamma_2 (alpha's own term).
inline constexpr float robust_neg_g11 = robust_neg_slack * higham_gamma(11);
inline constexpr float robust_neg_alpha_term = robust_neg_slack * (5.0f * higham_gamma(2));
/// Largest widening (barycentric units): a test whose alpha bound exceeds it gets the plain
/// decision. Without a cap, a ray within a few roundings of parallel to a far plane has a t
/// uncertain by ~100 % and bounds of 1e6, and is accepted by triangles it passes at any
/// distance (found by tools/bench_rays' brute-force check on armadillo: hits at t ~ 3e7).
/// With 1 (a false hit lies within two triangle widths of an edge at worst) the guarantee
/// holds for global records on the shared-mesh cases up to offset 1e4 (measured: 0 holes;
/// 1/4 leaks 98 of 6000 rays at 1e4, 1/16 leaks at 1e3) and for local records at every
/// offset measured (1e5) — tests/hard/planes_robust_test.cpp. The test compares alpha's
/// floor (-den * alpha_bound) with -den * cap (exact for cap 1).
inline constexpr float robust_bound_cap = 1.0f;

}  // namespace detail

/// What the robust test needs per ray (prepared once per ray, not per triangle): the ray, the
/// norms of its origin and direction, and the bounds' per-ray factors (header comment), the
/// "neg_" ones times -bound_slack.
struct PlanesRobustRay {
    Ray ray;
    float o_l1;              ///< |O|_1
    float e_det, two_e_det;  ///< E_det = gamma_5 |D|_1, and 2 E_det (the parallel threshold)
    float neg_o_term;        ///< -slack gamma_11 |O|_inf
    float neg_t_term;        ///< -slack (gamma_11 + gamma_1) |D|_inf
    float neg_num_term;      ///< -slack gamma_7 |D|_inf (times |O|_1 + |d|: E_num |D|_inf)
    float neg_det_term;      ///< -slack (1 + gamma_1) E_det |D|_inf

    /// Inlined by force: called once per ray before the traversal, and out of line it cost a
    /// call per ray (tools/bench_rays, primary rays).
    [[gnu::always_inline]] static PlanesRobustRay of(const Ray& r) noexcept {
        const Vec3f ao = abs(r.o), ad = abs(r.d);
        const float o_max = max_component(ao), d_max = max_component(ad);
        const float e_det = higham_gamma(5) * ((ad.x + ad.y) + ad.z);
        return {r,
                (ao.x + ao.y) + ao.z,
                e_det,
                2.0f * e_det,
                detail::robust_neg_g11 * o_max,
                (detail::robust_neg_slack * detail::robust_g11_plus_g1) * d_max,
                (detail::robust_neg_slack * higham_gamma(7)) * d_max,
                (detail::robust_neg_slack * ((1.0f + higham_gamma(1)) * e_det)) * d_max};
    }
};

/// One robust planes test, before the decision: the computed t, beta, gamma, alpha; the
/// decision's scale and floors (accept iff scale * x >= x's floor for beta, gamma, alpha;
/// scale = den and floor = -den * bound, or scale 1 and floor 0 where no bound is given: the
/// plain decision); and, for reports and tests, the bounds in barycentric units (-floor /
/// scale, rounded up).
struct PlanesBounded {
    bool t_in_range = false;
    float t = 0.0f, beta = 0.0f, gamma = 0.0f, alpha = 0.0f;
    float scale = 1.0f;
    float beta_floor = 0.0f, gamma_floor = 0.0f, alpha_floor = 0.0f;
    float beta_bound = 0.0f, gamma_bound = 0.0f, alpha_bound = 0.0f;
};

namespace detail {

inline float l1_norm(Vec3f a) noexcept {
    return (std::abs(a.x) + std::abs(a.y)) + std::abs(a.z);
}

}  // namespace detail

/// The planes test of tri_planes.h without a decision: t, beta, gamma bit-identical to
/// PlanesTri's (same operations in the same order), alpha = (1 - beta) - gamma; bounds 0.
inline PlanesBounded planes_values(const PlanesCoefficients& c, const Ray& ray,
                                   float t_max) noexcept {
    PlanesBounded out;
    const float det = dot(c.n, ray.d);
    const float t = -(dot(c.n, ray.o) + c.d) / det;
    // Ordered: a NaN t (0/0) is out of range.
    if (!(t >= ray.t_min && t <= t_max)) return out;
    const Vec3f p = ray.o + t * ray.d;
    out.t_in_range = true;
    out.t = t;
    out.beta = dot(c.n_beta, p) + c.d_beta;
    out.gamma = dot(c.n_gamma, p) + c.d_gamma;
    out.alpha = (1.0f - out.beta) - out.gamma;
    return out;
}

/// Fills in the error bounds of the header comment for values from planes_values (det is
/// recomputed: the same 5 operations, cheaper than carrying it through the fast path). The
/// pack form (tri_planes_robust_simd.h) evaluates the same expressions in the same order.
inline void add_bounds(const PlanesCoefficients& c, const PlanesRobustRay& r,
                       PlanesBounded& out) noexcept {
    const float abs_det = std::abs(dot(c.n, r.ray.d));
    // Within rounding of parallel: no bound can be given cheaply; plain planes decision.
    if (!(abs_det > r.two_e_det)) return;
    const float den = abs_det - r.e_det;
    // Each floor as x0 + |t| x1 (header comment): x0 and x1 need only det, so the packs
    // compute them while t's division runs, and only one product and one sum wait for t.
    const float k0 = den * r.neg_o_term + r.neg_num_term * (r.o_l1 + std::abs(c.d));
    const float k1 = den * r.neg_t_term + r.neg_det_term;
    const float h = den * detail::robust_neg_g11;
    const float l_beta = detail::l1_norm(c.n_beta), l_gamma = detail::l1_norm(c.n_gamma);
    const float beta0 = l_beta * k0 + std::abs(c.d_beta) * h, beta1 = l_beta * k1;
    const float gamma0 = l_gamma * k0 + std::abs(c.d_gamma) * h, gamma1 = l_gamma * k1;
    const float alpha0 = (beta0 + gamma0) + den * detail::robust_neg_alpha_term;
    const float alpha1 = beta1 + gamma1;
    const float abs_t = std::abs(out.t);
    const float beta_floor = beta0 + abs_t * beta1;
    const float gamma_floor = gamma0 + abs_t * gamma1;
    const float alpha_floor = alpha0 + abs_t * alpha1;
    // alpha's bound is the largest; beyond the cap the crossing is too uncertain to widen.
    if (!(alpha_floor >= -den * detail::robust_bound_cap)) return;
    out.scale = den;
    out.beta_floor = beta_floor;
    out.gamma_floor = gamma_floor;
    out.alpha_floor = alpha_floor;
}

/// planes_values with the bounds, also in barycentric units (for the tests and reports; the
/// decision itself needs only the floors, so robust_intersect skips these three divisions).
inline PlanesBounded planes_with_bounds(const PlanesCoefficients& c, const PlanesRobustRay& r,
                                        float t_max) noexcept {
    PlanesBounded out = planes_values(c, r.ray, t_max);
    if (!out.t_in_range) return out;
    add_bounds(c, r, out);
    if (!(out.alpha_floor < 0.0f)) return out;  // no bound given (a given floor is < 0)
    // -floor / den rounded, then up by 2 ulp: at least the real bound the floor stands for.
    constexpr float up = 1.0f + 4.0f * float_unit_roundoff;
    out.beta_bound = (-out.beta_floor / out.scale) * up;
    out.gamma_bound = (-out.gamma_floor / out.scale) * up;
    out.alpha_bound = (-out.alpha_floor / out.scale) * up;
    return out;
}

/// Accepts a bounded test: scale * each barycentric >= its floor (ordered: NaN rejects). With
/// scale 1 and floors 0 this is the plain test (x * 1 is exact).
inline bool accept_bounded(const PlanesBounded& b, TriHit& hit) noexcept {
    if (!(b.t_in_range && b.beta * b.scale >= b.beta_floor && b.gamma * b.scale >= b.gamma_floor &&
          b.alpha * b.scale >= b.alpha_floor))
        return false;
    hit = TriHit{b.t, b.beta, b.gamma};
    return true;
}

/// The robust decision with a fast path: a crossing accepted with bound 0 (inside the
/// triangle as computed) is accepted without computing the bounds, since every floor is
/// <= 0 and the scale > 0 (or NaN, which only NaN values produce, and those fail the plain
/// test too); the
/// bounds are computed only for rays in the t range that the plain test rejects. Same
/// answers as accept_bounded(planes_with_bounds(...)) — tests/hard/planes_robust_test.cpp.
inline bool robust_intersect(const PlanesCoefficients& c, const PlanesRobustRay& r, float t_max,
                             TriHit& hit) noexcept {
    PlanesBounded b = planes_values(c, r.ray, t_max);
    if (!b.t_in_range) return false;
    if (!(b.beta >= 0.0f && b.gamma >= 0.0f && b.alpha >= 0.0f)) add_bounds(c, r, b);
    return accept_bounded(b, hit);
}

struct PlanesRobustTri {
    PlanesCoefficients planes;

    using RayPrep = PlanesRobustRay;
    static constexpr std::string_view name() { return "planes-robust"; }
    static constexpr std::string_view summary() { return "three-plane record with a rounding-error bound: no holes at shared edges"; }
    static constexpr RecordFrame frame = RecordFrame::global;
    static constexpr bool widens_edges = true;
    template <int W>
    using Pack = PlanesRobustPack<W>;
    static PlanesRobustTri from_vertices(Vec3f a, Vec3f b, Vec3f c, DegenerateCount& degenerate) {
        return PlanesRobustTri{PlanesCoefficients::compute(a, b, c, degenerate)};
    }
    static PlanesRobustRay prepare(const Ray& ray) noexcept { return PlanesRobustRay::of(ray); }

    PlanesBounded bounded(const PlanesRobustRay& ray, float t_max) const noexcept {
        return planes_with_bounds(planes, ray, t_max);
    }
    bool intersect(const PlanesRobustRay& ray, float t_max, TriHit& hit) const noexcept {
        return robust_intersect(planes, ray, t_max, hit);
    }
};
static_assert(sizeof(PlanesRobustTri) == 48);
static_assert(TriangleRecord<PlanesRobustTri>);

}  // namespace tripla
