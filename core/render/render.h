#pragma once
/// `render(scene, options)`: the whole picture. Builds the acceleration structure for the
/// chosen record type, path traces every pixel with `spp` samples over tiles in parallel
/// (TBB), and returns the image (plain per-pixel averages: a box filter) with AOVs and the
/// numbers of the timing report.
///
/// Determinism: every sample's value is a pure function of (pixel, sample index, seed), and
/// each pixel sums its samples in index order, so the image is bit-identical for any
/// `threads` (tests/unit/render/render_test.cpp, SameImageForAnyThreadCount).
/// With `time_limit_s`, samples are taken in passes of one sample per pixel and the render
/// stops after the pass during which the limit passed; the report says how many were done.
/// A part of a split render (`crop`, `sample_first`/`sample_count`) computes, for its pixels
/// and sample indices, exactly the values of the whole render (the sampler and the camera
/// ray take the pixel's coordinates in the full image), so merging parts reproduces it
/// (split/merge_parts.h; tests/unit/render/split_merge_test.cpp).
/// Thread safety: uses its own TBB arena; the scene is only read.
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "render/phase_shares.h"
#include "render/render_options.h"
#include "render/render_plan.h"
#include "scene/scene.h"

namespace tripla {

/// The environment map's part of a render (`--env FILE`): zeros without one.
struct EnvironmentStats {
    std::uint32_t width = 0, height = 0;  ///< of the map sampled (1 x 1 when uniform)
    bool collapsed_uniform = false;       ///< a uniform map, sampled as the constant
    double build_ms = 0;                  ///< building its sampling tables (TBB, all threads)
    std::uint64_t table_bytes = 0;        ///< the tables' size (the texels not included)
    bool sampled = false;                 ///< a light (map or constant) that carries light
};

struct RenderStats {
    std::string isect;          ///< record name
    std::string bsdf;           ///< "lambert", "gltf" or "gltf-transmission"
    std::uint32_t width = 0, height = 0;  ///< the full image
    PixelRegion region;         ///< the pixels rendered (the full image unless cropped)
    std::uint32_t spp_requested = 0;  ///< samples per pixel of the whole render
    std::uint32_t sample_first = 0;   ///< first sample index taken
    std::uint32_t spp_done = 0;       ///< samples taken, from sample_first on
    std::uint32_t threads = 0;
    double build_ms = 0;        ///< acceleration structure
    std::uint32_t build_threads = 0;  ///< the build's TBB threads (all hardware threads)
    double render_ms = 0;       ///< path tracing, wall time
    double sah_cost = 0;
    double bytes_per_tri = 0;
    std::size_t bvh_degenerate = 0;
    BvhQuality bvh_quality = BvhQuality::fast;
    std::size_t bvh_spatial_splits = 0;  ///< nodes split spatially (bvh_quality high)
    /// Instancing (scene/instances.h, render/accel.h): 0 instances for one flattened BVH.
    std::size_t instances = 0, prototypes = 0;
    std::uint64_t drawn_triangles = 0;  ///< triangles traced, each instance's counted
    std::size_t accel_bytes = 0;        ///< nodes, packs, slot maps, top level
    std::uint64_t camera_rays = 0, bounce_rays = 0, shadow_rays = 0;
    std::uint64_t nonfinite_samples = 0;
    std::size_t lights = 0;     ///< light sampler entries (emissive triangles + punctual + environment)
    std::string camera;         ///< name of the camera used, or "auto-framed"
    EnvironmentStats environment;
    PhaseShares phases;  ///< with RenderOptions::phase_times (render/phase_timer.h)
    /// The integrator that rendered, "path" or "batched" (render/integrator_choice.h), the one
    /// asked for, and why the per-path loop rendered when that was not what was asked.
    std::string integrator = "path";
    std::string integrator_requested = "auto";
    std::string integrator_reason;
    /// Batched renders (render/path_stream.h): active lanes / lanes of the SoA shading
    /// stages, and paths in flight / the stream's size, averaged over the stream's bounces.
    double lane_utilisation = 0;
    double stream_occupancy = 0;
};

struct RenderResult {
    std::uint32_t width = 0, height = 0;  ///< of the rendered region (stats.region)
    std::vector<float> rgb;     ///< 3 floats per pixel, row 0 at the top
    std::vector<float> albedo;  ///< 3 per pixel, when requested
    std::vector<float> normal;  ///< 3 per pixel, when requested
    std::vector<float> depth;   ///< 1 per pixel, when requested (inf where every sample missed)
    std::vector<std::uint32_t> depth_hits;  ///< with depth: samples that hit, which weight it
    RenderStats stats;
};

/// Progress: called from worker threads with the fraction done in [0, 1] (monotonic).
using ProgressFn = std::function<void(double fraction_done)>;

/// Plans (render/render_plan.h) and renders. Throws PlanError (a std::invalid_argument)
/// when the plan is impossible.
RenderResult render(const Scene& scene, const RenderOptions& options, const ProgressFn& progress = {});

/// Renders a plan made by plan_render(scene, options) for the same scene and options.
RenderResult render(const Scene& scene, const RenderPlan& plan, const RenderOptions& options,
                    const ProgressFn& progress = {});

}  // namespace tripla
