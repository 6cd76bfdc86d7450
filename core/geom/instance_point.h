#pragma once
/// A hit point found on an instance, taken from object space to world space with an error
/// bound that keeps spawned rays off their own surface after the ray transform of the next
/// query (render/accel.h) takes them back into the instance.
///
/// The world bound covers, mapped through |world_from_object| (pbrt-v4 sec. 6.8.3, eq.
/// (6.25), math/affine3f.h), three object-space errors:
/// - the point's own (surface_point, pbrt-v4 eq. (6.26));
/// - the intersectors' plane-distance floor 16 u |P|_inf that spawn.h keeps in world space,
///   here relative to the object-space point the records see;
/// - the rounding of the next ray's origin on its way in, gamma_3 |object_from_world|
///   (|P_world|, 1), padded by 2 because the spawned origin lies an offset away from P.
/// Sufficient because for any world box e and world normal n, dot(|n|, |M| e) >=
/// |Mᵀ n| dot(|n_object|, e): an offset that clears the world box along n clears the object
/// box along the object normal n_object ∝ Mᵀ n by the same margin (the distance along the
/// normal is d in world and d / |Mᵀ n| in object space).
/// tests/hard/instance_spawn_test.cpp (instances at 1e4-1e6 from the origin, scales 1e-4
/// to 1e4, mirrored).
/// Thread safe (pure function).
#include "geom/spawn.h"
#include "math/affine3f.h"
#include "math/error_bounds.h"

namespace tripla {

/// Takes the instance's two transforms, not the instance (scene/instances.h), so geometry
/// does not depend on the scene: object_from_world must be the one the next query applies
/// to the ray, since its rounding is what back_in bounds.
inline SurfacePoint instance_point_to_world(const SurfacePoint& object,
                                            const Affine3f& world_from_object,
                                            const Affine3f& object_from_world) noexcept {
    const Vec3f p = transform_point(world_from_object, object.p);
    const float floor_object =
        16.0f * float_unit_roundoff * max_component(abs(object.p)) + 0x1p-100f;
    const Vec3f back_in = (2.0f * higham_gamma(3)) * transform_magnitude(object_from_world, p);
    const Vec3f e = object.error + Vec3f{floor_object, floor_object, floor_object} + back_in;
    return {p, transform_point_error(world_from_object, object.p, e)};
}

}  // namespace tripla
