#pragma once
/// Moller-Trumbore ray-triangle test (Moller & Trumbore 1997, JGT 2(1), "Fast, Minimum
/// Storage Ray/Triangle Intersection", sec. 2): a yardstick that works from the vertices
/// (36 bytes, no precomputation), two-sided, no epsilon on the determinant.
///
/// NaN rejects: det == 0 gives an infinite or NaN inverse, which fails the ordered
/// barycentric comparisons. Thread safety: immutable values.
#include <string_view>

#include "geom/hit.h"
#include "geom/ray.h"
#include "geom/record_concept.h"
#include "geom/triangle.h"
#include "math/vec.h"

namespace tripla {

struct MollerTri {
    Triangle tri;

    using RayPrep = Ray;
    static constexpr std::string_view name() { return "moller"; }
    static constexpr std::string_view summary() { return "Moller-Trumbore 1997, from the vertices"; }
    static constexpr RecordFrame frame = RecordFrame::global;
    static constexpr bool widens_edges = false;
    static MollerTri from_vertices(Vec3f a, Vec3f b, Vec3f c, DegenerateCount& degenerate);
    static Ray prepare(const Ray& ray) noexcept { return ray; }

    bool intersect(const Ray& ray, float t_max, TriHit& hit) const noexcept {
        const Vec3f e1 = tri.v1 - tri.v0;
        const Vec3f e2 = tri.v2 - tri.v0;
        const Vec3f p = cross(ray.d, e2);
        const float det = dot(e1, p);
        const float inv_det = 1.0f / det;
        const Vec3f s = ray.o - tri.v0;
        const float beta = dot(s, p) * inv_det;
        if (!(beta >= 0.0f && beta <= 1.0f)) return false;
        const Vec3f q = cross(s, e1);
        const float gamma = dot(ray.d, q) * inv_det;
        if (!(gamma >= 0.0f && beta + gamma <= 1.0f)) return false;
        const float t = dot(e2, q) * inv_det;
        if (!(t >= ray.t_min && t <= t_max)) return false;
        hit = TriHit{t, beta, gamma};
        return true;
    }
};
static_assert(sizeof(MollerTri) == 36);

}  // namespace tripla
