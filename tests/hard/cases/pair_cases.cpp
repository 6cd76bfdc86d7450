#include <cmath>
#include <cstdio>
#include <limits>

#include "geom/tri_exact.h"
#include "hard_cases.h"
#include "math/float_bits.h"
#include "support/random_geometry.h"

namespace tripla::hard {
namespace {

using test::Rng;
using test::to_float;

constexpr float inf = std::numeric_limits<float>::infinity();
constexpr float qnan = std::numeric_limits<float>::quiet_NaN();

std::string format_param(const char* key, double value) {
    char buf[64];
    std::snprintf(buf, sizeof buf, "%s=%.0e", key, value);
    return buf;
}

/// Barycentrics of the target point: inside the triangle for even i (uniform over its
/// area), outside for odd i (uniform over [-1, 2]^2 minus the triangle).
void target_barycentrics(Rng& rng, int i, double& beta, double& gamma) {
    if (i % 2 == 0) {
        double u = rng.uniform(), v = rng.uniform();
        if (u + v > 1.0) u = 1.0 - u, v = 1.0 - v;
        beta = u;
        gamma = v;
        return;
    }
    do {
        beta = rng.uniform(-1.0, 2.0);
        gamma = rng.uniform(-1.0, 2.0);
    } while (beta >= 0.0 && gamma >= 0.0 && beta + gamma <= 1.0);
}

struct Shape {
    Vec3d a, e1, e2;  // triangle relative to its target point's frame
};

Shape random_shape(Rng& rng, double size) {
    const Vec3d a = size * rng.uniform_in_cube(1.0);
    const Vec3d b = size * rng.uniform_in_cube(1.0);
    const Vec3d c = size * rng.uniform_in_cube(1.0);
    return {a, b - a, c - a};
}

/// Places `shape` so that its point at (beta, gamma) is at `target`, with the whole pair
/// (triangle and ray origin) translated by `shift`, and rounds everything to float.
/// Callers draw at most one random argument inline and the others in statements before the
/// call: C++ leaves the order of argument evaluation unspecified (GCC went right to left,
/// clang left to right), and the cases must be the same bits with every compiler
/// (tests/hard/case_determinism_test.cpp). The statements keep GCC's order.
void emit(PairCase& out, const Shape& s, double beta, double gamma, Vec3d origin, Vec3d dir,
          double t, Vec3d shift) {
    const Vec3d target = origin + t * dir;
    const Vec3d a = target - beta * s.e1 - gamma * s.e2;
    const Vec3f v0 = to_float(a + shift);
    const Vec3f v1 = to_float(a + s.e1 + shift);
    const Vec3f v2 = to_float(a + s.e2 + shift);
    out.tris.push_back(Triangle{v0, v1, v2});
    Ray ray;
    ray.o = to_float(origin + shift);
    ray.d = to_float(dir);
    ray.t_min = 0.0f;
    ray.t_max = inf;
    out.rays.push_back(ray);
}

Vec3d unit_normal(const Shape& s) { return normalize(cross(s.e1, s.e2)); }

/// A random unit direction whose angle to the plane with normal n is at least asin(0.2).
Vec3d non_grazing_direction(Rng& rng, Vec3d n) {
    for (;;) {
        const Vec3d d = rng.unit_vector();
        if (std::abs(dot(d, n)) >= 0.2) return d;
    }
}

/// Any unit vector orthogonal to n.
Vec3d orthogonal(Vec3d n) {
    const Vec3d helper = std::abs(n.x) < 0.6 ? Vec3d{1, 0, 0} : Vec3d{0, 1, 0};
    return normalize(cross(n, helper));
}

}  // namespace

PairCase random_pairs(int count, std::uint64_t seed) {
    PairCase out{"random", "unit", {}, {}};
    Rng rng(seed);
    for (int i = 0; i < count; ++i) {
        const Shape s = random_shape(rng, 1.0);
        double beta, gamma;
        target_barycentrics(rng, i, beta, gamma);
        const double distance = rng.uniform(2, 8);
        const Vec3d dir = rng.unit_vector();
        emit(out, s, beta, gamma, rng.uniform_in_cube(1.0), dir, distance, {});
    }
    return out;
}

PairCase random_blocks(int ray_count, int tris_per_ray, std::uint64_t seed) {
    PairCase out{"random_blocks", "unit", {}, {}};
    out.tris.reserve(static_cast<std::size_t>(ray_count) * static_cast<std::size_t>(tris_per_ray));
    out.rays.reserve(out.tris.capacity());
    Rng rng(seed);
    for (int r = 0; r < ray_count; ++r) {
        const Vec3d origin = rng.uniform_in_cube(1.0);
        const Vec3d dir = rng.unit_vector();
        for (int j = 0; j < tris_per_ray; ++j) {
            const Shape s = random_shape(rng, 1.0);
            double beta, gamma;
            target_barycentrics(rng, j, beta, gamma);
            emit(out, s, beta, gamma, origin, dir, rng.uniform(2, 8), {});
            out.rays.back() = out.rays[static_cast<std::size_t>(r) * static_cast<std::size_t>(tris_per_ray)];
        }
    }
    return out;
}

PairCase sliver(double aspect, int count, std::uint64_t seed) {
    PairCase out{"sliver", format_param("aspect", aspect), {}, {}};
    Rng rng(seed);
    for (int i = 0; i < count; ++i) {
        // An orthonormal frame (x along the long edge, y across it) in a random orientation.
        const Vec3d x = rng.unit_vector();
        const Vec3d y = orthogonal(x);
        const Vec3d a = rng.uniform_in_cube(0.5);
        const double along = rng.uniform();
        const Shape s{a, x, along * x + (1.0 / aspect) * y};
        double beta, gamma;
        target_barycentrics(rng, i, beta, gamma);
        const double distance = rng.uniform(2, 8);
        const Vec3d dir = non_grazing_direction(rng, unit_normal(s));
        emit(out, s, beta, gamma, rng.uniform_in_cube(1.0), dir, distance, {});
    }
    return out;
}

PairCase far_origin(double offset, int count, std::uint64_t seed) {
    PairCase out{"far_origin", format_param("offset", offset), {}, {}};
    Rng rng(seed);
    for (int i = 0; i < count; ++i) {
        const Shape s = random_shape(rng, 1.0);
        double beta, gamma;
        target_barycentrics(rng, i, beta, gamma);
        const Vec3d shift = offset * rng.unit_vector();
        const double distance = rng.uniform(2, 8);
        const Vec3d dir = non_grazing_direction(rng, unit_normal(s));
        emit(out, s, beta, gamma, rng.uniform_in_cube(1.0), dir, distance, shift);
    }
    return out;
}

PairCase tiny(double size, bool at_unit_distance, int count, std::uint64_t seed) {
    PairCase out{"tiny", format_param("size", size) + (at_unit_distance ? ",at=1" : ",at=0"), {},
                 {}};
    Rng rng(seed);
    for (int i = 0; i < count; ++i) {
        const Shape s = random_shape(rng, size);
        double beta, gamma;
        target_barycentrics(rng, i, beta, gamma);
        const Vec3d shift = at_unit_distance ? rng.unit_vector() : Vec3d{};
        const double distance = size * rng.uniform(2, 8);
        const Vec3d dir = non_grazing_direction(rng, unit_normal(s));
        emit(out, s, beta, gamma, size * rng.uniform_in_cube(1.0), dir, distance, shift);
    }
    return out;
}

PairCase grazing(double angle, int count, std::uint64_t seed) {
    PairCase out{"grazing", format_param("angle", angle), {}, {}};
    Rng rng(seed);
    for (int i = 0; i < count; ++i) {
        const Shape s = random_shape(rng, 1.0);
        const Vec3d n = unit_normal(s);
        const Vec3d in_plane = orthogonal(n);
        const double phi_sin = rng.uniform(0, 6.283185307179586);
        const double phi_cos = rng.uniform(0, 6.283185307179586);
        const Vec3d u = normalize(std::cos(phi_cos) * in_plane + std::sin(phi_sin) * cross(n, in_plane));
        const double side = (i / 2) % 2 == 0 ? 1.0 : -1.0;
        const Vec3d d = std::cos(angle) * u + (side * std::sin(angle)) * n;
        double beta, gamma;
        target_barycentrics(rng, i, beta, gamma);
        const double distance = rng.uniform(2, 8);
        emit(out, s, beta, gamma, rng.uniform_in_cube(1.0), d, distance, {});
    }
    return out;
}

PairCase zero_dir_component(int count, std::uint64_t seed) {
    PairCase out{"zero_dir_component", "axis-aligned", {}, {}};
    Rng rng(seed);
    for (int i = 0; i < count; ++i) {
        const int axis = static_cast<int>(rng.bits() % 3);
        const bool two_zeros = (i / 2) % 2 == 0;
        // Direction: +-e_axis (two zero components) or a direction in the plane orthogonal
        // to one other axis (one zero component); zero signs drawn at random.
        Vec3d d{};
        d[axis] = rng.bits() % 2 ? 1.0 : -1.0;
        const int other = (axis + 1 + static_cast<int>(rng.bits() % 2)) % 3;
        if (!two_zeros) d[other] = rng.uniform(-1.0, 1.0);
        d = normalize(d);
        for (int k = 0; k < 3; ++k)
            if (d[k] == 0.0) d[k] = rng.bits() % 2 ? 0.0 : -0.0;
        // Triangle: axis-aligned (perpendicular to the axis, exact in float) half the time.
        Shape s = random_shape(rng, 1.0);
        if (rng.bits() % 2) {
            s.e1[axis] = 0.0;
            s.e2[axis] = 0.0;
            s.a[axis] = 0.0;
        }
        if (std::abs(dot(unit_normal(s), d)) < 0.05) s.e1[axis] += 0.5;  // keep it non-grazing
        double beta, gamma;
        target_barycentrics(rng, i, beta, gamma);
        // An origin on the integer grid keeps the zero-component coordinates exact.
        Vec3d origin = rng.uniform_in_cube(1.0);
        for (int k = 0; k < 3; ++k) origin[k] = std::round(origin[k] * 8.0) / 8.0;
        emit(out, s, beta, gamma, origin, d, std::round(rng.uniform(2, 8)), {});
        // Restore the exact zero signs after rounding the direction.
        for (int k = 0; k < 3; ++k)
            if (d[k] == 0.0) out.rays.back().d[k] = std::signbit(d[k]) ? -0.0f : 0.0f;
    }
    return out;
}

PairCase t_range_ends(int count, std::uint64_t seed) {
    PairCase out{"t_range_ends", "ulps=0..3", {}, {}};
    Rng rng(seed);
    for (int i = 0; i < count; ++i) {
        const Shape s = random_shape(rng, 1.0);
        // Well inside the triangle, so only the t range decides.
        const double beta = rng.uniform(0.2, 0.4), gamma = rng.uniform(0.2, 0.4);
        const double distance = rng.uniform(2, 8);
        const Vec3d dir = non_grazing_direction(rng, unit_normal(s));
        emit(out, s, beta, gamma, rng.uniform_in_cube(1.0), dir, distance, {});
        const ExactResult exact = exact_intersect(out.tris.back(), out.rays.back());
        float t = round_to_float(exact.t);
        const int ulps = static_cast<int>(rng.bits() % 4);
        const bool move_up = rng.bits() % 2;
        for (int k = 0; k < ulps; ++k) t = move_up ? next_float_up(t) : next_float_down(t);
        if ((i / 2) % 2 == 0) out.rays.back().t_max = t;
        else out.rays.back().t_min = t;
    }
    return out;
}

PairCase degenerate(int count, std::uint64_t seed) {
    PairCase out{"degenerate", "all kinds", {}, {}};
    Rng rng(seed);
    for (int i = 0; i < count; ++i) {
        // Grid points (multiples of 1/8) keep the collinear combination exact in float.
        Vec3d p = rng.uniform_in_cube(1.0), q = rng.uniform_in_cube(1.0);
        for (int k = 0; k < 3; ++k) p[k] = std::round(p[k] * 8) / 8, q[k] = std::round(q[k] * 8) / 8;
        Triangle tri;
        switch (i % 5) {
            case 0: tri = {to_float(p), to_float(p), to_float(p)}; break;        // a point
            case 1: tri = {to_float(p), to_float(q), to_float(p)}; break;        // repeated
            case 2: tri = {to_float(p), to_float(q), to_float(0.5 * (p + q))}; break;  // collinear
            case 3: tri = {to_float(p), to_float(q), Vec3f{inf, 0, 0}}; break;   // infinite
            default: tri = {to_float(p), Vec3f{qnan, 0, 0}, to_float(q)}; break; // NaN
        }
        out.tris.push_back(tri);
        const Vec3d target = 0.5 * (p + q);
        const Vec3d d = rng.unit_vector();
        out.rays.push_back(Ray{to_float(target - 3.0 * d), 0.0f, to_float(d), inf});
    }
    return out;
}

PairCase nan_input(int count, std::uint64_t seed) {
    PairCase out{"nan_input", "rays", {}, {}};
    PairCase base = random_pairs(count, seed);
    out.tris = base.tris;
    for (int i = 0; i < count; ++i) {
        Ray ray = base.rays[static_cast<std::size_t>(i)];
        switch (i % 6) {
            case 0: ray.o.y = qnan; break;
            case 1: ray.d.z = qnan; break;
            case 2: ray.d.x = inf; break;
            case 3: ray.t_min = qnan; break;
            case 4: ray.t_max = qnan; break;
            default: ray.d = Vec3f{0, 0, 0}; break;
        }
        out.rays.push_back(ray);
    }
    return out;
}

std::vector<PairCase> named_pair_cases(int count, std::uint64_t first_seed) {
    std::uint64_t seed = first_seed;
    std::vector<PairCase> list;
    for (double aspect : {1e2, 1e4, 1e7}) list.push_back(sliver(aspect, count, seed++));
    for (double offset : {1e3, 1e4, 1e5, 1e7}) list.push_back(far_origin(offset, count, seed++));
    list.push_back(tiny(1e-6, false, count, seed++));
    list.push_back(tiny(1e-6, true, count, seed++));
    for (double angle : {1e-2, 1e-4, 1e-7}) list.push_back(grazing(angle, count, seed++));
    list.push_back(zero_dir_component(count, seed++));
    list.push_back(t_range_ends(count, seed++));
    list.push_back(degenerate(count, seed++));
    list.push_back(nan_input(count, seed++));
    return list;
}

}  // namespace tripla::hard
