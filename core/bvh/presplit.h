#pragma once
/// Triangle pre-splitting before the SAH build (Karras & Aila 2013, "Fast Parallel
/// Construction of High-Quality Bounding Volume Hierarchies", HPG, sec. 4): a long or
/// diagonal triangle has a box far larger than itself, and that box overlaps its
/// neighbours' at every level of the tree. Splitting it into several references, each
/// bounding one piece, lets the builder separate the pieces; a leaf stores the triangle
/// itself, so a triangle may sit in several leaves (SahBuildOptions::presplit).
///
/// - Priority: p = (2^-l (A_box - A_ideal))^(1/4), A_box the half surface area of the
///   triangle's box, A_ideal = 2 x its area (what the box of an axis-aligned right triangle
///   has, so a well-fitting triangle gets none), l the coarsest level of the scene's dyadic
///   grid with a plane inside the box: a triangle across a coarse plane overlaps boxes near
///   the root (Karras & Aila's X^i with X = 2). The paper's 1/4 power spreads the splits.
/// - Budget: triangle t gets s_t = min(floor(D p_t), max_splits_per_triangle) splits, D the
///   largest (bisection) with sum s_t <= budget x triangles.
/// - Splitting: a box is cut at its coarsest grid plane (ties: the longest axis); the
///   triangle is split at that plane and each side's points bound a child box, intersected
///   with the parent's (as Embree's spatial splits do); the remaining splits go to the sides
///   in proportion to their half areas. Each crossing point is computed in double and
///   bracketed by float bounds rounded outward, so every piece box contains its part of the
///   triangle exactly; together the pieces cover the triangle's part of the parent box.
/// - A widening record (R::widens_edges) may accept a crossing just outside its triangle;
///   the pieces bound the triangle only, so such a crossing can be culled where a piece
///   ends, as one outside the triangle's box is without pre-splitting.
/// Measured (docs/performance.md): on the fetched meshes it lowers
/// neither the SAH cost nor the trace time, so it is off by default.
/// Deterministic (per-triangle work into offsets from a prefix sum); thread safe.
#include <cstddef>
#include <span>
#include <vector>

#include "bvh/sah_prim_ref.h"
#include "geom/triangle.h"

namespace tripla::detail::sah {

inline constexpr std::uint32_t max_splits_per_triangle = 32;

/// The references of `refs` (one per kept triangle, id = index into `triangles`) with up to
/// budget x refs.size() extra references from splitting. budget <= 0 returns refs as given.
std::vector<PrimRef> presplit(std::span<const Triangle> triangles, std::span<const PrimRef> refs,
                              float budget);

/// The two sides of `box` (a piece of triangle t) cut at `plane` on `axis`: each contains
/// the part of t inside `box` on its side of the plane (closed half-spaces). A side holding
/// none of t is empty. Exposed for the tests.
void split_piece(const Triangle& t, const Bounds3f& box, int axis, float plane, Bounds3f& left,
                 Bounds3f& right) noexcept;

}  // namespace tripla::detail::sah
