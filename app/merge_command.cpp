#include "merge_command.h"

#include <chrono>
#include <cstdio>
#include <exception>
#include <vector>

#include "image/exr_io.h"
#include "image/exr_regions.h"
#include "output.h"
#include "split/merge_parts.h"
#include "split/merged_report.h"
#include "io/memory_budget.h"

namespace tripla::app {

namespace {

// Per pixel of the whole image, merge_parts holds a double sum per channel, the merged
// float per channel, and four counters (samples 8 B, depth hits 8 B, two holder ids 4 B).
constexpr std::uint64_t kMergeBytesPerChannel = sizeof(double) + sizeof(float);
constexpr std::uint64_t kMergeBytesPerPixel = 8 + 8 + 4 + 4;

}  // namespace

int run_merge(const MergeOptions& o) {
    if (const std::string why = check_outputs({{"--output", o.output, true}, {"--report", o.report, false}},
                                              o.parts, o.force);
        !why.empty()) {
        std::fprintf(stderr, "tripla: merge %s\n", why.c_str());
        return 1;
    }
    try {
        const auto start = std::chrono::steady_clock::now();
        // The headers' claims, before any pixel is read: the parts' pixels and the whole image.
        MemoryBudget budget(o.max_memory);
        std::uint64_t whole = 0;
        std::string whole_what;
        for (const std::string& path : o.parts) {
            // What OpenEXR allocates for the header itself must fit in what is left.
            const ExrHeader h = read_exr_header(path, budget.limit() - budget.used());
            const std::uint64_t channels = static_cast<std::uint64_t>(std::max(h.channels, 0));
            budget.reserve(static_cast<std::uint64_t>(std::max(h.width, 0)) *
                               static_cast<std::uint64_t>(std::max(h.height, 0)) * channels * sizeof(float),
                           path + " (" + std::to_string(h.width) + " x " + std::to_string(h.height) + " x " +
                               std::to_string(h.channels) + " channels)");
            const std::uint64_t full = static_cast<std::uint64_t>(std::max(h.window.full_width, 0)) *
                                       static_cast<std::uint64_t>(std::max(h.window.full_height, 0)) *
                                       (channels * kMergeBytesPerChannel + kMergeBytesPerPixel);
            if (full >= whole)
                whole_what = "the merged " + std::to_string(h.window.full_width) + " x " +
                             std::to_string(h.window.full_height) + " image (the display window of " + path + ")";
            whole = std::max(whole, full);
        }
        budget.reserve(whole, whole_what);
        std::vector<RenderPart> parts;
        parts.reserve(o.parts.size());
        for (const std::string& path : o.parts) parts.push_back(read_render_part(path, budget.limit()));
        const MergedRender merged = merge_parts(parts);
        std::vector<EncodedOutput> outputs;
        outputs.push_back({o.output, encode_exr(o.output, merged.whole.image, merged.whole.metadata)});
        const double merge_ms =
            std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
        if (!o.report.empty()) {
            const std::string json = merged_report_json(merged, merge_ms);
            outputs.push_back({o.report, std::vector<unsigned char>(json.begin(), json.end())});
        }
        write_outputs(outputs, o.force);
        std::fprintf(stderr, "tripla: wrote %s: %s\n", o.output.c_str(), merged_summary(merged, merge_ms).c_str());
        return 0;
    } catch (const std::bad_alloc&) {
        std::fprintf(stderr, "tripla: merge: out of memory (parts: %zu; see --max-memory)\n", o.parts.size());
        return 1;
    } catch (const std::exception& e) {  // ImageIoError, PartError, MemoryBudgetError: they name the files
        std::fprintf(stderr, "tripla: %s\n", e.what());
        return 1;
    }
}

}  // namespace tripla::app
