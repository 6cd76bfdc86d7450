#pragma once
/// Eight rays in SoA form, one per AVX lane: what a packet triangle test reads (the packs'
/// `packet_lanes`, tri_planes_simd.h and tri_projection_simd.h) when one triangle's
/// coefficients are broadcast against eight rays, the transpose of the pack test (one ray
/// against eight triangles). Record-independent, like simd_lanes.h.
/// Thread safety: values only.
#include <immintrin.h>

namespace tripla {

struct RayPacket8 {
    __m256 o[3];
    __m256 d[3];
    __m256 t_min;
};

/// Per-lane results of a packet test, valid in the lanes of the returned mask.
struct PacketLaneHits {
    __m256 t, beta, gamma;
};

}  // namespace tripla
