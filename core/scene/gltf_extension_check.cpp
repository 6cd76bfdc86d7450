// Which glTF extensions tripla implements: a required one it lacks fails the load, a used
// one it lacks is a warning that says what the image loses.
#include <algorithm>
#include <array>
#include <string>
#include <string_view>
#include <vector>

#include "scene/gltf_context.h"
#include "scene/gltf_load.h"

namespace tripla {

namespace {

// The three mesh encodings are decoded to the core's plain arrays: meshopt and Draco right
// after the parse (gltf_mesh_compression.cpp), the quantised types when read
// (read_attribute).
constexpr std::array<std::string_view, 12> kSupportedExtensions = {
    "KHR_lights_punctual",        "KHR_materials_emissive_strength", "KHR_materials_specular",
    "KHR_materials_transmission", "KHR_materials_ior",               "KHR_materials_volume",
    "KHR_texture_transform",      "KHR_materials_clearcoat",         "KHR_materials_sheen",
    "KHR_mesh_quantization",      "EXT_meshopt_compression",         "KHR_draco_mesh_compression"};

}  // namespace

std::span<const std::string_view> supported_extensions() noexcept { return kSupportedExtensions; }

namespace detail {

void check_extensions(GltfContext& cx) {
    const auto supported = [](const std::string& e) {
        return std::find(kSupportedExtensions.begin(), kSupportedExtensions.end(), e) !=
               kSupportedExtensions.end();
    };
    for (const std::string& e : cx.model.extensionsRequired)
        if (!supported(e))
            fail("extensionsRequired names '" + e + "', which tripla does not support");
    const auto names = [&](const std::vector<std::string>& list, const char* e) {
        return std::find(list.begin(), list.end(), e) != list.end();
    };
    cx.mesh_quantization = names(cx.model.extensionsUsed, "KHR_mesh_quantization") ||
                           names(cx.model.extensionsRequired, "KHR_mesh_quantization");
    for (const std::string& e : cx.model.extensionsUsed) {
        if (supported(e)) continue;
        cx.warn("extension '" + e + "' is used but not supported; ignored");
    }
}

}  // namespace detail

}  // namespace tripla
