#pragma once
/// Double-precision edge vectors and normal of a float triangle, the common start of every
/// record precomputation, with an exact degeneracy decision.
#include <optional>
#include <span>

#include "geom/triangle.h"
#include "math/vec.h"

namespace tripla {

struct TriangleGeometry {
    Vec3d a;   ///< vertex 0
    Vec3d e1;  ///< v1 - v0
    Vec3d e2;  ///< v2 - v0
    Vec3d n;   ///< e1 x e2 (length = twice the area)
};

/// Returns nullopt when the triangle is degenerate: a non-finite vertex, or a cross product
/// that is exactly zero (repeated or collinear vertices). The double cross product is
/// trusted when one component exceeds its rounding bound; otherwise the decision is made
/// exactly (GMP), so exactly collinear float vertices are always caught and nearly
/// collinear ones are never mistaken for degenerate.
std::optional<TriangleGeometry> triangle_geometry(Vec3f v0, Vec3f v1, Vec3f v2);

/// Rounds each precomputed coefficient to float once (round_to_float, so the GCC 12 SLP bug
/// cannot skip the rounding). False when one is not finite in float: a coefficient that
/// overflows (a sliver beyond float range) cannot be stored, and the record must treat the
/// triangle as degenerate. `out` must be as long as `in`.
bool round_coefficients(std::span<const double> in, std::span<float> out) noexcept;

/// Exact test of (v1 - v0) x (v2 - v0) == 0 for float vertices (GMP integers; a repeated
/// vertex is answered without them).
bool exactly_collinear(Vec3f v0, Vec3f v1, Vec3f v2);

}  // namespace tripla
