// Which glTF extensions tripla implements: a required one it lacks fails the load, a used
// one it lacks is a warning that says what the image loses.
#include <algorithm>
#include <array>
#include <string>
#include <string_view>
#include <vector>

#include "scene/gltf_context.h"
#include "scene/gltf_load.h"
#include "scene/texture.h"

namespace tripla {

namespace {

// The three mesh encodings are decoded to the core's plain arrays: meshopt and Draco right
// after the parse (gltf_mesh_compression.cpp), the quantised types when read
// (read_attribute).
constexpr std::array<std::string_view, 14> kSupportedExtensions = {
    "KHR_lights_punctual",        "KHR_materials_emissive_strength", "KHR_materials_specular",
    "KHR_materials_transmission", "KHR_materials_ior",               "KHR_materials_volume",
    "KHR_texture_transform",      "KHR_materials_clearcoat",         "KHR_materials_sheen",
    "KHR_mesh_quantization",      "EXT_meshopt_compression",         "KHR_draco_mesh_compression",
    "EXT_mesh_gpu_instancing",    "EXT_texture_webp"};

// Extensions tripla meets and does not implement: what each is, and what an image rendered
// without it leaves out, so that the one warning (or, when required, the one error) says
// what the user loses. The registry's ratified KHR_ extensions and the EXT_/vendor ones
// that exporters and optimisers commonly write; others get the generic text.
struct UnsupportedExtension {
    std::string_view name;
    std::string_view feature;
    std::string_view left_out;
};
constexpr UnsupportedExtension kUnsupportedExtensions[] = {
    {"KHR_materials_anisotropy", "anisotropic specular",
     "highlights are isotropic, from the roughness alone"},
    {"KHR_materials_iridescence", "thin-film iridescence", "surfaces show no thin-film colours"},
    {"KHR_materials_dispersion", "dispersion", "transmission refracts every wavelength alike"},
    {"KHR_materials_diffuse_transmission", "diffuse transmission",
     "surfaces let no diffuse light through"},
    {"KHR_materials_variants", "material variants",
     "each primitive renders with its default material"},
    {"KHR_materials_pbrSpecularGlossiness", "specular-glossiness materials",
     "materials render from their metallic-roughness values (the defaults when the file has none)"},
    {"KHR_materials_unlit", "unlit materials", "unlit materials are shaded as lit metallic-roughness surfaces"},
    {"KHR_animation_pointer", "animation of properties", "nothing is animated; the scene renders at rest"},
    {"KHR_xmp_json_ld", "XMP metadata", "the metadata is not read (the image is unaffected)"},
    {"KHR_xmp", "XMP metadata", "the metadata is not read (the image is unaffected)"},
    {"KHR_texture_basisu", "KTX2 (Basis Universal) textures, which no Debian library decodes",
     "textures use their PNG/JPEG fallback source, or their factors alone"},
    {"KHR_node_visibility", "node visibility", "hidden nodes are drawn"},
    {"KHR_lights_area", "area lights", "the lights are left out"},
    {"KHR_techniques_webgl", "GLSL techniques", "materials render from their PBR values"},
    {"KHR_materials_volume_scatter", "volume scattering", "volumes absorb but do not scatter"},
    {"KHR_physics_rigid_bodies", "rigid-body physics", "the scene renders as placed"},
    {"KHR_audio", "audio", "nothing (a renderer has no use for it)"},
    {"EXT_lights_image_based", "image-based lights", "the environment light is left out (use --env)"},
    {"EXT_texture_avif", "AVIF textures", "textures use their PNG/JPEG fallback source, or their factors alone"},
    {"MSFT_texture_dds", "DDS textures", "textures use their PNG/JPEG fallback source, or their factors alone"},
    {"MSFT_lod", "levels of detail", "only each node's own (most detailed) level is drawn"},
    {"MSFT_packing_normalRoughnessMetallic", "packed normal-roughness-metallic textures",
     "materials use their core textures"},
    {"MSFT_packing_occlusionRoughnessMetallic", "packed occlusion-roughness-metallic textures",
     "materials use their core textures"},
    {"EXT_lights_ies", "IES light profiles", "lights emit without their profiles"},
    {"EXT_mesh_features", "feature ids", "the ids are not read (the image is unaffected)"},
    {"EXT_structural_metadata", "structural metadata", "the metadata is not read (the image is unaffected)"},
    {"CESIUM_primitive_outline", "primitive outlines", "outlines are not drawn"},
    {"ADOBE_materials_thin_transparency", "thin transparency", "materials render from their core values"},
    {"ADOBE_materials_clearcoat_specular", "clearcoat specular", "the coat's specular tint is left out"},
    {"ADOBE_materials_clearcoat_tint", "clearcoat tint", "the coat is untinted"},
    {"FB_geometry_metadata", "geometry metadata", "the metadata is not read (the image is unaffected)"},
    {"GOOGLE_camera_settings", "camera settings", "cameras render from their glTF values"},
    {"AGI_articulations", "articulations", "the scene renders as placed"},
};

const UnsupportedExtension* known_unsupported(const std::string& e) {
    for (const UnsupportedExtension& u : kUnsupportedExtensions)
        if (u.name == e) return &u;
    return nullptr;
}

}  // namespace

std::span<const std::string_view> supported_extensions() noexcept { return kSupportedExtensions; }

namespace detail {

void check_extensions(GltfContext& cx) {
    const auto supported = [](const std::string& e) {
        return std::find(kSupportedExtensions.begin(), kSupportedExtensions.end(), e) !=
               kSupportedExtensions.end();
    };
    for (const std::string& e : cx.model.extensionsRequired) {
        if (supported(e)) continue;
        const UnsupportedExtension* u = known_unsupported(e);
        fail("extensionsRequired names '" + e + "'" + (u ? " (" + std::string(u->feature) + ")" : std::string()) +
             ", which tripla does not support");
    }
    const auto names = [&](const std::vector<std::string>& list, const char* e) {
        return std::find(list.begin(), list.end(), e) != list.end();
    };
    cx.mesh_quantization = names(cx.model.extensionsUsed, "KHR_mesh_quantization") ||
                           names(cx.model.extensionsRequired, "KHR_mesh_quantization");
    // WebP goes through OpenImageIO, whose build may lack it: a file that cannot render
    // without it is refused before anything is read.
    if (cx.options.load_textures && names(cx.model.extensionsRequired, "EXT_texture_webp"))
        if (const std::string& why = webp_unreadable_reason(); !why.empty())
            fail("extensionsRequired names 'EXT_texture_webp', but OpenImageIO cannot decode WebP here (" + why + ")");
    // One warning per extension, whether the file lists it once or (as some exporters do)
    // more than once.
    for (const std::string& e : cx.model.extensionsUsed) {
        if (supported(e)) continue;
        const UnsupportedExtension* u = known_unsupported(e);
        if (u != nullptr)
            cx.warn("extension '" + e + "' (" + std::string(u->feature) + ") is not supported: " +
                    std::string(u->left_out));
        else
            cx.warn("extension '" + e + "' is used but not supported; ignored");
    }
}

}  // namespace detail

}  // namespace tripla
