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
///
/// Traits every record in the registry (geom/records.h) declares, so that nothing outside
/// its own file and the registry names a concrete record (RegisteredRecord):
/// - `R::summary()`: what it is, for `--help` and the tools' usage;
/// - `R::frame`: RecordFrame::global (coefficients in world space) or RecordFrame::per_pack
///   (stored relative to a LocalFrame per wide-BVH pack, tri_planes_local.h; such a record
///   is built with `R::in_frame` and intersects rays already in the frame, and
///   OwnFrame<R> is its stand-alone TriangleRecord form);
/// - `R::widens_edges`: whether the barycentric test is widened by a rounding-error bound
///   (tri_planes_robust.h), so it may accept a crossing just outside the closed triangle;
/// - `template <int W> using Pack`: the SoA pack of W lanes the wide BVH leaves store,
///   only for records with a pack form (PackedRecord).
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

/// Where a record's coefficients live (see the traits above).
enum class RecordFrame { global, per_pack };

template <class R>
concept RegisteredRecord = requires {
    { R::name() } -> std::convertible_to<std::string_view>;
    { R::summary() } -> std::convertible_to<std::string_view>;
    { R::frame } -> std::convertible_to<RecordFrame>;
    { R::widens_edges } -> std::convertible_to<bool>;
};

/// A record the wide BVH can store: registered, with a pack form at widths 4 and 8, and
/// either a TriangleRecord (global frame) or built in a per-pack frame.
template <class R>
concept PackedRecord = RegisteredRecord<R> && requires {
    typename R::template Pack<4>;
    typename R::template Pack<8>;
} && (R::frame == RecordFrame::per_pack || TriangleRecord<R>);

/// The pack type of record R at width W.
template <PackedRecord R, int W>
using PackOf = typename R::template Pack<W>;

}  // namespace tripla
