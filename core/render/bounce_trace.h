#pragma once
/// How the batched integrator traces its bounce rays (closest hits after a diffuse bounce:
/// incoherent), render/trace_batch.h: one ray at a time (trace_wide), or 16 rays interleaved
/// with a prefetch of each ray's next node or leaf (bvh/traverse_interleaved.h). Both give
/// every ray trace_wide's hit, bit for bit, so the choice changes times, never images.
///
/// `automatic` interleaves when the scene's BVH (nodes and leaf packs, AccelReport::bytes)
/// is larger than kInterleaveBounceBytes. Measured (docs/performance.md,
/// tools/bench_rays --stream 256 on the RAYS.md diffuse rays, 1 thread): on the dragon
/// (871k triangles, 70 MB of nodes and packs, far past the caches) interleave16 traced 1.49x
/// the one-ray kernel's rays per second; on 2CylinderEngine (121k triangles, 9 MB, which the
/// last-level cache holds) 0.69x, the cost of keeping 16 traversal states in memory and
/// switching between them where the one-ray kernel's misses are short. The threshold lies
/// between the two, at the size of one Zen 4 core complex's L3 (32 MiB): only those two
/// sizes were measured, so it is a bound from them, not a measured crossover.
#include <cstddef>

namespace tripla {

enum class BounceTrace { automatic, one_ray, interleaved };

inline constexpr std::size_t kInterleaveBounceBytes = std::size_t{32} << 20;

/// Whether bounce rays are interleaved for a BVH of `bvh_bytes`.
constexpr bool interleave_bounces(BounceTrace choice, std::size_t bvh_bytes) noexcept {
    return choice == BounceTrace::interleaved ||
           (choice == BounceTrace::automatic && bvh_bytes > kInterleaveBounceBytes);
}

}  // namespace tripla
