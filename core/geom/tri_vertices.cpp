// from_vertices of the records that keep the vertices themselves: nothing to precompute, but
// degenerate triangles are counted the same way as for the plane records.
#include "geom/tri_moller.h"
#include "geom/tri_watertight.h"
#include "geom/triangle_geometry.h"

namespace tripla {

MollerTri MollerTri::from_vertices(Vec3f a, Vec3f b, Vec3f c, DegenerateCount& degenerate) {
    if (!triangle_geometry(a, b, c)) ++degenerate.count;
    return MollerTri{Triangle{a, b, c}};
}

WatertightTri WatertightTri::from_vertices(Vec3f a, Vec3f b, Vec3f c,
                                           DegenerateCount& degenerate) {
    if (!triangle_geometry(a, b, c)) ++degenerate.count;
    return WatertightTri{Triangle{a, b, c}};
}

}  // namespace tripla
