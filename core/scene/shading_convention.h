#pragma once
/// How a glTF file's materials and spot lights are turned into scattering and emission,
/// chosen with `--shading`. The glTF 2.0 specification gives the metallic-roughness BRDF
/// (Appendix B) and recommends a spot cone falloff (KHR_lights_punctual, "Inner and Outer
/// Cone Angles"); Blender's importer maps the same file onto Cycles' Principled BSDF and
/// Blender spot lights, which differ from both in two terms:
///
/// - `gltf` (the default): Appendix B as written, whose dielectric diffuse lobe is
///   Lambertian, base_color / pi, weighted by 1 - F (shading/bsdf_gltf.h); the spot's
///   recommended ramp, squared, between the outer and inner cone.
/// - `cycles`: what Blender 3.4's importer and Cycles 3.4 render for the same file.
///   The dielectric diffuse is the Principled v1 diffuse, Burley's (Burley 2012,
///   "Physically-Based Shading at Disney", sec. 5.3), which is not weighted by the
///   specular Fresnel term (shading/burley_diffuse.h); spots use Blender's cone
///   (spot_size = 2 outer, spot_blend = 1 - inner / outer, as the importer sets them) with
///   Cycles' attenuation: cos(angle to the axis) times a smoothstep over the blend band
///   (render/spot_falloff.h). A transmitting material without KHR_materials_volume,
///   thin-walled by that extension's rule, is a solid (a volume boundary with no
///   absorption), since the importer makes it a Principled BSDF with Transmission, which
///   Cycles refracts on entering and leaving the mesh. KHR_materials_clearcoat is Principled
///   v1's clearcoat (GTR1, a quarter of the Fresnel, added to the base without dimming it)
///   and KHR_materials_sheen the Velvet BSDF the importer adds to the Principled BSDF
///   (shading/cycles_layers.h), where `gltf` layers them as the extensions write it.
///
/// Measured against Cycles on the Blender scenes (docs/blender.md): the image means
/// differ by 5-10 % under `gltf` and by under 1 % under `cycles`. The base's GGX lobe masks
/// with Cycles' separable Smith term G1(o) G1(i) under `cycles` (shading/ggx.h), glTF's
/// height-correlated one under `gltf`. Everything else (the rest of the specular lobes,
/// metals' Fresnel, the glass BSDF itself, light units) is the same under both. The load stores the
/// choice in each Material and PunctualLight, so shading reads no global state.
#include <optional>
#include <string>
#include <string_view>

namespace tripla {

enum class ShadingConvention { gltf, cycles };

/// The `--shading` value: "gltf" or "cycles".
std::string_view shading_convention_name(ShadingConvention c) noexcept;
std::optional<ShadingConvention> parse_shading_convention(std::string_view name) noexcept;
/// `--help` text for the option.
std::string shading_convention_help();

}  // namespace tripla
