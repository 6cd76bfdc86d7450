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
/// The memory the parsed document takes is reserved in the budget before it is parsed
/// (json_document_bytes), and that of tinygltf's model of it before tinygltf builds it.
#include <cstdint>
#include <span>

#include "io/memory_budget.h"

namespace tripla::detail {

/// Deepest nesting of JSON arrays and objects accepted. tinygltf 2.7 converts the document
/// into its own value tree recursively, one stack frame chain per level: 20,000 levels
/// overflow the 8 MiB main stack (SIGSEGV), 10,000 pass. glTF's own
/// schema nests at most 8 levels; 512 leaves room for any `extras` and stays 20x below
/// the depth that crashes. tests/unit/scene/hostile_input_test.cpp, DeepJsonIsRefused.
inline constexpr int kMaxJsonDepth = 512;

/// What a JSON text holds, counted by a scan of its characters before it is parsed.
struct JsonCounts {
    std::uint64_t scalars = 0;     ///< numbers, true, false, null
    std::uint64_t strings = 0;     ///< string values (not keys)
    std::uint64_t string_bytes = 0;
    std::uint64_t members = 0;     ///< object members (their keys)
    std::uint64_t key_bytes = 0;
    std::uint64_t containers = 0;  ///< arrays and objects
};

/// The bytes the parsed document holds at its peak while tinygltf loads it: nlohmann::json's
/// tree of it and tinygltf's own copy (tinygltf::Value) of each `extras` and `extensions`,
/// measured per kind of value (the constants in gltf_json_check.cpp). An upper bound for
/// values outside `extras`, which tinygltf copies into its structs instead.
std::uint64_t json_document_bytes(const JsonCounts& counts) noexcept;

/// `bytes` is the JSON text of a .gltf, or a whole .glb (its JSON chunk is checked; a
/// malformed GLB header is left to tinygltf's own checks). Reserves in `budget`, before
/// each is built, the parsed document (json_document_bytes) and tinygltf's structs for the
/// document's arrays (nodes, meshes and primitives, accessors, ...); MemoryBudgetError names
/// which. Both stay reserved: the caller holds the model until the scene is built.
void check_gltf_json(std::span<const unsigned char> bytes, MemoryBudget& budget);

}  // namespace tripla::detail
