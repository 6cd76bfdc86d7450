#include "scene/light_units.h"

#include <numbers>

namespace tripla {

std::string_view light_units_name(LightUnits units) noexcept {
    switch (units) {
        case LightUnits::photometric:
            return "photometric";
        case LightUnits::radiometric:
            return "radiometric";
        case LightUnits::blender_raw:
            return "blender-raw";
    }
    return "?";
}

std::optional<LightUnits> parse_light_units(std::string_view name) noexcept {
    for (const LightUnits u : {LightUnits::photometric, LightUnits::radiometric, LightUnits::blender_raw})
        if (light_units_name(u) == name) return u;
    return std::nullopt;
}

std::string light_units_help() {
    return "how KHR_lights_punctual intensities are read: photometric (the glTF spec and Blender's "
           "default export: point/spot candela and sun lux, divided by 683 lm/W); radiometric (the "
           "number is W/sr or, for a sun, W/m2: Blender's 'Unitless' export); blender-raw "
           "(point/spot numbers are Blender watts of power, intensity = value/4pi W/sr; sun W/m2: "
           "Blender's 'Raw' export). Emission is never converted";
}

double radiometric_scale(LightUnits units, PunctualLight::Type type) noexcept {
    switch (units) {
        case LightUnits::photometric:
            return 1.0 / kLumensPerWatt;
        case LightUnits::radiometric:
            return 1.0;
        case LightUnits::blender_raw:
            // Blender's point and spot lights emit power P uniformly over the sphere (a
            // spot is a point light with a cone mask): intensity P / 4π.
            return type == PunctualLight::Type::directional ? 1.0 : 1.0 / (4.0 * std::numbers::pi);
    }
    return 1.0;
}

std::string_view file_intensity_unit(LightUnits units, PunctualLight::Type type) noexcept {
    const bool sun = type == PunctualLight::Type::directional;
    switch (units) {
        case LightUnits::photometric:
            return sun ? "lx" : "cd";
        case LightUnits::radiometric:
            return sun ? "W/m2" : "W/sr";
        case LightUnits::blender_raw:
            return sun ? "W/m2" : "W";
    }
    return "?";
}

}  // namespace tripla
