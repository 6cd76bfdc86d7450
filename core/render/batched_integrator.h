#pragma once
/// The batched (stream) form of the path integrator (render/integrator.h), templated like it
/// on the record R and the BSDF B (LambertBsdf, GltfBsdf or GltfTransmissionBsdf), for every
/// scene, alpha MASK and BLEND and normal maps included (render/integrator_choice.h says
/// where `auto` picks it). Each thread keeps a stream of paths from its tile and runs
/// them a bounce at a time, stage by stage: refill the stream from the tile's next (pixel,
/// sample)s and make their camera rays; trace every path's ray (trace_batch); end the paths
/// that missed (environment); shade the hits in groups of 8 lanes (surface data with the
/// normal map applied, apply_normal_maps; a hit cut away by its alpha is not shaded, its
/// path stays in the stream with its ray continued past the hit, pass_cut_outs; emission,
/// next-event estimation, BSDF sample, Russian roulette); trace the shadow rays of all
/// groups as one occlusion batch (occluded_batch), walk the blocked ones again through alpha
/// cut-outs as the per-path loop does (walk_blocked_shadows), and add what they let through;
/// hand finished paths to the film in the tile's (pixel, sample) order; compact.
///
/// The same image, bit for bit, as the per-path loop: each path owns its SobolSampler, so
/// it makes the same draws in the same order whatever the other paths do; every value is
/// computed by the same functions in the same order (the build contracts no a * b + c,
/// CMakeLists.txt); a path's radiance is summed in the same order (its vertex's emission,
/// then its light sample once the shadow ray is settled, then the next vertex); and the film
/// gets each pixel's samples in index order, through a ring of results indexed by the
/// path's place in the tile (tests/unit/render/batched_render_test.cpp).
/// The sampler's draws are made for the 8 lanes of a group at once (sampling/sobol_lanes.h),
/// and so are the hit's point, normals and shading frame (render/surface_lanes.h), the area
/// lights' samples (LightSampler::sample_lanes) and the spawned origins of shadow and bounce
/// rays, on rows of 8 floats; the uv sets, textures, emission and the light pick stay per
/// lane (scalar functions). What follows the light sample is the BSDF's: for LambertBsdf
/// (shade_group) the light samples' contributions (render/light_contribution_lanes.h), the
/// BSDF sample (shading/lambert_lanes.h), the frame transform, throughput and roulette
/// (render/roulette_lanes.h) run on rows too; for the glTF BSDFs
/// (shade_group_general) each lane runs the per-path loop's scalar code, one BSDF per lane
/// and bounce: their lobes branch per lane. Closest hits (camera rays as 8-ray packets) and
/// shadow rays go through the stream kernels (render/trace_batch.h), whose answers are the
/// one-ray queries' bit for bit, exact ties included. The measured cost against the
/// per-path loop is in render/integrator_choice.h.
/// One instance per render; render_tile is reentrant (each call gets its thread's stream).
#include <oneapi/tbb/blocked_range.h>
#include <oneapi/tbb/blocked_range2d.h>
#include <oneapi/tbb/parallel_for.h>

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <initializer_list>
#include <new>
#include <type_traits>
#include <optional>
#include <span>
#include <vector>

#include "geom/lane_rows.h"
#include "geom/lane_scatter.h"
#include "geom/spawn.h"
#include "geom/spawn_lanes.h"
#include "math/frame.h"
#include "render/accel.h"
#include "render/alpha_cut_outs.h"
#include "render/shading_tables.h"
#include "render/camera_rays.h"
#include "render/integrator.h"
#include "render/light_contribution_lanes.h"
#include "render/light_sampler.h"
#include "render/normal_mapped_hit.h"
#include "render/path_stream.h"
#include "render/render_options.h"
#include "render/roulette_lanes.h"
#include "render/russian_roulette.h"
#include "render/surface.h"
#include "render/surface_attributes.h"
#include "render/surface_lanes.h"
#include "render/trace_batch.h"
#include "sampling/sobol_lanes.h"
#include "shading/bsdf_gltf.h"
#include "shading/bsdf_transmission.h"
#include "shading/gltf_base_lanes.h"
#include "shading/dielectric_lanes.h"
#include "shading/lambert_lanes.h"

namespace tripla {

template <PackedRecord R, Bsdf B>
class BatchedIntegrator {
public:
    /// Paths in flight per thread. 256 keeps a stream's state (about 40 KiB) in L2 beside
    /// the BVH's top levels; a shading group of 8 is one AVX register of floats.
    static constexpr std::uint32_t stream_size = 256;
    static constexpr int lanes = 8;
    /// Finished paths wait here for the earlier ones of their tile; a path ahead of the
    /// oldest unfinished one by this many waits for it before the stream refills further.
    static constexpr std::uint32_t ring_size = 4096;
    static_assert((ring_size & (ring_size - 1)) == 0 && ring_size >= stream_size);

    BatchedIntegrator(const Scene& scene, const Accel<R>& accel, const LightSampler& lights,
                      const RenderOptions& options)
        : scene_(scene), accel_(accel), lights_(lights), options_(options),
          normals_(triangle_normal_table(scene)), constant_params_(constant_material_params(scene)) {}

