#pragma once
/// Exact ray-triangle reference (GMP integers): the ground truth against which hit/miss and
/// the errors of t, beta, gamma are measured. The float inputs are scaled by 2^149 into
/// integers, so every intermediate (edge vectors, cross and dot products) is exact; the
/// ratios are then rounded once to double (MPFR, round to nearest).
///
/// Classification (the closed triangle, two-sided): det != 0, beta >= 0, gamma >= 0,
/// beta + gamma <= 1, t_min <= t <= t_max, all decided exactly. A ray in the triangle's
/// plane (det == 0) and a degenerate triangle are misses, as for every record.
/// Thread safe (no shared state); slow (microseconds per test): tests and tools only.
#include <string_view>

#include "geom/hit.h"
#include "geom/ray.h"
#include "geom/triangle.h"

namespace tripla {

struct ExactResult {
    bool hit = false;
    bool parallel = false;  ///< det == 0: the ray is parallel to the plane (or degenerate)
    double t = 0.0;         ///< correctly rounded; meaningful only when !parallel
    double beta = 0.0;
    double gamma = 0.0;
    /// min(beta, gamma, 1 - beta - gamma): the barycentric distance of the line's crossing
    /// point to the nearest edge (negative outside), correctly rounded.
    double edge_distance = 0.0;
};

/// Intersects the ray's line with the triangle exactly; `hit` also checks [t_min, t_max].
ExactResult exact_intersect(const Triangle& tri, const Ray& ray);

/// The exact reference as a record, so the typed tests and the study run it like the
/// others. It stores the vertices (36 bytes).
struct ExactTri {
    Triangle tri;
    using RayPrep = Ray;

    static constexpr std::string_view name() { return "exact"; }
    static ExactTri from_vertices(Vec3f a, Vec3f b, Vec3f c, DegenerateCount& degenerate);
    static Ray prepare(const Ray& ray) noexcept { return ray; }
    bool intersect(const Ray& ray, float t_max, TriHit& hit) const noexcept;
};

}  // namespace tripla
