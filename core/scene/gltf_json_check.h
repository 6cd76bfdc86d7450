#pragma once
/// Type check of a glTF JSON document before tinygltf sees it. tinygltf 2.7 silently skips
/// an optional property of the wrong type (a string `name` of 42, an object where an array
/// belongs, a string `scale`), so a malformed file would load with defaults in place of
/// its values. This check walks every property the loader reads and throws SceneError
/// ("wrong type: materials[0].normalTexture.scale must be a number"), or ("invalid JSON:
/// ...") when the text does not parse. Ranges and references are checked by the loader.
#include <span>

namespace tripla::detail {

/// `bytes` is the JSON text of a .gltf, or a whole .glb (its JSON chunk is checked; a
/// malformed GLB header is left to tinygltf's own checks).
void check_gltf_json(std::span<const unsigned char> bytes);

}  // namespace tripla::detail
