#pragma once
/// A ray in the 32-byte layout of shared/RAYS.md: origin, t_min, direction, t_max. The
/// direction need not be normalised; hits satisfy t_min <= t <= t_max in units of |d|.
#include <cstddef>

#include "math/vec.h"

namespace tripla {

struct Ray {
    Vec3f o;
    float t_min = 0.0f;
    Vec3f d;
    float t_max = 0.0f;
};
static_assert(sizeof(Ray) == 32, "RAYS.md ray record is 32 bytes");
static_assert(offsetof(Ray, d) == 16);

}  // namespace tripla
