#pragma once
/// The three-plane triangle record (Havel 2008, "Fast Ray-Triangle Intersection", sec. 3.2;
/// Havel & Herout, IEEE TVCG 16(3), 2010): tripla's own intersector.
///
/// Layout (48 bytes, 16-byte aligned, one cache-line third):
///   offset  0: n.xyz, d          triangle plane, |n| = 1, n = normalize(e1 x e2), d = -n.A
///   offset 16: n_beta.xyz, d_beta    edge plane through A and C (perpendicular to the
///                                    triangle), scaled so that n_beta.P + d_beta = beta
///   offset 32: n_gamma.xyz, d_gamma  edge plane through A and B, n_gamma.P + d_gamma = gamma
/// with A = v0, e1 = v1 - v0, e2 = v2 - v0 and beta, gamma the weights of v1, v2.
///
/// Derivation (ours; the seed paper's eq. (5) writes N'_beta / (N'_beta . B) and d = N.A,
/// which misses the "- A" offset and the sign): a plane through A and C perpendicular to the
/// triangle has a normal orthogonal to e2 and to n, i.e. along e2 x n. Its signed distance
/// must be 0 at A and C and 1 at B = A + e1, so
///   n_beta = (e2 x n) / ((e2 x n) . e1) = (e2 x n) / |n|^2,   d_beta = -n_beta . A,
/// because (e2 x n) . e1 = n . (e1 x e2) = |n|^2. Likewise
///   n_gamma = (n x e1) / |n|^2,   d_gamma = -n_gamma . A.
/// tests/unit/geom/tri_planes_test.cpp checks beta, gamma at the three vertices.
///
/// Test (2008, sec. 3.1, eqs. (1), (2)): t = -(n.O + d) / (n.D), P = O + tD,
/// beta = n_beta.P + d_beta, gamma = n_gamma.P + d_gamma, hit iff t in [t_min, t_max],
/// beta >= 0, gamma >= 0, beta + gamma <= 1. Two-sided. PlanesDeferredTri is the 2010
/// paper's form that multiplies through by det = n.D and divides only on a hit.
///
/// NaN: every acceptance test is written as !(x >= lo && ...) so a NaN rejects. Never-hit
/// record for degenerate input: n = 0, d = 1, n_beta = 0, d_beta = -1 (beta = -1 always).
/// Thread safety: records are immutable values.
#include <cmath>
#include <string_view>

#include "geom/hit.h"
#include "geom/ray.h"
#include "geom/record_concept.h"
#include "geom/triangle.h"
#include "math/vec.h"

namespace tripla {

/// The SoA pack form (tri_*_simd.h), declared here for the record's Pack trait.
template <int W>
struct PlanesPack;

/// The coefficients shared by both forms of the three-plane test.
struct alignas(16) PlanesCoefficients {
    Vec3f n;
    float d;
    Vec3f n_beta;
    float d_beta;
    Vec3f n_gamma;
    float d_gamma;

    /// Computes in double and rounds each coefficient once; the never-hit record (and one
    /// more in `degenerate`) for degenerate triangles.
    /// `origin`: the coefficients of the triangle translated by -origin (the local-origin
    /// records, tri_planes_local.h); A - origin is taken in double, exact for origin 0.
    static PlanesCoefficients compute(Vec3f a, Vec3f b, Vec3f c, DegenerateCount& degenerate,
                                      Vec3d origin = {0.0, 0.0, 0.0});
    static PlanesCoefficients never_hit() noexcept;
};
static_assert(sizeof(PlanesCoefficients) == 48);

struct PlanesTri : PlanesCoefficients {
    using RayPrep = Ray;
    static constexpr std::string_view name() { return "planes"; }
    static constexpr std::string_view summary() { return "three-plane record (Havel 2008)"; }
    static constexpr RecordFrame frame = RecordFrame::global;
    static constexpr bool widens_edges = false;
    template <int W>
    using Pack = PlanesPack<W>;
    static PlanesTri from_vertices(Vec3f a, Vec3f b, Vec3f c, DegenerateCount& degenerate) {
        return PlanesTri{compute(a, b, c, degenerate)};
    }
    static Ray prepare(const Ray& ray) noexcept { return ray; }

    bool intersect(const Ray& ray, float t_max, TriHit& hit) const noexcept {
        const float det = dot(n, ray.d);
        const float t = -(dot(n, ray.o) + d) / det;
        // det == 0 gives t = +-inf or NaN; an infinite t makes beta or gamma infinite or NaN,
        // which the barycentric test rejects, so no explicit det check is needed.
        if (!(t >= ray.t_min && t <= t_max)) return false;
        const Vec3f p = ray.o + t * ray.d;
        const float beta = dot(n_beta, p) + d_beta;
        const float gamma = dot(n_gamma, p) + d_gamma;
        if (!(beta >= 0.0f && gamma >= 0.0f && beta + gamma <= 1.0f)) return false;
        hit = TriHit{t, beta, gamma};
        return true;
    }
};
static_assert(sizeof(PlanesTri) == 48);

struct PlanesDeferredTri : PlanesCoefficients {
    using RayPrep = Ray;
    static constexpr std::string_view name() { return "planes-deferred"; }
    static constexpr std::string_view summary() { return "three-plane test dividing only on a hit (Havel & Herout 2010)"; }
    static constexpr RecordFrame frame = RecordFrame::global;
    static constexpr bool widens_edges = false;
    static PlanesDeferredTri from_vertices(Vec3f a, Vec3f b, Vec3f c,
                                           DegenerateCount& degenerate) {
        return PlanesDeferredTri{compute(a, b, c, degenerate)};
    }
    static Ray prepare(const Ray& ray) noexcept { return ray; }

    bool intersect(const Ray& ray, float t_max, TriHit& hit) const noexcept {
        // Havel & Herout 2010, sec. 3: with det = n.D and t' = -(n.O + d) = t det,
        // det P = det O + t' D, so beta det = n_beta.(det P) + d_beta det and the same for
        // gamma. Comparing with the sign of det folded in avoids the division on a miss.
        const float det = dot(n, ray.d);
        const float t_scaled = -(dot(n, ray.o) + d);
        const Vec3f p_scaled = det * ray.o + t_scaled * ray.d;
        const float beta_scaled = dot(n_beta, p_scaled) + d_beta * det;
        const float gamma_scaled = dot(n_gamma, p_scaled) + d_gamma * det;
        const float sign = std::copysign(1.0f, det);
        const float abs_det = std::abs(det);
        const float tb = beta_scaled * sign;
        const float tg = gamma_scaled * sign;
        const float tt = t_scaled * sign;
        // abs_det > 0 rejects rays parallel to the plane (det = 0 would otherwise accept a ray
        // lying in the plane with t' = 0); t_max * abs_det is NaN for inf * 0, which rejects.
        if (!(abs_det > 0.0f && tb >= 0.0f && tg >= 0.0f && tb + tg <= abs_det &&
              tt >= ray.t_min * abs_det && tt <= t_max * abs_det))
            return false;
        const float inv_det = 1.0f / det;
        hit = TriHit{t_scaled * inv_det, beta_scaled * inv_det, gamma_scaled * inv_det};
        return true;
    }
};
static_assert(sizeof(PlanesDeferredTri) == 48);

}  // namespace tripla
