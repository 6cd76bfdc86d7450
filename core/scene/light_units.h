#pragma once
/// How the intensity numbers of KHR_lights_punctual become the renderer's radiometric
/// units (W/sr for point and spot lights, W/m² for directional ones, in the same RGB
/// "watts" as emissive radiance), chosen with `--light-units`.
///
/// The glTF extension specifies photometric units: point and spot intensity in candela
/// (lm/sr), directional in lux (lm/m²). A path tracer works in radiometric units, and the
/// conversion needs a luminous efficacy; every common convention uses 683 lm/W (the SI
/// definition of the candela at 540 THz), so `photometric` divides by 683. This is what
/// Blender 3.4's glTF importer does in its default lighting mode ("Standard", SPEC):
/// point/spot power P = cd / 683 · 4π W, i.e. radiant intensity P / 4π = cd / 683 W/sr as
/// Cycles emits it, and sun strength = lux / 683 W/m². Emission (emissiveFactor ×
/// KHR_materials_emissive_strength) is radiance as written and is never converted.
///
/// The other modes match what other exporters (and Blender's other lighting modes) write:
/// - `radiometric`: the number already is W/sr (point, spot) or W/m² (directional);
///   Blender's "Unitless" (COMPAT) mode: P = I · 4π, sun = value.
/// - `blender-raw`: point/spot numbers are Blender's radiant power in W, so the intensity
///   is value / 4π W/sr; directional as W/m². Blender's "Raw (Deprecated)" mode.
/// Blender 3.4's exporter is the inverse of its importer in each mode (SPEC writes
/// P / 4π · 683 cd and a sun's W/m² · 683 lx), so a Blender scene exported with defaults
/// and read with `photometric` has Cycles' light values (docs/blender.md).
/// Values only; thread safe.
#include <optional>
#include <string>
#include <string_view>

#include "scene/light.h"

namespace tripla {

enum class LightUnits { photometric, radiometric, blender_raw };

/// Luminous efficacy of the photometric conversion, lm/W: the candela's SI definition
/// (monochromatic 540 THz radiation of 1/683 W/sr is 1 cd), the value Blender's glTF
/// add-on uses (PBR_WATTS_TO_LUMENS).
inline constexpr double kLumensPerWatt = 683.0;

/// The `--light-units` value: "photometric", "radiometric", "blender-raw".
std::string_view light_units_name(LightUnits units) noexcept;
std::optional<LightUnits> parse_light_units(std::string_view name) noexcept;
/// One line per mode for `--help`.
std::string light_units_help();

/// The factor from the file's intensity number to radiant intensity (W/sr, point and spot)
/// or irradiance (W/m², directional) under `units`.
double radiometric_scale(LightUnits units, PunctualLight::Type type) noexcept;

/// The file's unit of a light's intensity under `units`, for messages and --info:
/// "cd", "lx", "W/sr", "W/m2" or "W".
std::string_view file_intensity_unit(LightUnits units, PunctualLight::Type type) noexcept;

}  // namespace tripla