    /// Renders samples [sample_first, sample_first + sample_count) of every pixel of `tile`
    /// (full-image coordinates), calling commit(x, y, L, first) once per (pixel, sample) in
    /// the per-path loop's order: rows, then columns, then samples. `first` is null unless
    /// `aovs`. The paths' samplers have no seed cache: every draw of this loop is a lane draw
    /// (sampling/sobol_lanes.h), which hashes its seeds and reads no cache.
    template <class Timer, class Commit>
    void render_tile(const tbb::blocked_range2d<std::uint32_t>& tile, std::uint32_t sample_first,
                     std::uint32_t sample_count, std::uint32_t image_width, const CameraRays& camera,
                     bool aovs, PathStream& stream, PathCounters& counters, Timer& timer,
                     Commit&& commit) const {
        const std::uint32_t x0 = tile.cols().begin(), y0 = tile.rows().begin();
        const std::uint32_t tile_width = tile.cols().end() - x0;
        const std::uint32_t pixel_count = tile_width * (tile.rows().end() - y0);
        const std::uint32_t total = pixel_count * sample_count;
        prepare(stream);
        std::uint32_t next = 0;       // the next sequence to start
        std::uint32_t committed = 0;  // every sequence below has gone to the film
        const auto pixel_of = [&](std::uint32_t sequence, std::uint32_t& x, std::uint32_t& y, std::uint32_t& s) {
            const std::uint32_t p = sequence / sample_count;
            s = sample_first + sequence % sample_count;
            x = x0 + p % tile_width;
            y = y0 + p / tile_width;
        };
        for (;;) {
            // Refill: the tile's next (pixel, sample)s, as far as the ring has room; their
            // camera jitters drawn 8 lanes at a time.
            const std::size_t first_new = stream.live.size();
            while (!stream.free_slots.empty() && next < total && next - committed < ring_size) {
                std::uint32_t x, y, s;
                pixel_of(next, x, y, s);
                const std::uint32_t slot = stream.free_slots.back();
                stream.free_slots.pop_back();
                PathState& p = stream.slots[slot];
                p.restart(next, SobolSampler(static_cast<std::size_t>(y) * image_width + x, s, options_.seed));
                ++next;
                stream.live.push_back(slot);
                ++counters.camera_rays;
            }
            stream.rays.resize(stream.live.size());
            for (std::size_t g = first_new; g < stream.live.size(); g += lanes) {
                const int count = static_cast<int>(std::min<std::size_t>(lanes, stream.live.size() - g));
                SobolSampler* samplers[lanes] = {};
                for (int l = 0; l < count; ++l) samplers[l] = &stream.slots[stream.live[g + l]].sampler;
                float jitter[2][lanes];
                timer.sample([&] { draw_lanes(samplers, (1u << count) - 1u, jitter); });
                for (int l = 0; l < count; ++l) {
                    std::uint32_t x, y, s;
                    pixel_of(stream.slots[stream.live[g + l]].sequence, x, y, s);
                    stream.rays[g + l] = camera.generate(x, y, jitter[0][l], jitter[1][l]);
                }
            }
            const std::size_t n = stream.live.size();
            if (n == 0) break;
            ++stream.counters.iterations;
            stream.counters.paths_in_flight += n;
            stream.counters.capacity += stream_size;
            stream.hits.resize(n);
            stream.ended.assign(n, 0);
            timer.trace([&] {
                trace_batch(accel_, std::span<const Ray>(stream.rays), std::span<BatchHit>(stream.hits), first_new);
            });

            // Partition by shading kind: misses end here (environment), hits are shaded.
            stream.shaded.clear();
            for (std::uint32_t k = 0; k < n; ++k) {
                if (stream.hits[k].found) {
                    stream.shaded.push_back(k);
                } else {
                    PathState& p = stream.slots[stream.live[k]];
                    add_escaped_environment(lights_, stream.rays[k].d, p.throughput, p.prev_delta, p.prev_bsdf_pdf, p.L);
                    stream.ended[k] = 1;
                }
            }
            stream.shadow_count = 0;
            for (std::size_t g = 0; g < stream.shaded.size(); g += lanes) {
                const int count = static_cast<int>(std::min<std::size_t>(lanes, stream.shaded.size() - g));
                if constexpr (std::is_same_v<B, LambertBsdf>)
                    shade_group(stream, &stream.shaded[g], count, aovs, counters, timer);
                else
                    shade_group_general(stream, &stream.shaded[g], count, aovs, counters, timer);
            }
            // The shadow rays of every group as one occlusion batch; a path adds its light
            // sample after its vertex's emission and before its next vertex, as the per-path
            // loop does.
            const std::span<const Ray> shadow_rays(stream.shadow_rays.data(), stream.shadow_count);
            const std::span<std::uint8_t> blocked(stream.blocked.data(), stream.shadow_count);
            timer.trace([&] { occluded_batch(accel_, shadow_rays, blocked); });
            walk_blocked_shadows(shadow_rays, blocked, timer);
            for (std::uint32_t k = 0; k < stream.shadow_count; ++k)
                if (!blocked[k]) stream.slots[stream.shadows[k].slot].L += stream.shadows[k].contribution;

            // Finished paths to the ring and their slots freed; then to the film in order.
            std::size_t kept = 0;
            for (std::size_t k = 0; k < n; ++k) {
                const std::uint32_t slot = stream.live[k];
                if (stream.ended[k]) {
                    finish(stream, stream.slots[slot], aovs, counters);
                    stream.free_slots.push_back(slot);
                    continue;
                }
                stream.live[kept] = slot;
                stream.rays[kept] = stream.rays[k];
                ++kept;
            }
            stream.live.resize(kept);
            stream.rays.resize(kept);
            timer.in(Phase::film, [&] {
                for (; committed != next; ++committed) {
                    const std::uint32_t r = committed & (ring_size - 1);
                    if (!stream.result_done[r]) break;
                    std::uint32_t x, y, s;
                    pixel_of(committed, x, y, s);
                    commit(x, y, stream.result_L[r], aovs ? &stream.result_first[r] : nullptr);
                    stream.result_done[r] = 0;
                }
            });
        }
    }

private:
    void prepare(PathStream& stream) const {
        stream.slots.resize(stream_size);
        stream.free_slots.clear();
        for (std::uint32_t i = stream_size; i-- > 0;) stream.free_slots.push_back(i);
        stream.live.clear();
        stream.rays.clear();
        stream.live.reserve(stream_size);
        stream.rays.reserve(stream_size);
        stream.shadow_rays.resize(stream_size);
        stream.shadows.resize(stream_size);
        stream.blocked.resize(stream_size);
        if (stream.result_done.size() != ring_size) {
            stream.result_L.assign(ring_size, {});
            stream.result_first.assign(ring_size, {});
            stream.result_done.assign(ring_size, 0);
        }
    }

    /// The end of a path: its radiance (dropped if not finite, as the per-path loop does)
    /// into the ring.
    static void finish(PathStream& stream, const PathState& p, bool aovs, PathCounters& counters) noexcept {
        const std::uint32_t r = p.sequence & (ring_size - 1);
        if (is_finite(p.L)) {
            stream.result_L[r] = p.L;
        } else {
            ++counters.nonfinite_samples;
            stream.result_L[r] = {};
        }
        if (aovs) stream.result_first[r] = p.first;
        stream.result_done[r] = 1;
    }

