#pragma once
/// Where a number came from: the machine and the build, for the render's timing report, the
/// ray benchmark and the study (STYLE sec. 8: name the CPU, cores, compiler, flags and git
/// revision). One module, so that the three say it the same way.
#include <string>

namespace tripla {

/// The CPU's model name from /proc/cpuinfo, or "unknown".
std::string cpu_model();

struct Provenance {
    std::string cpu;                ///< cpu_model()
    unsigned hardware_threads = 0;  ///< std::thread::hardware_concurrency()
    std::string compiler;           ///< "g++ <version>"
    std::string flags;              ///< build type, optimisation and ISA flags of this build
    std::string git_revision;       ///< short hash at build time, or "unknown"
    bool git_dirty = false;         ///< tracked files differed from it at build time
    /// "<hash>" or "<hash>-dirty".
    std::string git() const { return git_revision + (git_dirty ? "-dirty" : ""); }
};

/// This machine and this build. The revision is stamped at build time
/// (cmake/write_build_info.cmake), so an installed binary reports the tree it was built
/// from without running git.
Provenance provenance();

}  // namespace tripla
