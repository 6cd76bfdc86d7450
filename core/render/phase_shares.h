#pragma once
/// The render's split into trace / shade / sample / film (+ other: render time outside the
/// camera samples), measured when the timing report asks (render/phase_timer.h): shares of
/// the profiling signals that landed in each phase. Values only.
#include <cstdint>

namespace tripla {

struct PhaseShares {
    double trace = 0, shade = 0, sample = 0, film = 0, other = 0;  ///< sum to 1 when signals > 0
    std::uint64_t signals = 0;  ///< profiling signals counted; 0: phases were not measured
};

}  // namespace tripla
