#include "shading/dielectric_lanes.h"

namespace tripla {

namespace {

using namespace gltf_lanes;

[[gnu::always_inline]] inline __m256 zero8() noexcept { return _mm256_setzero_ps(); }
[[gnu::always_inline]] inline __m256 abs8(__m256 x) noexcept { return _mm256_andnot_ps(splat(-0.0f), x); }
[[gnu::always_inline]] inline __m256 neg8(__m256 x) noexcept { return _mm256_xor_ps(x, splat(-0.0f)); }
[[gnu::always_inline]] inline __m256 and8(__m256 a, __m256 b) noexcept { return _mm256_and_ps(a, b); }
[[gnu::always_inline]] inline __m256 or8(__m256 a, __m256 b) noexcept { return _mm256_or_ps(a, b); }
/// a & ~b.
[[gnu::always_inline]] inline __m256 and_not8(__m256 a, __m256 b) noexcept { return _mm256_andnot_ps(b, a); }
[[gnu::always_inline]] inline V8 select3(__m256 mask, const V8& a, const V8& b) noexcept {
    return {select(mask, a.x, b.x), select(mask, a.y, b.y), select(mask, a.z, b.z)};
}
[[gnu::always_inline]] inline V8 neg3(const V8& a) noexcept { return {neg8(a.x), neg8(a.y), neg8(a.z)}; }
/// s * a per channel (Spectrum's and Vec3's s * a.x order).
[[gnu::always_inline]] inline V8 scale3(__m256 s, const V8& a) noexcept { return {mul(s, a.x), mul(s, a.y), mul(s, a.z)}; }
[[gnu::always_inline]] inline V8 masked3(__m256 mask, const V8& a) noexcept {
    return {and8(mask, a.x), and8(mask, a.y), and8(mask, a.z)};
}
/// x != 0 with NaN true: the lanes where the scalar `x == 0.0f` test fails.
[[gnu::always_inline]] inline __m256 nonzero(__m256 x) noexcept { return _mm256_cmp_ps(x, zero8(), _CMP_NEQ_UQ); }

/// fresnel_dielectric on four lanes in double: clamp, the side's relative index, Snell's
/// sin^2, the two amplitude ratios; the lanes of total internal reflection in `tir`.
[[gnu::always_inline]] inline __m128 fresnel_x4(__m128 cos_i, __m128 eta, int& tir) noexcept {
    const __m256d one = _mm256_set1_pd(1.0), zero = _mm256_setzero_pd();
    // std::clamp(c, -1, 1): c < -1 ? -1 : 1 < c ? 1 : c, as MAXPD(-1, c) then MINPD(1, .).
    __m256d c = _mm256_min_pd(one, _mm256_max_pd(_mm256_set1_pd(-1.0), _mm256_cvtps_pd(cos_i)));
    __m256d e = _mm256_cvtps_pd(eta);
    const __m256d below = _mm256_cmp_pd(c, zero, _CMP_LT_OQ);
    e = _mm256_blendv_pd(e, _mm256_div_pd(one, e), below);
    c = _mm256_blendv_pd(c, _mm256_xor_pd(c, _mm256_set1_pd(-0.0)), below);
    const __m256d sin2_t = _mm256_div_pd(_mm256_sub_pd(one, _mm256_mul_pd(c, c)), _mm256_mul_pd(e, e));
    tir = _mm256_movemask_pd(_mm256_cmp_pd(sin2_t, one, _CMP_GE_OQ));
    const __m256d cos_t = _mm256_sqrt_pd(_mm256_sub_pd(one, sin2_t));
    const __m256d ec = _mm256_mul_pd(e, c), e_cos_t = _mm256_mul_pd(e, cos_t);
    const __m256d r_parallel = _mm256_div_pd(_mm256_sub_pd(ec, cos_t), _mm256_add_pd(ec, cos_t));
    const __m256d r_perpendicular = _mm256_div_pd(_mm256_sub_pd(c, e_cos_t), _mm256_add_pd(c, e_cos_t));
    return _mm256_cvtpd_ps(_mm256_mul_pd(_mm256_set1_pd(0.5), _mm256_add_pd(_mm256_mul_pd(r_parallel, r_parallel),
                                                                             _mm256_mul_pd(r_perpendicular, r_perpendicular))));
}

/// fresnel_dielectric(cos_i, eta) on each lane.
[[gnu::always_inline]] inline __m256 fresnel_dielectric_x8(__m256 cos_i, __m256 eta) noexcept {
    int tir_lo, tir_hi;
    const __m128 lo = fresnel_x4(_mm256_castps256_ps128(cos_i), _mm256_castps256_ps128(eta), tir_lo);
    const __m128 hi = fresnel_x4(_mm256_extractf128_ps(cos_i, 1), _mm256_extractf128_ps(eta, 1), tir_hi);
    const __m256 f = _mm256_insertf128_ps(_mm256_castps128_ps256(lo), hi, 1);
    return select(lanes_of(static_cast<unsigned>(tir_lo | tir_hi << 4)), splat(1.0f), f);
}

/// refract(w, n, eta, wt) of fresnel_dielectric.h; the returned mask is where it is true.
[[gnu::always_inline]] inline __m256 refract_x8(const V8& w, const V8& n, __m256 eta, V8& wt) noexcept {
    const __m256 one = splat(1.0f);
    const __m256 cos_i = dot(n, w);
    // std::max(0, x) = 0 < x ? x : 0, which MAXPS(x, 0) is (NaN and -0 give 0).
    const __m256 sin2_t = div(_mm256_max_ps(sub(one, mul(cos_i, cos_i)), zero8()), mul(eta, eta));
    const __m256 ok = _mm256_cmp_ps(sin2_t, one, _CMP_NGE_UQ);
    const __m256 cos_t = _mm256_sqrt_ps(sub(one, sin2_t));
    const __m256 s = sub(div(cos_i, eta), cos_t);
    wt = {add(div(neg8(w.x), eta), mul(s, n.x)), add(div(neg8(w.y), eta), mul(s, n.y)),
          add(div(neg8(w.z), eta), mul(s, n.z))};
    return ok;
}

/// ggx_lambda: +inf where cos^2 == 0, else t / (2 (1 + sqrt(1 + t))), t = alpha^2 (x^2 + y^2) / cos^2.
[[gnu::always_inline]] inline __m256 ggx_lambda_x8(const V8& w, __m256 alpha) noexcept {
    const __m256 one = splat(1.0f);
    const __m256 cos2 = mul(w.z, w.z);
    const __m256 t = div(mul(mul(alpha, alpha), add(mul(w.x, w.x), mul(w.y, w.y))), cos2);
    return select(_mm256_cmp_ps(cos2, zero8(), _CMP_EQ_OQ), splat(INFINITY),
                  div(t, mul(splat(2.0f), add(one, _mm256_sqrt_ps(add(one, t))))));
}

/// ggx_pdf_vndf(w, m, alpha): G1(w) max(w.m, 0) D(m) / w.z, 0 unless w.z > 0.
[[gnu::always_inline]] inline __m256 ggx_pdf_vndf_x8(const V8& w, const V8& m, __m256 alpha) noexcept {
    const __m256 above = gt(w.z, zero8());
    const __m256 g1 = div(splat(1.0f), add(splat(1.0f), ggx_lambda_x8(w, alpha)));
    return and8(above, div(mul(mul(g1, max0(dot(w, m))), ggx_d(m, alpha)), w.z));
}

/// The rows of a DielectricLanes in registers.
struct Glass {
    __m256 eta, alpha;
    V8 tint;
    __m256 smooth, thin;
};
[[gnu::always_inline]] inline Glass load_glass(const DielectricLanes& p) noexcept {
    return {_mm256_load_ps(p.eta),
            _mm256_load_ps(p.alpha),
            {_mm256_load_ps(p.tint[0]), _mm256_load_ps(p.tint[1]), _mm256_load_ps(p.tint[2])},
            lanes_of(p.smooth_lanes),
            lanes_of(p.thin_lanes)};
}

/// DielectricBsdf::half_vector's results: the microfacet normal, eta', whether wi is a
/// reflection, where the pair has a microfacet.
struct HalfVector {
    V8 wm;
    __m256 etap, reflect, valid;
};

[[gnu::always_inline]] inline HalfVector half_vector_x8(const Glass& g, const V8& wo, const V8& wi) noexcept {
    const __m256 zero = zero8(), one = splat(1.0f);
    const __m256 cos_o = wo.z, cos_i = wi.z;
    __m256 valid = and8(nonzero(cos_o), nonzero(cos_i));
    const __m256 o_above = gt(cos_o, zero);
    // (cos_o > 0) == (cos_i > 0).
    const __m256 reflect = _mm256_xor_ps(_mm256_xor_ps(o_above, gt(cos_i, zero)), _mm256_castsi256_ps(_mm256_set1_epi32(-1)));
    const __m256 thin_through = and_not8(g.thin, reflect);
    const __m256 refracts = and_not8(and_not8(_mm256_castsi256_ps(_mm256_set1_epi32(-1)), reflect), g.thin);
    const __m256 etap = select(refracts, select(o_above, g.eta, div(one, g.eta)), one);
    // wi as the microfacet sees it: mirrored for the thin sheet's transmission.
    const V8 wi_facing{wi.x, wi.y, select(thin_through, neg8(wi.z), wi.z)};
    const V8 sum = select3(refracts, V8{add(mul(etap, wi.x), wo.x), add(mul(etap, wi.y), wo.y), add(mul(etap, wi.z), wo.z)},
                           V8{add(wo.x, wi_facing.x), add(wo.y, wi_facing.y), add(wo.z, wi_facing.z)});
    const __m256 len2 = dot(sum, sum);
    valid = and8(valid, gt(len2, zero));
    const __m256 len = _mm256_sqrt_ps(len2);
    V8 wm{div(sum.x, len), div(sum.y, len), div(sum.z, len)};
    wm = select3(lt(wm.z, zero), neg3(wm), wm);
    // Walter 2007, sec. 5.3: a microfacet must face both directions from their sides.
    valid = and8(valid, gt(mul(dot(wm, wi_facing), wi_facing.z), zero));
    valid = and8(valid, gt(mul(dot(wm, wo), cos_o), zero));
    return {wm, etap, reflect, valid};
}

/// The Fresnel term at wo.wm: |wo.wm| for thin sheets.
[[gnu::always_inline]] inline __m256 glass_fresnel(const Glass& g, __m256 wo_m) noexcept {
    return fresnel_dielectric_x8(select(g.thin, abs8(wo_m), wo_m), g.eta);
}

/// DielectricBsdf::eval and pdf of (wo, wi) from one half vector.
[[gnu::always_inline]] inline void glass_eval_pdf(const Glass& g, const V8& wo, const V8& wi, V8& f_out,
                                                  __m256& pdf_out) noexcept {
    const __m256 one = splat(1.0f), four = splat(4.0f), zero = zero8();
    const HalfVector h = half_vector_x8(g, wo, wi);
    const __m256 ok = and_not8(h.valid, g.smooth);
    const __m256 cos_o = abs8(wo.z);
    const __m256 wo_m = dot(wo, h.wm);
    const __m256 f = glass_fresnel(g, wo_m);
    const __m256 one_minus_f = sub(one, f);
    const __m256 g2 = div(one, add(add(one, ggx_lambda_x8(wo, g.alpha)), ggx_lambda_x8(wi, g.alpha)));
    const __m256 dg = mul(ggx_d(h.wm, g.alpha), g2);
    const __m256 thin_through = and_not8(g.thin, h.reflect);
    const __m256 refracts = and_not8(and_not8(_mm256_castsi256_ps(_mm256_set1_epi32(-1)), h.reflect), g.thin);
    const __m256 wi_m = dot(wi, h.wm);
    const __m256 denom_root = add(wi_m, div(wo_m, h.etap));
    const __m256 denom = mul(denom_root, denom_root);
    const __m256 refract_ok = gt(denom, zero);

    // eval: f_r |cos_i| (Walter eq. 20); the thin sheet's tint (1 - F) lobe; Walter eq. 21
    // times |cos_i| over eta'^2 (dielectric.h).
    const __m256 v = div(mul(dg, f), mul(four, cos_o));
    const __m256 thin_v = div(mul(dg, one_minus_f), mul(four, cos_o));
    const __m256 ft = div(div(mul(mul(dg, one_minus_f), abs8(mul(wi_m, wo_m))), mul(cos_o, denom)), mul(h.etap, h.etap));
    const V8 transmitted = scale3(select(thin_through, thin_v, ft), g.tint);
    const __m256 t_ok = and8(ok, or8(thin_through, and8(refracts, refract_ok)));
    const V8 reflected{v, v, v};
    f_out = select3(h.reflect, masked3(ok, reflected), masked3(t_ok, transmitted));

    // pdf: Walter eqs. 14 and 17 with the visible-normal density from wo's side.
    const __m256 vndf = ggx_pdf_vndf_x8(select3(gt(wo.z, zero), wo, neg3(wo)), h.wm, g.alpha);
    const __m256 per_reflection = div(vndf, mul(four, abs8(wo_m)));
    const __m256 p_reflect = mul(per_reflection, f), p_thin = mul(per_reflection, one_minus_f);
    const __m256 p_refract = mul(div(mul(vndf, abs8(wi_m)), denom), one_minus_f);
    pdf_out = select(h.reflect, and8(ok, p_reflect), and8(t_ok, select(thin_through, p_thin, p_refract)));
}

/// DielectricBsdf::sample: its direction, weight, pdf and delta lanes; the mask is pdf > 0.
/// Only the lanes of `needed` are wanted: the rough or the smooth interface's work is
/// skipped when none of them has it (the selects drop the other lanes' values anyway).
[[gnu::always_inline]] inline __m256 glass_sample(const Glass& g, const V8& wo, __m256 ux, __m256 uy, __m256 u1,
                                                  __m256 needed, SampleLanes& out) noexcept {
    const __m256 zero = zero8(), one = splat(1.0f);
    const __m256 o_above = gt(wo.z, zero);
    const __m256 etap = select(o_above, g.eta, div(one, g.eta));

    V8 rough_wi{zero, zero, zero}, rough_weight{zero, zero, zero};
    __m256 rough_pdf = zero, rough_sampled = zero;
    if (_mm256_movemask_ps(and_not8(needed, g.smooth)) != 0) {
        // The rough interface: a visible normal from wo's side, reflection with probability F.
        const V8 wm = ggx_sample_vndf(select3(o_above, wo, neg3(wo)), g.alpha, ux, uy);
        const __m256 wo_m = dot(wo, wm);
        const __m256 f = glass_fresnel(g, wo_m);
        const __m256 twice = mul(splat(2.0f), wo_m);
        const V8 r{sub(mul(twice, wm.x), wo.x), sub(mul(twice, wm.y), wo.y), sub(mul(twice, wm.z), wo.z)};
        const __m256 r_ok = gt(mul(r.z, wo.z), zero);
        V8 t;
        __m256 t_ok = refract_x8(wo, select3(gt(wo_m, zero), wm, neg3(wm)), etap, t);
        t_ok = and8(t_ok, lt(mul(t.z, wo.z), zero));
        const __m256 pick_r = lt(u1, f);
        rough_wi = select3(pick_r, r, select3(g.thin, V8{r.x, r.y, neg8(r.z)}, t));
        const __m256 rough_ok = and8(nonzero(wo.z), select(or8(pick_r, g.thin), r_ok, t_ok));
        V8 rough_f;
        glass_eval_pdf(g, wo, rough_wi, rough_f, rough_pdf);
        rough_sampled = and8(rough_ok, gt(rough_pdf, zero));
        rough_weight = {div(rough_f.x, rough_pdf), div(rough_f.y, rough_pdf), div(rough_f.z, rough_pdf)};
    }

    V8 smooth_wi{zero, zero, zero}, smooth_weight{zero, zero, zero};
    __m256 smooth_pdf = zero, smooth_sampled = zero;
    if (_mm256_movemask_ps(and8(needed, g.smooth)) != 0) {
        // The smooth interface: the mirror with probability F, else straight through a thin
        // sheet or refracted with the radiance scaling.
        const __m256 fs = fresnel_dielectric_x8(select(g.thin, abs8(wo.z), wo.z), g.eta);
        const __m256 mirror = lt(u1, fs);
        V8 st;
        const V8 n{zero, zero, select(o_above, one, splat(-1.0f))};
        const __m256 st_ok = refract_x8(wo, n, etap, st);
        const __m256 etap2 = mul(etap, etap);
        smooth_wi = select3(mirror, V8{neg8(wo.x), neg8(wo.y), wo.z}, select3(g.thin, neg3(wo), st));
        const V8 through{div(g.tint.x, etap2), div(g.tint.y, etap2), div(g.tint.z, etap2)};
        smooth_weight = select3(mirror, V8{one, one, one}, select3(g.thin, g.tint, through));
        smooth_pdf = select(mirror, fs, sub(one, fs));
        const __m256 smooth_ok = and8(nonzero(wo.z), or8(or8(mirror, g.thin), st_ok));
        smooth_sampled = and8(smooth_ok, gt(smooth_pdf, zero));
    }

    const __m256 sampled = select(g.smooth, smooth_sampled, rough_sampled);
    out.wi = select3(g.smooth, smooth_wi, rough_wi);
    out.pdf = and8(sampled, select(g.smooth, smooth_pdf, rough_pdf));
    out.weight = select3(g.smooth, smooth_weight, rough_weight);
    out.delta = static_cast<unsigned>(_mm256_movemask_ps(and8(g.smooth, sampled)));
    return sampled;
}

/// GltfTransmissionBsdf's mixture: (1 - k) opaque + k glass, each part where the scalar
/// code adds it (k < 1, k > 0), to a zero start.
[[gnu::always_inline]] inline void mixture_eval_pdf(const Params& opaque, const Glass& g, __m256 k, const V8& wo,
                                                    const V8& wi, V8& f, __m256& pdf) noexcept {
    const __m256 zero = zero8(), one = splat(1.0f);
    const __m256 has_opaque = lt(k, one), has_glass = gt(k, zero);
    const __m256 one_minus_k = sub(one, k);
    // A part no lane adds is not evaluated (the selects below drop its values anyway): a
    // group of opaque lanes (k = 0) pays for no glass, a group of clear glass for no base.
    V8 fo{zero, zero, zero}, fg{zero, zero, zero};
    __m256 po = zero, pg = zero;
    if (_mm256_movemask_ps(has_opaque) != 0) {
        fo = base_eval(opaque, wo, wi);
        po = base_pdf(opaque, specular_probability(opaque, wo.z), wo, wi);
    }
    if (_mm256_movemask_ps(has_glass) != 0) glass_eval_pdf(g, wo, wi, fg, pg);
    const V8 fo_k = scale3(one_minus_k, fo), fg_k = scale3(k, fg);
    f = {select(has_opaque, add(zero, fo_k.x), zero), select(has_opaque, add(zero, fo_k.y), zero),
         select(has_opaque, add(zero, fo_k.z), zero)};
    f = {select(has_glass, add(f.x, fg_k.x), f.x), select(has_glass, add(f.y, fg_k.y), f.y),
         select(has_glass, add(f.z, fg_k.z), f.z)};
    pdf = select(has_opaque, add(zero, mul(one_minus_k, po)), zero);
    pdf = select(has_glass, add(pdf, mul(k, pg)), pdf);
}

/// GltfTransmissionBsdf::sample; the mask is pdf > 0.
[[gnu::always_inline]] inline __m256 mixture_sample(const GltfTransmissionLanes& p, const Params& opaque, const Glass& g,
                                                    __m256 k, const V8& wo, __m256 ux, __m256 uy, __m256 u1,
                                                    SampleLanes& out) noexcept {
    const __m256 zero = zero8(), one = splat(1.0f), below_one = splat(0x1.fffffep-1f);
    const __m256 pick_glass = lt(u1, k);
    // std::min(x, b) = b < x ? b : x, which MINPS(b, x) is.
    // Each lobe's sample only where some lane picks it (the selects drop the others).
    const int glass_picks = _mm256_movemask_ps(pick_glass);
    SampleLanes gs{{zero, zero, zero}, {zero, zero, zero}, zero};
    __m256 g_ok = zero;
    if (glass_picks != 0) g_ok = glass_sample(g, wo, ux, uy, _mm256_min_ps(below_one, div(u1, k)), pick_glass, gs);
    GltfSampleLanes os{{zero, zero, zero}, {zero, zero, zero}, zero};
    __m256 o_ok = zero;
    if (glass_picks != 0xff)
        o_ok = lanes_of(gltf_base_sample_x8(p.opaque, wo, ux, uy,
                                            _mm256_min_ps(below_one, div(sub(u1, k), sub(one, k))), os));
    const __m256 delta = and8(pick_glass, g.smooth);
    const V8 wi = select3(pick_glass, gs.wi, os.wi);
    const __m256 candidate = select(pick_glass, g_ok, o_ok);
    // One-sample MIS over the non-delta lobes: the mixture pdf and the full f.
    V8 f;
    __m256 pdf;
    mixture_eval_pdf(opaque, g, k, wo, wi, f, pdf);
    const __m256 mixed = and8(and_not8(candidate, delta), gt(pdf, zero));
    const __m256 delta_ok = and8(delta, g_ok);
    const __m256 sampled = or8(mixed, delta_ok);
    out.wi = wi;
    out.pdf = select(delta, and8(delta_ok, mul(gs.pdf, k)), and8(mixed, pdf));
    out.weight = select3(delta, gs.weight, V8{div(f.x, pdf), div(f.y, pdf), div(f.z, pdf)});
    out.delta = static_cast<unsigned>(_mm256_movemask_ps(delta_ok));
    return sampled;
}

}  // namespace

V8 dielectric_eval_x8(const DielectricLanes& params, const V8& wo, const V8& wi) noexcept {
    V8 f;
    __m256 pdf;
    glass_eval_pdf(load_glass(params), wo, wi, f, pdf);
    return f;
}

__m256 dielectric_pdf_x8(const DielectricLanes& params, const V8& wo, const V8& wi) noexcept {
    V8 f;
    __m256 pdf;
    glass_eval_pdf(load_glass(params), wo, wi, f, pdf);
    return pdf;
}

unsigned dielectric_sample_x8(const DielectricLanes& params, const V8& wo, __m256 ux, __m256 uy, __m256 u1,
                              SampleLanes& out) noexcept {
    const __m256 every_lane = _mm256_castsi256_ps(_mm256_set1_epi32(-1));
    return static_cast<unsigned>(_mm256_movemask_ps(glass_sample(load_glass(params), wo, ux, uy, u1, every_lane, out)));
}

V8 gltf_transmission_eval_x8(const GltfTransmissionLanes& params, const V8& wo, const V8& wi) noexcept {
    V8 f;
    __m256 pdf;
    mixture_eval_pdf(load(params.opaque), load_glass(params.glass), _mm256_load_ps(params.k), wo, wi, f, pdf);
    return f;
}

__m256 gltf_transmission_pdf_x8(const GltfTransmissionLanes& params, const V8& wo, const V8& wi) noexcept {
    V8 f;
    __m256 pdf;
    mixture_eval_pdf(load(params.opaque), load_glass(params.glass), _mm256_load_ps(params.k), wo, wi, f, pdf);
    return pdf;
}

unsigned gltf_transmission_sample_x8(const GltfTransmissionLanes& params, const V8& wo, __m256 ux, __m256 uy,
                                     __m256 u1, SampleLanes& out) noexcept {
    return static_cast<unsigned>(_mm256_movemask_ps(mixture_sample(
        params, load(params.opaque), load_glass(params.glass), _mm256_load_ps(params.k), wo, ux, uy, u1, out)));
}

void gltf_transmission_vertex_x8(const GltfTransmissionLanes& params, const Vec3Lanes& wo, const Vec3Lanes& light_wi,
                                 const float (&u)[3][8], GltfTransmissionVertexLanes& out) noexcept {
    const V8 o = load_rows(wo), light = load_rows(light_wi);
    const Params opaque = load(params.opaque);
    const Glass glass = load_glass(params.glass);
    const __m256 k = _mm256_load_ps(params.k);
    V8 f;
    __m256 pdf;
    mixture_eval_pdf(opaque, glass, k, o, light, f, pdf);
    store_rows(out.light_f, f);
    _mm256_store_ps(out.light_pdf, pdf);
    SampleLanes s;
    out.sampled = static_cast<unsigned>(_mm256_movemask_ps(
        mixture_sample(params, opaque, glass, k, o, _mm256_loadu_ps(u[0]), _mm256_loadu_ps(u[1]), _mm256_loadu_ps(u[2]), s)));
    out.delta = s.delta;
    store_rows(out.wi, s.wi);
    store_rows(out.weight, s.weight);
    _mm256_store_ps(out.pdf, s.pdf);
}

}  // namespace tripla
