#pragma once
/// The batched integrator's two traversal calls (render/batched_integrator.h): the closest
/// hits of a batch of rays and the occlusion of a batch of shadow rays. For a scene without
/// instances the camera rays (coherent: neighbouring samples of one pixel) and the shadow
/// rays run the 8-ray packet kernel of bvh/traverse_stream.h, the bounce rays the one-ray
/// kernel (interleaved on a large BVH), each what measured fastest for them. Their answers
/// are the one-ray queries', ray for ray and bit for bit, ties at exactly equal t included (every kernel takes the lowest
/// leaf slot, bvh/trace_query.h), so images do not depend on which traversal runs. A scene
/// with instances traces ray by ray (the two-level Accel::closest / occluded).
#include <cstdint>
#include <span>

#include "render/accel.h"

namespace tripla {

/// hits[i] = the closest hit of rays[i]; the spans have the same size; rays[first_camera..)
/// are camera rays (Accel::closest_batch, render/accel_members.h: which kernel traces which).
template <PackedRecord R>
void trace_batch(const Accel<R>& accel, std::span<const Ray> rays, std::span<BatchHit> hits,
                 std::size_t first_camera) {
    accel.closest_batch(rays, hits, first_camera);
}

/// blocked[i] = whether anything blocks rays[i] within [t_min, t_max]; same sizes. The
/// stream kernel's any-hit answers are the one-ray query's (Accel::occluded_batch).
template <PackedRecord R>
void occluded_batch(const Accel<R>& accel, std::span<const Ray> rays, std::span<std::uint8_t> blocked) {
    accel.occluded_batch(rays, blocked);
}

}  // namespace tripla
