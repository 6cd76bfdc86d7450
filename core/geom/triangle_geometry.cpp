#include "geom/triangle_geometry.h"

#include "math/float_bits.h"

#include <cmath>
#include <limits>

namespace tripla {

std::optional<TriangleGeometry> triangle_geometry(Vec3f v0, Vec3f v1, Vec3f v2) {
    if (!is_finite(v0) || !is_finite(v1) || !is_finite(v2)) return std::nullopt;
    TriangleGeometry g;
    g.a = Vec3d(v0);
    g.e1 = Vec3d(v1) - g.a;
    g.e2 = Vec3d(v2) - g.a;
    g.n = cross(g.e1, g.e2);
    // Each e component carries at most one double rounding (relative u), each product two
    // more and the difference one: |error| <= gamma_4 (|p| + |q|) per component, with
    // gamma_4 = 4u/(1-4u) for double (Higham eq. 3.8). 5u is a safe round-up of it.
    constexpr double bound_scale = 5.0 * std::numeric_limits<double>::epsilon() * 0.5;
    const Vec3d& e1 = g.e1;
    const Vec3d& e2 = g.e2;
    const double bx = bound_scale * (std::abs(e1.y * e2.z) + std::abs(e1.z * e2.y));
    const double by = bound_scale * (std::abs(e1.z * e2.x) + std::abs(e1.x * e2.z));
    const double bz = bound_scale * (std::abs(e1.x * e2.y) + std::abs(e1.y * e2.x));
    const bool surely_nonzero =
        std::abs(g.n.x) > bx || std::abs(g.n.y) > by || std::abs(g.n.z) > bz;
    if (!surely_nonzero && exactly_collinear(v0, v1, v2)) return std::nullopt;
    if (!is_finite(g.n) || dot(g.n, g.n) == 0.0 || !std::isfinite(dot(g.n, g.n)))
        return std::nullopt;
    return g;
}

bool round_coefficients(std::span<const double> in, std::span<float> out) noexcept {
    for (std::size_t i = 0; i < in.size(); ++i) {
        out[i] = round_to_float(in[i]);
        if (!std::isfinite(out[i])) return false;
    }
    return true;
}

}  // namespace tripla
