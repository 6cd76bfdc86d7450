#pragma once
/// KHR_lights_punctual lights in world space, in the extension's units: point and spot
/// intensity in candela (lm/sr), directional in lux (lm/m²). Emissive triangles are the
/// other lights (Scene::emissive_triangles). Values only.
#include <string>

#include "math/vec.h"

namespace tripla {

struct PunctualLight {
    enum class Type { point, spot, directional };
    Type type = Type::point;
    Vec3d position{0, 0, 0};    // node world translation (unused by directional)
    Vec3d direction{0, 0, -1};  // unit; the way the light travels: the node's world -Z
    Vec3f color{1, 1, 1};       // linear RGB
    float intensity = 1;
    float range = 0;            // 0 = infinite
    float inner_cone_angle = 0;            // radians, spot only
    float outer_cone_angle = 0.785398163f;  // π/4, the extension's default
    std::string name;
};

}  // namespace tripla
