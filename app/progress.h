#pragma once
// A progress bar on stderr for long renders: percent, samples per second and the time left,
// redrawn at most ten times a second, and only when stderr is a terminal (quiet in pipes,
// logs and CI).
#include <atomic>
#include <chrono>
#include <cstdint>
#include <mutex>

namespace tripla::app {

class ProgressBar {
public:
    /// total_samples: pixel samples of the whole render, for the samples/s figure.
    explicit ProgressBar(std::uint64_t total_samples);
    ~ProgressBar();
    ProgressBar(const ProgressBar&) = delete;
    ProgressBar& operator=(const ProgressBar&) = delete;

    bool enabled() const noexcept { return enabled_; }
    /// Thread safe; fraction in [0, 1].
    void update(double fraction);
    /// Ends the bar's line (called by the destructor too).
    void finish();

private:
    bool enabled_;
    bool finished_ = false;
    std::uint64_t total_samples_;
    std::chrono::steady_clock::time_point start_;
    std::atomic<std::int64_t> last_draw_us_{-1000000};
    std::mutex mutex_;
};

}  // namespace tripla::app
