#pragma once
/// SIMD forms of the three-plane test (tri_planes.h; Havel 2008, sec. 3.1, eqs. (1), (2);
/// Havel & Herout, IEEE TVCG 16(3), 2010, sec. 4):
///
/// - `PlanesDppsTri`: the 48-byte PlanesTri record read as three __m128 rows and dotted with
///   the ray by SSE4.1 `dpps`, the instruction the 2010 paper's listing is built on. A
///   TriangleRecord ("planes-dpps"), so the study times it beside the scalar forms.
/// - `PlanesPack<W>` (W = 4 SSE, W = 8 AVX): one ray against W records stored SoA, what the
///   wide BVH leaves hold. `PlanesPack8` / `PlanesPack4`.
///
/// dpps row layout (the PlanesTri record itself, offsets in bytes):
///   0: (n.x, n.y, n.z, d)      dotted with (O, 1) -> n.O + d, with (D, 0) -> det = n.D
///  16: (nb.x, nb.y, nb.z, d_b) dotted with (P, 1) -> beta
///  32: (ng.x, ng.y, ng.z, d_g) dotted with (P, 1) -> gamma
/// `dpps` adds the four products as (p0 + p1) + (p2 + p3) (Intel SDM, DPPS), the scalar code
/// as ((p0 + p1) + p2) + p3. det has a zero fourth product, so it is bit-identical to the
/// scalar det; n.O + d, beta and gamma differ by the summation order only, which
/// tests/unit/geom/tri_planes_simd_test.cpp bounds (DppsAgreesWithScalar*).
///
/// Pack layout (SoA, W floats per row, byte offsets for W = 8 / W = 4; 48 bytes per
/// triangle, 384 / 192 bytes = 6 / 3 cache lines per pack, 64-byte aligned):
///   row  0..3  at   0 /   0: n_x, n_y, n_z, d                  (offset 32 r / 16 r)
///   row  4..7  at 128 /  64: nb_x, nb_y, nb_z, d_beta
///   row  8..11 at 256 / 128: ng_x, ng_y, ng_z, d_gamma
/// Lane i holds exactly the coefficients of the i-th scalar record. Each lane evaluates the
/// scalar PlanesTri::intersect with the same operations in the same order (no FMA: the build
/// has -ffp-contract=off and the kernel writes none), so a pack lane and PlanesTri agree
/// bit for bit on hit/miss and t, beta, gamma — tests/unit/geom/tri_planes_simd_test.cpp,
/// PackMatchesScalar*. Lanes past the last triangle hold PlanesCoefficients::never_hit().
///
/// NaN: all comparisons are ordered (_CMP_GE_OQ, _CMP_LE_OQ, or `!(a >= b && ...)` in
/// scalar), false for a NaN operand, so a NaN anywhere in a lane rejects that lane.
/// Thread safety: records and packs are immutable values.
#include <immintrin.h>

#include <bit>
#include <cstddef>
#include <span>
#include <string_view>

#include "geom/hit.h"
#include "geom/ray.h"
#include "geom/ray_packet.h"
#include "geom/record_concept.h"
#include "geom/simd_lanes.h"
#include "geom/tri_planes.h"
#include "geom/triangle.h"

namespace tripla {

/// The ray as a pack test reads it: origin, direction and t_min broadcast to all lanes, once
/// per ray (the traversal keeps it across packs).
template <int W>
struct PlanesPackRay {
    using F = typename detail::Lanes<W>::F;
    F o[3], d[3], t_min;

