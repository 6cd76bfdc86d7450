#include "render/machine_info.h"

#include <fstream>
#include <thread>

namespace tripla {

namespace build_info {
extern const char* const git_revision;  // build_info.cpp, generated
extern const bool git_dirty;
}  // namespace build_info

std::string cpu_model() {
    std::ifstream in("/proc/cpuinfo");
    for (std::string line; std::getline(in, line);)
        if (line.rfind("model name", 0) == 0) return line.substr(line.find(':') + 2);
    return "unknown";
}

Provenance provenance() {
    Provenance p;
    p.cpu = cpu_model();
    p.hardware_threads = std::thread::hardware_concurrency();
    p.compiler = std::string("g++ ") + __VERSION__;
    p.flags = TRIPLA_BUILD_FLAGS;
    p.git_revision = build_info::git_revision;
    p.git_dirty = build_info::git_dirty;
    return p;
}

}  // namespace tripla
