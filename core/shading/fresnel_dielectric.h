#pragma once
/// The exact Fresnel reflectance of a smooth dielectric interface for unpolarised light
/// (Born & Wolf, "Principles of Optics", sec. 1.5.2; pbrt-v4 sec. 9.3.5, FrDielectric),
/// and Snell refraction. `eta` is the relative index n_t / n_i of the side the normal points
/// away from (the -z side of a shading frame) over the side it points into (+z).
/// Pure functions, thread safe; NaN propagates.
#include <algorithm>
#include <cmath>

#include "math/vec.h"

namespace tripla {

/// F(cos_i) for the direction with cosine cos_i against the normal: cos_i > 0 is incidence
/// from the +z side (relative index eta), cos_i < 0 from the -z side (relative index
/// 1 / eta). 1 under total internal reflection. Evaluated in double: the two amplitude
/// ratios cancel near the Brewster angle and near grazing, where float would lose most of
/// their digits (tests/unit/shading/dielectric_test.cpp, FresnelDielectric.KnownValues).
inline float fresnel_dielectric(float cos_i, float eta) noexcept {
    double c = std::clamp(static_cast<double>(cos_i), -1.0, 1.0);
    double e = static_cast<double>(eta);
    if (c < 0) {
        e = 1.0 / e;
        c = -c;
    }
    const double sin2_t = (1.0 - c * c) / (e * e);
    if (sin2_t >= 1.0) return 1.0f;
    const double cos_t = std::sqrt(1.0 - sin2_t);
    const double r_parallel = (e * c - cos_t) / (e * c + cos_t);
    const double r_perpendicular = (c - e * cos_t) / (c + e * cos_t);
    return static_cast<float>(0.5 * (r_parallel * r_parallel + r_perpendicular * r_perpendicular));
}

/// The refracted direction of w (unit, on the side n points into) through a surface with
/// unit normal n and relative index eta = n_t / n_i; false under total internal reflection.
/// Snell's law in vector form (pbrt-v4 eq. 9.4): wt = -w / eta + (cos_i / eta - cos_t) n.
inline bool refract(Vec3f w, Vec3f n, float eta, Vec3f& wt) noexcept {
    const float cos_i = dot(n, w);
    const float sin2_t = std::max(0.0f, 1.0f - cos_i * cos_i) / (eta * eta);
    if (sin2_t >= 1.0f) return false;
    const float cos_t = std::sqrt(1.0f - sin2_t);
    wt = -w / eta + (cos_i / eta - cos_t) * n;
    return true;
}

}  // namespace tripla
