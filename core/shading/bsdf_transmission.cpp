#include "shading/bsdf_transmission.h"

namespace tripla {

GltfMaterialParams GltfTransmissionBsdf::opaque_params(const GltfMaterialParams& p, float k) noexcept {
    GltfMaterialParams o = p;
    // (1 - k) mix(D, M, m') = (1 - m)(1 - t) D + m M needs m' = m / (1 - k) (header).
    o.metallic = k < 1.0f ? std::clamp(p.metallic, 0.0f, 1.0f) / (1.0f - k) : 0.0f;
    return o;
}

GltfTransmissionBsdf::GltfTransmissionBsdf(const GltfMaterialParams& p) noexcept
    : k_(std::clamp(p.transmission, 0.0f, 1.0f) * (1.0f - std::clamp(p.metallic, 0.0f, 1.0f))),
      opaque_(opaque_params(p, k_)),
      glass_(p.thin_walled || !p.from_inside ? p.ior : 1.0f / p.ior, p.roughness, p.base_color,
             p.thin_walled) {}

Spectrum GltfTransmissionBsdf::eval(Vec3f wo, Vec3f wi) const noexcept {
    Spectrum f{};
    if (k_ < 1.0f) f += (1.0f - k_) * opaque_.eval(wo, wi);
    if (k_ > 0.0f) f += k_ * glass_.eval(wo, wi);
    return f;
}

float GltfTransmissionBsdf::pdf(Vec3f wo, Vec3f wi) const noexcept {
    float p = 0.0f;
    if (k_ < 1.0f) p += (1.0f - k_) * opaque_.pdf(wo, wi);
    if (k_ > 0.0f) p += k_ * glass_.pdf(wo, wi);
    return p;
}

BsdfSample GltfTransmissionBsdf::sample(Vec3f wo, Vec2f u2, float u1) const noexcept {
    BsdfSample s;
    if (u1 < k_) {
        s = glass_.sample(wo, u2, std::min(u1 / k_, 0x1.fffffep-1f));
        if (!(s.pdf > 0.0f)) return {};
        if (s.is_delta) {
            s.pdf *= k_;  // the weight k f / (k p) is the lobe's own
            return s;
        }
    } else {
        s = opaque_.sample(wo, u2, std::min((u1 - k_) / (1.0f - k_), 0x1.fffffep-1f));
        if (!(s.pdf > 0.0f)) return {};
    }
    // One-sample MIS over the non-delta lobes: the mixture pdf and the full f.
    s.pdf = pdf(wo, s.wi);
    if (!(s.pdf > 0.0f)) return {};
    s.weight = eval(wo, s.wi) / s.pdf;
    return s;
}

bool any_transmission(std::span<const Material> materials) noexcept {
    return std::any_of(materials.begin(), materials.end(),
                       [](const Material& m) { return m.has_transmission(); });
}

}  // namespace tripla
