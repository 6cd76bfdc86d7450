#pragma once
/// The origin a group of local-origin records is stored relative to (tri_planes_local.h):
/// one per wide-BVH pack (bvh/collapse_wide.h, WideLeaves::frames), or one per triangle in
/// the OwnFrame adapter. Record-independent, so the BVH can hold frames without knowing the
/// record. Thread safety: immutable values.
#include <span>

#include "geom/ray.h"
#include "geom/triangle.h"
#include "math/vec.h"

namespace tripla {

struct LocalFrame {
    Vec3f origin;

    /// Centre of the vertex box of `tris`, in double, rounded once (the origin for an empty
    /// group or non-finite vertices is 0, so the records are the global ones).
    static LocalFrame around(std::span<const Triangle> tris);
    static LocalFrame around(Vec3f a, Vec3f b, Vec3f c) {
        const Triangle t{a, b, c};
        return around(std::span<const Triangle>(&t, 1));
    }
    /// The ray in this frame: once per leaf visit. Direction and t range are unchanged.
    Ray enter(const Ray& ray) const noexcept {
        return Ray{ray.o - origin, ray.t_min, ray.d, ray.t_max};
    }
};

}  // namespace tripla
