#pragma once
/// The isotropic GGX / Trowbridge-Reitz microfacet distribution in a shading frame
/// (z = normal, all directions unit length, pointing away from the surface), with the
/// height-correlated Smith masking-shadowing term and Heitz 2018 visible-normal sampling.
/// alpha is the GGX width (glTF: roughness^2), expected in [kGgxMinAlpha, 1]; callers
/// clamp with `ggx_alpha_from_roughness`. Directions below the horizon get D = 0, G = 0,
/// pdf = 0. NaN inputs give NaN. Pure functions, thread safe.
///
/// Properties pinned by tests/unit/shading/ggx_test.cpp: D is normalised
/// (integral of D(m) cos(theta_m) dm = 1), G1 satisfies the visible-area identity
/// (integral of G1(o) max(0, o.m) D(m) dm = cos(theta_o)), VNDF samples follow
/// ggx_pdf_vndf (chi-square), and V = G2 / (4 |n.l| |n.v|).
#include <algorithm>
#include <cmath>

#include "math/vec.h"
#include "math/vec2.h"
#include "sampling/warp.h"

namespace tripla {

/// Smallest alpha tripla renders. glTF allows roughness 0 (a perfect mirror), which would
/// need a delta lobe; alpha 1e-3 is indistinguishable from it in an image (a lobe of
/// ~0.06 degrees) while staying a proper density: the peak of D, 1 / (pi alpha^2) ~ 3e5,
/// is far from float overflow and the lobe is ~1e4 times wider than the rounding error
/// of a float direction (~1e-7 rad). pbrt-v4 calls alpha < 1e-3 "effectively smooth" for
/// the same reason.
inline constexpr float kGgxMinAlpha = 1e-3f;

/// glTF 2.0 Appendix B.3.2: alpha = roughness^2, clamped to [kGgxMinAlpha, 1].
inline float ggx_alpha_from_roughness(float roughness) noexcept {
    const float r = std::clamp(roughness, 0.0f, 1.0f);
    return std::max(r * r, kGgxMinAlpha);
}

/// D(m) = alpha^2 / (pi ((n.m)^2 (alpha^2 - 1) + 1)^2) (glTF 2.0 Appendix B.3.2; Walter
/// et al. 2007, eq. 33), evaluated as 1 / (pi alpha^2 (sin^2/alpha^2 + cos^2)^2): the
/// textbook form computes 1 - cos^2 by cancellation, which loses all digits of sin^2 for
/// the near-normal microfacets that dominate a low-alpha lobe.
inline float ggx_d(Vec3f m, float alpha) noexcept {
    if (!(m.z > 0.0f)) return 0.0f;
    const float a2 = alpha * alpha;
    const float e = (m.x * m.x + m.y * m.y) / a2 + m.z * m.z;
    return 1.0f / (kPi * a2 * e * e);
}

/// Smith Lambda for GGX (Heitz 2014, "Understanding the Masking-Shadowing Function", eq.
/// 86): (sqrt(1 + alpha^2 tan^2) - 1) / 2, written as t / (2 (1 + sqrt(1 + t))) with
/// t = alpha^2 tan^2, which has no cancellation for small t. +inf at the horizon.
inline float ggx_lambda(Vec3f w, float alpha) noexcept {
    const float cos2 = w.z * w.z;
    if (cos2 == 0.0f) return INFINITY;
    const float t = alpha * alpha * (w.x * w.x + w.y * w.y) / cos2;
    return t / (2.0f * (1.0f + std::sqrt(1.0f + t)));
}

/// Smith masking G1(w) = 1 / (1 + Lambda(w)) for w above the horizon, else 0.
inline float ggx_g1(Vec3f w, float alpha) noexcept {
    if (!(w.z > 0.0f)) return 0.0f;
    return 1.0f / (1.0f + ggx_lambda(w, alpha));
}

/// Height-correlated masking-shadowing G2 = 1 / (1 + Lambda(o) + Lambda(i)) (Heitz 2014,
/// eq. 99) for reflection (both above the horizon), else 0.
inline float ggx_g2(Vec3f wo, Vec3f wi, float alpha) noexcept {
    if (!(wo.z > 0.0f) || !(wi.z > 0.0f)) return 0.0f;
    return 1.0f / (1.0f + ggx_lambda(wo, alpha) + ggx_lambda(wi, alpha));
}

/// Visibility V = G2 / (4 |n.l| |n.v|) in the closed form of glTF 2.0 Appendix B.3.2,
/// 0.5 / (n.l sqrt((n.v)^2 (1 - a^2) + a^2) + n.v sqrt((n.l)^2 (1 - a^2) + a^2)), which
/// equals the quotient (substitute Lambda = (sqrt(c^2 + a^2 s^2) / c - 1) / 2) but stays
/// finite where one cosine is 0 and the quotient is 0/0. Symmetric in (wo, wi).
inline float ggx_visibility(Vec3f wo, Vec3f wi, float alpha) noexcept {
    if (!(wo.z > 0.0f) || !(wi.z > 0.0f)) return 0.0f;
    const float a2 = alpha * alpha;
    const float one_minus_a2 = 1.0f - a2;
    const float lo = wi.z * std::sqrt(wo.z * wo.z * one_minus_a2 + a2);
    const float li = wo.z * std::sqrt(wi.z * wi.z * one_minus_a2 + a2);
    return 0.5f / (lo + li);
}

/// The separable (uncorrelated) form, V = G1(o) G1(i) / (4 |n.l| |n.v|) (Walter et al. 2007,
/// "Microfacet Models for Refraction through Rough Surfaces", eq. 23 with G1 of eq. 34), which
/// Cycles 3.4's GGX reflection evaluates (bsdf_microfacet.h, bsdf_microfacet_ggx_eval_reflect:
/// G = G1o * G1i). It is at most the height-correlated term, the most below it where both
/// directions graze (4 % at cosines 0.26 and 0.17 for alpha 0.25).
inline float ggx_visibility_separable(Vec3f wo, Vec3f wi, float alpha) noexcept {
    if (!(wo.z > 0.0f) || !(wi.z > 0.0f)) return 0.0f;
    return ggx_g1(wo, alpha) * ggx_g1(wi, alpha) / (4.0f * wo.z * wi.z);
}

/// Heitz 2018, "Sampling the GGX Distribution of Visible Normals" (JCGT 7(4)), listing 1:
/// a microfacet normal m with density ggx_pdf_vndf(wo, m). wo must be above the horizon.
/// One change: the uniform disk point (t1, t2) comes from the concentric map instead of
/// the polar (sqrt(u1), 2 pi u2) map; both are uniform on the disk, and the concentric one
/// keeps the sampler's 2D stratification.
inline Vec3f ggx_sample_vndf(Vec3f wo, float alpha, Vec2f u) noexcept {
    // §3.2: stretch the view direction to the hemisphere configuration (alpha = 1).
    const Vec3f vh = normalize(Vec3f{alpha * wo.x, alpha * wo.y, wo.z});
    // §4.1: orthonormal basis around vh; T1 is arbitrary when vh is the pole.
    const float lensq = vh.x * vh.x + vh.y * vh.y;
    const Vec3f t1v = lensq > 0.0f ? Vec3f{-vh.y, vh.x, 0.0f} / std::sqrt(lensq)
                                   : Vec3f{1.0f, 0.0f, 0.0f};
    const Vec3f t2v = cross(vh, t1v);
    // §4.2: a uniform point on the disk, warped to the projected visible hemisphere.
    const Vec2f d = sample_uniform_disk_concentric(u);
    const float t1 = d.x;
    const float s = 0.5f * (1.0f + vh.z);
    const float t2 = (1.0f - s) * safe_sqrt(1.0f - t1 * t1) + s * d.y;
    // §4.3: lift onto the hemisphere; §3.4: unstretch back to the ellipsoid.
    const Vec3f nh = t1 * t1v + t2 * t2v + safe_sqrt(1.0f - t1 * t1 - t2 * t2) * vh;
    return normalize(Vec3f{alpha * nh.x, alpha * nh.y, std::max(nh.z, 0.0f)});
}

/// Density of ggx_sample_vndf over microfacet normals: D_wo(m) = G1(wo) max(0, wo.m) D(m)
/// / cos(theta_o) (Heitz 2018, eq. 1).
inline float ggx_pdf_vndf(Vec3f wo, Vec3f m, float alpha) noexcept {
    if (!(wo.z > 0.0f)) return 0.0f;
    return ggx_g1(wo, alpha) * std::max(dot(wo, m), 0.0f) * ggx_d(m, alpha) / wo.z;
}

/// Mirror reflection of w about the unit normal m.
inline Vec3f reflect(Vec3f w, Vec3f m) noexcept { return 2.0f * dot(w, m) * m - w; }

/// Solid-angle density of wi = reflect(wo, m) when m ~ VNDF: D_wo(m) / (4 wo.m), the
/// Jacobian of the reflection map (Walter et al. 2007, eq. 14). wi must be wo's reflection
/// about the half vector m = normalize(wo + wi).
inline float ggx_pdf_reflected(Vec3f wo, Vec3f wi, float alpha) noexcept {
    if (!(wo.z > 0.0f) || !(wi.z > 0.0f)) return 0.0f;
    const Vec3f m = normalize(wo + wi);
    const float wo_dot_m = dot(wo, m);
    if (!(wo_dot_m > 0.0f)) return 0.0f;
    return ggx_pdf_vndf(wo, m, alpha) / (4.0f * wo_dot_m);
}

}  // namespace tripla
