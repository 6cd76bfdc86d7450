#pragma once
// `--env`: a constant radiance R,G,B or an HDR environment map file (.exr, .hdr), and the
// map's loading for a render (scene/environment_map.h, render/env_map_light.h).
#include <cstdint>
#include <functional>
#include <string>

#include "render/render_options.h"

namespace tripla::app {

/// Checks an --env value for CLI11: empty when fine, else the reason (CLI11 prints
/// "--env: <reason>"). A value naming an existing path is a map file (checked when loaded);
/// otherwise a value with a comma must be three numbers R,G,B, each passing `check_number`;
/// anything else is a file name, whose absence the load reports with the file's name.
std::string check_env_value(const std::string& text,
                            const std::function<std::string(std::string&)>& check_number);

/// Puts a checked --env value into `options.environment` (R,G,B) or `env_file` (a map).
void apply_env_value(const std::string& text, RenderOptions& options, std::string& env_file);

/// Loads `env_file` into options.environment_map, within --max-memory: `max_memory` minus
/// `other_bytes` (the render's other estimates) is what the map and its tables may take.
/// Returns the one-line error ("sky.exr: texel (3, 7) R is nan: ...", or "sky.exr: its
/// brightest texel 3e+38 times --env-scale 10 overflows a float" when options'
/// environment_scale would make a texel infinite) or empty; `load_ms` gets the time taken.
std::string load_env_map(const std::string& env_file, std::uint64_t max_memory,
                         std::uint64_t other_bytes, RenderOptions& options, double& load_ms);

}  // namespace tripla::app
