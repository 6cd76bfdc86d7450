#pragma once
/// GltfBsdf's base lobes (shading/bsdf_gltf.h: the metallic-roughness BRDF of glTF 2.0
/// Appendix B with KHR_materials_specular, glTF's diffuse and the height-correlated GGX
/// masking, no clearcoat and no sheen) on 8 lanes of AVX, for the batched integrator's
/// shading groups: eval, pdf and sample with the directions, the draws and the lanes'
/// parameters as rows of 8 floats. Each lane makes the scalar functions' IEEE operations in
/// their order (GGX D, V and G1 of shading/ggx.h, Schlick's weight of shading/fresnel.h, the
/// VNDF sample of Heitz 2018 listing 1 with the concentric disk of sampling/warp_lanes.h,
/// std::min/max/clamp as MINPS/MAXPS with the operands in the order that keeps their NaN
/// rule, branches as selects), so each lane's results have GltfBsdf's bits
/// (tests/unit/shading/gltf_base_lanes_test.cpp). Lanes whose GltfBsdf is not base-only
/// (GltfBsdf::base_only) are not for these kernels. Thread safe (pure functions).
#include <immintrin.h>

#include "geom/lane_rows.h"
#include "sampling/warp_lanes.h"
#include "shading/bsdf_gltf.h"

namespace tripla {

/// The base lobes' parameters of 8 lanes (GltfBsdf::base_lobes) as rows.
struct alignas(32) GltfBaseLanes {
    float base[3][8] = {}, f0[3][8] = {};
    float metallic[8] = {}, specular[8] = {}, alpha[8] = {};
    unsigned specular_lanes = 0;  // bit l: lane l has a specular lobe
    unsigned diffuse_lanes = 0;   // bit l: lane l has a diffuse lobe

