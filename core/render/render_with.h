#pragma once
// The render loop for one record type and one BSDF type (render/render_bsdfs.h: one
// translation unit per BSDF instantiates it for every record): tiles of 16 x 16 pixels in parallel, one task per tile for all of its samples (with
// --time-limit, one pass per sample index instead, so the render can stop between passes).
#include <oneapi/tbb/blocked_range2d.h>
#include <oneapi/tbb/enumerable_thread_specific.h>
#include <oneapi/tbb/parallel_for.h>
#include <oneapi/tbb/task_arena.h>

#include <atomic>
#include <chrono>
#include <optional>
#include <type_traits>
#include <utility>

#include "image/film.h"
#include "render/accel.h"
#include "render/batched_integrator.h"
#include "render/camera_rays.h"
#include "render/env_map_light.h"
#include "render/integrator.h"
#include "render/integrator_choice.h"
#include "render/phase_timer.h"
#include "render/render.h"

namespace tripla::detail {

/// The class of BSDF B, for the choice of integrator.
template <Bsdf B>
inline constexpr BsdfClass bsdf_class = std::is_same_v<B, LambertBsdf> ? BsdfClass::lambert
                                        : bsdf_transmits<B>             ? BsdfClass::gltf_transmission
                                                                        : BsdfClass::gltf;

/// 16 x 16: 256 pixels amortise the task overhead, and a 640 x 480 image still makes 1200
/// tasks for load balance.
inline constexpr std::uint32_t tile_size = 16;

template <PackedRecord R, Bsdf B>
RenderResult render_with(const Scene& scene, const RenderPlan& plan, const RenderOptions& options,
                         const ProgressFn& progress) {
    // The pixels [x0, x1) x [y0, y1) of the full width x height image and the sample
    // indices [sample_first, sample_first + sample_count). Buffers hold only the region; the
    // sampler and the camera ray take full-image coordinates (render.h: a part computes the
    // whole render's values).
    // Not a structured binding: the lambdas below capture these, which clang 14 (the fuzz
    // build, tests/fuzz/README.md) cannot do for one.
    const std::uint32_t width = plan.image.width, height = plan.image.height;
    const PixelRegion region = plan.region;
    const std::uint32_t sample_first = plan.sample_first;
    const std::uint32_t sample_count = plan.samples_per_pixel;
    RenderResult result;
    result.width = region.width();
    result.height = region.height();
    // Built outside the render's arena, so the BVH build runs on all hardware threads
    // whatever --threads says (it is a short phase; --threads caps the render).
    const std::uint32_t build_threads = static_cast<std::uint32_t>(tbb::this_task_arena::max_concurrency());
    // Two levels when the scene has instances (render/accel.h).
    SahBuildOptions build_options;
    build_options.spatial_splits = spatial_split_budget(options.bvh_quality);
    const Accel<R> accel(scene, build_options, options.bounce_trace);
    const EnvironmentLight environment = make_environment_light(options);
    const LightSampler lights(scene, &environment, options.light_pick);
    // One integrator per render (render/integrator_choice.h).
    const IntegratorChoice choice = choose_integrator(options.integrator, bsdf_class<B>);
    std::optional<PathIntegrator<R, B>> integrator;
    std::optional<BatchedIntegrator<R, B>> batched;
    if (choice.batched)
        batched.emplace(scene, accel, lights, options);
    else
        integrator.emplace(scene, accel, lights, options);
    tbb::enumerable_thread_specific<PathStream> streams;
    const CameraRays camera_rays(plan.camera, width, height);
    // One pixel is written by the one task of its tile in each pass, passes in sample order
    // (Film's determinism contract).
    Film film(static_cast<int>(region.width()), static_cast<int>(region.height()), options.aovs);
    const bool aovs = options.aovs.any();

    tbb::enumerable_thread_specific<PathCounters> counters;
    tbb::enumerable_thread_specific<SobolSeedCache> seed_caches;  // 4 KiB each
    const int threads = options.threads ? static_cast<int>(options.threads)
                                        : tbb::this_task_arena::max_concurrency();
    tbb::task_arena arena(threads);
    std::optional<PhaseProfile> profile;
    if (options.phase_times) profile.emplace();
    const auto start = std::chrono::steady_clock::now();
    std::uint32_t passes = 0;
    std::atomic<std::uint64_t> tiles_done{0};
    const std::uint64_t tiles_per_pass =
        ((region.width() + tile_size - 1) / tile_size) *
        static_cast<std::uint64_t>((region.height() + tile_size - 1) / tile_size);
    const std::uint64_t total_tiles = tiles_per_pass * sample_count;
    // One camera sample of pixel (x, y), full-image coordinates, added to the film; with
    // PhaseTimer, its phases are tagged for the profile (render/phase_timer.h).
    const auto sample_with = [&]<class Timer>(std::uint32_t x, std::uint32_t y, std::uint32_t s, PathCounters& c,
                                              SobolSeedCache* seeds, Timer& timer) {
        SobolSampler sampler(static_cast<std::size_t>(y) * width + x, s, options.seed, seeds);
        const Vec2f jitter = timer.sample([&] { return sampler.get_2d(); });
        const Ray ray = camera_rays.generate(x, y, jitter.x, jitter.y);
        FirstHit first;
        const Spectrum L = integrator->radiance(ray, sampler, c, aovs ? &first : nullptr, timer);
        const int fx = static_cast<int>(x - region.x0), fy = static_cast<int>(y - region.y0);
        timer.in(Phase::film, [&] {
            if (aovs)
                film.add_sample(fx, fy, L, AovSample{first.albedo, first.normal, first.depth});
            else
                film.add_sample(fx, fy, L);
        });
    };
    const auto take_sample = [&](std::uint32_t x, std::uint32_t y, std::uint32_t s, PathCounters& c,
                                 SobolSeedCache* seeds) {
        PhaseTimer timer;
        timer.in(Phase::shade, [&] { sample_with(x, y, s, c, seeds, timer); });
    };
    // Samples [s, s + count) of every pixel of a tile by the batched integrator, each pixel's
    // samples to the film in index order.
    const auto batched_tile = [&](const tbb::blocked_range2d<std::uint32_t>& tile, std::uint32_t s,
                                  std::uint32_t count, PathCounters& c) {
        PathStream& stream = streams.local();
        const auto commit = [&](std::uint32_t x, std::uint32_t y, Spectrum L, const FirstHit* first) {
            const int fx = static_cast<int>(x - region.x0), fy = static_cast<int>(y - region.y0);
            if (first)
                film.add_sample(fx, fy, L, AovSample{first->albedo, first->normal, first->depth});
            else
                film.add_sample(fx, fy, L);
        };
        PhaseTimer timer;
        timer.in(Phase::shade, [&] {
            batched->render_tile(tile, s, count, width, camera_rays, aovs, stream, c, timer, commit);
        });
    };
    const tbb::blocked_range2d<std::uint32_t> tiles(region.y0, region.y1, tile_size, region.x0,
                                                     region.x1, tile_size);
    if (options.time_limit_s > 0) {
        // Passes of one sample per pixel, so the render can stop between passes.
        for (std::uint32_t s = sample_first; s < sample_first + sample_count; ++s) {
            arena.execute([&] {
                tbb::parallel_for(
                    tiles,
                    [&](const tbb::blocked_range2d<std::uint32_t>& tile) {
                        PathCounters& c = counters.local();
                        if (batched)
                            batched_tile(tile, s, 1, c);
                        else
                            for (std::uint32_t y = tile.rows().begin(); y < tile.rows().end(); ++y)
                                for (std::uint32_t x = tile.cols().begin(); x < tile.cols().end(); ++x)
                                    take_sample(x, y, s, c, nullptr);
                        const std::uint64_t done = tiles_done.fetch_add(1, std::memory_order_relaxed) + 1;
                        if (progress) progress(static_cast<double>(done) / static_cast<double>(total_tiles));
                    },
                    tbb::simple_partitioner());
            });
            ++passes;
            const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
            if (elapsed >= options.time_limit_s) break;
        }
    } else {
        // One task per tile for all of its samples: no barrier per sample pass, and each
        // pixel's samples run back to back. A pixel still sums its samples in index order.
        arena.execute([&] {
            tbb::parallel_for(
                tiles,
                [&](const tbb::blocked_range2d<std::uint32_t>& tile) {
                    PathCounters& c = counters.local();
                    if (batched) {
                        batched_tile(tile, sample_first, sample_count, c);
                    } else {
                        // The pixel's draw seeds, hashed by its first sample, reused by the rest.
                        SobolSeedCache& seeds = seed_caches.local();
                        for (std::uint32_t y = tile.rows().begin(); y < tile.rows().end(); ++y)
                            for (std::uint32_t x = tile.cols().begin(); x < tile.cols().end(); ++x)
                                for (std::uint32_t s = sample_first; s < sample_first + sample_count; ++s)
                                    take_sample(x, y, s, c, &seeds);
                    }
                    const std::uint64_t done =
                        tiles_done.fetch_add(sample_count, std::memory_order_relaxed) + sample_count;
                    if (progress) progress(static_cast<double>(done) / static_cast<double>(total_tiles));
                },
                tbb::simple_partitioner());
        });
        passes = sample_count;
    }
    const double render_ms =
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
    if (profile) {
        result.stats.phases = profile->shares();
        profile.reset();
    }
    if (progress) progress(1.0);

    FilmAverages averages = film.averages();
    result.rgb = std::move(averages.rgb);
    result.albedo = std::move(averages.albedo);
    result.normal = std::move(averages.normal);
    result.depth = std::move(averages.depth);
    result.depth_hits = std::move(averages.depth_hits);

    PathCounters total;
    for (const PathCounters& c : counters) total += c;
    RenderStats& st = result.stats;
    st.isect = std::string(R::name());
    st.width = width;
    st.height = height;
    st.region = region;
    st.spp_requested = options.spp;
    st.sample_first = sample_first;
    st.spp_done = passes;
    st.threads = static_cast<std::uint32_t>(threads);
    st.build_ms = accel.report().build_ms;
    st.build_threads = build_threads;
    st.render_ms = render_ms;
    st.sah_cost = accel.report().sah_cost;
    st.bytes_per_tri = accel.report().bytes_per_tri;
    st.bvh_degenerate = accel.report().degenerate;
    st.bvh_quality = options.bvh_quality;
    st.bvh_spatial_splits = accel.report().spatial_splits;
    st.instances = accel.report().instances;
    st.prototypes = accel.report().prototypes;
    st.drawn_triangles = scene.drawn_triangle_count;
    st.accel_bytes = accel.report().bytes;
    if (options.environment_map) {
        st.environment.width = environment.width();
        st.environment.height = environment.height();
        st.environment.build_ms = environment.build_ms();
        st.environment.table_bytes = environment.table_bytes();
        st.environment.collapsed_uniform = environment.collapsed_uniform();
    }
    st.environment.sampled = lights.environment() != nullptr;
    st.camera_rays = total.camera_rays;
    st.bounce_rays = total.bounce_rays;
    st.shadow_rays = total.shadow_rays;
    st.nonfinite_samples = total.nonfinite_samples + film.nonfinite_samples();
    st.integrator = choice.batched ? "batched" : "path";
    st.integrator_requested = std::string(integrator_name(options.integrator));
    st.integrator_reason = choice.reason;
    StreamCounters stream_total;
    for (const PathStream& p : streams) stream_total += p.counters;
    if (stream_total.lanes_total > 0)
        st.lane_utilisation =
            static_cast<double>(stream_total.lanes_active) / static_cast<double>(stream_total.lanes_total);
    if (stream_total.capacity > 0)
        st.stream_occupancy =
            static_cast<double>(stream_total.paths_in_flight) / static_cast<double>(stream_total.capacity);
    return result;
}

}  // namespace tripla::detail
