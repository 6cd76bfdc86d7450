#include "env_option.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <memory>
#include <vector>

#include "scene/environment_map.h"
#include "io/memory_budget.h"

namespace tripla::app {
namespace {

bool names_a_path(const std::string& text) {
    std::error_code ec;
    return std::filesystem::exists(std::filesystem::symlink_status(text, ec));
}

std::vector<std::string> split_commas(const std::string& text) {
    std::vector<std::string> parts(1);
    for (const char c : text) {
        if (c == ',')
            parts.emplace_back();
        else
            parts.back() += c;
    }
    return parts;
}

// The render multiplies each texel by --env-scale in float (render/env_map_light.h): a
// product past float's range is an infinite radiance, which the film drops as a non-finite
// sample, so the brightest texel decides whether the map survives the scale.
std::string scaled_overflow(const EnvironmentMap& map, float scale) {
    float brightest = 0;
    for (const Spectrum& t : map.texels) brightest = std::max({brightest, t.r, t.g, t.b});
    if (std::isfinite(brightest * scale)) return {};
    char why[160];
    std::snprintf(why, sizeof why, "its brightest texel %g times --env-scale %g overflows a float (max 3.4e38)",
                  static_cast<double>(brightest), static_cast<double>(scale));
    return map.source + ": " + why;
}

}  // namespace

std::string check_env_value(const std::string& text,
                            const std::function<std::string(std::string&)>& check_number) {
    if (text.find(',') == std::string::npos || names_a_path(text)) return {};
    std::vector<std::string> parts = split_commas(text);
    if (parts.size() != 3)
        return "'" + text +
               "' is neither R,G,B (three numbers) nor an existing environment map file";
    for (std::string& p : parts)
        if (std::string why = check_number(p); !why.empty()) return why;
    return {};
}

void apply_env_value(const std::string& text, RenderOptions& options, std::string& env_file) {
    if (text.find(',') == std::string::npos || names_a_path(text)) {
        env_file = text;
        return;
    }
    const std::vector<std::string> parts = split_commas(text);
    options.environment = {std::strtof(parts[0].c_str(), nullptr),
                           std::strtof(parts[1].c_str(), nullptr),
                           std::strtof(parts[2].c_str(), nullptr)};
}

std::string load_env_map(const std::string& env_file, std::uint64_t max_memory,
                         std::uint64_t other_bytes, RenderOptions& options, double& load_ms) {
    const auto start = std::chrono::steady_clock::now();
    MemoryBudget budget(max_memory);
    try {
        budget.reserve(other_bytes, "the scene, acceleration structure and image");
        options.environment_map =
            std::make_shared<const EnvironmentMap>(load_environment_map(env_file, budget));
    } catch (const SceneError& e) {
        return e.what();
    }
    if (std::string why = scaled_overflow(*options.environment_map, options.environment_scale); !why.empty()) {
        options.environment_map.reset();
        return why;
    }
    load_ms =
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
    return {};
}

}  // namespace tripla::app
