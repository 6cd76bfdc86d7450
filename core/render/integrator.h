#pragma once
/// Unidirectional path tracing with next-event estimation and multiple importance sampling
/// (Veach 1997, ch. 9, power heuristic with beta = 2) between BSDF sampling and light
/// sampling; Russian roulette from the fourth vertex on (render/russian_roulette.h: survival
/// probability the square root of the throughput's largest component, at least 5 %).
///
/// Emission is counted once: a light reached by BSDF sampling contributes with the MIS
/// weight of the BSDF strategy (in full at the camera vertex), and next-event estimation
/// adds the light strategy's share; punctual lights are delta lights, found only by NEE
/// (weight 1). The environment (render/env_map_light.h: a map or a constant) is a light
/// like the area lights: NEE samples it, and an escaping ray adds its radiance with the
/// BSDF strategy's MIS weight (in full at the camera vertex and after a specular bounce).
///
/// Templated on the record R (through Accel<R>) and the BSDF B (LambertBsdf when every
/// material is Lambertian, so such scenes never run specular code). One instance per
/// render; `radiance` is reentrant (each call gets its own sampler) and thread safe.
#include <oneapi/tbb/blocked_range.h>
#include <oneapi/tbb/parallel_for.h>

#include <cmath>
#include <cstdint>
#include <optional>
#include <vector>

#include "geom/spawn.h"
#include "math/frame.h"
#include "render/accel.h"
#include "render/alpha_cut_outs.h"
#include "render/light_sampler.h"
#include "render/normal_mapped_hit.h"
#include "render/phase_timer.h"
#include "render/shading_tables.h"
#include "render/render_options.h"
#include "render/russian_roulette.h"
#include "render/surface.h"
#include "sampling/sampler.h"
#include "shading/bsdf_gltf.h"
#include "shading/bsdf_transmission.h"

namespace tripla {

struct PathCounters {
    std::uint64_t camera_rays = 0;
    std::uint64_t bounce_rays = 0;
    std::uint64_t shadow_rays = 0;
    std::uint64_t nonfinite_samples = 0;  ///< paths dropped because their value was NaN/Inf
    PathCounters& operator+=(const PathCounters& o) noexcept {
        camera_rays += o.camera_rays;
        bounce_rays += o.bounce_rays;
        shadow_rays += o.shadow_rays;
        nonfinite_samples += o.nonfinite_samples;
        return *this;
    }
};

/// The first-hit data of the AOVs.
struct FirstHit {
    Spectrum albedo;
    Vec3f normal;
    float depth = INFINITY;
};

/// Power heuristic, beta = 2 (Veach 1997, eq. 9.13).
inline float power_heuristic(float pdf_a, float pdf_b) noexcept {
    const float a = pdf_a * pdf_a, b = pdf_b * pdf_b;
    return a > 0.0f ? a / (a + b) : 0.0f;
}

/// An escaped ray's environment radiance, MIS-weighted against next-event estimation's
/// environment samples (in full after a delta bounce or at the camera vertex, which passes
/// prev_delta); both integrators add it through this one function, so their bits agree.
inline void add_escaped_environment(const LightSampler& lights, Vec3f d, Spectrum throughput,
                                    bool prev_delta, float prev_bsdf_pdf, Spectrum& L) noexcept {
    const EnvironmentLight* env = lights.environment();
    if (!env) return;
    const Spectrum Le = env->eval(d);
    if (is_black(Le)) return;
    if (prev_delta) {
        L += throughput * Le;
    } else {
        L += throughput * Le * power_heuristic(prev_bsdf_pdf, lights.pdf_environment(d));
    }
}

/// Beer-Lambert transmittance exp(-sigma_a d) over distance d inside the material's volume,
/// sigma_a = -ln(attenuationColor) / attenuationDistance (KHR_materials_volume,
/// "Attenuation"); 1 for thin-walled materials and without attenuation. Both integrators
/// call this one function, so their bits agree.
inline Spectrum volume_transmittance(const Material& m, float distance) noexcept {
    if (m.thin_walled() || !std::isfinite(m.attenuation_distance)) return {1, 1, 1};
    const auto channel = [&](float c) {
        return c > 0.0f ? std::exp(std::log(c) / m.attenuation_distance * distance) : 0.0f;
    };
    return {channel(m.attenuation_color.x), channel(m.attenuation_color.y), channel(m.attenuation_color.z)};
}

/// The emission of a surface hit on `triangle` seen along -wo, MIS-weighted against
/// next-event estimation's sample of that triangle from the previous vertex (in full after a
/// delta bounce or at the camera vertex, which passes prev_delta); both integrators add it
/// through this one function, so their bits agree.
[[gnu::always_inline]] inline void add_hit_emission(const Scene& scene, const LightSampler& lights,
                                                    const Material& material, const SurfaceHit& sh,
                                                    std::uint32_t triangle, Vec3f wo, Spectrum throughput,
                                                    bool prev_delta, float prev_bsdf_pdf, Vec3f prev_p,
                                                    Vec3f prev_n, Spectrum& L) {
    const Spectrum emitted = emitted_radiance(scene, material, sh.uvs, sh.ng, wo);
    if (is_black(emitted)) return;
    if (prev_delta) {
        L += throughput * emitted;
    } else {
        const float light_pdf = lights.pdf_triangle(triangle, prev_p, prev_n, sh.point.p, sh.ng);
        L += throughput * emitted * power_heuristic(prev_bsdf_pdf, light_pdf);
    }
}

template <PackedRecord R, Bsdf B>
class PathIntegrator {
public:
    PathIntegrator(const Scene& scene, const Accel<R>& accel, const LightSampler& lights,
                   const RenderOptions& options)
        : scene_(scene), accel_(accel), lights_(lights), options_(options) {
        for (const Material& m : scene.materials)
            has_mask_ = has_mask_ || m.alpha_mode == AlphaMode::mask || m.alpha_mode == AlphaMode::blend;
        has_normal_maps_ = !scene.vertex_tangent.empty();
        constant_params_ = constant_material_params(scene);
        normals_ = triangle_normal_table(scene);
    }

