// from_vertices of the records that keep the vertices themselves: nothing to precompute, but
// degenerate triangles are counted and replaced, as for the plane records, by a never-hit
// record: three equal vertices at the origin, whose determinant is exactly zero for every
// ray (Moller-Trumbore: 0 * inf = NaN rejects; watertight: U = V = W = 0 rejects).
#include "geom/tri_moller.h"
#include "geom/tri_watertight.h"
#include "geom/triangle_geometry.h"

namespace tripla {

MollerTri MollerTri::from_vertices(Vec3f a, Vec3f b, Vec3f c, DegenerateCount& degenerate) {
    if (!triangle_geometry(a, b, c)) {
        ++degenerate.count;
        return MollerTri{Triangle{}};
    }
    return MollerTri{Triangle{a, b, c}};
}

WatertightTri WatertightTri::from_vertices(Vec3f a, Vec3f b, Vec3f c,
                                           DegenerateCount& degenerate) {
    if (!triangle_geometry(a, b, c)) {
        ++degenerate.count;
        return WatertightTri{Triangle{}};
    }
    return WatertightTri{Triangle{a, b, c}};
}

}  // namespace tripla
