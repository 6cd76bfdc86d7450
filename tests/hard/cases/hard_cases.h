#pragma once
/// The named hard cases of ray-triangle intersection (STYLE §7), as deterministic generators
/// shared by the tests in tests/hard/ and by tools/study_isect. Each generator constructs its
/// regime (it does not hope for it): sizes, offsets and angles are set exactly, and the
/// truth of every ray is decided by the exact reference, not by the generator.
///
/// Two shapes of case:
/// - PairCase: ray i is tested against triangle i only (random, sliver, far_origin, tiny,
///   grazing, zero_dir_component, t_range_ends, degenerate, nan_input).
/// - MeshCase: rays aimed exactly at the shared edges or vertices of a closed mesh; ray i
///   is tested against the triangles around its target (its fan), and a ray that the exact
///   reference sees hitting the fan but a method does not is a hole.
#include <cstdint>
#include <string>
#include <vector>

#include "geom/ray.h"
#include "geom/triangle.h"

namespace tripla::hard {

struct PairCase {
    std::string name;   ///< generator name, e.g. "sliver"
    std::string param;  ///< the regime, e.g. "aspect=1e4"
    std::vector<Triangle> tris;
    std::vector<Ray> rays;  ///< rays[i] goes with tris[i]
};

struct MeshCase {
    std::string name;
    std::string param;
    std::vector<Triangle> tris;  ///< a closed, consistently wound mesh
    std::vector<Ray> rays;
    /// Triangles around the target of ray i: fan_tris[fan_begin[i] .. fan_begin[i + 1]).
    std::vector<std::uint32_t> fan_begin;
    std::vector<std::uint32_t> fan_tris;
};

/// Random triangles of unit size (vertices uniform in [-1, 1]^3) and rays from origins
/// uniform in [-1, 1]^3 whose crossing point with the triangle's plane lies at a distance
/// t in [2, 8]; the crossing point is inside the triangle for half of the rays (uniform
/// barycentrics) and outside for the other half (uniform in [-1, 2]^2 minus the triangle).
PairCase random_pairs(int count, std::uint64_t seed);

/// The study's timing set: `ray_count` rays, each followed by `tris_per_ray` random
/// triangles placed along it as in random_pairs (rays are repeated, so rays[i] still goes
/// with tris[i] and the set can be evaluated like any pair case).
PairCase random_blocks(int ray_count, int tris_per_ray, std::uint64_t seed);

/// Slivers: one edge of length 1, height 1/aspect (aspect 1e2 .. 1e7).
PairCase sliver(double aspect, int count, std::uint64_t seed);

/// Unit-size triangles and their rays translated by `offset` (1e3 .. 1e7) along a fixed
/// random direction per pair.
PairCase far_origin(double offset, int count, std::uint64_t seed);

/// Triangles of size `size` (1e-6) at the origin ("at=0") or at unit distance ("at=1").
PairCase tiny(double size, bool at_unit_distance, int count, std::uint64_t seed);

/// Rays at angle `angle` (1e-2 .. 1e-7 rad) to the triangle's plane.
PairCase grazing(double angle, int count, std::uint64_t seed);

/// Axis-aligned triangles and rays with one or two exactly zero direction components
/// (signed zeros included).
PairCase zero_dir_component(int count, std::uint64_t seed);

/// Hits whose exact t lies within a few ulps of t_min or t_max (both sides).
PairCase t_range_ends(int count, std::uint64_t seed);

/// Zero-area, collinear, repeated-vertex and non-finite triangles.
PairCase degenerate(int count, std::uint64_t seed);

/// Rays with NaN or infinite components and NaN t ranges.
PairCase nan_input(int count, std::uint64_t seed);

/// The named pair cases the hard tests run (tests/hard/pair_cases_test.cpp), `count` pairs
/// each, with seeds first_seed, first_seed + 1, ... in this order: slivers (aspect 1e2, 1e4,
/// 1e7), far origins (1e3, 1e4, 1e5, 1e7), tiny at 0 and at 1, grazing (1e-2, 1e-4, 1e-7),
/// zero direction components, t-range ends, degenerate, NaN input: 16 cases.
std::vector<PairCase> named_pair_cases(int count, std::uint64_t first_seed);

/// Rays at points of shared edges (vertex_targets = false) or at shared vertices of a
/// jittered subdivided icosahedron (320 triangles) of radius `scale` centred at
/// `offset` * (1, 1, 1) / sqrt(3). Each ray comes from outside against the outward normal of
/// every triangle of its fan (by at least asin(0.1)), so it crosses the fan exactly once:
/// no hit at all is a hole.
MeshCase shared_mesh(bool vertex_targets, double scale, double offset, int count,
                     std::uint64_t seed);

}  // namespace tripla::hard