    /// The surface stage of a shading group: the rows (ShadingLanes: geometry, wo, frame,
    /// wo_local_rows) and, for the glTF body, the same values in each lane's SurfaceHit and
    /// ShadingFrame (the Lambert body's SurfaceHits get the uv sets, vertex colour, triangle
    /// and material but not the geometry, which it reads from the rows). The point,
    /// the normals, wo and the shading frame of the 8 lanes at once (render/surface_lanes.h);
    /// a hit through an instance by the scalar function, put into the rows. The uv sets, the
    /// vertex colour and the material per lane.
    void surface_stage(PathStream& stream, const std::uint32_t* index, int count) const {
        ShadingLanes& g = stream.lanes;
        SurfaceHit* const sh = g.sh;
        StreamCounters& sc = stream.counters;
        sc.lanes_total += lanes;
        sc.lanes_active += static_cast<std::uint64_t>(count);
        SurfaceGeometryLanes& geo = g.geometry;
        std::uint32_t triangle[lanes] = {};  // idle lanes: zeros, their rows unread
        alignas(32) float beta[lanes], gamma[lanes];
        unsigned instanced = 0;
        // The hits' (t, beta, gamma) and the rays' directions as rows, made in registers
        // (detail::rows_of_vec3s; idle lanes repeat lane 0's): no scalar copies into rows
        // read back as rows at once.
        const float* hit_of[lanes];
        const float* d_of[lanes];
        for (int l = 0; l < lanes; ++l) {
            const std::uint32_t i = index[l < count ? l : 0];
            hit_of[l] = &stream.hits[i].hit.t;
            d_of[l] = &stream.rays[i].d.x;
        }
        {
            __m256 t, b, c, x, y, z;
            detail::rows_of_vec3s(hit_of, t, b, c);
            detail::rows_of_vec3s(d_of, x, y, z);
            _mm256_store_ps(beta, b), _mm256_store_ps(gamma, c);
            _mm256_store_ps(g.ray_d.x, x), _mm256_store_ps(g.ray_d.y, y), _mm256_store_ps(g.ray_d.z, z);
        }
        for (int l = 0; l < count; ++l) {
            const BatchHit& h = stream.hits[index[l]];
            triangle[l] = h.triangle;
            if (h.instance != kNoInstance) instanced |= 1u << l;
        }
        const unsigned hit_lanes = (1u << count) - 1u;
        surface_geometry_x8(scene_, normals_.data(), triangle, beta, gamma, hit_lanes & ~instanced, geo);
        for (int l = 0; l < count; ++l) {
            const std::uint32_t i = index[l];
            const BatchHit& h = stream.hits[i];
            if (instanced >> l & 1u) {
                // Made in place (a prvalue initialises the object: no 170-byte copy).
                ::new (static_cast<void*>(&sh[l])) SurfaceHit(
                    make_surface_hit(scene_, h.triangle, h.instance, h.hit.beta, h.hit.gamma, normals_[h.triangle]));
                put_lane(geo.p, l, sh[l].point.p);
                put_lane(geo.error, l, sh[l].point.error);
                put_lane(geo.ng, l, sh[l].ng);
                put_lane(geo.spawn_n, l, sh[l].spawn_normal);
                put_lane(geo.ns, l, sh[l].ns);
                continue;
            }
            // make_surface_hit's other fields (its geometry comes from the rows below).
            const TriangleVertices& iv = scene_.triangle_vertices[h.triangle];
            sh[l].uvs = interpolate_uvs(scene_, iv, h.hit.beta, h.hit.gamma);
            sh[l].uv = sh[l].uvs.set[0];
            sh[l].vertex_color = interpolate_color(scene_, iv, h.hit.beta, h.hit.gamma);
            sh[l].triangle = h.triangle;
            sh[l].material = &scene_.materials[scene_.triangle_material[h.triangle]];
            sh[l].instance = nullptr;
        }
        apply_normal_maps(stream, index, count);
        Vec3Lanes &wo_rows = g.wo, &wo_local_rows = g.wo_local_rows;
        ShadingFrameLanes& frame = g.frame;
        outgoing_x8(g.ray_d, wo_rows);
        shading_frame_x8(geo.ns, geo.ng, wo_rows, frame, wo_local_rows);
        // The Lambert body reads the rows (its emissive lanes get their point and normal put
        // into their SurfaceHit, shade_group); the glTF body's per-lane BSDFs read each
        // lane's SurfaceHit and ShadingFrame.
        if constexpr (!std::is_same_v<B, LambertBsdf>) {
            ShadingFrame* const sf = g.sf;
            // The rows into each lane's SurfaceHit and ShadingFrame, which the per-lane stages read.
            lanes_from_rows(sh, offsetof(SurfaceHit, point),
                            {geo.p.x, geo.p.y, geo.p.z, geo.error.x, geo.error.y, geo.error.z, geo.ng.x, geo.ng.y});
            lanes_from_rows(sh, offsetof(SurfaceHit, ng) + sizeof(float),
                            {geo.ng.y, geo.ng.z, geo.spawn_n.x, geo.spawn_n.y, geo.spawn_n.z, geo.ns.x, geo.ns.y, geo.ns.z});
            lanes_from_rows(sf, offsetof(ShadingFrame, frame),
                            {frame.x.x, frame.x.y, frame.x.z, frame.y.x, frame.y.y, frame.y.z, frame.z.x, frame.z.y});
            lanes_from_rows(sf, offsetof(ShadingFrame, frame) + 4 * sizeof(float),
                            {frame.y.y, frame.y.z, frame.z.x, frame.z.y, frame.z.z, frame.ng.x, frame.ng.y, frame.ng.z});
            for (int l = 0; l < count; ++l) sf[l].used_geometric_fallback = (frame.fallback >> l & 1u) != 0;
        }
    }

