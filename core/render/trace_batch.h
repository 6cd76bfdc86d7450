#pragma once
/// The batched integrator's two traversal calls (render/batched_integrator.h): the closest
/// hits of a batch of rays and the occlusion of a batch of shadow rays. The occlusion batch
/// runs the stream kernel of bvh/traverse_stream.h (its any-hit answer is the one-ray
/// query's, ray for ray). The closest hits stay the one-ray query's, ray by ray: the stream
/// kernels may name the other triangle of a tie at exactly equal t (their contract), and a
/// different triangle would change a path's bits against the per-path loop. So images do not
/// depend on which traversal runs.
#include <cstdint>
#include <span>

#include "render/accel.h"

namespace tripla {

/// One closest-hit query's answer: the hit (valid when `found`), the scene triangle and the
/// instance it was hit through (kNoInstance for a flattened triangle).
struct BatchHit {
    TraceHit hit;
    std::uint32_t triangle = 0;
    std::uint32_t instance = kNoInstance;
    bool found = false;
};

/// hits[i] = the closest hit of rays[i]; the spans have the same size.
template <PackedRecord R>
void trace_batch(const Accel<R>& accel, std::span<const Ray> rays, std::span<BatchHit> hits) noexcept {
    for (std::size_t i = 0; i < rays.size(); ++i) {
        BatchHit& h = hits[i];
        h.found = accel.closest(rays[i], h.hit, h.triangle, h.instance);
    }
}

/// blocked[i] = whether anything blocks rays[i] within [t_min, t_max]; same sizes. The
/// stream kernel's any-hit answers are the one-ray query's (Accel::occluded_batch).
template <PackedRecord R>
void occluded_batch(const Accel<R>& accel, std::span<const Ray> rays, std::span<std::uint8_t> blocked) {
    accel.occluded_batch(rays, blocked);
}

}  // namespace tripla
