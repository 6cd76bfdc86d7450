#pragma once
/// Where a render's time goes: trace (BVH traversal and triangle tests, closest and
/// any-hit), sample (the sampler's draws), film (accumulation) and shade (the rest of a
/// camera sample: camera ray, hit data, materials, BSDFs, light sampling, spawn offsets);
/// "other" is render time outside any camera sample (the tile loop, TBB's scheduler).
///
/// How it is measured: statistically, as perf does. Each render thread keeps the phase it is
/// in as a thread-local tag, which the integrator and the render loop set around each traced
/// ray, sampler draw and film write (PhaseTimer); a profiling timer (ITIMER_PROF, one signal
/// per kPhaseTickUs of the process's CPU time, delivered to the thread that is running)
/// counts the tag it finds. Counting every interval with the time-stamp counter instead does
/// not work: the intervals are a few dozen cycles, the counter read in program order costs
/// 60-80 and moves in steps of 20 on this project's virtual machine, and the shares change
/// by 3x from run to run.
/// The tags are set whether or not a profile runs (nothing reads them then): they cost
/// 0.14 % (batched) and 0.34 % (per-path loop) of a render's instructions (callgrind, Cornell
/// box, docs/performance.md "Build and test time"), while a second, untimed instantiation of
/// the render for every record and BSDF cost 9 % of each render unit's compile.
/// One render per process profiles at a time (the counts are process-wide); another one
/// started meanwhile reports no phases. The signal handler only increments lock-free atomics.
#include <cstdint>
#include <type_traits>

#include "render/phase_shares.h"

namespace tripla {

enum class Phase : std::uint8_t { other, shade, trace, sample, film };
inline constexpr int kPhaseCount = 5;

/// One profiling signal per 1000 us of CPU time: the kernel checks process CPU timers at
/// its scheduler tick, so a shorter period would not give more samples; a 1 s render on 2
/// threads gets ~500-2000.
inline constexpr long kPhaseTickUs = 1000;

namespace detail {
/// The phase of the calling thread (constant-initialised, so the signal handler reads it
/// without any TLS initialisation).
inline thread_local Phase current_phase = Phase::other;
}  // namespace detail

/// Sets the calling thread's phase for the duration of a call and restores the previous one.
struct PhaseTimer {
    template <class F>
    static decltype(auto) in(Phase p, F&& f) {
        const Phase outer = detail::current_phase;
        detail::current_phase = p;
        if constexpr (std::is_void_v<decltype(f())>) {
            f();
            detail::current_phase = outer;
        } else {
            auto result = f();
            detail::current_phase = outer;
            return result;
        }
    }
    template <class F>
    static decltype(auto) trace(F&& f) {
        return in(Phase::trace, f);
    }
    template <class F>
    static decltype(auto) sample(F&& f) {
        return in(Phase::sample, f);
    }
};

/// Counts profiling signals by phase while it lives: the constructor installs the SIGPROF
/// handler (SA_RESTART, so interrupted system calls resume) and starts ITIMER_PROF, the
/// destructor stops it and restores the previous handler and timer. active() is false when
/// another profile was running (or the handler could not be installed).
class PhaseProfile {
public:
    PhaseProfile();
    ~PhaseProfile();
    PhaseProfile(const PhaseProfile&) = delete;
    PhaseProfile& operator=(const PhaseProfile&) = delete;

    bool active() const noexcept { return active_; }
    /// The shares of the signals counted so far (zero signals: all zero).
    PhaseShares shares() const noexcept;

private:
    bool active_ = false;
};

}  // namespace tripla
