#pragma once
/// The timing report of a merged render (`tripla merge --report merged.json`): each part's
/// times and rays as its EXR recorded them, the sum of their work, and the wall time of the
/// slowest part, which is the wall time of the split render when every part runs at once.
/// JSON written by nlohmann-json, keys in a fixed order. Thread safe.
#include <string>

#include "split/merge_parts.h"

namespace tripla {

/// The report as pretty-printed JSON text; `merge_ms` is the merge's own time.
std::string merged_report_json(const MergedRender& merged, double merge_ms);

/// A one-line human summary for stderr.
std::string merged_summary(const MergedRender& merged, double merge_ms);

}  // namespace tripla
