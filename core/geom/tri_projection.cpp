#include "geom/tri_projection.h"

#include <cmath>

#include "geom/triangle_geometry.h"
#include "math/assert.h"

namespace tripla {

ProjectionTri ProjectionTri::never_hit() noexcept {
    return ProjectionTri{0, 0, 0, 0, 0, 0, -1.0f, 0, 0, 0, 0, 0};
}

ProjectionTri ProjectionTri::from_vertices(Vec3f a, Vec3f b, Vec3f c,
                                           DegenerateCount& degenerate) {
    const auto g = triangle_geometry(a, b, c);
    if (!g) {
        ++degenerate.count;
        return never_hit();
    }
    const int k = max_dimension(abs(g->n));
    const int u = (k + 1) % 3;
    const int v = (k + 2) % 3;
    const double nk = g->n[k];  // nonzero: the largest component of a nonzero vector
    const double n_u = g->n[u] / nk;
    const double n_v = g->n[v] / nk;
    const double n_d = dot(g->n, g->a) / nk;
    const double b_u = g->e2[v] / nk;
    const double b_v = -g->e2[u] / nk;
    const double b_d = -(b_u * g->a[u] + b_v * g->a[v]);
    const double c_u = -g->e1[v] / nk;
    const double c_v = g->e1[u] / nk;
    const double c_d = -(c_u * g->a[u] + c_v * g->a[v]);
    const double coeffs[9] = {n_u, n_v, n_d, b_u, b_v, b_d, c_u, c_v, c_d};
    float r[9];
    if (!round_coefficients(coeffs, r)) {
        ++degenerate.count;
        return never_hit();
    }
    return ProjectionTri{r[0], r[1], r[2], static_cast<std::uint32_t>(k), r[3], r[4], r[5], 0,
                         r[6], r[7], r[8], 0};
}

}  // namespace tripla
