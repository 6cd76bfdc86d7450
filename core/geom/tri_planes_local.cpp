#include "geom/tri_planes_local.h"

#include <algorithm>
#include <cmath>

#include "geom/triangle_geometry.h"
#include "math/assert.h"
#include "math/float_bits.h"

namespace tripla {

LocalFrame LocalFrame::around(std::span<const Triangle> tris) {
    Vec3d lo{INFINITY, INFINITY, INFINITY}, hi{-INFINITY, -INFINITY, -INFINITY};
    for (const Triangle& t : tris)
        for (const Vec3f& v : {t.v0, t.v1, t.v2}) {
            if (!is_finite(v)) continue;
            lo = min(lo, Vec3d(v));
            hi = max(hi, Vec3d(v));
        }
    if (!(lo.x <= hi.x && lo.y <= hi.y && lo.z <= hi.z)) return LocalFrame{{0, 0, 0}};
    const Vec3d centre = 0.5 * (lo + hi);
    return LocalFrame{{round_to_float(centre.x), round_to_float(centre.y), round_to_float(centre.z)}};
}

PlanesCoefficients local_planes_coefficients(Vec3f a, Vec3f b, Vec3f c, const LocalFrame& frame,
                                             DegenerateCount& degenerate) {
    const auto g = triangle_geometry(a, b, c);
    if (!g) {
        ++degenerate.count;
        return PlanesCoefficients::never_hit();
    }
    // The same formulas as PlanesCoefficients::compute (tri_planes.h derivation), with the
    // vertex A replaced by A - C: e1, e2 and n do not depend on the origin.
    const Vec3d a_local = g->a - Vec3d(frame.origin);
    const double n_len2 = dot(g->n, g->n);
    const Vec3d n_unit = g->n / std::sqrt(n_len2);
    const Vec3d n_beta = cross(g->e2, g->n) / n_len2;
    const Vec3d n_gamma = cross(g->n, g->e1) / n_len2;
    const double coeffs[12] = {n_unit.x,  n_unit.y,  n_unit.z,  -dot(n_unit, a_local),
                               n_beta.x,  n_beta.y,  n_beta.z,  -dot(n_beta, a_local),
                               n_gamma.x, n_gamma.y, n_gamma.z, -dot(n_gamma, a_local)};
    float rounded[12];
    if (!round_coefficients(coeffs, rounded)) {
        ++degenerate.count;
        return PlanesCoefficients::never_hit();
    }
    PlanesCoefficients r{{rounded[0], rounded[1], rounded[2]}, rounded[3],
                         {rounded[4], rounded[5], rounded[6]}, rounded[7],
                         {rounded[8], rounded[9], rounded[10]}, rounded[11]};
    TRIPLA_ASSERT(is_finite(r.n) && is_finite(r.n_beta) && is_finite(r.n_gamma));
    return r;
}

}  // namespace tripla
