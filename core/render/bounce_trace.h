#pragma once
/// How the batched integrator traces its bounce rays (closest hits after a diffuse bounce:
/// incoherent), render/trace_batch.h: one ray at a time (trace_wide), or 16 rays interleaved
/// with a prefetch of each ray's next node or leaf (bvh/traverse_interleaved.h). Both give
/// every ray trace_wide's hit, bit for bit, so the choice changes times, never images.
///
/// `automatic` interleaves when the scene's BVH (nodes, lane ids and leaf packs,
/// AccelReport::bytes) is larger than kInterleaveBounceBytes. Measured (docs/performance.md,
/// tools/bench_rays --stream 256 on the RAYS.md diffuse rays, 1 thread, interleave16 against
/// the one-ray kernel): 2CylinderEngine, 9 MB of BVH: 0.69x; 2 and 4 copies of it side by
/// side, 18 and 36 MB: 0.82x and 0.84x; the Stanford dragon, 70 MB: 1.49x. Below, the
/// one-ray kernel's misses are mostly served by the caches (the 32 MiB L3 of the measuring
/// machine) and the cost of keeping 16 traversal states in memory and switching between them
/// remains; above, its visits wait on memory (42 ns per visit on the dragon, 20 on the
/// engine) and overlapping the misses pays. The threshold, 64 MiB, lies between the largest
/// losing and the smallest winning size: a bound from those sizes, not a measured crossover.
#include <cstddef>

namespace tripla {

enum class BounceTrace { automatic, one_ray, interleaved };

inline constexpr std::size_t kInterleaveBounceBytes = std::size_t{64} << 20;

/// Whether bounce rays are interleaved for a BVH of `bvh_bytes`.
constexpr bool interleave_bounces(BounceTrace choice, std::size_t bvh_bytes) noexcept {
    return choice == BounceTrace::interleaved ||
           (choice == BounceTrace::automatic && bvh_bytes > kInterleaveBounceBytes);
}

}  // namespace tripla
