#pragma once
/// Loads a glTF 2.0 file (.gltf with external or data-URI buffers, or .glb) into a
/// flattened `Scene` (scene/scene.h), with tinygltf (Debian's shared build) for the JSON
/// and buffers, scene/accessor_reader.h for every accessor and OpenImageIO for images.
///
/// Contract: either a complete Scene or a SceneError whose message starts with the file
/// name and says what is wrong, e.g. "box.gltf: accessor 3: index 7812 out of range for 24
/// vertices". Malformed input never crashes or reads out of bounds (the loader test suite
/// runs under ASan/UBSan, and tests/unit/scene/fuzz_gltf.cpp is its fuzz target).
/// Problems that leave a renderable scene are warnings (Scene::warnings): points and lines
/// skipped, a missing or undecodable texture (the factor is used alone), an unknown
/// `extensionsUsed` entry, ignored features (skins, morph targets, normal maps).
/// Errors: invalid JSON or GLB, wrong types, missing or short buffers, out-of-range
/// indices, accessors reading past their views, NaN/Inf positions, a scene without
/// triangles, an unsupported `extensionsRequired` entry.
/// Files: the scene, buffers and images must be regular files (not FIFOs, devices or
/// directories) no larger than LoadOptions::max_file_bytes; URIs must be relative.
/// JSON nested deeper than kMaxJsonDepth is refused before any parser sees it; a GLB must
/// have version 2.
/// Scene::content_hash is FNV-1a over exactly the bytes the load read.
/// Thread safety: independent calls may run concurrently.
#include <filesystem>
#include <span>
#include <string>
#include <string_view>

#include "io/scene_error.h"
#include "scene/load_options.h"
#include "scene/scene.h"

namespace tripla {

/// The extensions `load_gltf` implements (allowed in extensionsRequired).
std::span<const std::string_view> supported_extensions() noexcept;

Scene load_gltf(const std::filesystem::path& file, const LoadOptions& options = {});

/// Same, from bytes in memory (`.glb` when they start with the GLB magic, JSON otherwise).
/// External URIs are resolved against `base_dir`; `name` stands for the file in messages.
Scene load_gltf_from_memory(std::span<const unsigned char> bytes, const std::string& name,
                            const std::filesystem::path& base_dir,
                            const LoadOptions& options = {});

}  // namespace tripla
