#pragma once
/// Wall time since a steady_clock instant, in milliseconds: the unit of every time in the
/// reports (`build_ms`, `load_ms`, ...).
#include <chrono>

namespace tripla {

inline double ms_since(std::chrono::steady_clock::time_point start) {
    return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
}

}  // namespace tripla
