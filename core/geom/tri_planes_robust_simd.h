#pragma once
/// SoA pack form of the hole-free planes test (tri_planes_robust.h): one ray against W = 4
/// (SSE) or 8 (AVX) PlanesRobustTri records, the storage of PlanesPack<W> (48 bytes per
/// triangle, tri_planes_simd.h). Each lane evaluates exactly the scalar operations in the
/// same order (planes_values, then add_bounds: no FMA, -ffp-contract=off), so a lane and
/// PlanesRobustTri::intersect agree bit for bit on hit/miss, t, beta and gamma —
/// tests/hard/planes_robust_test.cpp, PackMatchesScalar. The bounds are computed for the
/// whole pack when some lane is in the t range; a lane is accepted when the plain test or
/// the bounded test accepts it (the scalar fast path's decision).
/// NaN: ordered compares, a NaN lane rejects. Thread safety: immutable values.
#include <bit>
#include <cstdint>
#include <span>

#include "geom/tri_planes_robust.h"
#include "geom/tri_planes_simd.h"

namespace tripla {

template <int W>
struct PlanesRobustShiftedRay;

/// PlanesRobustRay for the packs: the plain pack ray plus the per-ray factors of the bounds,
/// computed in scalar by PlanesRobustRay::of (bit for bit the scalar test's). The pack test
/// reads the two origin-dependent ones through o_l1_lanes() and neg_o_term_lanes(), so that
/// a local-origin pack's ray (PlanesRobustShiftedRay) can supply its own.
namespace detail {
inline const float* component(const Vec3f& v, int axis) noexcept {
    return axis == 0 ? &v.x : (axis == 1 ? &v.y : &v.z);
}
}  // namespace detail

template <int W>
struct PlanesRobustPackRay {
    using F = typename detail::Lanes<W>::F;
    // Scalars only, broadcast where used (a load operand each): held as vectors across the
    // traversal (the plain pack ray's 7, and 5 bound factors) they pushed the node loop's
    // box-ray registers to the stack (tools/bench_rays, perf annotate on elephant.glb).
    PlanesRobustRay factors;

    [[gnu::always_inline]] static PlanesRobustPackRay of(const Ray& ray) noexcept {
        return {PlanesRobustRay::of(ray)};
    }
    const PlanesRobustRay& scalars() const noexcept { return factors; }
    F o(int axis) const noexcept { return detail::Lanes<W>::broadcast(detail::component(factors.ray.o, axis)); }
    F d(int axis) const noexcept { return detail::Lanes<W>::broadcast(detail::component(factors.ray.d, axis)); }
    F t_min() const noexcept { return detail::Lanes<W>::broadcast(&factors.ray.t_min); }
    F o_l1_lanes() const noexcept { return detail::Lanes<W>::broadcast(&factors.o_l1); }
    F neg_o_term_lanes() const noexcept { return detail::Lanes<W>::broadcast(&factors.neg_o_term); }
    PlanesRobustShiftedRay<W> shifted(const Vec3f& c) const noexcept;
};

/// A PlanesRobustPackRay with origin O - c (in registers, lane for lane the scalar fl(O - c)
/// of LocalFrame::enter) and |O - c|_1 and -slack gamma_11 |O - c|_inf lane for lane as
/// PlanesRobustRay::of computes them for the entered ray ((|x| + |y|) + |z|; max is exact in
/// any order).
template <int W>
struct PlanesRobustShiftedRay {
    using F = typename detail::Lanes<W>::F;
    F origin[3];
    F o_l1, neg_o_term;
    const PlanesRobustPackRay<W>* base;

