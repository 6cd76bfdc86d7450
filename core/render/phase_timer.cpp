#include "render/phase_timer.h"

#include <signal.h>
#include <sys/time.h>

#include <atomic>
#include <cstring>

namespace tripla {
namespace {

std::atomic<std::uint64_t> signal_counts[kPhaseCount];
std::atomic<bool> profile_running{false};
struct sigaction previous_action;
struct itimerval previous_timer;

static_assert(std::atomic<std::uint64_t>::is_always_lock_free, "the signal handler needs lock-free counts");

extern "C" void count_phase_signal(int) {
    signal_counts[static_cast<int>(detail::current_phase)].fetch_add(1, std::memory_order_relaxed);
}

}  // namespace

PhaseProfile::PhaseProfile() {
    bool expected = false;
    if (!profile_running.compare_exchange_strong(expected, true)) return;
    for (auto& c : signal_counts) c.store(0, std::memory_order_relaxed);
    struct sigaction action;
    std::memset(&action, 0, sizeof action);
    action.sa_handler = count_phase_signal;
    action.sa_flags = SA_RESTART;
    sigemptyset(&action.sa_mask);
    if (sigaction(SIGPROF, &action, &previous_action) != 0) {
        profile_running.store(false);
        return;
    }
    struct itimerval timer;
    timer.it_interval = {0, kPhaseTickUs};
    timer.it_value = {0, kPhaseTickUs};
    if (setitimer(ITIMER_PROF, &timer, &previous_timer) != 0) {
        sigaction(SIGPROF, &previous_action, nullptr);
        profile_running.store(false);
        return;
    }
    active_ = true;
}

PhaseProfile::~PhaseProfile() {
    if (!active_) return;
    setitimer(ITIMER_PROF, &previous_timer, nullptr);
    sigaction(SIGPROF, &previous_action, nullptr);
    profile_running.store(false);
}

PhaseShares PhaseProfile::shares() const noexcept {
    PhaseShares s;
    if (!active_) return s;
    std::uint64_t n[kPhaseCount], total = 0;
    for (int i = 0; i < kPhaseCount; ++i) total += n[i] = signal_counts[i].load(std::memory_order_relaxed);
    s.signals = total;
    if (total == 0) return s;
    const auto share = [&](Phase p) { return static_cast<double>(n[static_cast<int>(p)]) / static_cast<double>(total); };
    s.trace = share(Phase::trace);
    s.shade = share(Phase::shade);
    s.sample = share(Phase::sample);
    s.film = share(Phase::film);
    s.other = share(Phase::other);
    return s;
}

}  // namespace tripla
