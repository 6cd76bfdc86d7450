#pragma once
// Generated meshes for the BVH tests: a random soup, a closed UV sphere (with the
// degenerate pole triangles a UV sphere has), a flat axis-aligned grid (triangle edges on
// box faces, flat boxes), and camera rays. Deterministic by seed.
#include <cmath>
#include <cstdint>
#include <numbers>
#include <vector>

#include "geom/ray.h"
#include "geom/triangle.h"
#include "support/infinity.h"
#include "support/random_geometry.h"

namespace tripla::test {

/// n triangles with vertices near random centres in [-1, 1]^3, edge lengths up to `size`.
inline std::vector<Triangle> random_soup(std::size_t n, double size, std::uint64_t seed) {
    Rng rng(seed);
    std::vector<Triangle> tris(n);
    for (auto& t : tris) {
        const Vec3d c = rng.uniform_in_cube(1.0);
        t = Triangle{to_float(c + rng.uniform_in_cube(size)), to_float(c + rng.uniform_in_cube(size)),
                     to_float(c + rng.uniform_in_cube(size))};
    }
    return tris;
}

/// Long thin diagonal triangles across [-1, 1]^3 (`slivers` of them, each `thickness` wide at
/// its third vertex) after a random_soup(soup, soup_size, seed): the case pre-splitting and
/// spatial splits are for.
inline std::vector<Triangle> slivers_in_soup(std::size_t soup, double soup_size, int slivers, double thickness,
                                             std::uint64_t seed) {
    auto tris = random_soup(soup, soup_size, seed);
    Rng rng(seed + 1);
    for (int i = 0; i < slivers; ++i) {
        const Vec3d a = rng.uniform_in_cube(1.0), b = rng.uniform_in_cube(1.0);
        tris.push_back(Triangle{to_float(a), to_float(b), to_float(0.5 * (a + b) + rng.uniform_in_cube(thickness))});
    }
    return tris;
}

/// Closed UV sphere of radius r: `rings` x `segments` quads as two triangles each. The two
/// triangles of each quad at the poles have two coincident vertices: degenerate on purpose.
inline std::vector<Triangle> uv_sphere(int rings, int segments, double r) {
    const auto vertex = [&](int i, int j) {
        const double theta = std::numbers::pi * i / rings;
        const double phi = 2.0 * std::numbers::pi * (j % segments) / segments;
        // Exact poles, so that the pole triangles are exactly degenerate.
        if (i == 0 || i == rings) return to_float(Vec3d{0, i == 0 ? r : -r, 0});
        return to_float(Vec3d{r * std::sin(theta) * std::cos(phi), r * std::cos(theta),
                              r * std::sin(theta) * std::sin(phi)});
    };
    std::vector<Triangle> tris;
    for (int i = 0; i < rings; ++i)
        for (int j = 0; j < segments; ++j) {
            const Vec3f a = vertex(i, j), b = vertex(i + 1, j), c = vertex(i + 1, j + 1),
                        d = vertex(i, j + 1);
            tris.push_back({a, b, c});
            tris.push_back({a, c, d});
        }
    return tris;
}

/// Flat grid in the plane z = 0 over [0, n]^2 with integer vertex coordinates: every edge
/// lies on a slab plane of some leaf box, and every box is flat in z.
inline std::vector<Triangle> flat_grid(int n) {
    std::vector<Triangle> tris;
    for (int i = 0; i < n; ++i)
        for (int j = 0; j < n; ++j) {
            const auto x0 = static_cast<float>(i), y0 = static_cast<float>(j);
            const Vec3f a{x0, y0, 0}, b{x0 + 1, y0, 0}, c{x0 + 1, y0 + 1, 0}, d{x0, y0 + 1, 0};
            tris.push_back({a, b, c});
            tris.push_back({a, c, d});
        }
    return tris;
}

/// Rays at flat_grid(n) with zero direction components: straight down and straight up
/// (d = (+-0, +-0, -+1)) from above and below every quarter step of [0, n]^2, whose origins
/// mostly lie on the leaf boxes' integer x and y planes (0 * inf in the slab test), then rays
/// along x and y in the plane z = +-0 itself, which graze every flat box.
inline std::vector<Ray> grid_zero_direction_rays(int n) {
    std::vector<Ray> rays;
    for (int i = 0; i <= 4 * n; ++i)
        for (int j = 0; j <= 4 * n; ++j) {
            const float x = 0.25f * static_cast<float>(i), y = 0.25f * static_cast<float>(j);
            for (const float zero : {0.0f, -0.0f}) {
                rays.push_back(Ray{{x, y, 5.0f}, 0.0f, {zero, zero, -1.0f}, inf});
                rays.push_back(Ray{{x, y, -5.0f}, 0.0f, {zero, -zero, 1.0f}, inf});
            }
        }
    for (int j = 0; j <= 2 * n; ++j) {
        const float y = 0.5f * static_cast<float>(j);
        for (const float z : {0.0f, -0.0f}) {
            rays.push_back(Ray{{-1.0f, y, z}, 0.0f, {1.0f, 0.0f, z}, inf});
            rays.push_back(Ray{{y, -1.0f, z}, 0.0f, {-0.0f, 1.0f, 0.0f}, inf});
        }
    }
    return rays;
}

/// flat_grid(n) turned into the plane x = 0 (grid x -> y, grid y -> z), and rays crossing it
/// along -x at every quarter step with y and z direction components +-0: the 0 * inf now
/// arises on the z axis, the last one the slab test folds in, where nothing later can mask it.
inline std::vector<Triangle> grid_as_wall(const std::vector<Triangle>& grid) {
    std::vector<Triangle> wall;
    for (const auto& t : grid)
        wall.push_back({{0, t.v0.x, t.v0.y}, {0, t.v1.x, t.v1.y}, {0, t.v2.x, t.v2.y}});
    return wall;
}
inline std::vector<Ray> wall_crossing_rays(int n) {
    std::vector<Ray> across;
    for (int i = 0; i <= 4 * n; ++i)
        for (int j = 0; j <= 4 * n; ++j)
            for (const float zero : {0.0f, -0.0f})
                across.push_back(Ray{{5.0f, 0.25f * static_cast<float>(i),
                                      0.25f * static_cast<float>(j)},
                                     0.0f, {-1.0f, zero, zero}, inf});
    return across;
}

/// Pinhole camera rays at `eye` looking at `target` (y up), w x h pixels, yfov in radians.
inline std::vector<Ray> camera_rays(Vec3d eye, Vec3d target, double yfov, int w, int h) {
    const Vec3d back = normalize(eye - target);
    const Vec3d right = normalize(cross(Vec3d{0, 1, 0}, back));
    const Vec3d up = cross(back, right);
    const double tan_half = std::tan(yfov / 2);
    std::vector<Ray> rays;
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
            const double sx = (2.0 * (x + 0.5) / w - 1.0) * tan_half * w / h;
            const double sy = (1.0 - 2.0 * (y + 0.5) / h) * tan_half;
            const Vec3d d = normalize(sx * right + sy * up - back);
            rays.push_back(Ray{to_float(eye), 0.0f, to_float(d),
                               inf});
        }
    return rays;
}

/// Rays from random points in [-2, 2]^3 in uniform directions, t in [0, inf).
inline std::vector<Ray> random_rays(std::size_t n, std::uint64_t seed) {
    Rng rng(seed);
    std::vector<Ray> rays(n);
    for (auto& r : rays)
        r = Ray{to_float(rng.uniform_in_cube(2.0)), 0.0f, to_float(rng.unit_vector()),
                inf};
    return rays;
}

}  // namespace tripla::test
