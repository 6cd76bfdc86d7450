#pragma once
// `tripla merge PART.exr... -o out.exr [--report merged.json] [--force]`: reads the parts,
// lets split/merge_parts.h check and combine them, writes the image and the report.
#include "cli.h"

namespace tripla::app {

/// Exit code: 0 written, 1 a part unreadable or not belonging (the message names the
/// files), or an output that cannot be written.
int run_merge(const MergeOptions& options);

}  // namespace tripla::app
