#pragma once
/// The glTF 2.0 metallic-roughness BRDF (glTF 2.0 specification, Appendix B) with
/// KHR_materials_specular, and the Lambertian BRDF it reduces to, in a shading frame
/// (z = shading normal; wo and wi unit length, pointing away from the surface; see
/// math/frame.h for building the frame from the hit).
///
/// The model, from Appendix B.3 ("complete model") and the KHR_materials_specular
/// specification ("Implementation"), with w = (1 - |wo.h|)^5 and h the half vector:
///   specular_brdf   = V_GGX(alpha = roughness^2) D_GGX(alpha)
///   dielectric F    = f0_d + (s - f0_d) w,    f0_d = min(f0 specular_color, 1) s
///   dielectric_brdf = F_d specular_brdf + (1 - max_component(F_d)) base_color / pi
///   metal_brdf      = (base_color + (1 - base_color) w) specular_brdf
///   f               = mix(dielectric_brdf, metal_brdf, metallic)
/// where f0 = ((ior - 1) / (ior + 1))^2 (KHR_materials_ior; 0.04 for the default 1.5) and
/// s is specularFactor (1 and specular_color 1 without the extension, which gives
/// the core spec's f0 = 0.04, f90 = 1). This is the normative mix of Appendix B.3.5, not
/// its "implementation" rewrite (1 - F) c_diff / pi, which differs for 0 < metallic < 1.
///
/// Energy: the metal lobe and the Lambertian case conserve energy; the Fresnel mix of the
/// dielectric lobe does not at grazing wo (the diffuse weight 1 - F(wo.h) is evaluated per
/// wi, not per wo), and a white dielectric reflects more than it receives there. That is
/// the specified model. Measured white-furnace albedo (2e5 samples): <= 1 for every
/// metallic/roughness at cos(theta_o) >= 0.75, 1.0011 at cos 0.7 (metallic 0, roughness
/// 0.3), 1.55 at cos 0.1 and 1.83 at cos 0.02 (roughness 0) —
/// tests/unit/shading/bsdf_furnace_sweep_test.cpp and bsdf_gltf_test.cpp.
///
/// Reflection only: eval and pdf are 0 unless wo.z > 0 and wi.z > 0, and sample fails
/// (pdf 0) for wo.z <= 0. No lobe is a delta: alpha >= kGgxMinAlpha (ggx.h).
/// Contract for the parameters: base_color and specular_color >= 0, metallic, roughness
/// and specular in [0, 1] (the constructor clamps the three scalars). Values only: thread
/// safe.
///
/// Layers (KHR_materials_sheen, then KHR_materials_clearcoat on top, as the extensions order
/// them), with `base` the BRDF above:
///   sheen:     f = sheenColor sheen_brdf + base min(1 - max3(sheenColor) E(n.wo),
///                                                   1 - max3(sheenColor) E(n.wi))
///              (shading/sheen.h: the Charlie lobe and its directional albedo E; the scaling
///              is clamped at 0 where E > 1, at grazing views of sheen roughness < 0.2)
///   clearcoat: f = mix(f, clearcoat_brdf, clearcoat Fc),  Fc = 0.04 + 0.96 (1 - |wo.nc|)^5,
///              clearcoat_brdf = V_GGX D_GGX(alpha = clearcoatRoughness^2) about the coat
///              normal nc (GltfMaterialParams::clearcoat_normal),
/// each lobe times the cosine against its own normal. Under --shading cycles the layers are
/// those of shading/cycles_layers.h instead, added to the base. A factor of 0 (no sheen
/// colour, no clearcoat) leaves the base's code path exactly as without the extensions.
/// Sampling picks the coat (VNDF about nc, or GTR1), the sheen (cosine) or the base by
/// estimates of their albedos at wo, each at least kMinLobeProbability, and weights with the
/// mixture pdf. With transmission (bsdf_transmission.h) the layers cover the opaque part.
/// Not done: the coat does not dim the emission beneath it (the extension's
/// coated_emission), as light sampling would have to do the same.
///
/// "A scene whose materials are all Lambertian never runs specular code": LambertBsdf has
/// the same interface and no specular code; the integrator picks it once per render when
/// `all_lambertian(scene.materials)` holds (template parameter satisfying `Bsdf`).
/// GltfBsdf also takes the Lambertian path per hit for a material without a specular lobe.
#include <algorithm>
#include <cmath>
#include <concepts>
#include <span>
#include <vector>

#include "color/spectrum.h"
#include "math/frame.h"
#include "math/vec.h"
#include "math/vec2.h"
#include "sampling/warp.h"
#include "scene/material.h"
#include "scene/mesh.h"
#include "scene/texture.h"
#include "scene/texture_mapping.h"
#include "shading/fresnel.h"
#include "shading/ggx.h"

