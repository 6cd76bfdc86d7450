#pragma once
/// The contract every triangle record satisfies, shipped (planes, projection) and yardstick
/// (Moller-Trumbore, watertight) alike, so one traversal and one typed test suite serve all.
///
/// - `R::from_vertices(a, b, c, DegenerateCount&)` precomputes the record in double and
///   rounds each coefficient once. Degenerate input (zero area, collinear or repeated
///   vertices, non-finite vertices, coefficients that overflow float) gives a record that
///   never hits, and increments the counter. No stored coefficient is NaN or Inf.
/// - `R::prepare(const Ray&)` computes what a record type needs per ray (once per ray, not
///   per triangle); for the plane-based records it is the ray itself.
/// - `r.intersect(prep, t_max, hit)` is a two-sided test that accepts t in
///   [prep.t_min, t_max] and writes `hit` only when it returns true. Any NaN along the way
///   makes it return false.
/// - `R::name()` is the `--isect` value and the JSON "isect" field.
#include <concepts>
#include <string_view>
#include <type_traits>

#include "geom/hit.h"
#include "geom/ray.h"
#include "geom/triangle.h"

namespace tripla {

template <class R>
concept TriangleRecord =
    std::is_trivially_copyable_v<R> &&
    requires(const R r, Vec3f v, DegenerateCount& degenerate, const Ray& ray,
             const typename R::RayPrep& prep, float t_max, TriHit& hit) {
        { R::name() } -> std::convertible_to<std::string_view>;
        { R::from_vertices(v, v, v, degenerate) } -> std::same_as<R>;
        { R::prepare(ray) } -> std::same_as<typename R::RayPrep>;
        { r.intersect(prep, t_max, hit) } noexcept -> std::same_as<bool>;
    };

}  // namespace tripla
