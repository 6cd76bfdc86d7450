#pragma once
/// KHR_lights_punctual lights in world space, in radiometric units: point and spot
/// intensity in W/sr, directional in W/m², converted from the file's number by the load's
/// LightUnits (scene/light_units.h; photometric cd and lux / 683 by default). Emissive
/// triangles are the other lights (Scene::emissive_triangles). Values only.
#include <string>

#include "math/vec.h"

namespace tripla {

/// How a spot's intensity falls off towards its cone (render/spot_falloff.h): the glTF
/// extension's recommended ramp, or Blender's spot as Cycles renders it (--shading cycles).
enum class SpotFalloff { gltf, cycles };

struct PunctualLight {
    enum class Type { point, spot, directional };
    Type type = Type::point;
    Vec3d position{0, 0, 0};    // node world translation (unused by directional)
    Vec3d direction{0, 0, -1};  // unit; the way the light travels: the node's world -Z
    Vec3f color{1, 1, 1};       // linear RGB
    float intensity = 1;        // W/sr (point, spot) or W/m² (directional)
    double file_intensity = 1;  // the file's number, before the LightUnits conversion
    float range = 0;            // 0 = infinite
    float inner_cone_angle = 0;            // radians, spot only
    float outer_cone_angle = 0.785398163f;  // π/4, the extension's default
    SpotFalloff spot_falloff = SpotFalloff::gltf;  // spot only
    std::string name;
};

}  // namespace tripla
