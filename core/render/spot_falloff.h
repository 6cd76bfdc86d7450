#pragma once
/// A spot light's angular falloff, as a factor on its intensity, from the cosine of the
/// angle between the spot's axis and the direction to the lit point. Two models
/// (scene/shading_convention.h), stored per light by the load:
///
/// - SpotFalloff::gltf, KHR_lights_punctual's recommended implementation ("Inner and Outer
///   Cone Angles"): t = (cos - cos_outer) / (cos_inner - cos_outer), clamped to [0, 1] and
///   squared; 1 inside the inner cone.
/// - SpotFalloff::cycles, a Blender spot as Blender 3.4's importer makes it from the glTF
///   cone (spot_size = 2 outer, spot_blend = 1 - inner / outer) and Cycles 3.4 attenuates
///   it: 0 outside the outer cone, else cos times smoothstep(0, (1 - cos_outer) blend,
///   cos - cos_outer). Note the factor cos: Cycles dims a spot towards its rim even inside
///   the inner cone, where the glTF model is flat.
#include <algorithm>
#include <cmath>

#include "scene/light.h"

namespace tripla {

inline float spot_falloff(const PunctualLight& l, float cos_axis) noexcept {
    const float cos_outer = std::cos(l.outer_cone_angle);
    if (l.spot_falloff == SpotFalloff::cycles) {
        if (!(cos_axis > cos_outer)) return 0.0f;
        const float blend = 1.0f - l.inner_cone_angle / l.outer_cone_angle;
        const float band = (1.0f - cos_outer) * blend;
        const float t = cos_axis - cos_outer;
        if (!(t < band)) return cos_axis;
        const float x = t / band;
        return cos_axis * (x * x * (3.0f - 2.0f * x));
    }
    const float cos_inner = std::cos(l.inner_cone_angle);
    const float scale = 1.0f / std::max(0.001f, cos_inner - cos_outer);
    const float offset = -cos_outer * scale;
    const float a = std::clamp(cos_axis * scale + offset, 0.0f, 1.0f);
    return a * a;
}

}  // namespace tripla
