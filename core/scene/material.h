#pragma once
/// A glTF 2.0 metallic-roughness material with the extensions tripla implements:
/// KHR_materials_emissive_strength (folded into `emissive`) and KHR_materials_specular
/// (factors only). Texture fields index Scene::textures, -1 for none; each texture reads
/// the uv set and KHR_texture_transform of its TextureMapping (scene/texture_mapping.h).
/// Factors multiply their textures, as in the spec; COLOR_0 multiplies the base colour
/// (Scene::vertex_color). Values only.
#include <cstdint>
#include <string>

#include "math/vec.h"
#include "scene/texture_mapping.h"

namespace tripla {

enum class AlphaMode { opaque, mask, blend };

struct Material {
    Vec3f base_color{1, 1, 1};  // linear RGB, baseColorFactor.rgb
    float alpha = 1;            // baseColorFactor.a
    std::int32_t base_color_texture = -1;  // sRGB-decoded; RGB multiplies base_color, A alpha
    float metallic = 1;
    float roughness = 1;
    std::int32_t metallic_roughness_texture = -1;  // linear; B = metallic, G = roughness
    Vec3f emissive{0, 0, 0};  // emissiveFactor × emissive_strength, linear radiance scale
    std::int32_t emissive_texture = -1;            // sRGB-decoded
    float specular = 1;                  // KHR_materials_specular specularFactor
    Vec3f specular_color{1, 1, 1};       // KHR_materials_specular specularColorFactor
    bool double_sided = false;
    AlphaMode alpha_mode = AlphaMode::opaque;
    float alpha_cutoff = 0.5f;  // used by AlphaMode::mask only
    std::string name;
    TextureMapping base_color_mapping;          // uv set and transform of each texture
    TextureMapping metallic_roughness_mapping;
    TextureMapping emissive_mapping;

    /// Emits light wherever it is hit: a non-black emissive factor (the texture can only
    /// scale it down to black, never up from black).
    bool is_emissive() const noexcept {
        return emissive.x > 0 || emissive.y > 0 || emissive.z > 0;
    }
};

}  // namespace tripla
