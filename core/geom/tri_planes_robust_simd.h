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

/// PlanesRobustRay for the packs: the plain pack ray plus the per-ray magnitudes of the
/// bounds (|O|_1, |O|_inf, |D|_inf, the E_det factor gamma_5 |D|_1, computed in scalar
/// exactly as PlanesRobustTri does). The pack test reads the magnitudes through o_l1_lanes()
/// ... so that a local-origin pack's ray (PlanesRobustShiftedRay) can supply its own.
template <int W>
struct PlanesRobustPackRay {
    using F = typename detail::Lanes<W>::F;
    PlanesPackRay<W> plain;
    // Scalars, broadcast where used (a load operand each): as vectors they were 5 more
    // registers held across the traversal, which then spilled its own (tools/bench_rays).
    float o_l1, o_max, d_max, e_det;
    float c_det;  ///< (1 + gamma_1) E_det

    static PlanesRobustPackRay of(const Ray& ray) noexcept {
        const PlanesRobustRay r = PlanesRobustRay::of(ray);
        const float e_det = higham_gamma(5) * r.d_l1;
        return {PlanesPackRay<W>::of(ray), r.o_l1, r.o_max, r.d_max, e_det,
                (1.0f + higham_gamma(1)) * e_det};
    }
    const PlanesRobustPackRay& scalars() const noexcept { return *this; }
    F o_l1_lanes() const noexcept { return detail::Lanes<W>::broadcast(&o_l1); }
    F o_max_lanes() const noexcept { return detail::Lanes<W>::broadcast(&o_max); }
    PlanesRobustShiftedRay<W> shifted(const Vec3f& c) const noexcept;
};

/// A PlanesRobustPackRay with origin O - c (PlanesPackRay::shifted, in registers) and
/// |O - c|_1, |O - c|_inf lane for lane as PlanesRobustRay::of computes them for
/// LocalFrame::enter's ray ((|x| + |y|) + |z|; max is exact in any order).
template <int W>
struct PlanesRobustShiftedRay {
    using F = typename detail::Lanes<W>::F;
    PlanesPackRay<W> plain;
    F o_l1, o_max;
    const PlanesRobustPackRay<W>* base;

    const PlanesRobustPackRay<W>& scalars() const noexcept { return *base; }
    F o_l1_lanes() const noexcept { return o_l1; }
    F o_max_lanes() const noexcept { return o_max; }
};

template <int W>
inline PlanesRobustShiftedRay<W> PlanesRobustPackRay<W>::shifted(const Vec3f& c) const noexcept {
    using L = detail::Lanes<W>;
    const PlanesPackRay<W> moved = plain.shifted(c);
    const F abs_mask = L::set1(std::bit_cast<float>(0x7fffffffu));
    const F ax = L::both(moved.o[0], abs_mask), ay = L::both(moved.o[1], abs_mask),
            az = L::both(moved.o[2], abs_mask);
    return {moved, L::add(L::add(ax, ay), az), L::max_keep(L::max_keep(ax, ay), az), this};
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
    static RayPrep prepare(const Ray& ray) noexcept { return RayPrep::of(ray); }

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
    const F ox = r.plain.o[0], oy = r.plain.o[1], oz = r.plain.o[2];
    const F dx = r.plain.d[0], dy = r.plain.d[1], dz = r.plain.d[2];
    const F nx = L::load(p.n_x), ny = L::load(p.n_y), nz = L::load(p.n_z);
    const F det = L::add(L::add(L::mul(nx, dx), L::mul(ny, dy)), L::mul(nz, dz));
    const F dist =
        L::add(L::add(L::add(L::mul(nx, ox), L::mul(ny, oy)), L::mul(nz, oz)), L::load(p.d));
    const F t = L::div(L::neg(dist), det);
    const F in_range = L::both(L::ge(t, r.plain.t_min), L::le(t, L::broadcast(&t_max)));
    if (L::mask(in_range) == 0) return 0;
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
    // The scalar code's plain test (its fast path) is not evaluated: every bound is >= 0
    // (and-masked to +0 where none is given), so beta >= -bound accepts whatever beta >= 0
    // accepts, and the widened test alone is the scalar decision. No early return when every
    // in-range lane passes, or when none is near: in the study's timing set and on
    // elephant.glb that branch is unpredictable and measured slower (226 vs 196-233 Mtests/s,
    // tools/study_isect --quick; 0.87 vs 0.91 of planes on primary rays, tools/bench_rays).

    // add_bounds (tri_planes_robust.h), lane for lane.
    const F abs_mask = L::set1(std::bit_cast<float>(0x7fffffffu));
    const auto fabs = [&](F x) { return L::both(x, abs_mask); };
    const auto l1 = [&](F ax, F ay, F az) { return L::add(L::add(fabs(ax), fabs(ay)), fabs(az)); };
    const F abs_t = fabs(t);
    const F abs_det = fabs(det);
    const PlanesRobustPackRay<W>& per_ray = r.scalars();
    const F e_det = L::broadcast(&per_ray.e_det);
    // Scalar: !(abs_det > 2 e_det) gives bound 0; GT_OQ (ordered) is that predicate.
    F ok;
    if constexpr (W == 8) ok = _mm256_cmp_ps(abs_det, L::mul(L::set1(2.0f), e_det), _CMP_GT_OQ);
    else ok = _mm_cmp_ps(abs_det, L::mul(L::set1(2.0f), e_det), _CMP_GT_OQ);
    const F e_num = L::mul(L::set1(higham_gamma(7)), L::add(r.o_l1_lanes(), fabs(L::load(p.d))));
    // k = k0 + |t| k1 (tri_planes_robust.h): k0, k1 wait only for det, not for t.
    const F d_max = L::broadcast(&per_ray.d_max);
    const F g11 = L::set1(higham_gamma(11));
    const F q = L::div(L::set1(1.0f), L::sub(abs_det, e_det));
    const F k0 = L::add(L::mul(g11, r.o_max_lanes()), L::mul(L::mul(e_num, q), d_max));
    const F k1 = L::mul(d_max, L::add(L::set1(detail::robust_g11_plus_g1), L::mul(L::broadcast(&per_ray.c_det), q)));
    const F k = L::add(k0, L::mul(abs_t, k1));
    const F bb = L::add(L::mul(g11, fabs(db)), L::mul(l1(nbx, nby, nbz), k));
    const F bg = L::add(L::mul(g11, fabs(dg)), L::mul(l1(ngx, ngy, ngz), k));
    const F ba = L::add(L::add(bb, bg),
                        L::mul(L::set1(higham_gamma(2)), L::add(L::add(one, fabs(beta)), fabs(gamma))));
    // Lanes too close to parallel or over the cap get bound 0 (and-mask), as in the scalar
    // code (LE_OQ: a NaN bound fails the cap).
    // The negated bounds directly: (-slack) x is exactly -(slack x), the scalar -bound.
    const F neg_slack = L::set1(-detail::robust_bound_slack);
    const F neg_alpha_bound = L::mul(neg_slack, ba);
    ok = L::both(ok, L::ge(neg_alpha_bound, L::set1(-detail::robust_bound_cap)));
    const F widened =
        L::both(L::both(L::ge(beta, L::both(ok, L::mul(neg_slack, bb))),
                        L::ge(gamma, L::both(ok, L::mul(neg_slack, bg)))),
                L::ge(alpha, L::both(ok, neg_alpha_bound)));
    return L::mask(L::both(in_range, widened));
}

}  // namespace tripla