    /// One bounce of up to 8 paths that hit a surface (indices into the stream), in lanes:
    /// each stage runs over the lanes still active. The per-path loop's body from the hit on,
    /// stage for stage (render/integrator.h). The sampler's draws are made for the 8 lanes at
    /// once (sampling/sobol_lanes.h); the surface geometry and shading frame, the BSDF
    /// sample, the frame transform, the geometry test, the throughput, Russian roulette and
    /// the spawned origin of the last stage run on rows of 8 floats (render/surface_lanes.h,
    /// shading/lambert_lanes.h, render/roulette_lanes.h, geom/spawn_lanes.h), each lane with
    /// the scalar code's operations in its order.
    template <class Timer>
    void shade_group(PathStream& stream, const std::uint32_t* index, int count, bool aovs, PathCounters& counters,
                     Timer& timer) const {
        ShadingLanes& g = stream.lanes;
        SurfaceHit* const sh = g.sh;
        Spectrum* const reflectance = g.reflectance;
        PathState* path[lanes];
        SobolSampler* samplers[lanes] = {};
        unsigned active = 0;  // bit l: lane l's path goes on past the depth limit
        StreamCounters& sc = stream.counters;

        surface_stage(stream, index, count);
        const SurfaceGeometryLanes& geo = g.geometry;
        const Vec3Lanes &wo_rows = g.wo, &wo_local_rows = g.wo_local_rows;
        const ShadingFrameLanes& frame = g.frame;
        const unsigned cut = pass_cut_outs(stream, index, count, counters);

        // Emission, the depth limit.
        for (int l = 0; l < count; ++l) {
            if (cut >> l & 1u) continue;
            const std::uint32_t i = index[l];
            PathState& p = stream.slots[stream.live[i]];
            path[l] = &p;
            const BatchHit& h = stream.hits[i];
            const Ray& ray = stream.rays[i];
            const Material& material = *sh[l].material;
            reflectance[l] = material_param_at(scene_, constant_params_, sh[l], &GltfMaterialParams::base_color);
            if (aovs && p.depth == 0) {
                p.first.albedo = reflectance[l];
                p.first.normal = {frame.z.x[l], frame.z.y[l], frame.z.z[l]};
                p.first.depth = h.hit.t * length(ray.d);
            }
            // Most hits emit nothing (add_hit_emission's own first test): only an emissive
            // lane's SurfaceHit gets the point and geometric normal it reads from the rows
            // (surface_stage leaves the others' geometry in the rows).
            if (material.is_emissive()) {
                sh[l].point = {{geo.p.x[l], geo.p.y[l], geo.p.z[l]}, {geo.error.x[l], geo.error.y[l], geo.error.z[l]}};
                sh[l].ng = {geo.ng.x[l], geo.ng.y[l], geo.ng.z[l]};
                const Vec3f wo{wo_rows.x[l], wo_rows.y[l], wo_rows.z[l]};
                add_hit_emission(scene_, lights_, material, sh[l], h.triangle, wo, p.throughput, p.prev_delta,
                                 p.prev_bsdf_pdf, p.prev_p, p.prev_n, p.L);
            }
            if (++p.depth > options_.max_depth) {
                stream.ended[i] = 1;
                continue;
            }
            active |= 1u << l;
            samplers[l] = &p.sampler;
        }
        if (active == 0) return;
        const int live = std::popcount(active);

        // Next-event estimation: one light sample per lane, its shadow ray queued. Both draws
        // are made whether or not there are lights (the sampler's dimensions).
        sc.lanes_total += lanes;
        sc.lanes_active += static_cast<std::uint64_t>(live);
        // With them the BSDF stage's draw, the next pattern of every active lane: three
        // patterns in one pass (sampling/sobol_lanes.h, draw_lanes_run; the same values).
        // LambertBsdf reads two of the BSDF draw's three components (the lobe choice is
        // unused), so two are made; the draw is one pattern either way.
        float u_vertex[3][2][lanes];
        timer.sample([&] { draw_lanes_run(samplers, active, u_vertex); });
        const float(&u_select)[2][lanes] = u_vertex[0];
        const float(&u_point)[2][lanes] = u_vertex[1];
        // The lanes' throughputs and reflectances (LambertBsdf's weight) as rows, for the light
        // samples' contributions and the BSDF stage.
        Vec3Lanes &throughput = g.throughput, &weight = g.weight;
        unsigned reflecting = active;  // lanes whose reflectance is not black
        for (int l = 0; l < count; ++l) {
            if (!(active >> l & 1u)) continue;
            if (is_black(reflectance[l])) reflecting &= ~(1u << l);
            const Spectrum t = path[l]->throughput;
            throughput.x[l] = t.r;
            throughput.y[l] = t.g;
            throughput.z[l] = t.b;
            weight.x[l] = reflectance[l].r;
            weight.y[l] = reflectance[l].g;
            weight.z[l] = reflectance[l].b;
        }
        unsigned queued = 0;  // lanes whose light sample gets a shadow ray
        if (!lights_.empty()) {
            // The 8 lanes' light samples at once, as rows (LightSampler::sample_lanes: sample()'s
            // bits), from the surface stage's rows; the geometry test, the BSDF and the
            // contribution on the rows too (render/light_contribution_lanes.h).
            // A lane of black reflectance is left out: LambertBsdf::eval is then black in every
            // direction (0 times a finite cosine term), so the per-path loop queues no shadow
            // ray for it whatever the light sample is (an emitter's own surface, often black,
            // is most of the furnace's hits).
            LightSampleLanes& ls = g.light;
            const unsigned lit = lights_.sample_lanes(geo.p, frame.z, u_select, u_point, reflecting, ls);
            if (lit) queued = lambert_light_contributions_x8(frame, wo_local_rows.z, weight, throughput, ls, lit,
                                                             g.contribution);
        }
        if (queued) {
            const Vec3Lanes& c = g.contribution;
            std::uint32_t k = stream.shadow_count;
            for (int l = 0; l < count; ++l) {
                if (!(queued >> l & 1u)) continue;
                PendingShadow& pending = stream.shadows[k++];
                pending.slot = stream.live[index[l]];
                pending.contribution = {c.x[l], c.y[l], c.z[l]};
            }
            counters.shadow_rays += static_cast<std::uint64_t>(std::popcount(queued));
            queue_shadow_rays(stream, queued);
        }

        // The BSDF sample (its draw made above), the throughput, Russian roulette and the
        // next ray.
        sc.lanes_total += lanes;
        sc.lanes_active += static_cast<std::uint64_t>(live);
        const float(&u_bsdf)[2][lanes] = u_vertex[2];
        // Rows of 8 lanes (ShadingLanes: idle lanes' results are not read).
        Vec3Lanes& wi_local = g.wi_local;
        unsigned going = 0;  // lanes whose BSDF sample continues the path
        float* const bsdf_pdf = g.bsdf_pdf;
        {
            // LambertBsdf::sample on the 8 lanes (shading/lambert_lanes.h).
            __m256 x, y, z, pdf;
            const unsigned sampled = lambert_sample_x8(_mm256_load_ps(wo_local_rows.z), _mm256_loadu_ps(u_bsdf[0]),
                                                       _mm256_loadu_ps(u_bsdf[1]), x, y, z, pdf);
            _mm256_store_ps(wi_local.x, x);
            _mm256_store_ps(wi_local.y, y);
            _mm256_store_ps(wi_local.z, z);
            _mm256_store_ps(bsdf_pdf, pdf);
            going = active & sampled;
        }
        for (int l = 0; l < count; ++l) {
            if (!(active >> l & 1u)) continue;
            // The scalar test: !(bs.pdf > 0) || is_black(bs.weight), the weight the reflectance.
            if (!(going >> l & 1u) || is_black(reflectance[l])) {
                going &= ~(1u << l);
                stream.ended[index[l]] = 1;
            }
        }
        // The frame, the face-forwarded geometric normal and the hit's rows from the
        // surface stage.
        const Vec3Lanes &point = geo.p, &error = geo.error, &spawn_n = geo.spawn_n;
        Vec3Lanes& wi = g.wi;
        frame_to_world_x8(frame, wi_local, wi);
        const unsigned above = reflects_above_geometry_x8(frame, wi);
        // The throughput (LambertBsdf's weight is its reflectance) and the survival
        // probability of Russian roulette, on rows.
        // (The throughput and weight rows were filled before next-event estimation.)
        float* const survive = g.survive;
        unsigned roulette = 0;  // lanes that draw for Russian roulette
        for (int l = 0; l < count; ++l) {
            if (!(going >> l & 1u)) continue;
            if (!(above >> l & 1u)) {
                going &= ~(1u << l);
                stream.ended[index[l]] = 1;
                continue;
            }
            if (russian_roulette_applies(path[l]->depth)) roulette |= 1u << l;
        }
        throughput_and_survival_x8(throughput, weight, survive);
        float u_roulette[1][lanes];
        if (roulette) timer.sample([&] { draw_lanes(samplers, roulette, u_roulette); });
        Vec3Lanes& origin = g.origin;
        offset_ray_origins_normalized(point, error, spawn_n, wi, origin);
        __m256 ray[lanes];
        ray_lanes(origin, _mm256_setzero_ps(), wi, _mm256_set1_ps(INFINITY), ray);
        for (int l = 0; l < count; ++l) {
            if (!(going >> l & 1u)) continue;
            const std::uint32_t i = index[l];
            PathState& p = *path[l];
            Spectrum t{throughput.x[l], throughput.y[l], throughput.z[l]};
            p.prev_bsdf_pdf = bsdf_pdf[l];
            p.prev_delta = false;  // LambertBsdf samples are never delta
            p.prev_p = {point.x[l], point.y[l], point.z[l]};
            p.prev_n = {frame.z.x[l], frame.z.y[l], frame.z.z[l]};
            if (roulette >> l & 1u) {
                if (u_roulette[0][l] >= survive[l]) {
                    stream.ended[i] = 1;
                    p.throughput = t;
                    continue;
                }
                t = t / survive[l];
            }
            p.throughput = t;
            store_ray(stream.rays[i], ray[l]);
            ++counters.bounce_rays;
        }
    }

