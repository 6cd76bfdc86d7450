#pragma once
/// The batched integrator's two traversal calls (render/batched_integrator.h): the closest
/// hits of a batch of rays and the occlusion of a batch of shadow rays. For now each loops
/// over the single-ray queries of render/accel.h; stream traversal kernels that trace a
/// batch together replace the loop body here and nowhere else. The results are those of the
/// single-ray queries, ray for ray, so images do not depend on which traversal runs.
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

/// blocked[i] = whether anything blocks rays[i] within [t_min, t_max]; same sizes.
template <PackedRecord R>
void occluded_batch(const Accel<R>& accel, std::span<const Ray> rays, std::span<std::uint8_t> blocked) noexcept {
    for (std::size_t i = 0; i < rays.size(); ++i) blocked[i] = accel.occluded(rays[i]) ? 1 : 0;
}

}  // namespace tripla
