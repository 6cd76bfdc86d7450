#include "support/random_geometry.h"

#include <cmath>
#include <cstdio>

#include "math/float_bits.h"

namespace tripla::test {

Vec3d Rng::unit_vector() {
    // Marsaglia-style rejection from the cube: uniform on the sphere.
    for (;;) {
        const Vec3d v = uniform_in_cube(1.0);
        const double len2 = dot(v, v);
        if (len2 > 1e-6 && len2 <= 1.0) return v / std::sqrt(len2);
    }
}

Vec3f to_float(Vec3d v) { return {round_to_float(v.x), round_to_float(v.y), round_to_float(v.z)}; }

std::string hex(Vec3f v) {
    char buf[128];
    std::snprintf(buf, sizeof buf, "(%a, %a, %a)", static_cast<double>(v.x),
                  static_cast<double>(v.y), static_cast<double>(v.z));
    return buf;
}

std::string hex(const Ray& ray) {
    char buf[64];
    std::snprintf(buf, sizeof buf, " t=[%a, %a]", static_cast<double>(ray.t_min),
                  static_cast<double>(ray.t_max));
    return "o=" + hex(ray.o) + " d=" + hex(ray.d) + buf;
}

std::string hex(const Triangle& tri) {
    return "v0=" + hex(tri.v0) + " v1=" + hex(tri.v1) + " v2=" + hex(tri.v2);
}

}  // namespace tripla::test
