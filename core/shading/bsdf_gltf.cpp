#include "shading/bsdf_gltf.h"

#include "math/assert.h"
#include "shading/burley_diffuse.h"
#include "shading/cycles_layers.h"
#include "shading/sheen.h"

namespace tripla {

namespace {

/// shading/bsdf_gltf.h says why.
constexpr float kMinLobeProbability = kGltfMinLobeProbability;

Spectrum min1(Spectrum a) noexcept {
    return {std::min(a.r, 1.0f), std::min(a.g, 1.0f), std::min(a.b, 1.0f)};
}

}  // namespace

GltfMaterialParams resolve_material(const Material& m, std::span<const Texture> textures,
                                    TexCoord uv) noexcept {
    SurfaceUvs uvs;
    uvs.set.fill(uv);
    return resolve_material(m, textures, uvs);
}

GltfMaterialParams resolve_material(const Material& m, std::span<const Texture> textures,
                                    const SurfaceUvs& uvs, Rgba vertex_color) noexcept {
    GltfMaterialParams p;
    p.base_color = {m.base_color.x, m.base_color.y, m.base_color.z};
    p.alpha = m.alpha;
    p.metallic = m.metallic;
    p.roughness = m.roughness;
    p.specular = m.specular;
    p.specular_color = {m.specular_color.x, m.specular_color.y, m.specular_color.z};
    p.base_color *= Spectrum{vertex_color.r, vertex_color.g, vertex_color.b};
    p.alpha *= vertex_color.a;
    if (m.base_color_texture >= 0) {
        const TexCoord uv = uvs.at(m.base_color_mapping);
        const Rgba t = sample_texture(textures[static_cast<std::size_t>(m.base_color_texture)],
                                      uv.u, uv.v);
        p.base_color *= Spectrum{t.r, t.g, t.b};
        p.alpha *= t.a;
    }
    p.dielectric_f0 = m.dielectric_f0;
    p.ior = m.ior;
    p.thin_walled = m.thin_walled();
    p.burley_diffuse = m.diffuse_model == DiffuseModel::burley;
    p.separable_masking = m.specular_masking == SpecularMasking::separable;
    p.transmission = m.transmission;
    if (m.transmission_texture >= 0) {
        const TexCoord uv = uvs.at(m.transmission_mapping);
        p.transmission *= sample_texture(textures[static_cast<std::size_t>(m.transmission_texture)], uv.u, uv.v).r;
    }
    if (m.metallic_roughness_texture >= 0) {
        const TexCoord uv = uvs.at(m.metallic_roughness_mapping);
        const Rgba t = sample_texture(
            textures[static_cast<std::size_t>(m.metallic_roughness_texture)], uv.u, uv.v);
        p.metallic *= t.b;
        p.roughness *= t.g;
    }
    p.cycles_layers = m.layer_model == LayerModel::cycles;
    if (m.has_clearcoat()) {
        p.clearcoat = m.clearcoat;
        p.clearcoat_roughness = m.clearcoat_roughness;
        if (m.clearcoat_texture >= 0) {
            const TexCoord uv = uvs.at(m.clearcoat_mapping);
            p.clearcoat *= sample_texture(textures[static_cast<std::size_t>(m.clearcoat_texture)], uv.u, uv.v).r;
        }
        if (m.clearcoat_roughness_texture >= 0) {
            const TexCoord uv = uvs.at(m.clearcoat_roughness_mapping);
            p.clearcoat_roughness *=
                sample_texture(textures[static_cast<std::size_t>(m.clearcoat_roughness_texture)], uv.u, uv.v).g;
        }
    }
    if (m.has_sheen()) {
        p.sheen_color = {m.sheen_color.x, m.sheen_color.y, m.sheen_color.z};
        p.sheen_roughness = m.sheen_roughness;
        if (m.sheen_color_texture >= 0) {
            const TexCoord uv = uvs.at(m.sheen_color_mapping);
            const Rgba t = sample_texture(textures[static_cast<std::size_t>(m.sheen_color_texture)], uv.u, uv.v);
            p.sheen_color *= Spectrum{t.r, t.g, t.b};
        }
        if (m.sheen_roughness_texture >= 0) {
            const TexCoord uv = uvs.at(m.sheen_roughness_mapping);
            p.sheen_roughness *= sample_texture(textures[static_cast<std::size_t>(m.sheen_roughness_texture)], uv.u, uv.v).a;
        }
    }
    return p;
}

bool is_lambertian(const Material& m) noexcept {
    return m.metallic == 0.0f && m.specular == 0.0f && m.diffuse_model == DiffuseModel::gltf_lambert &&
           !m.has_clearcoat() && !m.has_sheen();
}

bool all_lambertian(std::span<const Material> materials) noexcept {
    return std::all_of(materials.begin(), materials.end(),
                       [](const Material& m) { return is_lambertian(m); });
}

GltfBsdf::GltfBsdf(const GltfMaterialParams& p) noexcept
    : base_color_(p.base_color),
      metallic_(std::clamp(p.metallic, 0.0f, 1.0f)),
      specular_(std::clamp(p.specular, 0.0f, 1.0f)),
      alpha_(ggx_alpha_from_roughness(p.roughness)),
      roughness_(std::clamp(p.roughness, 0.0f, 1.0f)),
      // KHR_materials_specular, "Implementation": the product with 0.04 is clamped
      // before the multiplication by specularFactor.
      dielectric_f0_(min1(p.dielectric_f0 * p.specular_color) * specular_),
      has_specular_(metallic_ > 0.0f || specular_ > 0.0f),
      has_diffuse_(metallic_ < 1.0f && max_component(p.base_color) > 0.0f),
      burley_(p.burley_diffuse) {
    // The factors' defaults (0) disable the layers; NaN disables them too.
    has_clearcoat_ = p.clearcoat > 0.0f;
    has_sheen_ = max_component(p.sheen_color) > 0.0f;
    cycles_layers_ = p.cycles_layers;
    separable_masking_ = p.separable_masking;
    if (has_clearcoat_) {
        clearcoat_ = std::min(p.clearcoat, 1.0f);
        coat_alpha_ = cycles_layers_ ? cycles_clearcoat_a2(p.clearcoat_roughness)
                                     : ggx_alpha_from_roughness(p.clearcoat_roughness);
        const Vec3f n = p.clearcoat_normal;
        coat_is_shading_frame_ = n.x == 0.0f && n.y == 0.0f && n.z > 0.0f;
        if (!coat_is_shading_frame_) {
            const float len2 = dot(n, n);
            if (len2 > 0.0f && std::isfinite(len2)) {
                coat_frame_ = Frame::from_z(n / std::sqrt(len2));
            } else {
                coat_is_shading_frame_ = true;
            }
        }
    }
    if (has_sheen_) {
        sheen_color_ = {std::max(p.sheen_color.r, 0.0f), std::max(p.sheen_color.g, 0.0f),
                        std::max(p.sheen_color.b, 0.0f)};
        sheen_max_ = max_component(sheen_color_);
        sheen_roughness_ = std::clamp(p.sheen_roughness, 0.0f, 1.0f);
        sheen_alpha_ = sheen_alpha_from_roughness(sheen_roughness_);
    }
}

float GltfBsdf::coat_weight(Vec3f wo_coat) const noexcept {
    // The extension's fresnel_coat: Schlick's Fresnel of ior 1.5 at |wo.nc|, not wo.h.
    if (cycles_layers_) return 0.25f * clearcoat_ * fresnel_dielectric(std::abs(wo_coat.z), 1.5f);
    return clearcoat_ * fresnel_schlick(0.04f, 1.0f, wo_coat.z);
}

float GltfBsdf::coat_eval_cos(Vec3f wo_coat, Vec3f wi_coat) const noexcept {
    if (!(wo_coat.z > 0.0f) || !(wi_coat.z > 0.0f)) return 0.0f;
    if (cycles_layers_) return 0.25f * clearcoat_ * cycles_clearcoat_eval_cos(wo_coat, wi_coat, coat_alpha_);
    const Vec3f h = normalize(wo_coat + wi_coat);
    return ggx_visibility(wo_coat, wi_coat, coat_alpha_) * ggx_d(h, coat_alpha_) * wi_coat.z;
}

float GltfBsdf::coat_pdf(Vec3f wo_coat, Vec3f wi_coat) const noexcept {
    return cycles_layers_ ? gtr1_pdf_reflected(wo_coat, wi_coat, coat_alpha_)
                          : ggx_pdf_reflected(wo_coat, wi_coat, coat_alpha_);
}

Spectrum GltfBsdf::eval(Vec3f wo, Vec3f wi) const noexcept {
    if (!has_clearcoat_ && !has_sheen_) return base_eval(wo, wi);
    if (!(wo.z > 0.0f) || !(wi.z > 0.0f)) return {};
    Spectrum f = base_eval(wo, wi);
    if (cycles_layers_) {
        if (has_sheen_) f += sheen_color_ * velvet_eval_cos(wo, wi, sheen_roughness_);
        if (has_clearcoat_) {
            const float c = coat_eval_cos(to_coat(wo), to_coat(wi));
            f += Spectrum{c, c, c};
        }
        return f;
    }
    if (has_sheen_) {
        const float scale = std::max(0.0f, 1.0f - sheen_max_ * std::max(sheen_directional_albedo(wo.z, sheen_roughness_),
                                                                         sheen_directional_albedo(wi.z, sheen_roughness_)));
        f = f * scale + sheen_color_ * (charlie_sheen_brdf(wo, wi, sheen_alpha_) * wi.z);
    }
    if (has_clearcoat_) {
        const Vec3f wo_c = to_coat(wo);
        const float w = coat_weight(wo_c);
        const float c = w * coat_eval_cos(wo_c, to_coat(wi));
        f = f * (1.0f - w) + Spectrum{c, c, c};
    }
    return f;
}

GltfBsdf::LobeProbabilities GltfBsdf::layer_probabilities(Vec3f wo) const noexcept {
    LobeProbabilities p;
    if (!has_clearcoat_ && !has_sheen_) return p;
    // Albedo estimates at wo: the coat's is its weight (its lobe reflects about all it
    // receives), the sheen's E (or, for the Velvet, half its colour), the base takes the rest.
    float coat = has_clearcoat_ ? coat_weight(to_coat(wo)) : 0.0f;
    float sheen = 0.0f;
    if (has_sheen_) {
        sheen = cycles_layers_ ? 0.5f * sheen_max_
                               : std::min(1.0f, sheen_max_ * sheen_directional_albedo(wo.z, sheen_roughness_));
    }
    float base = cycles_layers_ ? 1.0f : (1.0f - coat) * (1.0f - sheen);
    if (!cycles_layers_) sheen *= 1.0f - coat;
    if (has_clearcoat_) coat = std::max(coat, kMinLobeProbability);
    if (has_sheen_) sheen = std::max(sheen, kMinLobeProbability);
    base = std::max(base, kMinLobeProbability);
    const float total = coat + sheen + base;
    p.coat = coat / total;
    p.sheen = sheen / total;
    p.base = 1.0f - p.coat - p.sheen;
    return p;
}

float GltfBsdf::pdf(Vec3f wo, Vec3f wi) const noexcept {
    if (!has_clearcoat_ && !has_sheen_) return base_pdf(wo, wi);
    if (!(wo.z > 0.0f) || !(wi.z > 0.0f)) return 0.0f;
    const LobeProbabilities p = layer_probabilities(wo);
    float pdf = p.base * base_pdf(wo, wi);
    if (p.sheen > 0.0f) pdf += p.sheen * cosine_hemisphere_pdf(wi.z);
    if (p.coat > 0.0f) pdf += p.coat * coat_pdf(to_coat(wo), to_coat(wi));
    return pdf;
}

BsdfSample GltfBsdf::sample(Vec3f wo, Vec2f u2, float u1) const noexcept {
    if (!has_clearcoat_ && !has_sheen_) return base_sample(wo, u2, u1);
    BsdfSample s;
    if (!(wo.z > 0.0f)) return s;
    const LobeProbabilities p = layer_probabilities(wo);
    if (u1 < p.coat) {
        const Vec3f wo_c = to_coat(wo);
        if (!(wo_c.z > 0.0f)) return s;
        const Vec3f m = cycles_layers_ ? gtr1_sample_half_vector(coat_alpha_, u2) : ggx_sample_vndf(wo_c, coat_alpha_, u2);
        if (!(dot(wo_c, m) > 0.0f)) return s;
        s.wi = from_coat(reflect(wo_c, m));
    } else if (u1 < p.coat + p.sheen) {
        s.wi = sample_cosine_hemisphere(u2);
    } else {
        // The base's own lobe choice reads u1 rescaled to its share, so it stays uniform.
        const float u = std::clamp((u1 - p.coat - p.sheen) / p.base, 0.0f, 0x1.fffffep-1f);
        const BsdfSample b = base_sample(wo, u2, u);
        if (!(b.pdf > 0.0f)) return s;
        s.wi = b.wi;
    }
    if (!(s.wi.z > 0.0f)) return s;
    s.pdf = pdf(wo, s.wi);
    if (!(s.pdf > 0.0f)) {
        s.pdf = 0.0f;
        return s;
    }
    s.weight = eval(wo, s.wi) / s.pdf;
    return s;
}

Spectrum GltfBsdf::base_eval(Vec3f wo, Vec3f wi) const noexcept {
    if (!(wo.z > 0.0f) || !(wi.z > 0.0f)) return {};
    const Spectrum diffuse = base_color_ * kInvPi;
    // metallic 0, specular 0: F_d = 0; the same operations as LambertBsdf, bit for bit.
    if (!has_specular_ && !burley_) return base_color_ * (kInvPi * wi.z);

    const Vec3f h = normalize(wo + wi);
    const float w = schlick_weight(dot(wo, h));
    const float spec = (separable_masking_ ? ggx_visibility_separable(wo, wi, alpha_)
                                           : ggx_visibility(wo, wi, alpha_)) *
                       ggx_d(h, alpha_);
    const Spectrum f_dielectric_fresnel =
        dielectric_f0_ + (Spectrum{specular_, specular_, specular_} - dielectric_f0_) * w;
    const Spectrum f_metal_fresnel = base_color_ + (Spectrum{1, 1, 1} - base_color_) * w;
    const float dielectric = 1.0f - metallic_;
    // mix(dielectric_brdf, metal_brdf, metallic), grouped as specular + diffuse parts.
    const Spectrum fresnel = dielectric * f_dielectric_fresnel + metallic_ * f_metal_fresnel;
    // Appendix B weights the diffuse lobe by 1 - F; Cycles' Principled diffuse is Burley's
    // shape with no Fresnel weight (scene/shading_convention.h).
    const float diffuse_weight =
        dielectric * (burley_ ? burley_diffuse_factor(wo.z, wi.z, dot(wi, h), roughness_)
                              : 1.0f - max_component(f_dielectric_fresnel));
    return (fresnel * spec + diffuse * diffuse_weight) * wi.z;
}

float GltfBsdf::specular_probability(Vec3f wo) const noexcept {
    if (!has_specular_) return 0.0f;
    if (!has_diffuse_) return 1.0f;
    // Both Fresnel terms at the macro-normal (wo.h ~ wo.z) estimate how the energy splits
    // between the lobes; the diffuse lobe's albedo is about its weight times base colour.
    const float w = schlick_weight(wo.z);
    const float f_dielectric =
        max_component(dielectric_f0_ + (Spectrum{specular_, specular_, specular_} -
                                        dielectric_f0_) * w);
    const float f_metal =
        max_component(base_color_ + (Spectrum{1, 1, 1} - base_color_) * w);
    const float e_spec = (1.0f - metallic_) * f_dielectric + metallic_ * f_metal;
    const float e_diff =
        (1.0f - metallic_) * (1.0f - f_dielectric) * max_component(base_color_);
    const float total = e_spec + e_diff;
    const float p = total > 0.0f ? e_spec / total : 0.5f;
    return std::clamp(p, kMinLobeProbability, 1.0f - kMinLobeProbability);
}

float GltfBsdf::base_pdf(Vec3f wo, Vec3f wi) const noexcept {
    if (!(wo.z > 0.0f) || !(wi.z > 0.0f)) return 0.0f;
    const float p_spec = specular_probability(wo);
    float pdf = 0.0f;
    if (p_spec > 0.0f) pdf += p_spec * ggx_pdf_reflected(wo, wi, alpha_);
    if (p_spec < 1.0f) pdf += (1.0f - p_spec) * cosine_hemisphere_pdf(wi.z);
    return pdf;
}

BsdfSample GltfBsdf::base_sample(Vec3f wo, Vec2f u2, float u1) const noexcept {
    BsdfSample s;
    if (!(wo.z > 0.0f)) return s;
    if (!has_specular_ && !burley_) {
        // The Lambertian path: same as LambertBsdf, weight exactly base_color.
        s.wi = sample_cosine_hemisphere(u2);
        if (!(s.wi.z > 0.0f)) return s;
        s.pdf = cosine_hemisphere_pdf(s.wi.z);
        s.weight = base_color_;
        return s;
    }
    const float p_spec = specular_probability(wo);
    if (u1 < p_spec) {
        const Vec3f m = ggx_sample_vndf(wo, alpha_, u2);
        s.wi = reflect(wo, m);
    } else {
        s.wi = sample_cosine_hemisphere(u2);
    }
    if (!(s.wi.z > 0.0f)) return s;  // VNDF reflections can go below the horizon
    // One-sample MIS over the two lobes: the weight uses the mixture pdf, so that either
    // lobe's samples are correct wherever the other lobe is non-zero too (Veach 1997, §9.2.4).
    s.pdf = base_pdf(wo, s.wi);
    if (!(s.pdf > 0.0f)) {
        s.pdf = 0.0f;
        return s;
    }
    s.weight = base_eval(wo, s.wi) / s.pdf;
    return s;
}

}  // namespace tripla
