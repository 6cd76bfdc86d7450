#include "geom/tri_planes_local.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "math/float_bits.h"

namespace tripla {

LocalFrame LocalFrame::around(std::span<const Triangle> tris) {
    constexpr double inf = std::numeric_limits<double>::infinity();
    Vec3d lo{inf, inf, inf}, hi{-inf, -inf, -inf};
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
    return PlanesCoefficients::compute(a, b, c, degenerate, Vec3d(frame.origin));
}

}  // namespace tripla
