#pragma once
/// A glTF 2.0 metallic-roughness material with the extensions tripla implements:
/// KHR_materials_emissive_strength (folded into `emissive`), KHR_materials_specular
/// (factors only), KHR_materials_transmission, KHR_materials_ior and KHR_materials_volume
/// (thickness only as thin-walled or not; shading/bsdf_transmission.h), KHR_materials_clearcoat
/// and KHR_materials_sheen (shading/bsdf_gltf.h, "Layers"), and normal maps.
/// Texture fields index Scene::textures, -1 for none; each texture reads the uv set and
/// KHR_texture_transform of its TextureMapping (scene/texture_mapping.h). Factors multiply
/// their textures, as in the spec; COLOR_0 multiplies the base colour (Scene::vertex_color).
/// Values only.
#include <cmath>
#include <cstdint>
#include <string>

#include "math/vec.h"
#include "scene/texture_mapping.h"

namespace tripla {

enum class AlphaMode { opaque, mask, blend };

/// The dielectric diffuse lobe (scene/shading_convention.h): glTF's Lambertian weighted by
/// 1 - F (Appendix B), or Burley's, unweighted, as in Cycles' Principled BSDF.
enum class DiffuseModel { gltf_lambert, burley };
/// The specular lobes' Smith masking-shadowing (scene/shading_convention.h): glTF's
/// height-correlated form (Appendix B.3.2), or the separable G1(o) G1(i) of Cycles 3.4.
enum class SpecularMasking { height_correlated, separable };

/// How the clearcoat and sheen layers combine with the base (scene/shading_convention.h):
/// as the extensions write it, or as Blender 3.4 imports them and Cycles 3.4 renders them
/// (Principled v1 clearcoat added on top, sheen as an added Velvet BSDF).
enum class LayerModel { gltf, cycles };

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
    /// Normal map (glTF 2.0 sec. 3.9.3): linear RGB in tangent space, -1 for none;
    /// normalTexture.scale scales the map's X and Y.
    std::int32_t normal_texture = -1;
    float normal_scale = 1;
    /// KHR_materials_transmission: the fraction of the dielectric base that transmits
    /// (transmissionFactor times the R channel of transmission_texture).
    float transmission = 0;
    std::int32_t transmission_texture = -1;
    float ior = 1.5f;  ///< KHR_materials_ior (1.5 without it)
    /// ((ior - 1) / (ior + 1))^2, set with ior by the loader (dielectric_f0_from_ior below),
    /// so shading does not recompute it per hit.
    float dielectric_f0 = 0.04f;
    /// KHR_materials_volume: thickness 0 (or no extension) means thin-walled; > 0 means
    /// the mesh bounds a homogeneous medium absorbing with sigma_a = -ln(color) / distance.
    float thickness = 0;
    Vec3f attenuation_color{1, 1, 1};
    float attenuation_distance = INFINITY;
    /// KHR_materials_clearcoat: clearcoat = clearcoatFactor x R of clearcoat_texture, its
    /// roughness = clearcoatRoughnessFactor x G of clearcoat_roughness_texture (both linear),
    /// and its own normal map (none: the interpolated normal, never the base's map).
    float clearcoat = 0;
    std::int32_t clearcoat_texture = -1;
    float clearcoat_roughness = 0;
    std::int32_t clearcoat_roughness_texture = -1;
    std::int32_t clearcoat_normal_texture = -1;
    float clearcoat_normal_scale = 1;
    /// KHR_materials_sheen: colour = sheenColorFactor x RGB of sheen_color_texture (sRGB),
    /// roughness = sheenRoughnessFactor x A of sheen_roughness_texture (linear).
    Vec3f sheen_color{0, 0, 0};
    std::int32_t sheen_color_texture = -1;
    float sheen_roughness = 0;
    std::int32_t sheen_roughness_texture = -1;
    bool double_sided = false;
    LayerModel layer_model = LayerModel::gltf;
    DiffuseModel diffuse_model = DiffuseModel::gltf_lambert;
    SpecularMasking specular_masking = SpecularMasking::height_correlated;
    AlphaMode alpha_mode = AlphaMode::opaque;
    float alpha_cutoff = 0.5f;  // used by AlphaMode::mask only
    std::string name;
    TextureMapping base_color_mapping;          // uv set and transform of each texture
    TextureMapping metallic_roughness_mapping;
    TextureMapping emissive_mapping;
    TextureMapping normal_mapping;        // tangents come from its set, transformed (gltf_tangents.cpp)
    TextureMapping transmission_mapping;
    TextureMapping clearcoat_mapping;
    TextureMapping clearcoat_roughness_mapping;
    TextureMapping clearcoat_normal_mapping;  // its tangents are those of the vertex (gltf_tangents.cpp)
    TextureMapping sheen_color_mapping;
    TextureMapping sheen_roughness_mapping;

    /// The uv set and transform the vertex tangents are made for: the base normal map's, else
    /// the clearcoat normal map's (the extension asks both to share one set).
    const TextureMapping& tangent_mapping() const noexcept {
        return normal_texture >= 0 ? normal_mapping : clearcoat_normal_mapping;
    }
    bool has_transmission() const noexcept { return transmission > 0 || transmission_texture >= 0; }
    bool thin_walled() const noexcept { return !(thickness > 0); }
    /// The extensions disable a layer whose factor is 0; a texture only scales the factor.
    bool has_clearcoat() const noexcept { return clearcoat > 0; }
    bool has_sheen() const noexcept { return sheen_color.x > 0 || sheen_color.y > 0 || sheen_color.z > 0; }

    /// Emits light wherever it is hit: a non-black emissive factor (the texture can only
    /// scale it down to black, never up from black).
    bool is_emissive() const noexcept {
        return emissive.x > 0 || emissive.y > 0 || emissive.z > 0;
    }
};

/// f0 = ((ior - 1) / (ior + 1))^2, the normal-incidence reflectance against air (glTF 2.0
/// Appendix B.3.4, KHR_materials_ior), in double and rounded once: 1.5 gives 0.04f exactly,
/// the constant the core spec uses. It lives beside the field it sets because the loader
/// computes it, and the scene layer sits below shading.
inline float dielectric_f0_from_ior(float ior) noexcept {
    const double r = (static_cast<double>(ior) - 1.0) / (static_cast<double>(ior) + 1.0);
    return static_cast<float>(r * r);
}

}  // namespace tripla
