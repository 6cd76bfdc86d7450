#include "geom/tri_planes.h"

#include "geom/triangle_geometry.h"
#include "math/assert.h"

namespace tripla {

PlanesCoefficients PlanesCoefficients::never_hit() noexcept {
    return PlanesCoefficients{{0, 0, 0}, 1.0f, {0, 0, 0}, -1.0f, {0, 0, 0}, -1.0f};
}

PlanesCoefficients PlanesCoefficients::compute(Vec3f a, Vec3f b, Vec3f c,
                                               DegenerateCount& degenerate, Vec3d origin) {
    const auto g = triangle_geometry(a, b, c);
    if (!g) {
        ++degenerate.count;
        return never_hit();
    }
    // e1, e2 and n do not depend on the origin; only the offsets use A.
    const Vec3d a_rel = g->a - origin;
    const double n_len2 = dot(g->n, g->n);
    const Vec3d n_unit = g->n / std::sqrt(n_len2);
    const Vec3d n_beta = cross(g->e2, g->n) / n_len2;
    const Vec3d n_gamma = cross(g->n, g->e1) / n_len2;
    const double coeffs[12] = {n_unit.x, n_unit.y, n_unit.z, -dot(n_unit, a_rel),
                               n_beta.x, n_beta.y, n_beta.z, -dot(n_beta, a_rel),
                               n_gamma.x, n_gamma.y, n_gamma.z, -dot(n_gamma, a_rel)};
    float rounded[12];
    if (!round_coefficients(coeffs, rounded)) {
        ++degenerate.count;
        return never_hit();
    }
    PlanesCoefficients r{{rounded[0], rounded[1], rounded[2]}, rounded[3],
                         {rounded[4], rounded[5], rounded[6]}, rounded[7],
                         {rounded[8], rounded[9], rounded[10]}, rounded[11]};
    TRIPLA_ASSERT(is_finite(r.n) && is_finite(r.n_beta) && is_finite(r.n_gamma));
    return r;
}

}  // namespace tripla
