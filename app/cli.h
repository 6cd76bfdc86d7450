#pragma once
// The command line of `tripla`, parsed with CLI11 into RenderOptions and the file paths.
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "render/render_options.h"
#include "scene/instances.h"
#include "scene/light_units.h"
#include "scene/shading_convention.h"

namespace tripla::app {

/// `tripla merge PART.exr... -o out.exr`: put a split render back together.
struct MergeOptions {
    std::vector<std::string> parts;
    std::string output;
    std::string report;  ///< merged timing report JSON, or empty
    bool force = false;
    std::uint64_t max_memory = 0;  ///< --max-memory in bytes (io/memory_budget.h's default)
};

struct CliOptions {
    std::string scene;    ///< empty: the default scene (scenes/cornell-box.gltf)
    std::string output;   ///< EXR path; empty: <scene name>.exr in the working directory
    std::string report;   ///< timing report JSON path, or empty
    std::string preview;  ///< 8-bit sRGB preview (.png, .jpg, .tif: image/preview.h), or empty
    std::string env_file;  ///< `--env FILE`: an HDR environment map (app/env_option.h), or empty
    bool info = false;
    bool force = false;   ///< replace existing output files
    std::uint64_t max_memory = 0;  ///< --max-memory in bytes (io/memory_budget.h's default)
    RenderOptions render;
    /// --light-units: how KHR_lights_punctual intensities are read (scene/light_units.h).
    LightUnits light_units = LightUnits::photometric;
    /// --instancing auto|off (scene/instances.h).
    Instancing instancing = Instancing::automatic;
    /// --shading: glTF's BRDF and spot falloff, or Cycles' (scene/shading_convention.h).
    ShadingConvention shading = ShadingConvention::gltf;
    /// --exposure: display scale 2^EV of the written radiance (image/exposure.h).
    double exposure_ev = 0;
    std::optional<MergeOptions> merge;  ///< set: the merge subcommand, nothing else applies
};

/// Parses argv. On --help / --version prints and returns the exit code 0 in `exit_code`;
/// on a bad value prints one line "tripla: <what>" to stderr and sets exit_code to 2.
std::optional<CliOptions> parse_cli(int argc, char** argv, int& exit_code);

/// The default scene shipped with the sources.
std::string default_scene_path();

}  // namespace tripla::app
