#include "shading/dielectric.h"

namespace tripla {

namespace {

/// Height-correlated Smith G for reflection and transmission alike, 1 / (1 + Lambda(wo) +
/// Lambda(wi)) (Heitz 2014, eq. 99; Lambda depends on cos^2 only, so either side works).
float g2_either_side(Vec3f wo, Vec3f wi, float alpha) noexcept {
    return 1.0f / (1.0f + ggx_lambda(wo, alpha) + ggx_lambda(wi, alpha));
}

/// Density of the visible normal wm (+z hemisphere) seen from wo on either side: Heitz
/// 2018, eq. 1, with wo flipped to the +z side (ggx_sample_vndf samples that way).
float vndf_pdf_either_side(Vec3f wo, Vec3f wm, float alpha) noexcept {
    return ggx_pdf_vndf(wo.z > 0.0f ? wo : -wo, wm, alpha);
}

Vec3f mirror_z(Vec3f w) noexcept { return {w.x, w.y, -w.z}; }

}  // namespace

bool DielectricBsdf::half_vector(Vec3f wo, Vec3f wi, Vec3f& wm, float& etap,
                                 bool& reflect) const noexcept {
    const float cos_o = wo.z, cos_i = wi.z;
    if (cos_o == 0.0f || cos_i == 0.0f) return false;
    reflect = (cos_o > 0.0f) == (cos_i > 0.0f);
    etap = 1.0f;
    Vec3f sum;
    Vec3f wi_facing = wi;  // wi as the microfacet sees it: mirrored for thin transmission
    if (reflect) {
        sum = wo + wi;
    } else if (thin_walled_) {
        wi_facing = mirror_z(wi);
        sum = wo + wi_facing;
    } else {
        etap = cos_o > 0.0f ? eta_ : 1.0f / eta_;
        sum = etap * wi + wo;  // Walter 2007, eq. 16
    }
    const float len2 = dot(sum, sum);
    if (!(len2 > 0.0f)) return false;
    wm = sum / std::sqrt(len2);
    if (wm.z < 0.0f) wm = -wm;
    // Walter 2007, sec. 5.3: a microfacet must face both directions from their sides.
    if (!(dot(wm, wi_facing) * wi_facing.z > 0.0f) || !(dot(wm, wo) * cos_o > 0.0f)) return false;
    return true;
}

Spectrum DielectricBsdf::eval(Vec3f wo, Vec3f wi) const noexcept {
    if (smooth_) return {};
    Vec3f wm;
    float etap;
    bool reflect;
    if (!half_vector(wo, wi, wm, etap, reflect)) return {};
    const float cos_o = std::abs(wo.z);  // |cos_i| cancels: eval returns f |cos_i|
    const float f = fresnel_dielectric(thin_walled_ ? std::abs(dot(wo, wm)) : dot(wo, wm), eta_);
    const float dg = ggx_d(wm, alpha_) * g2_either_side(wo, wi, alpha_);
    if (reflect) {
        const float v = dg * f / (4.0f * cos_o);  // f_r |cos_i|, Walter eq. 20
        return {v, v, v};
    }
    if (thin_walled_) return tint_ * (dg * (1.0f - f) / (4.0f * cos_o));
    const float wi_m = dot(wi, wm), wo_m = dot(wo, wm);
    const float denom_root = wi_m + wo_m / etap;
    const float denom = denom_root * denom_root;
    if (!(denom > 0.0f)) return {};
    // Walter eq. 21 times |cos_i|, divided by eta'^2 for radiance (header).
    const float ft = dg * (1.0f - f) * std::abs(wi_m * wo_m) / (cos_o * denom) / (etap * etap);
    return tint_ * ft;
}

float DielectricBsdf::pdf(Vec3f wo, Vec3f wi) const noexcept {
    if (smooth_) return 0.0f;
    Vec3f wm;
    float etap;
    bool reflect;
    if (!half_vector(wo, wi, wm, etap, reflect)) return 0.0f;
    const float wo_m = dot(wo, wm);
    const float f = fresnel_dielectric(thin_walled_ ? std::abs(wo_m) : wo_m, eta_);
    const float vndf = vndf_pdf_either_side(wo, wm, alpha_);
    if (reflect) return vndf / (4.0f * std::abs(wo_m)) * f;  // Walter eq. 14
    if (thin_walled_) return vndf / (4.0f * std::abs(wo_m)) * (1.0f - f);
    const float wi_m = dot(wi, wm);
    const float denom_root = wi_m + wo_m / etap;
    const float denom = denom_root * denom_root;
    if (!(denom > 0.0f)) return 0.0f;
    return vndf * std::abs(wi_m) / denom * (1.0f - f);  // Walter eq. 17
}

BsdfSample DielectricBsdf::sample_smooth(Vec3f wo, float u1) const noexcept {
    BsdfSample s;
    s.is_delta = true;
    const float f = fresnel_dielectric(thin_walled_ ? std::abs(wo.z) : wo.z, eta_);
    if (u1 < f) {
        s.wi = {-wo.x, -wo.y, wo.z};
        s.pdf = f;
        s.weight = {1, 1, 1};  // F |cos| / cos divided by the probability F
        return s;
    }
    s.pdf = 1.0f - f;
    if (thin_walled_) {
        s.wi = -wo;  // straight through the sheet
        s.weight = tint_;
        return s;
    }
    const Vec3f n{0.0f, 0.0f, wo.z > 0.0f ? 1.0f : -1.0f};
    const float etap = wo.z > 0.0f ? eta_ : 1.0f / eta_;
    if (!refract(wo, n, etap, s.wi)) return BsdfSample{};  // f was 1: not reached
    s.weight = tint_ / (etap * etap);  // (1 - F) / (1 - F), radiance scaling (header)
    return s;
}

BsdfSample DielectricBsdf::sample(Vec3f wo, Vec2f u2, float u1) const noexcept {
    if (wo.z == 0.0f) return {};
    if (smooth_) return sample_smooth(wo, u1);
    const Vec3f wm = ggx_sample_vndf(wo.z > 0.0f ? wo : -wo, alpha_, u2);
    const float wo_m = dot(wo, wm);
    const float f = fresnel_dielectric(thin_walled_ ? std::abs(wo_m) : wo_m, eta_);
    BsdfSample s;
    if (u1 < f) {
        s.wi = reflect(wo, wm);
        if (!(s.wi.z * wo.z > 0.0f)) return {};
    } else if (thin_walled_) {
        const Vec3f r = reflect(wo, wm);
        if (!(r.z * wo.z > 0.0f)) return {};
        s.wi = mirror_z(r);
    } else {
        const Vec3f n = wo_m > 0.0f ? wm : -wm;
        const float etap = wo.z > 0.0f ? eta_ : 1.0f / eta_;
        if (!refract(wo, n, etap, s.wi)) return {};
        if (!(s.wi.z * wo.z < 0.0f)) return {};
    }
    // f and pdf from the pair (wo, wi), so that sample, eval and pdf agree exactly.
    s.pdf = pdf(wo, s.wi);
    if (!(s.pdf > 0.0f)) return {};
    s.weight = eval(wo, s.wi) / s.pdf;
    return s;
}

}  // namespace tripla