namespace tripla {

/// Floor on the probability of each of GltfBsdf's lobes when more than one exists. The lobe
/// weights are estimates at the macro-normal; they can be 0 where the lobe is not (a black
/// metal at normal incidence still reflects at grazing half vectors), and a lobe with
/// probability 0 is never sampled, which would bias the estimate. 0.05 costs at most 5% of
/// the samples of the more important lobe.
inline constexpr float kGltfMinLobeProbability = 0.05f;

struct BsdfSample {
    Vec3f wi{0, 0, 1};
    Spectrum weight{};  // f(wo, wi) cos(theta_i) / pdf; 0 when pdf == 0
    float pdf = 0;      // solid angle; 0 means "no sample" (end the path)
    bool is_delta = false;
};

/// A material's parameters at one surface point (textures applied), as the BSDF reads
/// them.
struct GltfMaterialParams {
    Spectrum base_color{1, 1, 1};
    float alpha = 1;  // coverage (baseColor alpha); the BSDF ignores it, the integrator's
                      // alpha MASK test reads it
    float metallic = 1;
    float roughness = 1;
    float specular = 1;
    Spectrum specular_color{1, 1, 1};
    /// ((ior - 1) / (ior + 1))^2 of KHR_materials_ior (0.04 for the default 1.5).
    float dielectric_f0 = 0.04f;
    /// KHR_materials_transmission / ior / volume, read by GltfTransmissionBsdf only
    /// (shading/bsdf_transmission.h).
    float transmission = 0;
    float ior = 1.5f;
    bool thin_walled = true;
    /// Material::diffuse_model == burley (--shading cycles): the dielectric diffuse lobe is
    /// Burley's, not weighted by 1 - F (shading/burley_diffuse.h), instead of Appendix B's.
    bool burley_diffuse = false;
    /// Material::specular_masking == separable (--shading cycles): the base's GGX lobe
    /// masks with G1(o) G1(i) (shading/ggx.h, ggx_visibility_separable) instead of glTF's
    /// height-correlated term.
    bool separable_masking = false;
    /// KHR_materials_clearcoat: the coat's weight (0: no coat) and roughness, and its normal
    /// in the shading frame, set by the integrator (z: the coat follows the shading normal).
    float clearcoat = 0;
    float clearcoat_roughness = 0;
    Vec3f clearcoat_normal{0, 0, 1};
    /// KHR_materials_sheen: the sheen colour (black: no sheen) and roughness.
    Spectrum sheen_color{0, 0, 0};
    float sheen_roughness = 0;
    /// Material::layer_model == cycles: the layers of shading/cycles_layers.h.
    bool cycles_layers = false;
    /// Set by the integrator for transmitting BSDFs: wo arrives from inside the volume
    /// (the back of the winding), so the frame's +z side is the medium, not the outside.
    bool from_inside = false;
};

/// The material's factors times its textures at uv (glTF 2.0 §3.9.2: base colour RGBA
/// multiplies baseColorTexture, metallic multiplies the texture's B channel, roughness its
/// G channel). `textures` is Scene::textures; uv is ignored for untextured materials.
GltfMaterialParams resolve_material(const Material& m, std::span<const Texture> textures,
                                    TexCoord uv) noexcept;
/// The same where each texture reads its own uv set through its TextureMapping
/// (KHR_texture_transform), and COLOR_0 multiplies base colour and alpha (glTF 2.0
/// sec. 3.9.2). The TexCoord overload reads `uv` for every set, with white vertex colour.
GltfMaterialParams resolve_material(const Material& m, std::span<const Texture> textures,
                                    const SurfaceUvs& uvs, Rgba vertex_color = {1, 1, 1, 1}) noexcept;

/// True when the material has no specular lobe at any point: metallic factor 0 (the
/// texture only scales it) and specularFactor 0, and its diffuse is glTF's. Such a
/// material is Lambertian.
bool is_lambertian(const Material& m) noexcept;
bool all_lambertian(std::span<const Material> materials) noexcept;

/// What the integrator needs from a BSDF; both classes below satisfy it.
template <class B>
concept Bsdf = requires(const B& b, Vec3f w, Vec2f u2, float u1, const GltfMaterialParams& p) {
    { B(p) };
    { b.eval(w, w) } -> std::same_as<Spectrum>;
    { b.sample(w, u2, u1) } -> std::same_as<BsdfSample>;
    { b.pdf(w, w) } -> std::same_as<float>;
};

/// f = base_color / pi (glTF 2.0 Appendix B.3.3 diffuse_brdf), cosine-sampled.
class LambertBsdf {
public:
    explicit LambertBsdf(Spectrum reflectance) noexcept : reflectance_(reflectance) {}
    /// Uses base_color only: a Lambertian material has metallic 0 and specular 0.
    explicit LambertBsdf(const GltfMaterialParams& p) noexcept : reflectance_(p.base_color) {}

