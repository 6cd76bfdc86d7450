#pragma once
/// The one exception type of scene loading. Its message names the file and the problem
/// ("scenes/x.gltf: accessor 3: index 7812 out of range for 24 vertices"); code below the
/// loader throws messages without the file name and `load_gltf` prefixes it.
#include <stdexcept>

namespace tripla {

struct SceneError : std::runtime_error {
    using runtime_error::runtime_error;
};

}  // namespace tripla