    /// Inlined by force, like every per-ray setup of the traversal: out of line (GCC's choice
    /// for some records) it cost a call per ray (tools/bench_rays, primary rays).
    [[gnu::always_inline]] static PlanesPackRay of(const Ray& r) noexcept {
        using L = detail::Lanes<W>;
        return {{L::set1(r.o.x), L::set1(r.o.y), L::set1(r.o.z)},
                {L::set1(r.d.x), L::set1(r.d.y), L::set1(r.d.z)},
                L::set1(r.t_min)};
    }
    /// The same ray with origin O - c, lane for lane the scalar fl(O - c) of LocalFrame::enter
    /// (tri_planes_local.h): a local-origin pack's ray, made once per pack from registers.
    PlanesPackRay shifted(const Vec3f& c) const noexcept {
        using L = detail::Lanes<W>;
        return {{L::sub(o[0], L::broadcast(&c.x)), L::sub(o[1], L::broadcast(&c.y)),
                 L::sub(o[2], L::broadcast(&c.z))},
                {d[0], d[1], d[2]},
                t_min};
    }
};

/// Per-lane results of a pack test: valid only in the lanes whose bit is set in the mask
/// returned with them.
template <int W>
struct alignas(32) PackHits {
    float t[W];
    float beta[W];
    float gamma[W];
};

/// Of the lanes set in `mask`, the one with the smallest t (the lowest lane on ties: the
/// leaf-slot order every wide traversal breaks ties by, bvh/trace_query.h), or -1 when the
/// mask is empty; writes `hit` only for a lane. Both records' packs use it. The scalar loop over the set bits
/// is cheaper than a horizontal minimum for the one or two hits a leaf usually has.
template <int W>
inline int closest_lane(unsigned mask, const PackHits<W>& lanes, TriHit& hit) noexcept {
    if (mask == 0) return -1;
    int best = std::countr_zero(mask);
    for (unsigned rest = mask & (mask - 1); rest != 0; rest &= rest - 1) {
        const int i = std::countr_zero(rest);
        if (lanes.t[i] < lanes.t[best]) best = i;
    }
    hit = TriHit{lanes.t[best], lanes.beta[best], lanes.gamma[best]};
    return best;
}

// ---------------------------------------------------------------------------------------
// dpps form

/// The ray as the two dpps operands: (O, 1) and (D, 0).
struct DppsRay {
    __m128 o1;
    __m128 d0;
    float t_min;
};

struct PlanesDppsTri : PlanesCoefficients {
    using RayPrep = DppsRay;
    static constexpr std::string_view name() { return "planes-dpps"; }
    static constexpr std::string_view summary() { return "three-plane record dotted by SSE4.1 dpps (Havel & Herout 2010)"; }
    static constexpr RecordFrame frame = RecordFrame::global;
    static constexpr bool widens_edges = false;
    static PlanesDppsTri from_vertices(Vec3f a, Vec3f b, Vec3f c, DegenerateCount& degenerate) {
        return PlanesDppsTri{compute(a, b, c, degenerate)};
    }
    static DppsRay prepare(const Ray& ray) noexcept {
        return DppsRay{_mm_setr_ps(ray.o.x, ray.o.y, ray.o.z, 1.0f),
                       _mm_setr_ps(ray.d.x, ray.d.y, ray.d.z, 0.0f), ray.t_min};
    }

    bool intersect(const DppsRay& ray, float t_max, TriHit& hit) const noexcept {
        const auto* bytes = reinterpret_cast<const char*>(this);
        const __m128 plane = _mm_load_ps(reinterpret_cast<const float*>(bytes));
        // dpps immediate: high nibble = which products enter the sum, low nibble = which
        // result lanes receive it. 0x71 leaves out the fourth product, 0xF1 keeps it.
        const __m128 det = _mm_dp_ps(plane, ray.d0, 0x71);
        const __m128 dist = _mm_dp_ps(plane, ray.o1, 0xF1);
        const __m128 t = _mm_div_ss(_mm_xor_ps(dist, _mm_set_ss(-0.0f)), det);
        const float t_s = _mm_cvtss_f32(t);
        // det == 0 gives t = +-inf or NaN, rejected here or by the barycentric test below
        // (P then has an infinite or NaN component, w = 1 + inf * 0 = NaN), as in PlanesTri.
        if (!(t_s >= ray.t_min && t_s <= t_max)) return false;
        const __m128 p1 = _mm_add_ps(ray.o1, _mm_mul_ps(_mm_set1_ps(t_s), ray.d0));
        const __m128 plane_beta = _mm_load_ps(reinterpret_cast<const float*>(bytes + 16));
        const __m128 plane_gamma = _mm_load_ps(reinterpret_cast<const float*>(bytes + 32));
        const float beta = _mm_cvtss_f32(_mm_dp_ps(plane_beta, p1, 0xF1));
        const float gamma = _mm_cvtss_f32(_mm_dp_ps(plane_gamma, p1, 0xF1));
        if (!(beta >= 0.0f && gamma >= 0.0f && beta + gamma <= 1.0f)) return false;
        hit = TriHit{t_s, beta, gamma};
        return true;
    }
};
static_assert(sizeof(PlanesDppsTri) == 48 && alignof(PlanesDppsTri) == 16);
static_assert(offsetof(PlanesCoefficients, d) == 12);
static_assert(offsetof(PlanesCoefficients, n_beta) == 16);
static_assert(offsetof(PlanesCoefficients, n_gamma) == 32);
static_assert(TriangleRecord<PlanesDppsTri>);

// ---------------------------------------------------------------------------------------
// SoA packs

template <int W>
struct alignas(64) PlanesPack {
    static_assert(W == 4 || W == 8);
    static constexpr int width = W;
    using Record = PlanesTri;
    using RayPrep = PlanesPackRay<W>;