    const PlanesRobustRay& scalars() const noexcept { return base->factors; }
    F o(int axis) const noexcept { return origin[axis]; }
    F d(int axis) const noexcept { return base->d(axis); }
    F t_min() const noexcept { return base->t_min(); }
    F o_l1_lanes() const noexcept { return o_l1; }
    F neg_o_term_lanes() const noexcept { return neg_o_term; }
};

template <int W>
inline PlanesRobustShiftedRay<W> PlanesRobustPackRay<W>::shifted(const Vec3f& c) const noexcept {
    using L = detail::Lanes<W>;
    const F ox = L::sub(o(0), L::broadcast(&c.x)), oy = L::sub(o(1), L::broadcast(&c.y)),
            oz = L::sub(o(2), L::broadcast(&c.z));
    const F abs_mask = L::set1(std::bit_cast<float>(0x7fffffffu));
    const F ax = L::both(ox, abs_mask), ay = L::both(oy, abs_mask), az = L::both(oz, abs_mask);
    return {{ox, oy, oz},
            L::add(L::add(ax, ay), az),
            L::mul(L::set1(detail::robust_neg_g11), L::max_keep(L::max_keep(ax, ay), az)),
            this};
}

template <int W>
struct alignas(64) PlanesRobustPack {
    static constexpr int width = W;
    using Record = PlanesRobustTri;
    using RayPrep = PlanesRobustPackRay<W>;

    PlanesPack<W> planes;

    static PlanesRobustPack from_records(std::span<const PlanesRobustTri> records) noexcept {
        PlanesTri lanes[W];
        for (std::size_t i = 0; i < records.size(); ++i) lanes[i] = PlanesTri{records[i].planes};
        return PlanesRobustPack{PlanesPack<W>::from_records(std::span<const PlanesTri>(lanes, records.size()))};
    }
    /// Up to W triangles: the coefficients of PlanesRobustTri::from_vertices (those of
    /// PlanesTri), the never-hit record in the padding lanes.
    static PlanesRobustPack from_vertices(std::span<const Triangle> tris, DegenerateCount& degenerate) {
        return PlanesRobustPack{PlanesPack<W>::from_vertices(tris, degenerate)};
    }
    /// Lane i as the scalar record (the inverse of from_records).
    PlanesRobustTri lane(int i) const noexcept { return PlanesRobustTri{planes.lane(i)}; }
    [[gnu::always_inline]] static RayPrep prepare(const Ray& ray) noexcept { return RayPrep::of(ray); }

