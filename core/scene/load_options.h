#pragma once
/// What a glTF load may read and how it converts (scene/gltf_load.h): the limits on files,
/// accessors and memory, and the choices of light units, instancing and shading. In a
/// header of their own so that code which only holds options (the loader's internals,
/// gltf_context.h) does not take in the loading functions.
#include <cstddef>
#include <cstdint>

#include "io/memory_budget.h"
#include "scene/instances.h"
#include "scene/light_units.h"
#include "scene/shading_convention.h"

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

}  // namespace tripla
