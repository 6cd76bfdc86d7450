#pragma once
/// Atomic file output: write to a temporary file in the destination's directory, then give
/// it the destination's name in one step, so a reader never sees a partial file and a failed
/// write never damages an existing one. Without `overwrite` the final step is link(2), which
/// fails if the name exists (also when another process created it meanwhile, e.g. two
/// Slurm tasks rendering the same part). Shared by the EXR/PNG writers, the windowed EXR
/// parts and the text reports. Errors throw ImageIoError naming the destination.
#include <filesystem>
#include <string>

namespace tripla {

/// A temporary name next to `path`, unique per process and call, with the same extension
/// (OpenImageIO picks the format from it).
std::filesystem::path atomic_temp_path(const std::filesystem::path& path);

/// Moves the finished temporary file `tmp` to `path` (fsync first). Removes `tmp` on failure.
void commit_atomically(const std::filesystem::path& tmp, const std::filesystem::path& path,
                       bool overwrite);

/// Writes `text` to `path` atomically.
void write_text_atomically(const std::filesystem::path& path, const std::string& text,
                           bool overwrite);

}  // namespace tripla