    /// The per-path loop's apply_normal_map (render/normal_mapped_hit.h) on the lanes whose
    /// material has a normal texture, in a scene that stores tangents: the lane's
    /// interpolated normal in the rows (make_surface_hit's sh.ns, bit for bit) replaced by the
    /// mapped one before the shading frame is made from the rows. mapped_normal reads the
    /// lane's triangle, instance and uv sets, which the surface stage has set by then. Keeps
    /// the unmapped normals (ShadingLanes::ns_unmapped) of the lanes in
    /// ShadingLanes::normal_mapped, which a clearcoat's normal starts from.
    void apply_normal_maps(PathStream& stream, const std::uint32_t* index, int count) const noexcept {
        ShadingLanes& g = stream.lanes;
        g.normal_mapped = 0;
        if (!has_normal_maps_) return;
        Vec3Lanes& ns = g.geometry.ns;
        for (int l = 0; l < count; ++l) {
            const Material& m = *g.sh[l].material;
            if (m.normal_texture < 0) continue;
            const TraceHit& hit = stream.hits[index[l]].hit;
            const Vec3f unmapped{ns.x[l], ns.y[l], ns.z[l]};
            g.ns_unmapped[l] = unmapped;
            g.normal_mapped |= 1u << l;
            put_lane(ns, l,
                     mapped_normal(scene_, g.sh[l], hit.beta, hit.gamma, unmapped, m.normal_texture,
                                   m.normal_mapping, m.normal_scale));
        }
    }

    /// Alpha MASK and BLEND on camera and bounce rays, as the per-path loop does them: a lane
    /// whose hit is cut away (cut_out, render/alpha_cut_outs.h: the alpha resolved as the
    /// loop resolves it, the BLEND hash of the ray just traced) is not shaded. Its ray goes
    /// on from the hit in the same direction (offset off the surface, t from 0) and its path
    /// stays in the stream for the next trace, its depth, throughput and MIS state
    /// unchanged, so its next hit is shaded as the loop's next iteration would shade it;
    /// past max_cut_outs_per_path cut-outs the path ends. Returns the lanes cut away (those
    /// passed through and those ended). Makes no sampler draw, as the loop makes none.
    unsigned pass_cut_outs(PathStream& stream, const std::uint32_t* index, int count,
                           PathCounters& counters) const {
        if (!has_alpha_) return 0;
        ShadingLanes& g = stream.lanes;
        unsigned cut = 0;
        for (int l = 0; l < count; ++l) {
            const SurfaceHit& sh = g.sh[l];
            const Material& m = *sh.material;
            if (m.alpha_mode == AlphaMode::opaque) continue;  // never cut away
            const float alpha = material_param_at(scene_, constant_params_, sh, &GltfMaterialParams::alpha);
            const std::uint32_t i = index[l];
            Ray& ray = stream.rays[i];
            if (!cut_out(m, alpha, ray.o, ray.d)) continue;
            cut |= 1u << l;
            PathState& p = stream.slots[stream.live[i]];
            if (++p.cut_outs_passed > max_cut_outs_per_path) {
                stream.ended[i] = 1;
                continue;
            }
            // The surface stage's rows (the Lambert body puts no lane's geometry into sh).
            const SurfaceGeometryLanes& geo = g.geometry;
            const SurfacePoint point{{geo.p.x[l], geo.p.y[l], geo.p.z[l]}, {geo.error.x[l], geo.error.y[l], geo.error.z[l]}};
            ray.o = offset_ray_origin_normalized(point, {geo.spawn_n.x[l], geo.spawn_n.y[l], geo.spawn_n.z[l]}, ray.d);
            ray.t_min = 0.0f;
            ++counters.bounce_rays;
        }
        return cut;
    }

    /// The shadow rays past alpha cut-outs: in a scene with alpha MASK or BLEND, each ray the
    /// occlusion batch found blocked is walked again through its closest hits, as the
    /// per-path loop's shadow rays are (visible_past_cut_outs, render/alpha_cut_outs.h), and
    /// is let through if it passes cut-outs only. This gives the loop's answer for every
    /// ray. A ray the batch found blocked is decided by the loop's own walk from the same ray.
    /// A ray it found unblocked (the batch's answers are Accel::occluded's,
    /// render/trace_batch.h) makes the loop's walk return true at its first query,
    /// Accel::closest on the same ray, because that finds nothing either: both run the same
    /// traversal (bvh/traverse_wide.h, and the same top level over instances) with the same
    /// box and leaf tests; an any-hit query that finds nothing never stops early, so it
    /// tests every leaf whose box the ray meets within [t_min, t_max], while closest starts
    /// from the same t_max and only lowers it (to its best hit so far), so it tests a subset
    /// of those leaves with a t_max no larger, and a leaf test accepting a hit at t <= t_max'
    /// accepts it at t <= t_max.
    template <class Timer>
    void walk_blocked_shadows(std::span<const Ray> shadow_rays, std::span<std::uint8_t> blocked,
                              Timer& timer) const noexcept {
        if (!has_alpha_) return;
        for (std::size_t k = 0; k < shadow_rays.size(); ++k)
            if (blocked[k] && visible_past_cut_outs(scene_, accel_, normals_, shadow_rays[k], timer)) blocked[k] = 0;
    }

