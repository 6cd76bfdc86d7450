#pragma once
/// An HDR environment map as `--env FILE` gives it: linear RGB radiance per texel of a
/// latitude-longitude (equirectangular) image, row 0 at the top. Which direction each
/// texel covers is render/env_map_light.h's business (OpenEXR's lat-long convention).
///
/// Files: OpenEXR (read by OpenEXR itself, image/exr_openexr.h) and Radiance RGBE .hdr
/// (decoded by the OpenImageIO module, image/oiio_module.h), told apart by their first
/// bytes, not their names. Channels R, G, B; a file with only Y (or one channel) is grey.
/// Every texel must be finite and >= 0 (radiance); anything else, an unreadable file, a
/// non-regular file, or another format is a SceneError whose message starts with the path
/// and says why. Sizes are checked against the MemoryBudget from the header, before any
/// pixel is decoded: the decoder's floats, the kept texels and the light's sampling
/// distribution (environment_render_bytes) are reserved in it.
/// Values only; const access is thread safe.
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "color/spectrum.h"

namespace tripla {

class MemoryBudget;

struct EnvironmentMap {
    std::uint32_t width = 0, height = 0;
    std::vector<Spectrum> texels;  ///< width x height, row-major from the top row
    std::string source;            ///< the file, as given
    /// "fnv1a64:" and 16 hex digits of the file's bytes (scene/scene_hash.h's hash), for the
    /// render's provenance: parts of a split render must use the same map.
    std::string content_hash;

    const Spectrum& texel(std::uint32_t x, std::uint32_t y) const noexcept {
        return texels[std::size_t{y} * width + x];
    }
};

/// What a width x height map holds during a render: its texels and the light's sampling
/// tables (render/env_map_light.h: the 2D distribution and two floats per row).
std::uint64_t environment_render_bytes(std::uint64_t width, std::uint64_t height) noexcept;

/// Reads and checks `path` (see above); `budget` holds what the caller already uses.
EnvironmentMap load_environment_map(const std::filesystem::path& path, MemoryBudget& budget);

}  // namespace tripla