    Spectrum radiance(Ray ray, SobolSampler& sampler, PathCounters& counters, FirstHit* first) const {
        PhaseTimer timer;
        return radiance(ray, sampler, counters, first, timer);
    }

    /// The same with every traced ray passed through `timer` (render/phase_timer.h).
    template <class Timer>
    Spectrum radiance(Ray ray, SobolSampler& sampler, PathCounters& counters, FirstHit* first, Timer& timer) const {
        Spectrum L{}, throughput{1, 1, 1};
        float prev_bsdf_pdf = 0.0f;
        bool prev_delta = true;  // the camera vertex: emission seen directly counts in full
        Vec3f prev_p{}, prev_n{};
        ++counters.camera_rays;
        // Mask cut-outs a ray may pass before it counts as stuck (each one is a surface).
        constexpr int max_pass_through = max_cut_outs_per_path;
        int pass_through = 0;
        for (std::uint32_t depth = 0;;) {
            TraceHit th;
            std::uint32_t tri = 0, instance = kNoInstance;
            if (!timer.trace([&] { return accel_.closest(ray, th, tri, instance); })) {
                add_escaped_environment(lights_, ray.d, throughput, prev_delta, prev_bsdf_pdf, L);
                break;
            }
            SurfaceHit sh = make_surface_hit(scene_, tri, instance, th.beta, th.gamma, normals_[tri]);
            const Material& material = *sh.material;
            GltfMaterialParams params = material_params_at(scene_, constant_params_, sh);
            const Vec3f ns_unmapped = sh.ns;
            const bool base_mapped = has_normal_maps_ && material.normal_texture >= 0;
            if (base_mapped) apply_normal_map(scene_, sh, th.beta, th.gamma);
            if (masked_out(material, params.alpha) || blended_out(material, params.alpha, ray.o, ray.d)) {
                if (++pass_through > max_pass_through) break;
                ray.o = offset_ray_origin_normalized(sh.point, sh.spawn_normal, ray.d);
                ray.t_min = 0.0f;
                ++counters.bounce_rays;
                continue;
            }
            const Vec3f wo = -normalize(ray.d);
            if constexpr (bsdf_transmits<B>) {
                // Arriving at the back of the winding is arriving from the inside of the
                // volume the mesh bounds (KHR_materials_volume): the segment just traced
                // ran through its medium, which absorbs by Beer-Lambert.
                params.from_inside = dot(sh.ng, wo) < 0.0f;
                if (params.from_inside) throughput *= volume_transmittance(material, th.t * length(ray.d));
            }
            const ShadingFrame sf = make_shading_frame(sh.ns, sh.ng, wo);
            if (params.clearcoat > 0.0f)
                params.clearcoat_normal =
                    clearcoat_normal_in_frame(scene_, sh, th.beta, th.gamma, ns_unmapped, sf, base_mapped);
            if (first && depth == 0) {
                first->albedo = params.base_color;
                first->normal = sf.frame.z;
                first->depth = th.t * length(ray.d);
            }
            add_hit_emission(scene_, lights_, material, sh, tri, wo, throughput, prev_delta, prev_bsdf_pdf, prev_p,
                             prev_n, L);
            if (++depth > options_.max_depth) break;

            const B bsdf(params);
            const Vec3f wo_local = sf.frame.to_local(wo);
            sample_lights(sh, sf, bsdf, wo_local, throughput, sampler, counters, L, timer);

            const Vec3f u = timer.sample([&] { return sampler.get_3d(); });
            const BsdfSample bs = bsdf.sample(wo_local, {u.x, u.y}, u.z);
            if (!(bs.pdf > 0.0f) || is_black(bs.weight)) break;
            const Vec3f wi = sf.frame.to_world(bs.wi);
            if constexpr (bsdf_transmits<B>) {
                if (!geometry_agrees_with_shading(sf, wi, bs.wi.z)) break;
            } else {
                if (!reflects_above_geometry(sf, wi)) break;
            }
            throughput *= bs.weight;
            prev_bsdf_pdf = bs.pdf;
            prev_delta = bs.is_delta;
            prev_p = sh.point.p;
            prev_n = sf.frame.z;  // what sample_lights passed the light sampler at this vertex
            if (russian_roulette_applies(depth)) {
                const float survive = russian_roulette_survival(throughput);
                if (timer.sample([&] { return sampler.get_1d(); }) >= survive) break;
                throughput = throughput / survive;
            }
            ray = Ray{offset_ray_origin_normalized(sh.point, sh.spawn_normal, wi), 0.0f, wi, INFINITY};
            ++counters.bounce_rays;
        }
        if (!is_finite(L)) {
            ++counters.nonfinite_samples;
            return {};
        }
        return L;
    }

private:

