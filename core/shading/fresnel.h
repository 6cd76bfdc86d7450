#pragma once
/// Schlick's Fresnel approximation (Schlick 1994, "An Inexpensive BRDF Model for
/// Physically-based Rendering", eq. 15), as glTF 2.0 Appendix B.3.4 uses it:
/// F = f0 + (f90 - f0) (1 - |cos|)^5, with cos the cosine between the view (or light)
/// direction and the microfacet normal. Pure functions, thread safe; NaN propagates.
#include <algorithm>
#include <cmath>

#include "color/spectrum.h"

namespace tripla {

/// The Schlick weight (1 - |cos|)^5, with |cos| clamped to 1 so that a cosine that
/// rounded slightly above 1 gives 0, not a negative weight.
inline float schlick_weight(float cos_theta) noexcept {
    const float m = 1.0f - std::min(std::abs(cos_theta), 1.0f);
    const float m2 = m * m;
    return m2 * m2 * m;
}

inline float fresnel_schlick(float f0, float f90, float cos_theta) noexcept {
    return f0 + (f90 - f0) * schlick_weight(cos_theta);
}

inline Spectrum fresnel_schlick(Spectrum f0, Spectrum f90, float cos_theta) noexcept {
    return f0 + (f90 - f0) * schlick_weight(cos_theta);
}

}  // namespace tripla