    /// shade_group for the glTF BSDFs (GltfBsdf, GltfTransmissionBsdf): the surface stage on
    /// rows as above (normal maps applied) and the lanes cut away by their alpha passed
    /// (pass_cut_outs), then each other lane by the per-path loop's scalar code in its order (its
    /// material parameters with the clearcoat normal and, for a transmitting BSDF, the side
    /// of the volume and the medium's absorption over the segment; emission; the depth limit;
    /// the light sample, checked and weighted against the BSDF; the BSDF sample with its
    /// lobe choice; the geometry test; the throughput; Russian roulette). The draws are made
    /// for the 8 lanes at once, each lane's in the per-path loop's order: light pick and
    /// point, the BSDF sample's three components (get_3d's values), Russian roulette. One
    /// BSDF per lane and bounce, made once for the light sample and the BSDF sample, as the
    /// per-path loop does.
    template <class Timer>
    void shade_group_general(PathStream& stream, const std::uint32_t* index, int count, bool aovs,
                             PathCounters& counters, Timer& timer) const {
        ShadingLanes& g = stream.lanes;
        SurfaceHit* const sh = g.sh;
        ShadingFrame* const sf = g.sf;
        GltfMaterialParams* const params = g.params;
        PathState* path[lanes];
        SobolSampler* samplers[lanes] = {};
        unsigned active = 0;  // bit l: lane l's path goes on past the depth limit
        StreamCounters& sc = stream.counters;

        surface_stage(stream, index, count);
        const SurfaceGeometryLanes& geo = g.geometry;
        const Vec3Lanes &wo_rows = g.wo, &wo_local_rows = g.wo_local_rows;
        const ShadingFrameLanes& frame = g.frame;
        const unsigned cut = pass_cut_outs(stream, index, count, counters);

        // The material, emission, the depth limit.
        for (int l = 0; l < count; ++l) {
            if (cut >> l & 1u) continue;
            const std::uint32_t i = index[l];
            PathState& p = stream.slots[stream.live[i]];
            path[l] = &p;
            const BatchHit& h = stream.hits[i];
            const Ray& ray = stream.rays[i];
            const Material& material = *sh[l].material;
            params[l] = material_params_at(scene_, constant_params_, sh[l]);
            const Vec3f wo{wo_rows.x[l], wo_rows.y[l], wo_rows.z[l]};
            if constexpr (bsdf_transmits<B>) {
                // The per-path loop's rule (render/integrator.h): a hit on the back of the
                // winding ends a segment through the volume's medium (KHR_materials_volume).
                params[l].from_inside = dot(sh[l].ng, wo) < 0.0f;
                if (params[l].from_inside) p.throughput *= volume_transmittance(material, h.hit.t * length(ray.d));
            }
            // The coat's normal starts from the interpolated one, before the base's normal
            // map (apply_normal_maps kept it for the lanes it mapped).
            if (params[l].clearcoat > 0.0f) {
                const bool base_mapped = (g.normal_mapped >> l & 1u) != 0;
                params[l].clearcoat_normal = clearcoat_normal_in_frame(
                    scene_, sh[l], h.hit.beta, h.hit.gamma, base_mapped ? g.ns_unmapped[l] : sh[l].ns, sf[l], base_mapped);
            }
            if (aovs && p.depth == 0) {
                p.first.albedo = params[l].base_color;
                p.first.normal = sf[l].frame.z;
                p.first.depth = h.hit.t * length(ray.d);
            }
            add_hit_emission(scene_, lights_, material, sh[l], h.triangle, wo, p.throughput, p.prev_delta,
                             p.prev_bsdf_pdf, p.prev_p, p.prev_n, p.L);
            if (++p.depth > options_.max_depth) {
                stream.ended[i] = 1;
                continue;
            }
            active |= 1u << l;
            samplers[l] = &p.sampler;
        }
        if (active == 0) return;
        const int live = std::popcount(active);

        // The draws of the light sample and of the BSDF sample (each lane's sampler in the
        // per-path loop's order), and the 8 lanes' light samples at once.
        sc.lanes_total += 2 * lanes;
        sc.lanes_active += 2 * static_cast<std::uint64_t>(live);
        float u_light[2][2][lanes], u_bsdf[3][lanes];
        timer.sample([&] {
            draw_lanes_successive(samplers, active, u_light[0], u_light[1], u_bsdf);
        });
        // The light samples as rows (LightSampleLanes: sample()'s bits, lane by lane).
        LightSampleLanes& ls = g.light;
        unsigned lit = 0;  // lanes whose light sample carries light
        if (!lights_.empty()) lit = lights_.sample_lanes(geo.p, frame.z, u_light[0], u_light[1], active, ls);

        // The BSDF of each lane, made once for the light sample and the BSDF sample. A
        // GltfBsdf of base lobes only is evaluated and sampled on rows instead
        // (shading/gltf_base_lanes.h: GltfBsdf's bits), with the light sample's direction in
        // the shading frame and the geometry tests on rows too (render/surface_lanes.h).
        // A GltfTransmissionBsdf whose opaque part is its base lobes is on rows as well
        // (shading/dielectric_lanes.h: its bits, the delta lobes among them); its geometry
        // tests stay per lane (geometry_agrees_with_shading).
        std::optional<B> bsdfs[lanes];
        unsigned on_rows = 0;  // lanes whose BSDF work comes from the rows
        GltfBaseLanes base_params;
        GltfTransmissionLanes glass_params;
        for (int l = 0; l < count; ++l) {
            if (!(active >> l & 1u)) continue;
            const B& bsdf = bsdfs[l].emplace(params[l]);
            if constexpr (std::is_same_v<B, GltfBsdf>) {
                if (bsdf.base_only()) {
                    base_params.put(l, bsdf.base_lobes());
                    on_rows |= 1u << l;
                }
            } else if constexpr (std::is_same_v<B, GltfTransmissionBsdf>) {
                if (gltf_transmission_on_rows(bsdf)) {
                    glass_params.put(l, bsdf);
                    on_rows |= 1u << l;
                }
            }
        }
        std::conditional_t<bsdf_transmits<B>, GltfTransmissionVertexLanes, GltfBaseVertexLanes> base;
        unsigned light_above = 0, sample_above = 0;  // reflects_above_geometry of the rows' lanes
        if constexpr (std::is_same_v<B, GltfBsdf> || std::is_same_v<B, GltfTransmissionBsdf>) {
            if (on_rows) {
                // Frame::to_local of the light samples' directions: a dot product per axis.
                Vec3Lanes& light_local = g.wi_local;
                {
                    using namespace detail;
                    const __m256 wx = load_row(ls.wi.x), wy = load_row(ls.wi.y), wz = load_row(ls.wi.z);
                    store_row(light_local.x,
                              dot_x8(wx, wy, wz, load_row(frame.x.x), load_row(frame.x.y), load_row(frame.x.z)));
                    store_row(light_local.y,
                              dot_x8(wx, wy, wz, load_row(frame.y.x), load_row(frame.y.y), load_row(frame.y.z)));
                    store_row(light_local.z,
                              dot_x8(wx, wy, wz, load_row(frame.z.x), load_row(frame.z.y), load_row(frame.z.z)));
                }
                if constexpr (bsdf_transmits<B>) {
                    gltf_transmission_vertex_x8(glass_params, wo_local_rows, light_local, u_bsdf, base);
                    frame_to_world_x8(frame, base.wi, g.wi);
                } else {
                    light_above = reflects_above_geometry_x8(frame, ls.wi);
                    gltf_base_vertex_x8(base_params, wo_local_rows, light_local, u_bsdf, base);
                    frame_to_world_x8(frame, base.wi, g.wi);
                    sample_above = reflects_above_geometry_x8(frame, g.wi);
                }
            }
        }

        // Per lane: the BSDF's weight of the light sample (a shadow ray queued), its
        // sample, the geometry test, the throughput and the survival probability.
        unsigned queued = 0;    // lanes whose light sample gets a shadow ray
        unsigned going = 0;     // lanes whose BSDF sample continues the path
        unsigned roulette = 0;  // lanes that draw for Russian roulette
        float survive[lanes];
        Vec3f wi[lanes];
        for (int l = 0; l < count; ++l) {
            if (!(active >> l & 1u)) continue;
            PathState& p = *path[l];
            const B& bsdf = *bsdfs[l];
            const bool rows = (on_rows >> l & 1u) != 0;
            const Vec3f wo_local{wo_local_rows.x[l], wo_local_rows.y[l], wo_local_rows.z[l]};
            if (lit >> l & 1u) {
                const Vec3f light_wi{ls.wi.x[l], ls.wi.y[l], ls.wi.z[l]};
                Vec3f wi_local{};
                bool agrees;
                Spectrum f;
                if (rows) {
                    if constexpr (bsdf_transmits<B>)
                        agrees = geometry_agrees_with_shading(sf[l], light_wi, g.wi_local.z[l]);
                    else
                        agrees = (light_above >> l & 1u) != 0;
                    f = agrees ? Spectrum{base.light_f.x[l], base.light_f.y[l], base.light_f.z[l]} : Spectrum{};
                } else {
                    wi_local = sf[l].frame.to_local(light_wi);
                    if constexpr (bsdf_transmits<B>)
                        agrees = geometry_agrees_with_shading(sf[l], light_wi, wi_local.z);
                    else
                        agrees = reflects_above_geometry(sf[l], light_wi);
                    f = agrees ? bsdf.eval(wo_local, wi_local) : Spectrum{};
                }
                if (agrees && !is_black(f)) {
                    ++counters.shadow_rays;
                    queued |= 1u << l;
                    PendingShadow& pending =
                        stream.shadows[stream.shadow_count + static_cast<std::uint32_t>(std::popcount(queued)) - 1];
                    pending.slot = stream.live[index[l]];
                    const Spectrum radiance{ls.radiance.x[l], ls.radiance.y[l], ls.radiance.z[l]};
                    const float light_pdf = ls.pdf[l];
                    if (ls.delta >> l & 1u) {
                        pending.contribution = p.throughput * f * radiance / light_pdf;
                    } else {
                        const float bsdf_pdf = rows ? base.light_pdf[l] : bsdf.pdf(wo_local, wi_local);
                        const float w = power_heuristic(light_pdf, bsdf_pdf);
                        pending.contribution = p.throughput * f * radiance * (w / light_pdf);
                    }
                }
            }
            BsdfSample bs;
            if (rows) {
                bs.pdf = base.pdf[l];
                bs.weight = {base.weight.x[l], base.weight.y[l], base.weight.z[l]};
                bs.wi = {base.wi.x[l], base.wi.y[l], base.wi.z[l]};
                if constexpr (bsdf_transmits<B>) bs.is_delta = (base.delta >> l & 1u) != 0;
            } else {
                bs = bsdf.sample(wo_local, {u_bsdf[0][l], u_bsdf[1][l]}, u_bsdf[2][l]);
            }
            const std::uint32_t i = index[l];
            if (!(bs.pdf > 0.0f) || is_black(bs.weight)) {
                stream.ended[i] = 1;
                continue;
            }
            bool agrees;
            if (rows) {
                wi[l] = {g.wi.x[l], g.wi.y[l], g.wi.z[l]};
                if constexpr (bsdf_transmits<B>)
                    agrees = geometry_agrees_with_shading(sf[l], wi[l], bs.wi.z);
                else
                    agrees = (sample_above >> l & 1u) != 0;
            } else {
                wi[l] = sf[l].frame.to_world(bs.wi);
                if constexpr (bsdf_transmits<B>)
                    agrees = geometry_agrees_with_shading(sf[l], wi[l], bs.wi.z);
                else
                    agrees = reflects_above_geometry(sf[l], wi[l]);
            }
            if (!agrees) {
                stream.ended[i] = 1;
                continue;
            }
            p.throughput *= bs.weight;
            p.prev_bsdf_pdf = bs.pdf;
            p.prev_delta = bs.is_delta;
            p.prev_p = sh[l].point.p;
            p.prev_n = sf[l].frame.z;
            going |= 1u << l;
            if (russian_roulette_applies(p.depth)) {
                roulette |= 1u << l;
                survive[l] = russian_roulette_survival(p.throughput);
            }
        }
        if (queued) queue_shadow_rays(stream, queued);
        if (going == 0) return;

        // Russian roulette and the next rays, their origins spawned on rows of 8 lanes
        // (geom/spawn_lanes.h: offset_ray_origin_normalized's bits; idle lanes hold stale
        // values).
        float u_roulette[1][lanes];
        if (roulette) timer.sample([&] { draw_lanes(samplers, roulette, u_roulette); });
        Vec3Lanes &wi_rows = g.wi, &origin = g.origin;
        for (int l = 0; l < count; ++l)
            if (going >> l & 1u) put_lane(wi_rows, l, wi[l]);
        offset_ray_origins_normalized(geo.p, geo.error, geo.spawn_n, wi_rows, origin);
        for (int l = 0; l < count; ++l) {
            if (!(going >> l & 1u)) continue;
            const std::uint32_t i = index[l];
            PathState& p = *path[l];
            if (roulette >> l & 1u) {
                if (u_roulette[0][l] >= survive[l]) {
                    stream.ended[i] = 1;
                    continue;
                }
                p.throughput = p.throughput / survive[l];
            }
            stream.rays[i] = Ray{{origin.x[l], origin.y[l], origin.z[l]}, 0.0f, wi[l], INFINITY};
            ++counters.bounce_rays;
        }
    }

