#pragma once
/// The GGX dielectric (shading/dielectric.h) and the glTF transmission mixture
/// (shading/bsdf_transmission.h) on 8 lanes of AVX, for the batched integrator's shading
/// groups: eval, pdf and sample with the directions, the draws and the lanes' parameters as
/// rows of 8 floats. Each lane makes the scalar functions' IEEE operations in their order
/// (the exact Fresnel in double as fresnel_dielectric.h evaluates it, four lanes per
/// register; Snell refraction; the generalised half vector of Walter et al. 2007, eq. 16,
/// with its back-facing tests; GGX D, Lambda and the visible-normal density of ggx.h; the
/// smooth delta lobe and the thin-walled mirror; the one-sample mixture with the opaque
/// base lobes of shading/gltf_base_lanes.h), branches as selects, so each lane's results
/// have the scalar classes' bits (tests/unit/shading/dielectric_lanes_test.cpp). Lanes whose
/// GltfTransmissionBsdf is not for the rows (gltf_transmission_on_rows) are not for these
/// kernels. Compiled once (shading/dielectric_lanes.cpp), not in every record's integrator.
/// Thread safe (pure functions).
#include "shading/bsdf_transmission.h"
#include "shading/gltf_base_lanes.h"

namespace tripla {

/// A DielectricBsdf's parameters of 8 lanes as rows.
struct alignas(32) DielectricLanes {
    float eta[8] = {}, alpha[8] = {}, tint[3][8] = {};
    unsigned smooth_lanes = 0;  // bit l: lane l is the smooth (delta) interface
    unsigned thin_lanes = 0;    // bit l: lane l is thin-walled

    void put(int l, const DielectricBsdf& d) noexcept {
        eta[l] = d.eta(), alpha[l] = d.alpha();
        tint[0][l] = d.transmission_tint().r, tint[1][l] = d.transmission_tint().g, tint[2][l] = d.transmission_tint().b;
        const unsigned bit = 1u << l;
        smooth_lanes = d.is_smooth() ? smooth_lanes | bit : smooth_lanes & ~bit;
        thin_lanes = d.is_thin_walled() ? thin_lanes | bit : thin_lanes & ~bit;
    }
};

/// True when the rows compute this BSDF: a glass weight that is a number, and an opaque
/// part of base lobes alone (GltfBsdf::base_only) unless the glass is all of it.
inline bool gltf_transmission_on_rows(const GltfTransmissionBsdf& b) noexcept {
    const float k = b.glass_weight();
    return k == k && (k >= 1.0f || b.opaque().base_only());
}

/// A GltfTransmissionBsdf's parameters of 8 lanes as rows: its glass weight k, its opaque
/// base lobes and its dielectric.
struct alignas(32) GltfTransmissionLanes {
    GltfBaseLanes opaque;
    DielectricLanes glass;
    float k[8] = {};

    void put(int l, const GltfTransmissionBsdf& b) noexcept {
        opaque.put(l, b.opaque().base_lobes());
        glass.put(l, b.glass());
        k[l] = b.glass_weight();
    }
};

/// A sample's results on rows: lane l's direction, weight and pdf where its bit of the
/// returned mask is set (pdf > 0); elsewhere pdf is 0 and the rest values nothing should
/// read. delta: bit l, lane l's sample is a delta lobe's (BsdfSample::is_delta).
struct SampleLanes {
    V8 wi, weight;
    __m256 pdf;
    unsigned delta = 0;
};

/// For each lane l: DielectricBsdf::eval(wo[l], wi[l]), pdf(wo[l], wi[l]) and
/// sample(wo[l], {ux[l], uy[l]}, u1[l]) of lane l's dielectric.
V8 dielectric_eval_x8(const DielectricLanes& params, const V8& wo, const V8& wi) noexcept;
__m256 dielectric_pdf_x8(const DielectricLanes& params, const V8& wo, const V8& wi) noexcept;
unsigned dielectric_sample_x8(const DielectricLanes& params, const V8& wo, __m256 ux, __m256 uy, __m256 u1,
                              SampleLanes& out) noexcept;

/// For each lane l: GltfTransmissionBsdf::eval, pdf and sample of lane l's parameters.
V8 gltf_transmission_eval_x8(const GltfTransmissionLanes& params, const V8& wo, const V8& wi) noexcept;
__m256 gltf_transmission_pdf_x8(const GltfTransmissionLanes& params, const V8& wo, const V8& wi) noexcept;
unsigned gltf_transmission_sample_x8(const GltfTransmissionLanes& params, const V8& wo, __m256 ux, __m256 uy,
                                     __m256 u1, SampleLanes& out) noexcept;

/// What a transmitting glTF vertex of the batched integrator needs from its BSDF, as rows
/// (GltfBaseVertexLanes' fields), and which lanes' samples are delta lobes.
struct alignas(32) GltfTransmissionVertexLanes : GltfBaseVertexLanes {
    unsigned delta = 0;  // bit l: lane l's sample is a delta lobe's
};

/// For each lane l of a GltfTransmissionBsdf with lane l's parameters: out.light_f and
/// out.light_pdf its eval and pdf of (wo[l], light_wi[l]), and out's sample its
/// sample(wo[l], {u[0][l], u[1][l]}, u[2][l]), all in the shading frame.
void gltf_transmission_vertex_x8(const GltfTransmissionLanes& params, const Vec3Lanes& wo, const Vec3Lanes& light_wi,
                                 const float (&u)[3][8], GltfTransmissionVertexLanes& out) noexcept;

}  // namespace tripla
