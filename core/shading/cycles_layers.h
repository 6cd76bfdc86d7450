#pragma once
/// The clearcoat and sheen layers as Blender 3.4 imports KHR_materials_clearcoat and
/// KHR_materials_sheen and Cycles 3.4 renders them (--shading cycles,
/// scene/shading_convention.h), in a shading frame (z = the layer's normal). Read from
/// Blender 3.4.1's io_scene_gltf2 and Cycles' kernel (closure/bsdf_microfacet.h,
/// bsdf_ashikhmin_velvet.h, svm/closure.h of that release); the formulas are written here
/// from that reading.
///
/// Clearcoat. The importer sets the Principled BSDF's Clearcoat to clearcoatFactor (times
/// the texture's R), Clearcoat Roughness to clearcoatRoughnessFactor (times G), and links
/// clearcoatNormalTexture through a Normal Map node to Clearcoat Normal (unlinked, Cycles
/// uses the interpolated normal, not the base's map). Principled v1 adds the coat to the
/// base, which it does not dim:
///   f_coat = 0.25 clearcoat F(wi.h) D_GTR1(n.h) / (4 (n.wo) (n.wi) (1 + Lambda(wo) + Lambda(wi)))
/// with F the exact dielectric Fresnel of ior 1.5 (Cycles' interpolate_fresnel_color from
/// f0 0.04 to 1, whose f0 is that Fresnel's value at normal incidence, so it is the exact
/// curve), D Berry's GTR1 (Burley 2012, appendix B) with alpha^2 = (roughness^2)^2, and
/// Lambda GGX's Smith term at a fixed alpha of 0.25, as Disney's BRDF has it.
///
/// Sheen. The importer makes a Velvet BSDF (Color = sheenColor, Sigma = sheenRoughness) and
/// adds it to the Principled BSDF with an Add Shader; the exporter writes such a Velvet
/// node back as KHR_materials_sheen. The Velvet BSDF is Ashikhmin's (Ashikhmin et al. 2000,
/// "A Microfacet-based BRDF Generator"): with sigma = max(Sigma, 0.01),
///   D = exp(-cot^2(theta_h) / sigma^2) / (pi sigma^2 sin^4(theta_h)),
///   G = min(1, 2 (n.h)(n.wo) / |wo.h|, 2 (n.h)(n.wi) / |wo.h|),
///   f_velvet = D G / (4 (n.wo)(n.wi)),
/// added to the base, which it does not dim either. Neither layer conserves energy.
/// Pure functions, thread safe.
#include <algorithm>
#include <cmath>

#include "math/vec.h"
#include "math/vec2.h"
#include "shading/fresnel_dielectric.h"
#include "shading/ggx.h"

namespace tripla {

/// GTR1 (Berry): (a2 - 1) / (pi ln(a2) (1 + (a2 - 1) cos^2)); 1 / pi at a2 >= 1.
inline float gtr1_d(float cos_h, float a2) noexcept {
    if (!(cos_h > 0.0f)) return 0.0f;
    if (a2 >= 1.0f) return kInvPi;
    const float t = 1.0f + (a2 - 1.0f) * cos_h * cos_h;
    return (a2 - 1.0f) / (kPi * std::log(a2) * t);
}

/// A half vector with density gtr1_d(h.z) h.z (inverting its CDF in cos^2(theta_h):
/// (1 - a2^(1 - u)) / (1 - a2)).
inline Vec3f gtr1_sample_half_vector(float a2, Vec2f u) noexcept {
    const float cos2 = a2 >= 0.9999f ? 1.0f - u.x : (1.0f - std::pow(a2, 1.0f - u.x)) / (1.0f - a2);
    const float c = std::sqrt(std::clamp(cos2, 0.0f, 1.0f));
    const float s = std::sqrt(std::max(0.0f, 1.0f - c * c));
    const float phi = 2.0f * kPi * u.y;
    return {s * std::cos(phi), s * std::sin(phi), c};
}

/// Cycles' clearcoat alpha^2 for Clearcoat Roughness r: alpha = r^2, clamped as tripla clamps
/// every microfacet lobe (ggx.h, kGgxMinAlpha).
inline float cycles_clearcoat_a2(float roughness) noexcept {
    const float a = ggx_alpha_from_roughness(roughness);
    return a * a;
}

/// f_coat (without the weight 0.25 clearcoat) times cos(theta_i) for wo, wi in the coat's frame.
inline float cycles_clearcoat_eval_cos(Vec3f wo, Vec3f wi, float a2) noexcept {
    if (!(wo.z > 0.0f) || !(wi.z > 0.0f)) return 0.0f;
    const Vec3f h = normalize(wo + wi);
    constexpr float kDisneyCoatShadowingAlpha = 0.25f;
    const float g = 1.0f / (1.0f + ggx_lambda(wo, kDisneyCoatShadowingAlpha) + ggx_lambda(wi, kDisneyCoatShadowingAlpha));
    return fresnel_dielectric(dot(wi, h), 1.5f) * gtr1_d(h.z, a2) * g / (4.0f * wo.z);
}

/// The solid-angle density of wi when its half vector is drawn by gtr1_sample_half_vector.
inline float gtr1_pdf_reflected(Vec3f wo, Vec3f wi, float a2) noexcept {
    if (!(wo.z > 0.0f) || !(wi.z > 0.0f)) return 0.0f;
    const Vec3f h = normalize(wo + wi);
    const float wo_h = dot(wo, h);
    if (!(wo_h > 0.0f)) return 0.0f;
    return gtr1_d(h.z, a2) * h.z / (4.0f * wo_h);
}

/// Ashikhmin's velvet f_velvet times cos(theta_i), for Sigma `sigma` (clamped to 0.01 as Cycles does).
inline float velvet_eval_cos(Vec3f wo, Vec3f wi, float sigma) noexcept {
    if (!(wo.z > 0.0f) || !(wi.z > 0.0f)) return 0.0f;
    const float s = std::max(sigma, 0.01f);
    const float inv_s2 = 1.0f / (s * s);
    const Vec3f h = normalize(wo + wi);
    const float cos_nh = h.z;
    const float cos_ho = std::abs(dot(wo, h));
    // Cycles returns 0 at h = n exactly (sin^4 = 0) and for a vanishing wo.h.
    if (!(std::abs(cos_nh) < 1.0f - 1e-5f && cos_ho > 1e-5f)) return 0.0f;
    const float ratio = std::max(cos_nh / cos_ho, 1e-5f);
    const float g = std::min({1.0f, 2.0f * std::abs(ratio * wo.z), 2.0f * std::abs(ratio * wi.z)});
    const float sin2 = 1.0f - cos_nh * cos_nh;
    const float cot2 = cos_nh * cos_nh / sin2;
    const float d = std::exp(-cot2 * inv_s2) * inv_s2 * kInvPi / (sin2 * sin2);
    return 0.25f * d * g / wo.z;
}

}  // namespace tripla