    /// Next-event estimation: one light sample, MIS-weighted against the BSDF strategy
    /// unless the light is a delta light.
    template <class Timer>
    void sample_lights(const SurfaceHit& sh, const ShadingFrame& sf, const B& bsdf, Vec3f wo_local,
                       Spectrum throughput, SobolSampler& sampler, PathCounters& counters,
                       Spectrum& L, Timer& timer) const {
        // Both draws are made whether or not there are lights, so the sampler's dimensions
        // line up for every path.
        const Vec2f u_select = timer.sample([&] { return sampler.get_2d(); });
        const Vec2f u_point = timer.sample([&] { return sampler.get_2d(); });
        LightSample ls;
        if (lights_.empty() || !lights_.sample(sh.point.p, sf.frame.z, u_select, u_point, ls)) return;
        const Vec3f wi_local = sf.frame.to_local(ls.wi);
        if constexpr (bsdf_transmits<B>) {
            if (!geometry_agrees_with_shading(sf, ls.wi, wi_local.z)) return;
        } else {
            if (!reflects_above_geometry(sf, ls.wi)) return;
        }
        const Spectrum f = bsdf.eval(wo_local, wi_local);
        if (is_black(f)) return;
        ++counters.shadow_rays;
        if (!visible(sh, ls, timer)) return;
        if (ls.delta) {
            L += throughput * f * ls.radiance / ls.pdf;
        } else {
            const float w = power_heuristic(ls.pdf, bsdf.pdf(wo_local, wi_local));
            L += throughput * f * ls.radiance * (w / ls.pdf);
        }
    }

    /// The shadow ray from the hit to the light sample: both ends offset off their
    /// surfaces, so neither the receiver nor the emitter can block it.
    template <class Timer>
    bool visible(const SurfaceHit& sh, const LightSample& ls, Timer& timer) const noexcept {
        Ray shadow;
        shadow.o = offset_ray_origin_normalized(sh.point, sh.spawn_normal, ls.wi);
        shadow.t_min = 0.0f;
        if (std::isinf(ls.distance)) {
            shadow.d = ls.wi;
            shadow.t_max = INFINITY;
        } else {
            const Vec3f target =
                ls.delta ? ls.point : offset_ray_origin_normalized(ls.light_point, ls.point_spawn_normal, -ls.wi);
            shadow.d = target - shadow.o;
            shadow.t_max = 1.0f;  // the segment: t is in units of |d|
        }
        if (!has_mask_) return !timer.trace([&] { return accel_.occluded(shadow); });
        // Alpha MASK and BLEND: walk the hits along the segment and pass the cut-away ones
        // (render/alpha_cut_outs.h).
        return visible_past_cut_outs(scene_, accel_, normals_, shadow, timer);
    }

    const Scene& scene_;
    const Accel<R>& accel_;
    const LightSampler& lights_;
    const RenderOptions& options_;
    bool has_mask_ = false;
    bool has_normal_maps_ = false;  ///< the scene stores tangents (scene/scene.h)
    std::vector<TriangleNormals> normals_;  ///< per scene triangle (render/surface.h)
    /// Per material: its parameters when they are the same at every point (see above).
    std::vector<std::optional<GltfMaterialParams>> constant_params_;
};

}  // namespace tripla
