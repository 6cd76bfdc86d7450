#pragma once
/// SoA packs of Wald's projection record (tri_projection.h; Wald 2004, PhD thesis, sec. 7.1;
/// Benthin 2006; Havel 2008, eq. (4)): one ray against W = 4 (SSE) or W = 8 (AVX2)
/// triangles, what the wide BVH leaves hold. `ProjectionPack8` / `ProjectionPack4`.
///
/// Layout (SoA, W values per row, byte offsets for W = 8 / W = 4; 40 bytes per triangle,
/// the scalar record's two pad floats dropped; 320 / 160 bytes per pack, 64 / 32-byte
/// aligned):
///   row 0..3 at   0 /   0: n_u, n_v, n_d, k    plane O_k + t D_k + n_u P_u + n_v P_v = n_d
///   row 4..6 at 128 /  64: b_u, b_v, b_d       beta  = b_u P_u + b_v P_v + b_d
///   row 7..9 at 224 / 112: c_u, c_v, c_d       gamma = c_u P_u + c_v P_v + c_d
/// k is int32 (0, 1, 2: the lane's dominant normal axis), u = (k+1) mod 3, v = (k+2) mod 3.
///
/// Per-lane axes without a modulo: the ray prep holds O and D repeated as
/// (x, y, z, x, y, z, x, y), so elements k, k+1, k+2 (k <= 2, indices <= 4) are O_k, O_u,
/// O_v; one _mm256_permutevar8x32_ps per operand gathers them for all lanes (the 4-wide pack
/// uses the low half of the same permute).
///
/// Each lane evaluates ProjectionTri::intersect with the same operations in the same order
/// and no FMA, so lanes and the scalar record agree bit for bit on hit/miss and t, beta,
/// gamma — tests/unit/geom/pack_simd_test.cpp, PackMatchesScalar*. Lanes past the
/// last triangle hold ProjectionTri::never_hit() (k = 0, b_d = -1: beta = -1 always).
///
/// NaN: ordered comparisons (_CMP_GE_OQ, _CMP_LE_OQ) reject a NaN in any lane.
/// Thread safety: packs are immutable values.
#include <immintrin.h>

#include <cstddef>
#include <cstdint>
#include <span>

#include "geom/hit.h"
#include "geom/ray.h"
#include "geom/ray_packet.h"
#include "geom/tri_planes_simd.h"
#include "geom/tri_projection.h"
#include "geom/triangle.h"

namespace tripla {

/// The ray with each of O and D repeated as (x, y, z, x, y, z, x, y) for the axis gather.
struct alignas(32) ProjectionPackRay {
    float o_rep[8];
    float d_rep[8];
    float t_min;
};

namespace detail {

/// Per-lane axis indices and the permute that gathers ray components by them.
template <int W>
struct AxisGather;

template <>
struct AxisGather<8> {
    using I = __m256i;
    static I load(const std::int32_t* p) noexcept {
        return _mm256_load_si256(reinterpret_cast<const __m256i*>(p));
    }
    static I plus(I a, int b) noexcept { return _mm256_add_epi32(a, _mm256_set1_epi32(b)); }
    static __m256 pick(const float* rep, I idx) noexcept {
        return _mm256_permutevar8x32_ps(_mm256_load_ps(rep), idx);
    }
};

template <>
struct AxisGather<4> {
    using I = __m128i;
    static I load(const std::int32_t* p) noexcept {
        return _mm_load_si128(reinterpret_cast<const __m128i*>(p));
    }
    static I plus(I a, int b) noexcept { return _mm_add_epi32(a, _mm_set1_epi32(b)); }
    static __m128 pick(const float* rep, I idx) noexcept {
        // The upper four indices are undefined and only select the discarded upper half.
        return _mm256_castps256_ps128(
            _mm256_permutevar8x32_ps(_mm256_load_ps(rep), _mm256_castsi128_si256(idx)));
    }
};

}  // namespace detail

template <int W>
struct alignas(W == 8 ? 64 : 32) ProjectionPack {
    static_assert(W == 4 || W == 8);
    static constexpr int width = W;
    using Record = ProjectionTri;
    using RayPrep = ProjectionPackRay;

    float n_u[W], n_v[W], n_d[W];
    std::int32_t k[W];
    float b_u[W], b_v[W], b_d[W];
    float c_u[W], c_v[W], c_d[W];

    /// Up to W records in lanes 0..size-1; the rest never hit.
    static ProjectionPack from_records(std::span<const ProjectionTri> records) noexcept;
    /// Up to W triangles through ProjectionTri::from_vertices.
    static ProjectionPack from_vertices(std::span<const Triangle> tris,
                                        DegenerateCount& degenerate);
    /// The scalar record in lane i (pads zero).
    ProjectionTri lane(int i) const noexcept;

    [[gnu::always_inline]] static ProjectionPackRay prepare(const Ray& ray) noexcept {
        return ProjectionPackRay{
            {ray.o.x, ray.o.y, ray.o.z, ray.o.x, ray.o.y, ray.o.z, ray.o.x, ray.o.y},
            {ray.d.x, ray.d.y, ray.d.z, ray.d.x, ray.d.y, ray.d.z, ray.d.x, ray.d.y},
            ProjectionTri::checked_t_min(ray)};
    }

