#pragma once
/// What the timing report and the study say about the machine they ran on.
#include <string>

namespace tripla {

/// The CPU's model name from /proc/cpuinfo, or "unknown".
std::string cpu_model();

}  // namespace tripla
