#pragma once
/// Deterministic random geometry for tests and the study: a seeded generator (seed = trial
/// index, STYLE §7) and helpers to print floats exactly (hex, %a) on failure.
#include <cstdint>
#include <random>
#include <string>

#include "geom/ray.h"
#include "geom/triangle.h"
#include "math/vec.h"

namespace tripla::test {

class Rng {
public:
    explicit Rng(std::uint64_t seed) : engine_(seed) {}
    /// Uniform in [lo, hi).
    double uniform(double lo = 0.0, double hi = 1.0) {
        return std::uniform_real_distribution<double>(lo, hi)(engine_);
    }
    Vec3d uniform_in_cube(double half_extent) {
        return {uniform(-half_extent, half_extent), uniform(-half_extent, half_extent),
                uniform(-half_extent, half_extent)};
    }
    Vec3d unit_vector();
    std::uint64_t bits() { return engine_(); }

private:
    std::mt19937_64 engine_;
};

/// Rounds each component to float (through the GCC 12 SLP barrier, numerics fact 2).
Vec3f to_float(Vec3d v);

/// "x y z" in hex floats, for failure messages.
std::string hex(Vec3f v);
std::string hex(const Ray& ray);
std::string hex(const Triangle& tri);

}  // namespace tripla::test
