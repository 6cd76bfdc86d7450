#pragma once
/// Eight rays in SoA form, one per AVX lane: what a packet triangle test reads (the packs'
/// `packet_lanes`, tri_planes_simd.h and tri_projection_simd.h) when one triangle's
/// coefficients are broadcast against eight rays, the transpose of the pack test (one ray
/// against eight triangles). Record-independent, like simd_lanes.h.
/// Thread safety: values only.
#include <immintrin.h>

#include "geom/simd_lanes.h"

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

/// The last step of both packs' packet test (`packet_lanes`): the rays of `in_range` (t in
/// [t_min, t_max]) whose (beta, gamma) lies inside the triangle, beta >= 0, gamma >= 0 and
/// beta + gamma <= 1, with the one-ray pack test's compares in its order, so that the two
/// agree bit for bit; t, beta and gamma into `out`. The compares are ordered: a NaN or an
/// infinite beta or gamma (from det == 0) is outside.
[[gnu::always_inline]] inline __m256 packet_hit_lanes(__m256 in_range, __m256 t, __m256 beta, __m256 gamma,
                                                      PacketLaneHits& out) noexcept {
    using L = detail::Lanes<8>;
    const __m256 zero = L::set1(0.0f);
    const __m256 one = L::set1(1.0f);
    const __m256 inside =
        L::both(L::both(L::ge(beta, zero), L::ge(gamma, zero)), L::le(L::add(beta, gamma), one));
    out = PacketLaneHits{t, beta, gamma};
    return L::both(in_range, inside);
}

}  // namespace tripla