    void put(int l, const GltfBsdf::BaseLobes& b) noexcept {
        base[0][l] = b.base_color.r, base[1][l] = b.base_color.g, base[2][l] = b.base_color.b;
        f0[0][l] = b.dielectric_f0.r, f0[1][l] = b.dielectric_f0.g, f0[2][l] = b.dielectric_f0.b;
        metallic[l] = b.metallic, specular[l] = b.specular, alpha[l] = b.alpha;
        const unsigned bit = 1u << l;
        specular_lanes = b.has_specular ? specular_lanes | bit : specular_lanes & ~bit;
        diffuse_lanes = b.has_diffuse ? diffuse_lanes | bit : diffuse_lanes & ~bit;
    }
};

/// Three rows in registers: a direction or a colour of 8 lanes.
struct V8 {
    __m256 x, y, z;
};

namespace gltf_lanes {

[[gnu::always_inline]] inline __m256 splat(float v) noexcept { return _mm256_set1_ps(v); }
/// A Vec3Lanes (aligned rows) into registers and back.
[[gnu::always_inline]] inline V8 load_rows(const Vec3Lanes& v) noexcept {
    return {_mm256_load_ps(v.x), _mm256_load_ps(v.y), _mm256_load_ps(v.z)};
}
[[gnu::always_inline]] inline void store_rows(Vec3Lanes& to, const V8& v) noexcept {
    _mm256_store_ps(to.x, v.x);
    _mm256_store_ps(to.y, v.y);
    _mm256_store_ps(to.z, v.z);
}
[[gnu::always_inline]] inline __m256 add(__m256 a, __m256 b) noexcept { return _mm256_add_ps(a, b); }
[[gnu::always_inline]] inline __m256 sub(__m256 a, __m256 b) noexcept { return _mm256_sub_ps(a, b); }
[[gnu::always_inline]] inline __m256 mul(__m256 a, __m256 b) noexcept { return _mm256_mul_ps(a, b); }
[[gnu::always_inline]] inline __m256 div(__m256 a, __m256 b) noexcept { return _mm256_div_ps(a, b); }
[[gnu::always_inline]] inline __m256 gt(__m256 a, __m256 b) noexcept { return _mm256_cmp_ps(a, b, _CMP_GT_OQ); }
[[gnu::always_inline]] inline __m256 lt(__m256 a, __m256 b) noexcept { return _mm256_cmp_ps(a, b, _CMP_LT_OQ); }
/// mask ? a : b on each lane.
[[gnu::always_inline]] inline __m256 select(__m256 mask, __m256 a, __m256 b) noexcept {
    return _mm256_blendv_ps(b, a, mask);
}
/// All ones in the lanes whose bit is set.
[[gnu::always_inline]] inline __m256 lanes_of(unsigned bits) noexcept {
    return _mm256_castsi256_ps(_mm256_cmpgt_epi32(
        _mm256_and_si256(_mm256_set1_epi32(static_cast<int>(bits)), _mm256_setr_epi32(1, 2, 4, 8, 16, 32, 64, 128)),
        _mm256_setzero_si256()));
}
/// dot(a, b) in dot's order: a.x * b.x + a.y * b.y + a.z * b.z.
[[gnu::always_inline]] inline __m256 dot(const V8& a, const V8& b) noexcept {
    return add(add(mul(a.x, b.x), mul(a.y, b.y)), mul(a.z, b.z));
}
/// normalize: a / length(a), each component divided.
[[gnu::always_inline]] inline V8 normalize(const V8& a) noexcept {
    const __m256 len = _mm256_sqrt_ps(dot(a, a));
    return {div(a.x, len), div(a.y, len), div(a.z, len)};
}
/// Spectrum's max_component: m = r > g ? r : g, then m > b ? m : b (MAXPS(a, b) = a > b ? a : b).
[[gnu::always_inline]] inline __m256 max_component(const V8& c) noexcept {
    return _mm256_max_ps(_mm256_max_ps(c.x, c.y), c.z);
}
/// schlick_weight: m = 1 - std::min(|cos|, 1) (MINPS(1, a) = 1 < a ? 1 : a, std::min's rule),
/// then m^2 m^2 m.
[[gnu::always_inline]] inline __m256 schlick_weight(__m256 cos_theta) noexcept {
    const __m256 one = splat(1.0f);
    const __m256 magnitude = _mm256_andnot_ps(splat(-0.0f), cos_theta);
    const __m256 m = sub(one, _mm256_min_ps(one, magnitude));
    const __m256 m2 = mul(m, m);
    return mul(mul(m2, m2), m);
}
/// f0 + (f90 - f0) w per channel (Spectrum * float multiplies each channel by w).
[[gnu::always_inline]] inline V8 fresnel_mix(const V8& f0, __m256 f90, __m256 w) noexcept {
    return {add(f0.x, mul(w, sub(f90, f0.x))), add(f0.y, mul(w, sub(f90, f0.y))), add(f0.z, mul(w, sub(f90, f0.z)))};
}
/// std::max(x, 0) = x < 0 ? 0 : x, which MAXPS(0, x) is (NaN and -0 kept).
[[gnu::always_inline]] inline __m256 max0(__m256 x) noexcept { return _mm256_max_ps(_mm256_setzero_ps(), x); }

/// ggx_d(m, alpha): 1 / (pi alpha^2 e^2), e = (x^2 + y^2) / alpha^2 + z^2; 0 unless m.z > 0.
[[gnu::always_inline]] inline __m256 ggx_d(const V8& m, __m256 alpha) noexcept {
    const __m256 a2 = mul(alpha, alpha);
    const __m256 e = add(div(add(mul(m.x, m.x), mul(m.y, m.y)), a2), mul(m.z, m.z));
    const __m256 d = div(splat(1.0f), mul(mul(mul(splat(kPi), a2), e), e));
    return _mm256_and_ps(gt(m.z, _mm256_setzero_ps()), d);
}
/// ggx_g1(w, alpha): 1 / (1 + Lambda) for w.z > 0, else 0; Lambda = t / (2 (1 + sqrt(1 + t))),
/// t = alpha^2 (x^2 + y^2) / cos^2, +inf where cos^2 == 0.
[[gnu::always_inline]] inline __m256 ggx_g1(const V8& w, __m256 alpha) noexcept {
    const __m256 one = splat(1.0f), zero = _mm256_setzero_ps();
    const __m256 cos2 = mul(w.z, w.z);
    const __m256 t = div(mul(mul(alpha, alpha), add(mul(w.x, w.x), mul(w.y, w.y))), cos2);
    const __m256 lambda = select(_mm256_cmp_ps(cos2, zero, _CMP_EQ_OQ), splat(INFINITY),
                                 div(t, mul(splat(2.0f), add(one, _mm256_sqrt_ps(add(one, t))))));
    return _mm256_and_ps(gt(w.z, zero), div(one, add(one, lambda)));
}
/// ggx_visibility(wo, wi, alpha): 0.5 / (wi.z sqrt(wo.z^2 (1 - a2) + a2) + wo.z sqrt(wi.z^2 (1 - a2) + a2)),
/// 0 unless both are above the horizon.
[[gnu::always_inline]] inline __m256 ggx_visibility(const V8& wo, const V8& wi, __m256 alpha) noexcept {
    const __m256 zero = _mm256_setzero_ps();
    const __m256 a2 = mul(alpha, alpha);
    const __m256 one_minus_a2 = sub(splat(1.0f), a2);
    const __m256 lo = mul(wi.z, _mm256_sqrt_ps(add(mul(mul(wo.z, wo.z), one_minus_a2), a2)));
    const __m256 li = mul(wo.z, _mm256_sqrt_ps(add(mul(mul(wi.z, wi.z), one_minus_a2), a2)));
    const __m256 upper = _mm256_and_ps(gt(wo.z, zero), gt(wi.z, zero));
    return _mm256_and_ps(upper, div(splat(0.5f), add(lo, li)));
}

/// The rows of a GltfBaseLanes in registers.
struct Params {
    V8 base, f0;
    __m256 metallic, specular, alpha, has_specular, has_diffuse;
};
[[gnu::always_inline]] inline Params load(const GltfBaseLanes& p) noexcept {
    return {{_mm256_load_ps(p.base[0]), _mm256_load_ps(p.base[1]), _mm256_load_ps(p.base[2])},
            {_mm256_load_ps(p.f0[0]), _mm256_load_ps(p.f0[1]), _mm256_load_ps(p.f0[2])},
            _mm256_load_ps(p.metallic),
            _mm256_load_ps(p.specular),
            _mm256_load_ps(p.alpha),
            lanes_of(p.specular_lanes),
            lanes_of(p.diffuse_lanes)};
}

/// GltfBsdf::base_eval.
[[gnu::always_inline]] inline V8 base_eval(const Params& p, const V8& wo, const V8& wi) noexcept {
    const __m256 zero = _mm256_setzero_ps(), one = splat(1.0f), inv_pi = splat(kInvPi);
    const __m256 upper = _mm256_and_ps(gt(wo.z, zero), gt(wi.z, zero));
    // No specular lobe (and glTF's diffuse): base_color * (1/pi * wi.z).
    const __m256 cos_scale = mul(inv_pi, wi.z);
    const V8 lambert{mul(cos_scale, p.base.x), mul(cos_scale, p.base.y), mul(cos_scale, p.base.z)};
    const V8 h = normalize({add(wo.x, wi.x), add(wo.y, wi.y), add(wo.z, wi.z)});
    const __m256 w = schlick_weight(dot(wo, h));
    const __m256 spec = mul(ggx_visibility(wo, wi, p.alpha), ggx_d(h, p.alpha));
    const V8 f_dielectric = fresnel_mix(p.f0, p.specular, w);
    const V8 f_metal = fresnel_mix(p.base, one, w);
    const __m256 dielectric = sub(one, p.metallic);
    const __m256 diffuse_weight = mul(dielectric, sub(one, max_component(f_dielectric)));
    // (fresnel * spec + diffuse * diffuse_weight) * wi.z, fresnel = dielectric F_d + metallic F_m,
    // diffuse = base_color / pi.
    const auto channel = [&](__m256 fd, __m256 fm, __m256 base, __m256 lambert_f) {
        const __m256 fresnel = add(mul(dielectric, fd), mul(p.metallic, fm));
        const __m256 f = mul(add(mul(spec, fresnel), mul(diffuse_weight, mul(inv_pi, base))), wi.z);
        return _mm256_and_ps(upper, select(p.has_specular, f, lambert_f));
    };
    return {channel(f_dielectric.x, f_metal.x, p.base.x, lambert.x), channel(f_dielectric.y, f_metal.y, p.base.y, lambert.y),
            channel(f_dielectric.z, f_metal.z, p.base.z, lambert.z)};
}

/// GltfBsdf::specular_probability at wo's local z.
[[gnu::always_inline]] inline __m256 specular_probability(const Params& p, __m256 wo_z) noexcept {
    const __m256 zero = _mm256_setzero_ps(), one = splat(1.0f);
    const __m256 w = schlick_weight(wo_z);
    const __m256 f_dielectric = max_component(fresnel_mix(p.f0, p.specular, w));
    const __m256 f_metal = max_component(fresnel_mix(p.base, one, w));
    const __m256 dielectric = sub(one, p.metallic);
    const __m256 e_spec = add(mul(dielectric, f_dielectric), mul(p.metallic, f_metal));
    const __m256 e_diff = mul(mul(dielectric, sub(one, f_dielectric)), max_component(p.base));
    const __m256 total = add(e_spec, e_diff);
    const __m256 ratio = select(gt(total, zero), div(e_spec, total), splat(0.5f));
    // std::clamp(ratio, lo, hi): ratio < lo ? lo : hi < ratio ? hi : ratio.
    const __m256 clamped = _mm256_max_ps(splat(kGltfMinLobeProbability),
                                         _mm256_min_ps(splat(1.0f - kGltfMinLobeProbability), ratio));
    return _mm256_and_ps(p.has_specular, select(p.has_diffuse, clamped, one));
}

/// GltfBsdf::base_pdf, with p_spec = specular_probability(wo.z).
[[gnu::always_inline]] inline __m256 base_pdf(const Params& p, __m256 p_spec, const V8& wo, const V8& wi) noexcept {
    const __m256 zero = _mm256_setzero_ps(), one = splat(1.0f);
    const __m256 upper = _mm256_and_ps(gt(wo.z, zero), gt(wi.z, zero));
    // ggx_pdf_reflected: G1(wo) max(wo.m, 0) D(m) / wo.z / (4 wo.m), m = normalize(wo + wi),
    // 0 unless wo.m > 0.
    const V8 m = normalize({add(wo.x, wi.x), add(wo.y, wi.y), add(wo.z, wi.z)});
    const __m256 wo_dot_m = dot(wo, m);
    const __m256 vndf = div(mul(mul(ggx_g1(wo, p.alpha), max0(wo_dot_m)), ggx_d(m, p.alpha)), wo.z);
    const __m256 reflected = _mm256_and_ps(gt(wo_dot_m, zero), div(vndf, mul(splat(4.0f), wo_dot_m)));
    __m256 pdf = zero;
    pdf = select(gt(p_spec, zero), add(pdf, mul(p_spec, reflected)), pdf);
    pdf = select(lt(p_spec, one), add(pdf, mul(sub(one, p_spec), mul(max0(wi.z), splat(kInvPi)))), pdf);
    return _mm256_and_ps(upper, pdf);
}

/// ggx_sample_vndf(wo, alpha, (ux, uy)): Heitz 2018, listing 1, with the concentric disk.
[[gnu::always_inline]] inline V8 ggx_sample_vndf(const V8& wo, __m256 alpha, __m256 ux, __m256 uy) noexcept {
    const __m256 zero = _mm256_setzero_ps(), one = splat(1.0f);
    const V8 vh = normalize({mul(alpha, wo.x), mul(alpha, wo.y), wo.z});
    const __m256 lensq = add(mul(vh.x, vh.x), mul(vh.y, vh.y));
    const __m256 pole = _mm256_cmp_ps(lensq, zero, _CMP_GT_OQ);
    const __m256 len = _mm256_sqrt_ps(lensq);
    const V8 t1v{select(pole, div(_mm256_xor_ps(vh.y, splat(-0.0f)), len), one), select(pole, div(vh.x, len), zero),
                 select(pole, div(zero, len), zero)};
    // cross(vh, t1v).
    const V8 t2v{sub(mul(vh.y, t1v.z), mul(vh.z, t1v.y)), sub(mul(vh.z, t1v.x), mul(vh.x, t1v.z)),
                 sub(mul(vh.x, t1v.y), mul(vh.y, t1v.x))};
    __m256 dx, dy;
    sample_uniform_disk_concentric_x8(ux, uy, dx, dy);
    const __m256 t1 = dx;
    const __m256 s = mul(splat(0.5f), add(one, vh.z));
    const __m256 t2 = add(mul(sub(one, s), _mm256_sqrt_ps(max0(sub(one, mul(t1, t1))))), mul(s, dy));
    const __m256 lift = _mm256_sqrt_ps(max0(sub(sub(one, mul(t1, t1)), mul(t2, t2))));
    const V8 nh{add(add(mul(t1, t1v.x), mul(t2, t2v.x)), mul(lift, vh.x)),
                add(add(mul(t1, t1v.y), mul(t2, t2v.y)), mul(lift, vh.y)),
                add(add(mul(t1, t1v.z), mul(t2, t2v.z)), mul(lift, vh.z))};
    return normalize({mul(alpha, nh.x), mul(alpha, nh.y), max0(nh.z)});
}

}  // namespace gltf_lanes

/// For each lane l: f[l] = GltfBsdf::eval(wo[l], wi[l]) for a base-only GltfBsdf with lane l's
/// parameters (each channel a row).
[[gnu::always_inline]] inline V8 gltf_base_eval_x8(const GltfBaseLanes& params, const V8& wo, const V8& wi) noexcept {
    return gltf_lanes::base_eval(gltf_lanes::load(params), wo, wi);
}

/// For each lane l: GltfBsdf::pdf(wo[l], wi[l]) for a base-only GltfBsdf with lane l's
/// parameters.
[[gnu::always_inline]] inline __m256 gltf_base_pdf_x8(const GltfBaseLanes& params, const V8& wo, const V8& wi) noexcept {
    const gltf_lanes::Params p = gltf_lanes::load(params);
    return gltf_lanes::base_pdf(p, gltf_lanes::specular_probability(p, wo.z), wo, wi);
}

/// GltfBsdf::sample's results on rows.
struct GltfSampleLanes {
    V8 wi, weight;
    __m256 pdf;
};

/// For each lane l: GltfBsdf::sample(wo[l], {ux[l], uy[l]}, u_lobe[l]) for a base-only
/// GltfBsdf with lane l's parameters: out's lane l has the sample's wi, weight and pdf
/// where it is a sample (pdf > 0, the returned bit l); elsewhere pdf is 0 and the direction
/// and weight are values nothing should read.
[[gnu::always_inline]] inline unsigned gltf_base_sample_x8(const GltfBaseLanes& params, const V8& wo, __m256 ux,
                                                           __m256 uy, __m256 u_lobe, GltfSampleLanes& out) noexcept {
    using namespace gltf_lanes;
    const __m256 zero = _mm256_setzero_ps();
    const Params p = load(params);
    const __m256 p_spec = specular_probability(p, wo.z);
    V8 cosine;
    sample_cosine_hemisphere_x8(ux, uy, cosine.x, cosine.y, cosine.z);
    // The specular lobe where u_lobe < p_spec: wo reflected about a VNDF normal m,
    // 2 dot(wo, m) m - wo.
    const V8 m = ggx_sample_vndf(wo, p.alpha, ux, uy);
    const __m256 twice = mul(splat(2.0f), dot(wo, m));
    const V8 reflected{sub(mul(twice, m.x), wo.x), sub(mul(twice, m.y), wo.y), sub(mul(twice, m.z), wo.z)};
    const __m256 pick = _mm256_and_ps(p.has_specular, lt(u_lobe, p_spec));
    const V8 wi{select(pick, reflected.x, cosine.x), select(pick, reflected.y, cosine.y), select(pick, reflected.z, cosine.z)};
    const __m256 pdf = base_pdf(p, p_spec, wo, wi);
    const V8 f = base_eval(p, wo, wi);
    // Without a specular lobe: the cosine's pdf (base_pdf's bits there) and the weight exactly
    // base_color; else base_eval / pdf.
    const __m256 ok = _mm256_and_ps(_mm256_and_ps(gt(wo.z, zero), gt(wi.z, zero)), gt(pdf, zero));
    out.wi = wi;
    out.pdf = _mm256_and_ps(ok, pdf);
    out.weight = {select(p.has_specular, div(f.x, pdf), p.base.x), select(p.has_specular, div(f.y, pdf), p.base.y),
                  select(p.has_specular, div(f.z, pdf), p.base.z)};
    return static_cast<unsigned>(_mm256_movemask_ps(ok));
}

/// What a base-only glTF vertex of the batched integrator needs from its BSDF, as rows: the
/// light sample's f and pdf, and the BSDF sample.
struct alignas(32) GltfBaseVertexLanes {
    Vec3Lanes light_f;       // eval(wo, light_wi)
    float light_pdf[8] = {};  // pdf(wo, light_wi)
    Vec3Lanes wi, weight;    // sample(wo, (u[0], u[1]), u[2]): its direction and weight
    float pdf[8] = {};        // and its pdf (0: no sample)
    unsigned sampled = 0;    // bit l: lane l's sample has pdf > 0
};

/// For each lane l of a base-only GltfBsdf with lane l's parameters: out.light_f and
/// out.light_pdf its eval and pdf of (wo[l], light_wi[l]), and out's sample its
/// sample(wo[l], {u[0][l], u[1][l]}, u[2][l]) (gltf_base_sample_x8), all in the shading
/// frame. Compiled once (shading/gltf_base_lanes.cpp), not in every record's integrator.
void gltf_base_vertex_x8(const GltfBaseLanes& params, const Vec3Lanes& wo, const Vec3Lanes& light_wi,
                         const float (&u)[3][8], GltfBaseVertexLanes& out) noexcept;

}  // namespace tripla
