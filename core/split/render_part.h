#pragma once
/// A render as an EXR: its channels, its metadata and where its pixels sit. Every render is
/// a part of a split render: the whole image and all samples [0, spp) unless `--crop` or
/// `--sample-range` chose fewer (render_options.h). The metadata says which part, of what
/// (scene hash, seed, intersector, camera, depth, environment, resolution, spp), and how
/// long it took, so that split/merge_parts.h can check that parts belong together and
/// put them back.
///
/// Channels: R, G, B; then albedo.R/G/B, N.X/Y/Z, Z when requested. An image that holds
/// only some of the samples and has Z also has Z.hits, the number of its samples that hit
/// something, which weights its depth in a merge (depth is averaged over hits only).
/// Metadata attributes (OpenEXR attributes; ints unless noted):
///   tripla:scene (string, the path given), tripla:scene_hash (string, scene_hash.h),
///   tripla:isect, tripla:camera, tripla:environment (strings; radiance as C99 hex floats),
///   tripla:resolution (string "W x H" of the full image), tripla:region (string
///   "x0,y0,x1,y1", half-open, also the EXR data window), tripla:spp (samples this image
///   holds), tripla:spp_total (of the whole render), tripla:sample_first, tripla:seed,
///   tripla:max_depth, tripla:threads, tripla:load_ms, tripla:build_ms, tripla:render_ms
///   (floats), tripla:rays (string "camera,bounce,shadow", 64-bit counts), tripla:parts
///   (the number of renders merged into this image; 1 for a render), tripla:light_units,
///   tripla:shading, tripla:exposure, tripla:instancing, tripla:bvh_quality and tripla:light_pick (strings: the
///   --light-units mode, the --shading convention, the --exposure EV as a hex float, the
///   --instancing mode: instances trace through transformed rays, copies through world-space
///   triangles, so the two round differently and their images differ; the --bvh-quality:
///   another tree visits triangles in another order, and of two triangles at exactly the
///   same distance the one visited last is hit; the --light-pick: the same expected image with
///   other noise, so parts of both would mix two renders). In a merged image the
///   times and rays are sums over its parts (their work) and threads the most any part had.
/// Values only; thread safe.
#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

#include "image/exr_io.h"
#include "image/exr_regions.h"
#include "image/image.h"
#include "render/render.h"

namespace tripla {

/// Where a render came from, besides what RenderResult says.
struct RenderProvenance {
    std::string scene;       ///< the scene path as given
    std::string scene_hash;  ///< scene_hash(scene)
    std::uint32_t seed = 0;
    std::uint32_t max_depth = 0;
    Spectrum environment{0, 0, 0};
    /// With an environment map: environment_provenance's text, which tripla:environment
    /// then holds instead of the constant's radiance.
    std::string environment_map;
    double load_ms = 0;
    std::string light_units = "photometric";  ///< --light-units (scene/light_units.h)
    std::string shading = "gltf";             ///< --shading (scene/shading_convention.h)
    double exposure_ev = 0;                   ///< --exposure (image/exposure.h)
    std::string instancing = "auto";          ///< --instancing auto|off (scene/instances.h)
    std::string bvh_quality = "fast";         ///< --bvh-quality fast|high (render_options.h)
    std::string light_pick = "auto";          ///< --light-pick auto|alias|bvh (render/light_pick.h; alias: the power pick)
};

struct EnvironmentMap;

/// "map <file hash> <W>x<H> scale <hex float> rotate <hex float>": equal for renders that
/// light the scene with the same map in the same way, whatever its file is called.
std::string environment_provenance(const EnvironmentMap& map, float scale, float rotate_deg);

/// What a render part's metadata says, parsed and checked.
struct PartInfo {
    std::string name;  ///< the file, for messages
    std::string scene, scene_hash, isect, camera, environment;
    /// tripla:light_units and tripla:exposure (hex float): how lights were read and the
    /// display scale applied; empty in parts written before they were recorded.
    std::string light_units, exposure;
    /// tripla:shading: glTF's or Cycles' BRDF and spot falloff; empty in older parts.
    std::string shading;
    /// tripla:instancing: "auto" or "off" (--instancing), tripla:bvh_quality: "fast" or
    /// "high" (--bvh-quality), tripla:light_pick: "auto", "alias" or "bvh" (--light-pick); empty
    /// in older parts.
    std::string instancing, bvh_quality, light_pick;
    std::uint32_t seed = 0, max_depth = 0;
    std::uint32_t width = 0, height = 0;  ///< the full image
    PixelRegion region;
    std::uint32_t spp_total = 0, sample_first = 0, sample_count = 0;
    std::uint32_t threads = 0, parts = 1;
    double load_ms = 0, build_ms = 0, render_ms = 0;
    std::uint64_t camera_rays = 0, bounce_rays = 0, shadow_rays = 0;
};

/// A render part read from a file or made in memory.
struct RenderPart {
    std::string name;  ///< the file (or any label), for messages
    Image image;       ///< the region's pixels
    ExrWindow window;  ///< where they sit in the full image
    std::vector<ImageAttribute> metadata;
};

/// A part whose metadata is missing, malformed or contradicts its pixels, or parts that do
/// not belong together. The message names the file(s).
class PartError : public std::runtime_error {
public:
    using std::runtime_error::runtime_error;
};

/// The EXR content of a render: channels as above, window from stats.region, metadata.
RenderPart render_part(const RenderResult& result, const RenderProvenance& provenance);

/// Writes a part (its data window placing a crop) atomically; throws ImageIoError.
void write_render_part(const std::filesystem::path& path, const RenderPart& part, bool overwrite);

/// The bytes write_render_part writes (`path` names the file in messages only).
std::vector<unsigned char> encode_render_part(const std::filesystem::path& path, const RenderPart& part);

/// Reads a part; throws ImageIoError (unreadable, or pixels over `max_pixel_bytes`) naming
/// the file.
RenderPart read_render_part(const std::filesystem::path& path,
                            std::uint64_t max_pixel_bytes = ~std::uint64_t{0});

/// Parses the metadata and checks it against the pixels (size, window). Throws PartError.
PartInfo part_info(const RenderPart& part);

/// The attributes for `info` (the inverse of part_info).
std::vector<ImageAttribute> part_metadata(const PartInfo& info);

/// The channel that weights Z in a merge.
inline constexpr const char* depth_hits_channel = "Z.hits";

}  // namespace tripla