    Spectrum eval(Vec3f wo, Vec3f wi) const noexcept {
        if (!(wo.z > 0.0f) || !(wi.z > 0.0f)) return {};
        return reflectance_ * (kInvPi * wi.z);
    }
    float pdf(Vec3f wo, Vec3f wi) const noexcept {
        if (!(wo.z > 0.0f) || !(wi.z > 0.0f)) return 0.0f;
        return cosine_hemisphere_pdf(wi.z);
    }
    /// u1 is unused (one lobe). The weight is exactly the reflectance: f cos / pdf cancels
    /// analytically, so a white Lambertian furnace is 1 in every sample.
    BsdfSample sample(Vec3f wo, Vec2f u2, float /*u1*/) const noexcept {
        BsdfSample s;
        if (!(wo.z > 0.0f)) return s;
        s.wi = sample_cosine_hemisphere(u2);
        if (!(s.wi.z > 0.0f)) return s;  // the disk's rim: a zero-measure set
        s.pdf = cosine_hemisphere_pdf(s.wi.z);
        s.weight = reflectance_;
        return s;
    }
    Spectrum reflectance() const noexcept { return reflectance_; }

private:
    Spectrum reflectance_;
};

class GltfBsdf {
public:
    explicit GltfBsdf(const GltfMaterialParams& p) noexcept;

    Spectrum eval(Vec3f wo, Vec3f wi) const noexcept;
    float pdf(Vec3f wo, Vec3f wi) const noexcept;
    /// u2 drives the direction (VNDF or cosine), u1 the lobe choice.
    BsdfSample sample(Vec3f wo, Vec2f u2, float u1) const noexcept;

    bool has_specular() const noexcept { return has_specular_; }
    bool has_layers() const noexcept { return has_clearcoat_ || has_sheen_; }
    bool has_diffuse() const noexcept { return has_diffuse_; }
    float alpha() const noexcept { return alpha_; }
    /// Probability that sample() picks the specular lobe for this wo (wo.z > 0).
    float specular_probability(Vec3f wo) const noexcept;

    /// Probabilities of sampling the coat, the sheen and the base for this wo (wo.z > 0);
    /// they sum to 1, and a lobe the material lacks gets 0.
    struct LobeProbabilities {
        float coat = 0, sheen = 0, base = 1;
    };
    LobeProbabilities layer_probabilities(Vec3f wo) const noexcept;

    /// True when the BSDF is its base lobes alone with glTF's diffuse and height-correlated
    /// masking (no clearcoat, no sheen, no --shading cycles terms): what the 8-lane kernels of
    /// shading/gltf_base_lanes.h compute.
    bool base_only() const noexcept {
        return !has_clearcoat_ && !has_sheen_ && !burley_ && !separable_masking_;
    }
    /// The base lobes' parameters as the constructor resolved them (clamped, alpha from the
    /// roughness), for shading/gltf_base_lanes.h.
    struct BaseLobes {
        Spectrum base_color, dielectric_f0;
        float metallic, specular, alpha;
        bool has_specular, has_diffuse;
    };
    BaseLobes base_lobes() const noexcept {
        return {base_color_, dielectric_f0_, metallic_, specular_, alpha_, has_specular_, has_diffuse_};
    }

private:
    // The metallic-roughness BRDF without layers (the class's whole BSDF when it has none).
    Spectrum base_eval(Vec3f wo, Vec3f wi) const noexcept;
    float base_pdf(Vec3f wo, Vec3f wi) const noexcept;
    BsdfSample base_sample(Vec3f wo, Vec2f u2, float u1) const noexcept;
    Vec3f to_coat(Vec3f w) const noexcept { return coat_is_shading_frame_ ? w : coat_frame_.to_local(w); }
    Vec3f from_coat(Vec3f w) const noexcept { return coat_is_shading_frame_ ? w : coat_frame_.to_world(w); }
    float coat_weight(Vec3f wo_coat) const noexcept;
    float coat_eval_cos(Vec3f wo_coat, Vec3f wi_coat) const noexcept;
    float coat_pdf(Vec3f wo_coat, Vec3f wi_coat) const noexcept;

    Spectrum base_color_;
    float metallic_;
    float specular_;
    float alpha_;
    float roughness_;  // perceptual, for Burley's F_D90
    Spectrum dielectric_f0_;
    bool has_specular_;
    bool has_diffuse_;
    bool burley_;
    bool separable_masking_ = false;
    bool has_clearcoat_ = false;
    bool has_sheen_ = false;
    bool cycles_layers_ = false;
    bool coat_is_shading_frame_ = true;
    float clearcoat_ = 0;
    float coat_alpha_ = 1;  // GGX alpha, or GTR1's alpha^2 under cycles_layers_
    Frame coat_frame_;
    Spectrum sheen_color_{};
    float sheen_max_ = 0;
    float sheen_alpha_ = 1;      // Charlie's a
    float sheen_roughness_ = 0;  // the table's (perceptual) roughness, or Velvet's sigma
};

static_assert(Bsdf<LambertBsdf>);
static_assert(Bsdf<GltfBsdf>);

}  // namespace tripla
