#pragma once
/// The timing report of a render (`tripla --report report.json`): what was rendered, with
/// which record and machine, and where the time went. JSON written by nlohmann-json.
#include <string>

#include "render/render.h"

namespace tripla {

struct ReportContext {
    std::string scene_path;
    std::string output_path;
    double load_ms = 0;    ///< scene loading
    double write_ms = 0;   ///< image output
    std::size_t triangles = 0;
    std::uint32_t seed = 0;
    std::uint32_t max_depth = 0;
    std::string env_file;    ///< `--env FILE`, or empty
    double env_load_ms = 0;  ///< reading and checking it
};

/// The report as pretty-printed JSON text (keys in a fixed order).
std::string timing_report_json(const RenderStats& stats, const ReportContext& context);

/// A one-line human summary for stderr.
std::string timing_summary(const RenderStats& stats, const ReportContext& context);

}  // namespace tripla
