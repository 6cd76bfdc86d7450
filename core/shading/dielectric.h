#pragma once
/// A dielectric interface BSDF in a shading frame (z = normal; wo and wi unit length,
/// pointing away from the surface, on either side of it): reflection and transmission of a
/// GGX microfacet surface (Walter, Marschner, Li & Torrance 2007, "Microfacet Models for
/// Refraction through Rough Surfaces", EGSR), its smooth limit as a delta lobe, and the
/// thin-walled variant of KHR_materials_transmission.
///
/// Conventions:
/// - `eta` = n(-z side) / n(+z side). A ray from the +z side entering glass has eta = ior.
/// - eval returns f(wo, wi) |cos(theta_i)| (like bsdf_gltf.h); sample's weight is
///   f |cos| / pdf; pdf is the solid-angle density of sample(). Delta lobes (smooth) are
///   never returned by eval or pdf (both 0), only by sample with is_delta.
/// - Radiance transport: the transmitted part is divided by eta'^2, eta' the relative
///   index from wo's side to wi's side (Veach 1997, sec. 5.2, eq. 5.12: radiance is
///   compressed into the smaller solid angle of the denser medium; pbrt-v4 sec. 9.5.2 uses
///   the same TransportMode::Radiance rule). Camera paths carry radiance, so this is the
///   only mode. It makes f non-symmetric; the generalised reciprocity
///   f(wo, wi) / n_o^2 = f(wi, wo) / n_i^2 holds (Veach 1997, eq. 5.14) —
///   tests/unit/shading/dielectric_test.cpp, DielectricBsdf.GeneralisedReciprocity.
///
/// Rough lobes (Walter 2007): with the generalised half vector
///   wm = normalize(eta' wi + wo)  (eq. 16; = normalize(wo + wi) for reflection),
///   f_r = D(wm) G(wo, wi) F(wo.wm) / (4 |cos_o cos_i|)                        (eq. 20)
///   f_t = D(wm) G(wo, wi) (1 - F) |wi.wm wo.wm| / (|cos_o cos_i| (wi.wm + wo.wm / eta')^2)
///         / eta'^2                                                    (eq. 21, radiance)
/// F the exact dielectric Fresnel (fresnel_dielectric.h), D GGX (ggx.h) and G the
/// height-correlated 1 / (1 + Lambda(wo) + Lambda(wi)) for both lobes, as pbrt-v4's
/// DielectricBxDF uses it. Microfacets back-facing to wo or wi contribute nothing.
/// Sampling: a visible normal of |wo| (Heitz 2018, ggx.h), then reflection with probability
/// F(wo.wm) and refraction otherwise; the pdf of the reflected direction is
/// D_wo(wm) / (4 |wo.wm|) (Walter eq. 14) and of the refracted one
/// D_wo(wm) |wi.wm| / (wi.wm + wo.wm / eta')^2 (Walter eq. 17).
///
/// Thin-walled (KHR_materials_transmission without KHR_materials_volume): the surface is
/// an infinitely thin sheet with air on both sides. Reflection is the rough lobe above with
/// eta = ior seen from either side; transmission is the same microfacet reflection mirrored
/// through the surface plane, wi -> (wi.x, wi.y, -wi.z), weighted by 1 - F: the light
/// passes without bending (no eta'^2, both sides are air). Symmetric in wo and wi.
///
/// Energy: every lobe here is single-scattering, so albedo <= 1 up to the height-correlated
/// G's approximation (white-furnace tests in dielectric_test.cpp); the smooth lobes
/// conserve energy exactly (weights F / F and (1 - F) / (1 - F)). Values only: thread safe.
#include <cmath>

#include "color/spectrum.h"
#include "math/vec.h"
#include "math/vec2.h"
#include "shading/bsdf_gltf.h"
#include "shading/fresnel_dielectric.h"
#include "shading/ggx.h"

namespace tripla {

class DielectricBsdf {
public:
    /// roughness is glTF's (alpha = roughness^2, ggx.h); roughness exactly 0 is the smooth
    /// (delta) interface. `transmission_tint` multiplies transmitted light (glTF: the
    /// base colour, KHR_materials_transmission "specular_btdf(alpha) * baseColor").
    DielectricBsdf(float eta, float roughness, Spectrum transmission_tint, bool thin_walled) noexcept
        : eta_(eta),
          alpha_(ggx_alpha_from_roughness(roughness)),
          tint_(transmission_tint),
          smooth_(!(roughness > 0.0f)),
          thin_walled_(thin_walled) {}

    Spectrum eval(Vec3f wo, Vec3f wi) const noexcept;
    float pdf(Vec3f wo, Vec3f wi) const noexcept;
    /// u2 drives the microfacet normal, u1 the choice between reflection and transmission.
    BsdfSample sample(Vec3f wo, Vec2f u2, float u1) const noexcept;

    bool is_smooth() const noexcept { return smooth_; }
    bool is_thin_walled() const noexcept { return thin_walled_; }
    float eta() const noexcept { return eta_; }
    float alpha() const noexcept { return alpha_; }
    Spectrum transmission_tint() const noexcept { return tint_; }

private:
    /// The microfacet normal of (wo, wi), in the +z hemisphere, with the relative index
    /// eta' of wi's side and whether wi is a reflection; false when the pair has no valid
    /// microfacet (a direction in the plane, back-facing microfacets).
    bool half_vector(Vec3f wo, Vec3f wi, Vec3f& wm, float& etap, bool& reflect) const noexcept;
    BsdfSample sample_smooth(Vec3f wo, float u1) const noexcept;

    float eta_;
    float alpha_;
    Spectrum tint_;
    bool smooth_;
    bool thin_walled_;
};

}  // namespace tripla
