#include "geom/tri_planes_simd.h"

#include "math/assert.h"

namespace tripla {

template <int W>
PlanesPack<W> PlanesPack<W>::from_records(std::span<const PlanesTri> records) noexcept {
    TRIPLA_ASSERT(records.size() <= static_cast<std::size_t>(W));
    PlanesPack pack;
    for (int i = 0; i < W; ++i) {
        const PlanesCoefficients r = static_cast<std::size_t>(i) < records.size()
                                         ? static_cast<const PlanesCoefficients&>(records[i])
                                         : PlanesCoefficients::never_hit();
        pack.n_x[i] = r.n.x;
        pack.n_y[i] = r.n.y;
        pack.n_z[i] = r.n.z;
        pack.d[i] = r.d;
        pack.nb_x[i] = r.n_beta.x;
        pack.nb_y[i] = r.n_beta.y;
        pack.nb_z[i] = r.n_beta.z;
        pack.d_beta[i] = r.d_beta;
        pack.ng_x[i] = r.n_gamma.x;
        pack.ng_y[i] = r.n_gamma.y;
        pack.ng_z[i] = r.n_gamma.z;
        pack.d_gamma[i] = r.d_gamma;
    }
    return pack;
}

template <int W>
PlanesPack<W> PlanesPack<W>::from_vertices(std::span<const Triangle> tris,
                                           DegenerateCount& degenerate) {
    TRIPLA_ASSERT(tris.size() <= static_cast<std::size_t>(W));
    PlanesTri records[W];
    for (std::size_t i = 0; i < tris.size(); ++i)
        records[i] = PlanesTri::from_vertices(tris[i].v0, tris[i].v1, tris[i].v2, degenerate);
    return from_records(std::span<const PlanesTri>(records, tris.size()));
}

template <int W>
PlanesTri PlanesPack<W>::lane(int i) const noexcept {
    TRIPLA_ASSERT(i >= 0 && i < W);
    return PlanesTri{PlanesCoefficients{{n_x[i], n_y[i], n_z[i]},
                                        d[i],
                                        {nb_x[i], nb_y[i], nb_z[i]},
                                        d_beta[i],
                                        {ng_x[i], ng_y[i], ng_z[i]},
                                        d_gamma[i]}};
}

template struct PlanesPack<4>;
template struct PlanesPack<8>;

}  // namespace tripla
