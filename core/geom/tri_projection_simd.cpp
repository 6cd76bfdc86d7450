#include "geom/tri_projection_simd.h"

#include "math/assert.h"

namespace tripla {

template <int W>
ProjectionPack<W> ProjectionPack<W>::from_records(
    std::span<const ProjectionTri> records) noexcept {
    TRIPLA_ASSERT(records.size() <= static_cast<std::size_t>(W));
    ProjectionPack pack;
    for (int i = 0; i < W; ++i) {
        const ProjectionTri r = static_cast<std::size_t>(i) < records.size()
                                    ? records[static_cast<std::size_t>(i)]
                                    : ProjectionTri::never_hit();
        TRIPLA_ASSERT(r.k <= 2);  // the axis gather reads elements k..k+2 of an 8-vector
        pack.n_u[i] = r.n_u;
        pack.n_v[i] = r.n_v;
        pack.n_d[i] = r.n_d;
        pack.k[i] = static_cast<std::int32_t>(r.k);
        pack.b_u[i] = r.b_u;
        pack.b_v[i] = r.b_v;
        pack.b_d[i] = r.b_d;
        pack.c_u[i] = r.c_u;
        pack.c_v[i] = r.c_v;
        pack.c_d[i] = r.c_d;
    }
    return pack;
}

template <int W>
ProjectionPack<W> ProjectionPack<W>::from_vertices(std::span<const Triangle> tris,
                                                   DegenerateCount& degenerate) {
    TRIPLA_ASSERT(tris.size() <= static_cast<std::size_t>(W));
    ProjectionTri records[W];
    for (std::size_t i = 0; i < tris.size(); ++i)
        records[i] = ProjectionTri::from_vertices(tris[i].v0, tris[i].v1, tris[i].v2, degenerate);
    return from_records(std::span<const ProjectionTri>(records, tris.size()));
}

template <int W>
ProjectionTri ProjectionPack<W>::lane(int i) const noexcept {
    TRIPLA_ASSERT(i >= 0 && i < W);
    return ProjectionTri{n_u[i], n_v[i], n_d[i], static_cast<std::uint32_t>(k[i]),
                         b_u[i], b_v[i], b_d[i], 0.0f,
                         c_u[i], c_v[i], c_d[i], 0.0f};
}

template struct ProjectionPack<4>;
template struct ProjectionPack<8>;

}  // namespace tripla
