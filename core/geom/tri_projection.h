#pragma once
/// Wald's projection triangle record (Wald 2004, PhD thesis, sec. 7.1; Benthin 2006, as in
/// Havel 2008 eq. (4)): the comparison method of `--isect=projection`.
///
/// Layout (48 bytes, 16-byte aligned):
///   offset  0: n_u, n_v, n_d, k   plane scaled so that its k-th normal component is 1:
///                                 O_k + t D_k + n_u (O_u + t D_u) + n_v (O_v + t D_v) = n_d
///   offset 16: b_u, b_v, b_d, pad beta  = b_u P_u + b_v P_v + b_d   (Havel eq. (4))
///   offset 32: c_u, c_v, c_d, pad gamma = c_u P_u + c_v P_v + c_d
/// k is the dominant axis of the normal (largest |n_k|), u = (k+1) mod 3, v = (k+2) mod 3.
///
/// Derivation: with n = e1 x e2 and P - A = beta e1 + gamma e2 projected on (u, v), Cramer's
/// rule gives beta = ((P_u - A_u) e2_v - (P_v - A_v) e2_u) / n_k and
/// gamma = ((P_v - A_v) e1_u - (P_u - A_u) e1_v) / n_k, since n_k = e1_u e2_v - e1_v e2_u.
/// The plane: n.P = n.A divided by n_k.
///
/// NaN rejects (comparisons ordered as in PlanesTri). Never-hit record: all zero but
/// b_d = -1 (beta = -1 always). Thread safety: immutable values.
#include <cstdint>
#include <limits>
#include <string_view>

#include "geom/hit.h"
#include "geom/ray.h"
#include "geom/record_concept.h"
#include "geom/triangle.h"
#include "math/vec.h"

namespace tripla {

/// The SoA pack form (tri_*_simd.h), declared here for the record's Pack trait.
template <int W>
struct ProjectionPack;

/// A ray with components addressable by index, for the record's runtime axis k.
struct IndexedRay {
    float o[3];
    float d[3];
    float t_min;
};

struct alignas(16) ProjectionTri {
    float n_u, n_v, n_d;
    std::uint32_t k;
    float b_u, b_v, b_d, pad0;
    float c_u, c_v, c_d, pad1;

    using RayPrep = IndexedRay;
    static constexpr std::string_view name() { return "projection"; }
    static constexpr std::string_view summary() { return "projection record (Wald 2004)"; }
    static constexpr RecordFrame frame = RecordFrame::global;
    static constexpr bool widens_edges = false;
    template <int W>
    using Pack = ProjectionPack<W>;
    static ProjectionTri from_vertices(Vec3f a, Vec3f b, Vec3f c, DegenerateCount& degenerate);
    static ProjectionTri never_hit() noexcept;
    static IndexedRay prepare(const Ray& ray) noexcept {
        return IndexedRay{{ray.o.x, ray.o.y, ray.o.z}, {ray.d.x, ray.d.y, ray.d.z},
                          checked_t_min(ray)};
    }
    /// t_min, or NaN (which fails every range test) for a ray with an infinite component:
    /// an infinite D_k makes t = 0 while P_u, P_v stay finite, a false hit at the origin.
    static float checked_t_min(const Ray& ray) noexcept {
        return is_finite(ray.o) && is_finite(ray.d) ? ray.t_min
                                                    : std::numeric_limits<float>::quiet_NaN();
    }

    bool intersect(const IndexedRay& ray, float t_max, TriHit& hit) const noexcept {
        // (k + 1) mod 3 and (k + 2) mod 3 without division.
        constexpr std::uint32_t next[5] = {0, 1, 2, 0, 1};
        const std::uint32_t u = next[k + 1];
        const std::uint32_t v = next[k + 2];
        const float det = ray.d[k] + n_u * ray.d[u] + n_v * ray.d[v];
        const float t = (n_d - ray.o[k] - n_u * ray.o[u] - n_v * ray.o[v]) / det;
        if (!(t >= ray.t_min && t <= t_max)) return false;
        const float p_u = ray.o[u] + t * ray.d[u];
        const float p_v = ray.o[v] + t * ray.d[v];
        const float beta = b_u * p_u + b_v * p_v + b_d;
        const float gamma = c_u * p_u + c_v * p_v + c_d;
        if (!(beta >= 0.0f && gamma >= 0.0f && beta + gamma <= 1.0f)) return false;
        hit = TriHit{t, beta, gamma};
        return true;
    }
};
static_assert(sizeof(ProjectionTri) == 48);

}  // namespace tripla
