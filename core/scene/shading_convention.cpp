#include "scene/shading_convention.h"

namespace tripla {

std::string_view shading_convention_name(ShadingConvention c) noexcept {
    switch (c) {
        case ShadingConvention::gltf:
            return "gltf";
        case ShadingConvention::cycles:
            return "cycles";
    }
    return "?";
}

std::optional<ShadingConvention> parse_shading_convention(std::string_view name) noexcept {
    for (const ShadingConvention c : {ShadingConvention::gltf, ShadingConvention::cycles})
        if (shading_convention_name(c) == name) return c;
    return std::nullopt;
}

std::string shading_convention_help() {
    return "how materials and spot lights are shaded: gltf (the glTF 2.0 BRDF of Appendix B, "
           "Lambertian diffuse weighted by 1 - Fresnel, and KHR_lights_punctual's recommended spot "
           "falloff); cycles (as Blender 3.4 imports the file and Cycles renders it: Burley's "
           "diffuse of the Principled BSDF, not Fresnel-weighted, Blender's spot cone, glass "
           "without KHR_materials_volume refracted as a solid, and clearcoat and sheen as the Principled "
           "BSDF's clearcoat and an added Velvet BSDF)";
}

}  // namespace tripla
