#pragma once
/// Type check of a glTF JSON document before tinygltf sees it. tinygltf 2.7 silently skips
/// an optional property of the wrong type (a string `name` of 42, an object where an array
/// belongs, a string `scale`), so a malformed file would load with defaults in place of
/// its values. This check walks every property the loader reads and throws SceneError
/// ("wrong type: materials[0].normalTexture.scale must be a number"), or ("invalid JSON:
/// ...") when the text does not parse. Ranges and references are checked by the loader.
/// Before parsing, the text's nesting depth is checked (kMaxJsonDepth) and a GLB's version;
/// after, a few values tinygltf would silently mangle: asset.version's major number,
/// aspectRatio (0 is tinygltf's "absent"), sparse counts beyond int, absolute URIs.
#include <span>

namespace tripla::detail {

/// Deepest nesting of JSON arrays and objects accepted. tinygltf 2.7 converts the document
/// into its own value tree recursively, one stack frame chain per level: 20,000 levels
/// overflow the 8 MiB main stack (SIGSEGV), 10,000 pass. glTF's own
/// schema nests at most 8 levels; 512 leaves room for any `extras` and stays 20x below
/// the depth that crashes. tests/unit/scene/hostile_input_test.cpp, DeepJsonIsRefused.
inline constexpr int kMaxJsonDepth = 512;

/// `bytes` is the JSON text of a .gltf, or a whole .glb (its JSON chunk is checked; a
/// malformed GLB header is left to tinygltf's own checks).
void check_gltf_json(std::span<const unsigned char> bytes);

}  // namespace tripla::detail
