#pragma once
/// The one exception type of scene loading. Its message names the file and the problem
/// ("scenes/x.gltf: accessor 3: index 7812 out of range for 24 vertices"); code below the
/// loader throws messages without the file name and `load_gltf` prefixes it.
#include <filesystem>
#include <stdexcept>
#include <string>

namespace tripla {

struct SceneError : std::runtime_error {
    using runtime_error::runtime_error;
};

/// Throws Error("<file>: <what>"), the form of every message about one file: SceneError for
/// a bad input, or another file error of the same form (image/exr_io.h's ImageIoError).
template <class Error = SceneError>
[[noreturn]] void fail_file(const std::filesystem::path& file, const std::string& what) {
    throw Error(file.string() + ": " + what);
}

}  // namespace tripla
