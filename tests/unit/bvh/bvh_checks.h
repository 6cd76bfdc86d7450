#pragma once
// Checks shared by the BVH tests: a triangle's box, box containment, and the tally of a
// comparison against brute force. One definition here, so that the test files of
// tripla_tests_bvh can be compiled together (the unity build of tests/CMakeLists.txt).
#include <cstddef>

#include "geom/triangle.h"
#include "math/bounds.h"
#include "math/vec.h"

namespace tripla::test {

/// The box of a triangle's three vertices.
inline Bounds3f triangle_bounds(const Triangle& t) {
    return bounds_union(Bounds3f{t.v0}, bounds_union(Bounds3f{t.v1}, Bounds3f{t.v2}));
}

/// True iff p (in double) lies in the closed box b.
inline bool holds(const Bounds3f& b, const Vec3d& p) {
    for (int a = 0; a < 3; ++a)
        if (p[a] < static_cast<double>(b.lo[a]) || p[a] > static_cast<double>(b.hi[a])) return false;
    return true;
}

/// True iff inner lies in the closed box outer; false when a bound is NaN (the compares are
/// written so that a NaN fails them, so a NaN box never passes as inside).
inline bool inside(const Bounds3f& inner, const Bounds3f& outer) {
    for (int a = 0; a < 3; ++a)
        if (!(inner.lo[a] >= outer.lo[a] && inner.hi[a] <= outer.hi[a])) return false;
    return true;
}

/// The tally of one ray set traced by a BVH and by brute force.
struct Outcome {
    std::size_t rays = 0, hits = 0, ties = 0;
    /// Rays whose brute-force hit a widening record accepts only through its bound, outside
    /// the triangle's box, which the BVH culls (widened_hit_culled, bvh/brute_force.h).
    std::size_t widened_culled = 0;
};

}  // namespace tripla::test
