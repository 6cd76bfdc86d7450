#pragma once
/// KHR_materials_sheen's lobe, in a shading frame (z = normal; directions unit length,
/// pointing away from the surface): the "Charlie" sheen of Estevez and Kulla 2017
/// ("Production Friendly Microfacet Sheen BRDF"), as the extension's implementation notes
/// write it:
///   sheen_brdf   = D_charlie(h) V_charlie(wo, wi)        (F = 1)
///   D_charlie    = (2 + 1 / a) sin(theta_h)^(1 / a) / (2 pi),   a = sheenRoughness^2
///   V_charlie    = 1 / ((1 + Lambda(n.wo) + Lambda(n.wi)) 4 (n.wo) (n.wi))
///   Lambda(c)    = exp(l(c)) for c < 0.5, else exp(2 l(0.5) - l(1 - c)),
///   l(x)         = A / (1 + B x^C) + D x + E, the coefficients mixed between the paper's
///                  fits for a = 1 and a = 0 by (1 - a)^2.
/// D integrates to 1 against cos(theta_h) for every a > 0. Its directional albedo
/// E(cos_o, roughness) = integral of sheen_brdf cos(theta_i) dwi is the table of
/// shading/sheen_albedo_table.h (made by tools/sheen_albedo/make_sheen_albedo_table.cpp
/// from these same functions), read by sheen_directional_albedo().
///
/// a = 0 (sheenRoughness 0, the extension's default) would need sin^inf: a is clamped to
/// kSheenMinAlpha, where the lobe is already confined to within ~8 degrees of grazing
/// microfacets (sin^100) and reflects under 1 % at normal view.
/// Templates on the float type so that the table generator evaluates the same formulas in
/// double. Pure functions, thread safe.
#include <algorithm>
#include <cmath>

namespace tripla {

inline constexpr float kSheenMinAlpha = 0.01f;

/// a = sheenRoughness^2, clamped to [kSheenMinAlpha, 1].
template <class T = float>
inline T sheen_alpha_from_roughness(T roughness) noexcept {
    const T r = std::clamp(roughness, T(0), T(1));
    return std::max(r * r, static_cast<T>(kSheenMinAlpha));
}

/// D_charlie at cos(theta_h) = cos_h, for a in [kSheenMinAlpha, 1]; 0 below the horizon.
template <class T>
inline T charlie_d(T cos_h, T alpha) noexcept {
    if (!(cos_h > T(0))) return T(0);
    const T sin2 = std::max(T(1) - cos_h * cos_h, T(0));
    const T pi = static_cast<T>(3.14159265358979323846);
    return (T(2) + T(1) / alpha) * std::pow(sin2, T(0.5) / alpha) / (T(2) * pi);
}

/// Estevez and Kulla's fit l(x) (their table 1), interpolated by (1 - a)^2 as the
/// extension writes it.
template <class T>
inline T charlie_l(T x, T alpha) noexcept {
    const T t = (T(1) - alpha) * (T(1) - alpha);
    const auto mix = [t](T at_rough, T at_smooth) { return at_rough + (at_smooth - at_rough) * t; };
    const T a = mix(T(21.5473), T(25.3245));
    const T b = mix(T(3.82987), T(3.32435));
    const T c = mix(T(0.19823), T(0.16801));
    const T d = mix(T(-1.97760), T(-1.27393));
    const T e = mix(T(-4.32054), T(-4.85967));
    return a / (T(1) + b * std::pow(x, c)) + d * x + e;
}

template <class T>
inline T charlie_lambda(T cos_theta, T alpha) noexcept {
    return cos_theta < T(0.5) ? std::exp(charlie_l(cos_theta, alpha))
                              : std::exp(T(2) * charlie_l(T(0.5), alpha) - charlie_l(T(1) - cos_theta, alpha));
}

/// V_charlie for cosines cos_o, cos_i > 0 (0 otherwise).
template <class T>
inline T charlie_visibility(T cos_o, T cos_i, T alpha) noexcept {
    if (!(cos_o > T(0)) || !(cos_i > T(0))) return T(0);
    return T(1) / ((T(1) + charlie_lambda(cos_o, alpha) + charlie_lambda(cos_i, alpha)) * (T(4) * cos_o * cos_i));
}

/// sheen_brdf (without sheenColor) for wo, wi in the shading frame, not times cos(theta_i).
template <class T, class V>
inline T charlie_sheen_brdf(const V& wo, const V& wi, T alpha) noexcept {
    if (!(wo.z > T(0)) || !(wi.z > T(0))) return T(0);
    const T hx = wo.x + wi.x, hy = wo.y + wi.y, hz = wo.z + wi.z;
    const T len = std::sqrt(hx * hx + hy * hy + hz * hz);
    if (!(len > T(0))) return T(0);
    return charlie_d(hz / len, alpha) * charlie_visibility(static_cast<T>(wo.z), static_cast<T>(wi.z), alpha);
}

/// E(cos_o, sheenRoughness): the directional albedo of sheen_brdf (sheenColor 1), bilinear
/// in the table's 32 x 32 grid over cos_o in [0, 1] and roughness in [0, 1] (both clamped).
float sheen_directional_albedo(float cos_o, float roughness) noexcept;

}  // namespace tripla
