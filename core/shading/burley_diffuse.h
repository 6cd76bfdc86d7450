#pragma once
/// Burley's diffuse shape (Burley 2012, "Physically-Based Shading at Disney", sec. 5.3):
///   f_d = base_color / pi * (1 + (F_D90 - 1)(1 - cos_i)^5) (1 + (F_D90 - 1)(1 - cos_o)^5),
///   F_D90 = 0.5 + 2 roughness cos_d^2,
/// with cos_d = wi.h = wo.h. This returns the factor after base_color / pi. It is
/// symmetric in wi and wo (reciprocal), 1 at normal incidence and view for any roughness,
/// and it is the diffuse lobe of Cycles 3.4's Principled BSDF (v1) with roughness the
/// material's perceptual roughness (not alpha). Smooth surfaces darken at grazing angles
/// (F_D90 = 0.5), rough ones brighten (retro-reflection, F_D90 up to 2.5); it does not
/// conserve energy exactly, which Burley accepted for the match to measured materials.
/// Used only under `--shading cycles` (scene/shading_convention.h).
#include "shading/fresnel.h"

namespace tripla {

inline float burley_diffuse_factor(float cos_o, float cos_i, float cos_d, float roughness) noexcept {
    const float fd90 = 0.5f + 2.0f * roughness * cos_d * cos_d;
    return (1.0f + (fd90 - 1.0f) * schlick_weight(cos_i)) * (1.0f + (fd90 - 1.0f) * schlick_weight(cos_o));
}

}  // namespace tripla
