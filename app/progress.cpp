#include "progress.h"

#include <unistd.h>

#include <algorithm>
#include <cstdio>

namespace tripla::app {

ProgressBar::ProgressBar(std::uint64_t total_samples)
    : enabled_(isatty(STDERR_FILENO) == 1),
      total_samples_(total_samples),
      start_(std::chrono::steady_clock::now()) {}

ProgressBar::~ProgressBar() { finish(); }

void ProgressBar::update(double fraction) {
    if (!enabled_) return;
    const auto now = std::chrono::steady_clock::now();
    const std::int64_t us = std::chrono::duration_cast<std::chrono::microseconds>(now - start_).count();
    // Redraw at most every 100 ms, and never from two threads at once.
    std::int64_t last = last_draw_us_.load(std::memory_order_relaxed);
    if (fraction < 1.0 && us - last < 100000) return;
    if (!last_draw_us_.compare_exchange_strong(last, us)) return;
    std::lock_guard lock(mutex_);
    if (finished_) return;
    fraction = std::clamp(fraction, 0.0, 1.0);
    const double seconds = static_cast<double>(us) * 1e-6;
    const double rate = seconds > 0 ? fraction * static_cast<double>(total_samples_) / seconds : 0.0;
    const double eta = fraction > 0 ? seconds * (1.0 - fraction) / fraction : 0.0;
    constexpr int bar_width = 30;
    char bar[bar_width + 1];
    const int filled = static_cast<int>(fraction * bar_width);
    for (int i = 0; i < bar_width; ++i) bar[i] = i < filled ? '#' : '.';
    bar[bar_width] = '\0';
    std::fprintf(stderr, "\r[%s] %5.1f%%  %.2f Msamples/s  ETA %.0f s   ", bar, 100.0 * fraction,
                 rate * 1e-6, eta);
    std::fflush(stderr);
}

void ProgressBar::finish() {
    if (!enabled_) return;
    std::lock_guard lock(mutex_);
    if (finished_) return;
    finished_ = true;
    std::fputc('\n', stderr);
}

}  // namespace tripla::app
