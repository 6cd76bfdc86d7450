#pragma once
/// Seeded triangle/ray cases shared by the SIMD record and pack tests (seed = trial index).
///
/// Distribution: vertices uniform in [-1, 1]^3; the ray aims at a point A + beta e1 + gamma e2
/// of the triangle's plane, inside the triangle with probability 1/2 (beta, gamma uniform
/// on the triangle) and otherwise with beta, gamma uniform in [-0.5, 1.5]^2 (outside, or
/// inside by chance); direction uniform on the sphere; origin 0.5..2 units back along the
/// ray, so t is never near t_min = 0 and t_max = +inf never binds: hit/miss differences can
/// only come from the barycentric tests.
#include <array>
#include <cmath>
#include <limits>

#include "geom/ray.h"
#include "geom/triangle.h"
#include "support/random_geometry.h"

namespace tripla::test {

struct Case {
    Triangle tri;
    Ray ray;
};

inline Triangle random_triangle(Rng& rng) {
    return Triangle{to_float(rng.uniform_in_cube(1.0)), to_float(rng.uniform_in_cube(1.0)),
                    to_float(rng.uniform_in_cube(1.0))};
}

/// A point of the triangle's plane, in the triangle with probability 1/2.
inline Vec3d random_target(Rng& rng, const Triangle& tri) {
    double beta = rng.uniform(), gamma = rng.uniform();
    if (rng.uniform() < 0.5) {
        if (beta + gamma > 1.0) {
            beta = 1.0 - beta;
            gamma = 1.0 - gamma;
        }
    } else {
        beta = 2.0 * beta - 0.5;
        gamma = 2.0 * gamma - 0.5;
    }
    const Vec3d a = Vec3d(tri.v0);
    return a + beta * (Vec3d(tri.v1) - a) + gamma * (Vec3d(tri.v2) - a);
}

/// A ray towards `target` from 0.5..2 units away, t in [0, +inf].
inline Ray ray_towards(Rng& rng, Vec3d target, Vec3d dir) {
    const double dist = rng.uniform(0.5, 2.0);
    return Ray{to_float(target - dist * dir), 0.0f, to_float(dir),
               std::numeric_limits<float>::infinity()};
}

inline Case random_case(std::uint64_t seed) {
    Rng rng(seed);
    Case c;
    c.tri = random_triangle(rng);
    c.ray = ray_towards(rng, random_target(rng, c.tri), rng.unit_vector());
    return c;
}

/// As random_case, with one or two direction components set to +0 or -0 (chosen by the
/// seed: every combination of axes and signs occurs), and for odd seeds an axis-aligned
/// triangle (all vertices share one coordinate).
inline Case zero_dir_case(std::uint64_t seed) {
    Rng rng(seed);
    Case c;
    c.tri = random_triangle(rng);
    if (seed % 2 == 1) {
        const int axis = static_cast<int>((seed / 2) % 3);
        const float shared = c.tri.v0[axis];
        c.tri.v1[axis] = shared;
        c.tri.v2[axis] = shared;
    }
    Vec3d dir = rng.unit_vector();
    const int zeros = 1 + static_cast<int>((seed / 6) % 2);
    const int first = static_cast<int>((seed / 12) % 3);
    for (int j = 0; j < zeros; ++j) {
        const int axis = (first + j) % 3;
        dir[axis] = ((seed / 36) + static_cast<std::uint64_t>(j)) % 2 == 0 ? 0.0 : -0.0;
    }
    dir = dir / std::sqrt(dot(dir, dir));
    c.ray = ray_towards(rng, random_target(rng, c.tri), dir);
    // to_float of an exact zero keeps its sign, so the zeros survive.
    return c;
}

}  // namespace tripla::test