    float n_x[W], n_y[W], n_z[W], d[W];
    float nb_x[W], nb_y[W], nb_z[W], d_beta[W];
    float ng_x[W], ng_y[W], ng_z[W], d_gamma[W];

    /// Up to W records in lanes 0..size-1; the rest never hit.
    static PlanesPack from_records(std::span<const PlanesTri> records) noexcept;
    /// Up to W triangles through PlanesTri::from_vertices (same coefficients, same count of
    /// degenerate triangles).
    static PlanesPack from_vertices(std::span<const Triangle> tris, DegenerateCount& degenerate);
    /// The scalar record in lane i.
    PlanesTri lane(int i) const noexcept;

    [[gnu::always_inline]] static PlanesPackRay<W> prepare(const Ray& ray) noexcept {
        return PlanesPackRay<W>::of(ray);
    }

    /// Bit i set iff lane i hits with t in [ray.t_min, t_max]; fills `out` for those lanes.
    unsigned intersect_lanes(const PlanesPackRay<W>& ray, float t_max, PackHits<W>& out) const noexcept;
    /// Closest hit: the lane with the smallest t (lowest lane on ties) and its hit, or -1.
    int intersect(const PlanesPackRay<W>& ray, float t_max, TriHit& hit) const noexcept {
        PackHits<W> lanes;
        return closest_lane<W>(intersect_lanes(ray, t_max, lanes), lanes, hit);
    }
    /// Any hit: the mask of hitting lanes (nonzero = occluded).
    unsigned hit_mask(const PlanesPackRay<W>& ray, float t_max) const noexcept {
        PackHits<W> lanes;
        return intersect_lanes(ray, t_max, lanes);
    }
    /// The transpose: the triangle of lane k against the eight rays of `rays`, its
    /// coefficients broadcast (the three-plane record suits it: every step is a plane dot
    /// product). An all-ones lane (ray) iff it hits with t in [t_min, t_max]; `out` holds t,
    /// beta, gamma there. The same operations in the same order as intersect_lanes, so a
    /// ray's t, beta, gamma are bit for bit those of the one-ray test.
    [[gnu::always_inline]] __m256 packet_lanes(int k, const RayPacket8& rays, __m256 t_max,
                                               PacketLaneHits& out) const noexcept;
};

using PlanesPack4 = PlanesPack<4>;
using PlanesPack8 = PlanesPack<8>;
static_assert(sizeof(PlanesPack4) == 192 && sizeof(PlanesPack8) == 384);
static_assert(offsetof(PlanesPack8, nb_x) == 128 && offsetof(PlanesPack8, ng_x) == 256);
static_assert(offsetof(PlanesPack4, nb_x) == 64 && offsetof(PlanesPack4, ng_x) == 128);

template <int W>
inline unsigned PlanesPack<W>::intersect_lanes(const PlanesPackRay<W>& ray, float t_max,
                                               PackHits<W>& out) const noexcept {
    using L = detail::Lanes<W>;
    using F = typename L::F;
    const F ox = ray.o[0], oy = ray.o[1], oz = ray.o[2];
    const F dx = ray.d[0], dy = ray.d[1], dz = ray.d[2];
    // PlanesTri::intersect term by term: det = n.D, t = -(n.O + d) / det, with dot(a, b)
    // evaluated as (a.x b.x + a.y b.y) + a.z b.z.
    const F nx = L::load(n_x), ny = L::load(n_y), nz = L::load(n_z);
    const F det = L::add(L::add(L::mul(nx, dx), L::mul(ny, dy)), L::mul(nz, dz));
    const F dist =
        L::add(L::add(L::add(L::mul(nx, ox), L::mul(ny, oy)), L::mul(nz, oz)), L::load(d));
    const F t = L::div(L::neg(dist), det);
    using K = detail::LaneMasks<W>;
    const typename K::M in_range = K::both(K::ge(t, ray.t_min), K::le(t, L::broadcast(&t_max)));
    if (K::bits(in_range) == 0) return 0;
    // P = O + t D; an infinite or NaN t (det == 0) makes beta or gamma infinite or NaN,
    // which the ordered tests below reject, as in the scalar form.
    const F px = L::add(ox, L::mul(t, dx));
    const F py = L::add(oy, L::mul(t, dy));
    const F pz = L::add(oz, L::mul(t, dz));
    const F beta = L::add(L::add(L::add(L::mul(L::load(nb_x), px), L::mul(L::load(nb_y), py)),
                                 L::mul(L::load(nb_z), pz)),
                          L::load(d_beta));
    const F gamma = L::add(L::add(L::add(L::mul(L::load(ng_x), px), L::mul(L::load(ng_y), py)),
                                  L::mul(L::load(ng_z), pz)),
                           L::load(d_gamma));
    const F zero = L::set1(0.0f);
    const F one = L::set1(1.0f);
    const typename K::M inside =
        K::both(K::both(K::ge(beta, zero), K::ge(gamma, zero)), K::le(L::add(beta, gamma), one));
    const unsigned m = K::bits(K::both(in_range, inside));
    L::store(out.t, t);
    L::store(out.beta, beta);
    L::store(out.gamma, gamma);
    return m;
}

template <int W>
inline __m256 PlanesPack<W>::packet_lanes(int k, const RayPacket8& rays, __m256 t_max,
                                          PacketLaneHits& out) const noexcept {
    using L = detail::Lanes<8>;
    using F = L::F;
    const F nx = L::broadcast(&n_x[k]), ny = L::broadcast(&n_y[k]), nz = L::broadcast(&n_z[k]);
    const F det = L::add(L::add(L::mul(nx, rays.d[0]), L::mul(ny, rays.d[1])), L::mul(nz, rays.d[2]));
    const F dist = L::add(L::add(L::add(L::mul(nx, rays.o[0]), L::mul(ny, rays.o[1])),
                                 L::mul(nz, rays.o[2])),
                          L::broadcast(&d[k]));
    const F t = L::div(L::neg(dist), det);
    const F in_range = L::both(L::ge(t, rays.t_min), L::le(t, t_max));
    if (L::mask(in_range) == 0) return in_range;
    const F px = L::add(rays.o[0], L::mul(t, rays.d[0]));
    const F py = L::add(rays.o[1], L::mul(t, rays.d[1]));
    const F pz = L::add(rays.o[2], L::mul(t, rays.d[2]));
    const F beta = L::add(L::add(L::add(L::mul(L::broadcast(&nb_x[k]), px), L::mul(L::broadcast(&nb_y[k]), py)),
                                 L::mul(L::broadcast(&nb_z[k]), pz)),
                          L::broadcast(&d_beta[k]));
    const F gamma = L::add(L::add(L::add(L::mul(L::broadcast(&ng_x[k]), px), L::mul(L::broadcast(&ng_y[k]), py)),
                                  L::mul(L::broadcast(&ng_z[k]), pz)),
                           L::broadcast(&d_gamma[k]));
    return packet_hit_lanes(in_range, t, beta, gamma, out);
}

}  // namespace tripla
