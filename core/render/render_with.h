#pragma once
// The render loop for one record type and one BSDF type (isect_dispatch.cpp instantiates
// it): tiles of 16 x 16 pixels in parallel, one pass per sample index.
#include <oneapi/tbb/blocked_range2d.h>
#include <oneapi/tbb/enumerable_thread_specific.h>
#include <oneapi/tbb/parallel_for.h>
#include <oneapi/tbb/task_arena.h>

#include <atomic>
#include <chrono>
#include <utility>

#include "render/accel.h"
#include "render/camera_rays.h"
#include "render/integrator.h"
#include "render/render.h"

namespace tripla::detail {

/// 16 x 16: 256 pixels amortise the task overhead, and a 640 x 480 image still makes 1200
/// tasks for load balance.
inline constexpr std::uint32_t tile_size = 16;

template <TriangleRecord R, Bsdf B>
RenderResult render_with(const Scene& scene, const RenderOptions& options, const Camera& camera,
                         std::uint32_t width, std::uint32_t height, const ProgressFn& progress) {
    // The pixels [x0, x1) x [y0, y1) of the full width x height image and the sample
    // indices [sample_first, sample_first + sample_count). Buffers hold only the region; the
    // sampler and the camera ray take full-image coordinates (render.h: a part computes the
    // whole render's values).
    const PixelRegion region = options.crop ? *options.crop : PixelRegion{0, 0, width, height};
    const std::uint32_t sample_first = options.sample_first;
    const std::uint32_t sample_count = options.sample_count ? options.sample_count : options.spp - sample_first;
    RenderResult result;
    result.width = region.width();
    result.height = region.height();
    const Accel<R> accel(scene.triangles);
    const LightSampler lights(scene);
    const PathIntegrator<R, B> integrator(scene, accel, lights, options);
    const CameraRays camera_rays(camera, width, height);
    const std::size_t pixels = static_cast<std::size_t>(region.width()) * region.height();
    std::vector<double> sum(3 * pixels, 0.0);
    std::vector<double> albedo_sum, normal_sum, depth_sum;
    std::vector<std::uint32_t> depth_count;
    if (options.aovs.albedo) albedo_sum.assign(3 * pixels, 0.0);
    if (options.aovs.normal) normal_sum.assign(3 * pixels, 0.0);
    if (options.aovs.depth) depth_sum.assign(pixels, 0.0), depth_count.assign(pixels, 0);

    tbb::enumerable_thread_specific<PathCounters> counters;
    const int threads = options.threads ? static_cast<int>(options.threads)
                                        : tbb::this_task_arena::max_concurrency();
    tbb::task_arena arena(threads);
    const auto start = std::chrono::steady_clock::now();
    std::uint32_t passes = 0;
    std::atomic<std::uint64_t> tiles_done{0};
    const std::uint64_t tiles_per_pass =
        ((region.width() + tile_size - 1) / tile_size) *
        static_cast<std::uint64_t>((region.height() + tile_size - 1) / tile_size);
    const std::uint64_t total_tiles = tiles_per_pass * sample_count;
    for (std::uint32_t s = sample_first; s < sample_first + sample_count; ++s) {
        arena.execute([&] {
            tbb::parallel_for(
                tbb::blocked_range2d<std::uint32_t>(region.y0, region.y1, tile_size, region.x0, region.x1, tile_size),
                [&](const tbb::blocked_range2d<std::uint32_t>& tile) {
                    PathCounters& c = counters.local();
                    for (std::uint32_t y = tile.rows().begin(); y < tile.rows().end(); ++y) {
                        for (std::uint32_t x = tile.cols().begin(); x < tile.cols().end(); ++x) {
                            const std::size_t p = static_cast<std::size_t>(y - region.y0) * region.width() + (x - region.x0);
                            SobolSampler sampler(static_cast<std::size_t>(y) * width + x, s, options.seed);
                            const Vec2f jitter = sampler.get_2d();
                            const Ray ray = camera_rays.generate(x, y, jitter.x, jitter.y);
                            FirstHit first;
                            const Spectrum L = integrator.radiance(ray, sampler, c, options.aovs.any() ? &first : nullptr);
                            sum[3 * p] += static_cast<double>(L.r);
                            sum[3 * p + 1] += static_cast<double>(L.g);
                            sum[3 * p + 2] += static_cast<double>(L.b);
                            if (!albedo_sum.empty()) {
                                albedo_sum[3 * p] += static_cast<double>(first.albedo.r);
                                albedo_sum[3 * p + 1] += static_cast<double>(first.albedo.g);
                                albedo_sum[3 * p + 2] += static_cast<double>(first.albedo.b);
                            }
                            if (!normal_sum.empty()) {
                                normal_sum[3 * p] += static_cast<double>(first.normal.x);
                                normal_sum[3 * p + 1] += static_cast<double>(first.normal.y);
                                normal_sum[3 * p + 2] += static_cast<double>(first.normal.z);
                            }
                            if (!depth_sum.empty() && std::isfinite(first.depth)) {
                                depth_sum[p] += static_cast<double>(first.depth);
                                ++depth_count[p];
                            }
                        }
                    }
                    const std::uint64_t done = tiles_done.fetch_add(1, std::memory_order_relaxed) + 1;
                    if (progress) progress(static_cast<double>(done) / static_cast<double>(total_tiles));
                },
                tbb::simple_partitioner());
        });
        ++passes;
        const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
        if (options.time_limit_s > 0 && elapsed >= options.time_limit_s) break;
    }
    const double render_ms =
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
    if (progress) progress(1.0);

    const double inv = 1.0 / passes;
    result.rgb.resize(3 * pixels);
    for (std::size_t i = 0; i < 3 * pixels; ++i) result.rgb[i] = static_cast<float>(sum[i] * inv);
    if (!albedo_sum.empty()) {
        result.albedo.resize(3 * pixels);
        for (std::size_t i = 0; i < 3 * pixels; ++i) result.albedo[i] = static_cast<float>(albedo_sum[i] * inv);
    }
    if (!normal_sum.empty()) {
        result.normal.resize(3 * pixels);
        for (std::size_t i = 0; i < 3 * pixels; ++i) result.normal[i] = static_cast<float>(normal_sum[i] * inv);
    }
    if (!depth_sum.empty()) {
        result.depth.resize(pixels);
        for (std::size_t i = 0; i < pixels; ++i)
            result.depth[i] = depth_count[i] ? static_cast<float>(depth_sum[i] / depth_count[i]) : INFINITY;
        result.depth_hits = std::move(depth_count);
    }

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
    st.render_ms = render_ms;
    st.sah_cost = accel.report().sah_cost;
    st.bytes_per_tri = accel.report().bytes_per_tri;
    st.bvh_degenerate = accel.report().degenerate;
    st.camera_rays = total.camera_rays;
    st.bounce_rays = total.bounce_rays;
    st.shadow_rays = total.shadow_rays;
    st.nonfinite_samples = total.nonfinite_samples;
    return result;
}

}  // namespace tripla::detail
