#include "merge_command.h"

#include <chrono>
#include <cstdio>
#include <exception>
#include <vector>

#include "image/exr_io.h"
#include "output.h"
#include "render/merge_parts.h"
#include "render/merged_report.h"

namespace tripla::app {

int run_merge(const MergeOptions& o) {
    for (const std::string& path : {o.output, o.report}) {
        std::string why;
        if (!path.empty() && !output_writable(path, o.force, why)) {
            std::fprintf(stderr, "tripla: %s: %s\n", path.c_str(), why.c_str());
            return 1;
        }
    }
    try {
        const auto start = std::chrono::steady_clock::now();
        std::vector<RenderPart> parts;
        parts.reserve(o.parts.size());
        for (const std::string& path : o.parts) parts.push_back(read_render_part(path));
        const MergedRender merged = merge_parts(parts);
        write_exr(o.output, merged.whole.image, merged.whole.metadata, ExrPixelType::float32, o.force);
        const double merge_ms =
            std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
        if (!o.report.empty()) write_text_atomically(o.report, merged_report_json(merged, merge_ms), o.force);
        std::fprintf(stderr, "tripla: wrote %s: %s\n", o.output.c_str(), merged_summary(merged, merge_ms).c_str());
        return 0;
    } catch (const std::exception& e) {  // ImageIoError, PartError: the message names the files
        std::fprintf(stderr, "tripla: %s\n", e.what());
        return 1;
    }
}

}  // namespace tripla::app
