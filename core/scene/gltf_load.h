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
#include <cstddef>
#include <filesystem>
#include <span>
#include <string>

#include "scene/light_units.h"
#include "scene/shading_convention.h"
#include "io/memory_budget.h"
#include "scene/scene.h"
#include "io/scene_error.h"

namespace tripla {

struct LoadOptions {
    /// Decode textures. Off, materials keep their factors and texture indices are -1
    /// (`tripla --info` can use this to skip image decoding).
    bool load_textures = true;
    /// Upper bound on the values one accessor may expand to, in bytes of double. Accessors
    /// without a bufferView (all zeros, maybe sparse) take their size from `count` alone, so
    /// a hostile count could otherwise ask for terabytes. 2 GiB of doubles is 89 M VEC3
    /// vertices, over ten times the largest mesh tripla benchmarks (tools/fetch_scenes.sh).
    std::size_t max_accessor_bytes = std::size_t{2} << 30;
    /// The memory budget of the load (`--max-memory`, io/memory_budget.h): file bytes,
    /// accessor values, triangles after instancing and decoded texels are estimated before
    /// they are allocated; past the limit the load fails with MemoryBudgetError.
    std::uint64_t max_memory_bytes = default_memory_limit();
    /// Largest scene, buffer or image file read (io/regular_file.h). tinygltf takes sizes
    /// as 32-bit unsigned, so 4 GiB - 1 is also the most it could accept.
    std::uint64_t max_file_bytes = 0xFFFFFFFFu;
    /// How KHR_lights_punctual intensities convert to W/sr and W/m² (`--light-units`).
    LightUnits light_units = LightUnits::photometric;
    /// Meshes referenced by several nodes: copied per node (flatten, every triangle in world
    /// space in RAYS.md order, what tools writing RAYS.md files need) or stored once and
    /// instanced by the rule of scene/instances.h (`tripla --instancing auto`, the default).
    Instancing instancing = Instancing::flatten;
    /// glTF's BRDF and spot falloff, or Cycles' (`--shading`, scene/shading_convention.h).
    ShadingConvention shading = ShadingConvention::gltf;
};

/// The extensions `load_gltf` implements (allowed in extensionsRequired).
std::span<const std::string_view> supported_extensions() noexcept;

Scene load_gltf(const std::filesystem::path& file, const LoadOptions& options = {});

/// Same, from bytes in memory (`.glb` when they start with the GLB magic, JSON otherwise).
/// External URIs are resolved against `base_dir`; `name` stands for the file in messages.
Scene load_gltf_from_memory(std::span<const unsigned char> bytes, const std::string& name,
                            const std::filesystem::path& base_dir,
                            const LoadOptions& options = {});

}  // namespace tripla