    /// Bit i set iff lane i hits with t in [ray.t_min, t_max]; fills `out` for those lanes.
    unsigned intersect_lanes(const ProjectionPackRay& ray, float t_max,
                             PackHits<W>& out) const noexcept;
    /// Closest hit: the lane with the smallest t (lowest lane on ties) and its hit, or -1.
    int intersect(const ProjectionPackRay& ray, float t_max, TriHit& hit) const noexcept {
        PackHits<W> lanes;
        return closest_lane<W>(intersect_lanes(ray, t_max, lanes), lanes, hit);
    }
    /// Any hit: the mask of hitting lanes (nonzero = occluded).
    unsigned hit_mask(const ProjectionPackRay& ray, float t_max) const noexcept {
        PackHits<W> lanes;
        return intersect_lanes(ray, t_max, lanes);
    }
    /// The transpose: the triangle of lane k against the eight rays of `rays`, its
    /// coefficients broadcast and its axes k, u, v picking the rays' component rows (an
    /// index, no branch). An all-ones lane (ray) iff it hits with t in [t_min, t_max];
    /// `out` holds t, beta, gamma there, bit for bit those of intersect_lanes (same
    /// operations, same order). The rays must be finite (the traversal drops the others,
    /// which is what checked_t_min does here).
    [[gnu::always_inline]] __m256 packet_lanes(int k, const RayPacket8& rays, __m256 t_max,
                                               PacketLaneHits& out) const noexcept;
};

using ProjectionPack4 = ProjectionPack<4>;
using ProjectionPack8 = ProjectionPack<8>;
static_assert(sizeof(ProjectionPack4) == 160 && sizeof(ProjectionPack8) == 320);
static_assert(offsetof(ProjectionPack8, b_u) == 128 && offsetof(ProjectionPack8, c_u) == 224);
static_assert(offsetof(ProjectionPack4, b_u) == 64 && offsetof(ProjectionPack4, c_u) == 112);

template <int W>
inline unsigned ProjectionPack<W>::intersect_lanes(const ProjectionPackRay& ray, float t_max,
                                                   PackHits<W>& out) const noexcept {
    using L = detail::Lanes<W>;
    using G = detail::AxisGather<W>;
    using F = typename L::F;
    const typename G::I ik = G::load(k);
    const typename G::I iu = G::plus(ik, 1);
    const typename G::I iv = G::plus(ik, 2);
    const F o_k = G::pick(ray.o_rep, ik), o_u = G::pick(ray.o_rep, iu), o_v = G::pick(ray.o_rep, iv);
    const F d_k = G::pick(ray.d_rep, ik), d_u = G::pick(ray.d_rep, iu), d_v = G::pick(ray.d_rep, iv);
    // ProjectionTri::intersect term by term:
    // det = (D_k + n_u D_u) + n_v D_v, t = (((n_d - O_k) - n_u O_u) - n_v O_v) / det.
    const F nu = L::load(n_u), nv = L::load(n_v);
    const F det = L::add(L::add(d_k, L::mul(nu, d_u)), L::mul(nv, d_v));
    const F t = L::div(
        L::sub(L::sub(L::sub(L::load(n_d), o_k), L::mul(nu, o_u)), L::mul(nv, o_v)), det);
    const F in_range = L::both(L::ge(t, L::broadcast(&ray.t_min)), L::le(t, L::broadcast(&t_max)));
    if (L::mask(in_range) == 0) return 0;
    // An infinite or NaN t (det == 0) gives an infinite or NaN beta or gamma: rejected below.
    const F p_u = L::add(o_u, L::mul(t, d_u));
    const F p_v = L::add(o_v, L::mul(t, d_v));
    const F beta =
        L::add(L::add(L::mul(L::load(b_u), p_u), L::mul(L::load(b_v), p_v)), L::load(b_d));
    const F gamma =
        L::add(L::add(L::mul(L::load(c_u), p_u), L::mul(L::load(c_v), p_v)), L::load(c_d));
    const F zero = L::set1(0.0f);
    const F one = L::set1(1.0f);
    const F inside =
        L::both(L::both(L::ge(beta, zero), L::ge(gamma, zero)), L::le(L::add(beta, gamma), one));
    const unsigned m = L::mask(L::both(in_range, inside));
    L::store(out.t, t);
    L::store(out.beta, beta);
    L::store(out.gamma, gamma);
    return m;
}

template <int W>
inline __m256 ProjectionPack<W>::packet_lanes(int lane, const RayPacket8& rays, __m256 t_max,
                                              PacketLaneHits& out) const noexcept {
    using L = detail::Lanes<8>;
    using F = L::F;
    // (k + 1) mod 3 and (k + 2) mod 3 without division, as ProjectionTri::intersect.
    constexpr int next[5] = {0, 1, 2, 0, 1};
    const int kk = k[lane];
    const int u = next[kk + 1], v = next[kk + 2];
    const F o_k = rays.o[kk], o_u = rays.o[u], o_v = rays.o[v];
    const F d_k = rays.d[kk], d_u = rays.d[u], d_v = rays.d[v];
    const F nu = L::broadcast(&n_u[lane]), nv = L::broadcast(&n_v[lane]);
    const F det = L::add(L::add(d_k, L::mul(nu, d_u)), L::mul(nv, d_v));
    const F t = L::div(
        L::sub(L::sub(L::sub(L::broadcast(&n_d[lane]), o_k), L::mul(nu, o_u)), L::mul(nv, o_v)), det);
    const F in_range = L::both(L::ge(t, rays.t_min), L::le(t, t_max));
    if (L::mask(in_range) == 0) return in_range;
    const F p_u = L::add(o_u, L::mul(t, d_u));
    const F p_v = L::add(o_v, L::mul(t, d_v));
    const F beta = L::add(L::add(L::mul(L::broadcast(&b_u[lane]), p_u), L::mul(L::broadcast(&b_v[lane]), p_v)),
                          L::broadcast(&b_d[lane]));
    const F gamma = L::add(L::add(L::mul(L::broadcast(&c_u[lane]), p_u), L::mul(L::broadcast(&c_v[lane]), p_v)),
                           L::broadcast(&c_d[lane]));
    return packet_hit_lanes(in_range, t, beta, gamma, out);
}

}  // namespace tripla