    /// `Prep`: PlanesRobustPackRay<W> or PlanesRobustShiftedRay<W>.
    template <class Prep>
    unsigned intersect_lanes(const Prep& r, float t_max, PackHits<W>& out) const noexcept;
    template <class Prep>
    int intersect(const Prep& r, float t_max, TriHit& hit) const noexcept {
        PackHits<W> lanes;
        return closest_lane<W>(intersect_lanes(r, t_max, lanes), lanes, hit);
    }
    template <class Prep>
    unsigned hit_mask(const Prep& r, float t_max) const noexcept {
        PackHits<W> lanes;
        return intersect_lanes(r, t_max, lanes);
    }
};
using PlanesRobustPack4 = PlanesRobustPack<4>;
using PlanesRobustPack8 = PlanesRobustPack<8>;
static_assert(sizeof(PlanesRobustPack8) == 384 && sizeof(PlanesRobustPack4) == 192);

template <int W>
template <class Prep>
inline unsigned PlanesRobustPack<W>::intersect_lanes(const Prep& r, float t_max,
                                                     PackHits<W>& out) const noexcept {
    using L = detail::Lanes<W>;
    using F = typename L::F;
    const PlanesPack<W>& p = planes;
    const F ox = r.o(0), oy = r.o(1), oz = r.o(2);
    const F dx = r.d(0), dy = r.d(1), dz = r.d(2);
    const F nx = L::load(p.n_x), ny = L::load(p.n_y), nz = L::load(p.n_z);
    const F det = L::add(L::add(L::mul(nx, dx), L::mul(ny, dy)), L::mul(nz, dz));
    const F dist =
        L::add(L::add(L::add(L::mul(nx, ox), L::mul(ny, oy)), L::mul(nz, oz)), L::load(p.d));
    const F t = L::div(L::neg(dist), det);
    using K = detail::LaneMasks<W>;
    const typename K::M in_range = K::both(K::ge(t, r.t_min()), K::le(t, L::broadcast(&t_max)));
    if (K::bits(in_range) == 0) return 0;
    const F px = L::add(ox, L::mul(t, dx));
    const F py = L::add(oy, L::mul(t, dy));
    const F pz = L::add(oz, L::mul(t, dz));
    const F nbx = L::load(p.nb_x), nby = L::load(p.nb_y), nbz = L::load(p.nb_z);
    const F ngx = L::load(p.ng_x), ngy = L::load(p.ng_y), ngz = L::load(p.ng_z);
    const F db = L::load(p.d_beta), dg = L::load(p.d_gamma);
    const F beta = L::add(L::add(L::add(L::mul(nbx, px), L::mul(nby, py)), L::mul(nbz, pz)), db);
    const F gamma = L::add(L::add(L::add(L::mul(ngx, px), L::mul(ngy, py)), L::mul(ngz, pz)), dg);
    const F one = L::set1(1.0f);
    const F alpha = L::sub(L::sub(one, beta), gamma);
    L::store(out.t, t);
    L::store(out.beta, beta);
    L::store(out.gamma, gamma);
    // The decision is the scalar one: the plain test (the scalar fast path) or, where a bound
    // is given, den * x >= x's floor for beta, gamma, alpha. No early return when every
    // in-range lane passes, or when none is near: in the study's timing set and on
    // elephant.glb that branch is unpredictable and measured slower (226 vs 196-233 Mtests/s,
    // tools/study_isect --quick; 0.87 vs 0.91 of planes on primary rays, tools/bench_rays).

    // add_bounds (tri_planes_robust.h), lane for lane.
    const F abs_mask = L::set1(std::bit_cast<float>(0x7fffffffu));
    const auto fabs = [&](F x) { return L::both(x, abs_mask); };
    const auto l1 = [&](F ax, F ay, F az) { return L::add(L::add(fabs(ax), fabs(ay)), fabs(az)); };
    const PlanesRobustRay& per_ray = r.scalars();
    const F abs_det = fabs(det);
    // Scalar: !(abs_det > 2 e_det) gives no bound; GT_OQ (ordered) is that predicate.
    // Compares through LaneMasks (opmasks where the build has AVX-512VL).
    const typename K::M not_parallel = K::gt(abs_det, L::broadcast(&per_ray.two_e_det));
    const F den = L::sub(abs_det, L::broadcast(&per_ray.e_det));
    // Each floor as x0 + |t| x1, x0 and x1 from det alone (add_bounds).
    const F k0 = L::add(L::mul(den, r.neg_o_term_lanes()),
                        L::mul(L::broadcast(&per_ray.neg_num_term), L::add(r.o_l1_lanes(), fabs(L::load(p.d)))));
    const F k1 = L::add(L::mul(den, L::broadcast(&per_ray.neg_t_term)), L::broadcast(&per_ray.neg_det_term));
    const F h = L::mul(den, L::set1(detail::robust_neg_g11));
    const F l_beta = l1(nbx, nby, nbz), l_gamma = l1(ngx, ngy, ngz);
    const F beta0 = L::add(L::mul(l_beta, k0), L::mul(fabs(db), h)), beta1 = L::mul(l_beta, k1);
    const F gamma0 = L::add(L::mul(l_gamma, k0), L::mul(fabs(dg), h)), gamma1 = L::mul(l_gamma, k1);
    const F alpha0 = L::add(L::add(beta0, gamma0), L::mul(den, L::set1(detail::robust_neg_alpha_term)));
    const F alpha1 = L::add(beta1, gamma1);
    const F abs_t = fabs(t);
    const F beta_floor = L::add(beta0, L::mul(abs_t, beta1));
    const F gamma_floor = L::add(gamma0, L::mul(abs_t, gamma1));
    const F alpha_floor = L::add(alpha0, L::mul(abs_t, alpha1));
    // Lanes too close to parallel or over the cap take the plain decision alone, as in the
    // scalar code (GE_OQ: a NaN floor fails the cap). The plain test is ORed in rather than
    // selecting a scale of 1: it is ready early, and the widened test's compares need no
    // select on the floors' chain.
    const typename K::M ok = K::both(
        not_parallel, K::ge(alpha_floor, L::mul(L::neg(den), L::set1(detail::robust_bound_cap))));
    const F zero = L::set1(0.0f);
    const typename K::M plain = K::both(K::both(K::ge(beta, zero), K::ge(gamma, zero)), K::ge(alpha, zero));
    const typename K::M scaled =
        K::both(K::both(K::ge(L::mul(beta, den), beta_floor), K::ge(L::mul(gamma, den), gamma_floor)),
                K::ge(L::mul(alpha, den), alpha_floor));
    return K::bits(K::both(in_range, K::either(plain, K::both(ok, scaled))));
}

}  // namespace tripla
