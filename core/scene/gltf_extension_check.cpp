// Which glTF extensions tripla implements: a required one it lacks fails the load, a used
// one it lacks is a warning that says what the image loses.
#include <algorithm>
#include <array>
#include <string>
#include <string_view>

#include "scene/gltf_context.h"
#include "scene/gltf_load.h"

namespace tripla {

namespace {

constexpr std::array<std::string_view, 9> kSupportedExtensions = {
    "KHR_lights_punctual",        "KHR_materials_emissive_strength", "KHR_materials_specular",
    "KHR_materials_transmission", "KHR_materials_ior",               "KHR_materials_volume",
    "KHR_texture_transform",      "KHR_materials_clearcoat",         "KHR_materials_sheen"};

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
    for (const std::string& e : cx.model.extensionsUsed) {
        if (supported(e)) continue;
        cx.warn("extension '" + e + "' is used but not supported; ignored");
    }
}

}  // namespace detail

}  // namespace tripla
