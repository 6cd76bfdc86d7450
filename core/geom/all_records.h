#pragma once
/// Every triangle record, and the static checks that they satisfy the record contract.
#include "geom/record_concept.h"
#include "geom/tri_exact.h"
#include "geom/tri_moller.h"
#include "geom/tri_planes.h"
#include "geom/tri_projection.h"
#include "geom/tri_watertight.h"

namespace tripla {
static_assert(TriangleRecord<PlanesTri>);
static_assert(TriangleRecord<PlanesDeferredTri>);
static_assert(TriangleRecord<ProjectionTri>);
static_assert(TriangleRecord<MollerTri>);
static_assert(TriangleRecord<WatertightTri>);
static_assert(TriangleRecord<ExactTri>);
}  // namespace tripla
