#pragma once
/// A triangle as three float vertices in world space (36 bytes, the RAYS.md triangle file
/// record), and the counter of degenerate triangles that record precomputation reports.
#include <cstddef>

#include "math/vec.h"

namespace tripla {

struct Triangle {
    Vec3f v0, v1, v2;
};
static_assert(sizeof(Triangle) == 36);

/// Counts triangles whose record was replaced by the never-hit record during precompute.
struct DegenerateCount {
    std::size_t count = 0;
};

}  // namespace tripla