    /// Float r of lanes_of[l] from byte `offset` on = rows[r][l] (geom/lane_scatter.h): each
    /// of the 8 structures must have room for 8 floats from there, which the static_asserts
    /// below check for the fields written.
    template <class T>
    static void lanes_from_rows(T* lanes_of, std::size_t offset, std::initializer_list<const float*> rows) noexcept {
        float* to[lanes];
        for (int l = 0; l < lanes; ++l)
            to[l] = reinterpret_cast<float*>(reinterpret_cast<unsigned char*>(&lanes_of[l]) + offset);
        const float* from[lanes] = {};
        int r = 0;
        for (const float* row : rows) from[r++] = row;
        transpose_rows_to_lanes(from, to);
    }
    static_assert(std::is_standard_layout_v<SurfaceHit> && std::is_standard_layout_v<ShadingFrame>);
    static_assert(offsetof(SurfaceHit, spawn_normal) == offsetof(SurfaceHit, ng) + sizeof(Vec3f) &&
                  offsetof(SurfaceHit, ns) == offsetof(SurfaceHit, spawn_normal) + sizeof(Vec3f) &&
                  offsetof(SurfaceHit, ns) + sizeof(Vec3f) <= offsetof(SurfaceHit, uv));
    static_assert(offsetof(SurfaceHit, point) + sizeof(SurfacePoint) == offsetof(SurfaceHit, ng) &&
                  offsetof(SurfaceHit, spawn_normal) + 8 * sizeof(float) <= sizeof(SurfaceHit));
    static_assert(offsetof(ShadingFrame, frame) == 0 && sizeof(Frame) == 9 * sizeof(float) &&
                  offsetof(ShadingFrame, ng) == sizeof(Frame) && 13 * sizeof(float) <= sizeof(ShadingFrame));
    static_assert(sizeof(SurfacePoint) == 6 * sizeof(float) && sizeof(Vec3f) == 3 * sizeof(float));
    static_assert(std::is_standard_layout_v<TraceHit> && offsetof(TraceHit, beta) == offsetof(TraceHit, t) + sizeof(float) &&
                  offsetof(TraceHit, gamma) == offsetof(TraceHit, beta) + sizeof(float));
    static_assert(std::is_standard_layout_v<Ray> && sizeof(Ray) == 8 * sizeof(float) &&
                  offsetof(Ray, t_min) == 3 * sizeof(float) && offsetof(Ray, d) == 4 * sizeof(float) &&
                  offsetof(Ray, t_max) == 7 * sizeof(float));

