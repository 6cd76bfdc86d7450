#pragma once
/// The glTF BSDF with KHR_materials_transmission (and _ior, _volume): the extension's mix
///   dielectric_brdf = fresnel_mix(ior, base = mix(diffuse_brdf, specular_btdf * baseColor,
///                                                 transmission), layer = specular_brdf)
///   f = mix(dielectric_brdf, metal_brdf, metallic)
/// regrouped, since it is linear in its parts, as
///   f = (1 - k) f_opaque + k f_glass,   k = transmission (1 - metallic),
/// where f_opaque is GltfBsdf (bsdf_gltf.h) with metallic' = metallic / (1 - k) (which
/// keeps its diffuse, dielectric and metal weights those of the extension), and f_glass is
/// the dielectric interface of shading/dielectric.h: F specular_brdf + (1 - F)
/// specular_btdf baseColor. One deliberate difference: f_glass uses the exact dielectric
/// Fresnel where the extension writes Schlick's, so that a ray leaving the glass sees total
/// internal reflection and the lobe conserves energy (Schlick's f0 from ior is the exact
/// value at normal incidence; the two differ by < 0.01 below 60 degrees for ior 1.5).
/// KHR_materials_specular does not modify f_glass.
///
/// Frame: as for every BSDF of the integrator, z is the shading normal turned towards wo;
/// `from_inside` (GltfMaterialParams) says that this side is the inside of a volume, so
/// the relative index towards -z is 1 / ior instead of ior. Thin-walled materials have air
/// on both sides (dielectric.h).
///
/// Sampling picks f_glass with probability k, else f_opaque, and weights with the mixture
/// pdf (one-sample MIS, Veach 1997 sec. 9.2.4); a smooth glass (roughness 0) is a delta
/// lobe, returned with is_delta and never by eval or pdf. Values only: thread safe.
///
/// A scene without transmission never runs this: render/render.cpp picks this BSDF only
/// when a material has transmission, and the integrator's transmission code is under
/// `if constexpr (bsdf_transmits<B>)`.
#include <algorithm>
#include <span>

#include "shading/bsdf_gltf.h"
#include "shading/dielectric.h"

namespace tripla {

class GltfTransmissionBsdf {
public:
    explicit GltfTransmissionBsdf(const GltfMaterialParams& p) noexcept;

    Spectrum eval(Vec3f wo, Vec3f wi) const noexcept;
    float pdf(Vec3f wo, Vec3f wi) const noexcept;
    BsdfSample sample(Vec3f wo, Vec2f u2, float u1) const noexcept;

    float glass_weight() const noexcept { return k_; }
    /// The two parts of the mixture, for the 8-lane kernels of shading/dielectric_lanes.h.
    const GltfBsdf& opaque() const noexcept { return opaque_; }
    const DielectricBsdf& glass() const noexcept { return glass_; }

private:
    static GltfMaterialParams opaque_params(const GltfMaterialParams& p, float k) noexcept;

    float k_;
    GltfBsdf opaque_;
    DielectricBsdf glass_;
};

static_assert(Bsdf<GltfTransmissionBsdf>);

/// True for BSDFs with a transmission lobe: the integrator then accepts directions on the
/// far side of the geometric surface and attenuates inside volumes.
template <class B>
inline constexpr bool bsdf_transmits = false;
template <>
inline constexpr bool bsdf_transmits<GltfTransmissionBsdf> = true;

/// True when some material transmits (KHR_materials_transmission with a non-zero factor).
bool any_transmission(std::span<const Material> materials) noexcept;

}  // namespace tripla