    /// Rows (o.x, o.y, o.z, t_min, d.x, d.y, d.z, t_max) to 8 Rays in registers (one 8 x 8
    /// transpose, geom/lane_rows.h): ray[l] is lane l's Ray, for a 32-byte store into place.
    static void ray_lanes(const Vec3Lanes& o, __m256 t_min, const Vec3Lanes& d, __m256 t_max, __m256 ray[lanes]) noexcept {
        ray[0] = _mm256_load_ps(o.x), ray[1] = _mm256_load_ps(o.y), ray[2] = _mm256_load_ps(o.z), ray[3] = t_min;
        ray[4] = _mm256_load_ps(d.x), ray[5] = _mm256_load_ps(d.y), ray[6] = _mm256_load_ps(d.z), ray[7] = t_max;
        transpose8x8(ray);
    }
    static void store_ray(Ray& to, __m256 ray) noexcept { _mm256_storeu_ps(reinterpret_cast<float*>(&to), ray); }

    static void put_lane(Vec3Lanes& rows, int l, Vec3f v) noexcept {
        rows.x[l] = v.x;
        rows.y[l] = v.y;
        rows.z[l] = v.z;
    }

    /// The per-path loop's shadow rays (PathIntegrator::visible) of the lanes in `queued`, in
    /// lane order after the bounce's earlier ones, from the rows of the surface stage
    /// (stream.lanes.geometry) and of the light samples (stream.lanes.light): both ends offset
    /// off their surfaces, the offsets of the 8 lanes at once (geom/spawn_lanes.h), and
    /// the direction and extent by selects (idle lanes work on stale values, never stored).
    static void queue_shadow_rays(PathStream& stream, unsigned queued) noexcept {
        ShadingLanes& g = stream.lanes;
        const SurfaceGeometryLanes& geo = g.geometry;
        const LightSampleLanes& ls = g.light;
        Vec3Lanes &back = g.back, &origin = g.shadow_origin, &target = g.shadow_target, &d = g.shadow_d;
        const __m256 sign = _mm256_set1_ps(-0.0f);
        const __m256 wx = _mm256_load_ps(ls.wi.x), wy = _mm256_load_ps(ls.wi.y), wz = _mm256_load_ps(ls.wi.z);
        _mm256_store_ps(back.x, _mm256_xor_ps(wx, sign));
        _mm256_store_ps(back.y, _mm256_xor_ps(wy, sign));
        _mm256_store_ps(back.z, _mm256_xor_ps(wz, sign));
        offset_ray_origins_normalized(geo.p, geo.error, geo.spawn_n, ls.wi, origin);
        offset_ray_origins_normalized(ls.point, ls.error, ls.spawn_n, back, target);
        // std::isinf(distance): toward wi without end; else the segment to the delta light's
        // point or the offset target (t in units of |d|).
        const __m256 infinite = _mm256_cmp_ps(_mm256_andnot_ps(sign, _mm256_load_ps(ls.distance)),
                                              _mm256_set1_ps(INFINITY), _CMP_EQ_OQ);
        const __m256 delta = _mm256_castsi256_ps(_mm256_cmpgt_epi32(
            _mm256_and_si256(_mm256_set1_epi32(static_cast<int>(ls.delta)), _mm256_setr_epi32(1, 2, 4, 8, 16, 32, 64, 128)),
            _mm256_setzero_si256()));
        const auto axis = [&](const float* point, const float* offset, const float* o, __m256 w, float* out) {
            const __m256 to = _mm256_blendv_ps(_mm256_load_ps(offset), _mm256_load_ps(point), delta);
            _mm256_store_ps(out, _mm256_blendv_ps(_mm256_sub_ps(to, _mm256_load_ps(o)), w, infinite));
        };
        axis(ls.point.x, target.x, origin.x, wx, d.x);
        axis(ls.point.y, target.y, origin.y, wy, d.y);
        axis(ls.point.z, target.z, origin.z, wz, d.z);
        __m256 ray[lanes];
        ray_lanes(origin, _mm256_setzero_ps(), d, _mm256_blendv_ps(_mm256_set1_ps(1.0f), _mm256_set1_ps(INFINITY), infinite),
                  ray);
        for (int l = 0; l < lanes; ++l)
            if (queued >> l & 1u) store_ray(stream.shadow_rays[stream.shadow_count++], ray[l]);
    }

    const Scene& scene_;
    const Accel<R>& accel_;
    const LightSampler& lights_;
    const RenderOptions& options_;
    std::vector<TriangleNormals> normals_;
    std::vector<std::optional<GltfMaterialParams>> constant_params_;
    /// Whether any material can cut a hit away (alpha MASK or BLEND), and whether the scene
    /// stores tangents (scene/scene.h), as the per-path loop decides them: without either,
    /// none of the stages for them runs. (Initialised after scene_, which they read.)
    bool has_alpha_ = has_alpha_cut_outs(scene_);
    bool has_normal_maps_ = !scene_.vertex_tangent.empty();
};

}  // namespace tripla
