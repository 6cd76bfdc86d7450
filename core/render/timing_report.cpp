#include "render/timing_report.h"

#include "render/machine_info.h"
#include "render/phase_timer.h"
#include "render/report_header.h"

#include <nlohmann/json.hpp>

#include <cstdio>
#include <thread>

namespace tripla {
namespace {

double rays_per_second(const RenderStats& s) {
    const double rays = static_cast<double>(s.camera_rays + s.bounce_rays + s.shadow_rays);
    return s.render_ms > 0 ? rays / (s.render_ms * 1e-3) : 0.0;
}

}  // namespace

std::string timing_report_json(const RenderStats& s, const ReportContext& c) {
    nlohmann::ordered_json j;
    ReportHeader h;
    h.scene = c.scene_path;
    h.output = c.output_path;
    h.isect = s.isect;
    h.bsdf = s.bsdf;
    h.camera = s.camera;
    h.width = s.width;
    h.height = s.height;
    h.spp_requested = s.spp_requested;
    h.spp = s.spp_done;
    h.region = s.region;
    h.sample_first = s.sample_first;
    h.seed = c.seed;
    h.max_depth = c.max_depth;
    write_report_header(j, h);
    j["threads"] = s.threads;
    j["triangles"] = c.triangles;
    j["lights"] = s.lights;
    j["time_ms"] = {{"load", c.load_ms}, {"build", s.build_ms}, {"render", s.render_ms}, {"write", c.write_ms}};
    const double build_and_render_ms = s.build_ms + s.render_ms;
    j["bvh"] = {{"sah_cost", s.sah_cost}, {"bytes_per_tri", s.bytes_per_tri}, {"degenerate_left_out", s.bvh_degenerate},
                {"build_threads", s.build_threads},
                {"quality", s.bvh_quality == BvhQuality::high ? "high" : "fast"},
                {"spatial_splits", s.bvh_spatial_splits},
                {"build_share", build_and_render_ms > 0 ? s.build_ms / build_and_render_ms : 0.0}};
    if (s.instances > 0)
        j["instancing"] = {{"instances", s.instances}, {"prototypes", s.prototypes},
                           {"unique_triangles", c.triangles}, {"drawn_triangles", s.drawn_triangles},
                           {"accel_bytes", s.accel_bytes}};
    // Chosen once per render (render/integrator_choice.h); a batched render's lanes and
    // stream (render/path_stream.h).
    nlohmann::ordered_json integrator = {{"used", s.integrator}, {"requested", s.integrator_requested}};
    if (!s.integrator_reason.empty()) integrator["reason"] = s.integrator_reason;
    if (s.integrator == "batched") {
        integrator["lane_utilisation"] = s.lane_utilisation;
        integrator["stream_occupancy"] = s.stream_occupancy;
    }
    j["integrator"] = integrator;
    j["rays"] = {{"camera", s.camera_rays}, {"bounce", s.bounce_rays}, {"shadow", s.shadow_rays},
                 {"mrays_per_s", rays_per_second(s) * 1e-6}};
    if (!c.env_file.empty()) {
        const EnvironmentStats& e = s.environment;
        j["environment"] = {{"map", c.env_file}, {"width", e.width}, {"height", e.height},
                            {"uniform_as_constant", e.collapsed_uniform},
                            {"time_ms", {{"load", c.env_load_ms}, {"build", e.build_ms}}},
                            {"table_bytes", e.table_bytes}, {"build_threads", s.build_threads}};
    }
    if (s.phases.signals > 0) {
        // render/phase_timer.h: shares of the profiling signals, scaled to the render's time.
        const PhaseShares& p = s.phases;
        j["phases"] = {{"signals", p.signals},
                       {"tick_us", kPhaseTickUs},
                       {"share", {{"trace", p.trace}, {"shade", p.shade}, {"sample", p.sample}, {"film", p.film},
                                  {"other", p.other}}},
                       {"render_ms",
                        {{"trace", p.trace * s.render_ms},
                         {"shade", p.shade * s.render_ms},
                         {"sample", p.sample * s.render_ms},
                         {"film", p.film * s.render_ms},
                         {"other", p.other * s.render_ms}}}};
    }
    j["nonfinite_samples_dropped"] = s.nonfinite_samples;
    const Provenance p = provenance();
    j["machine"] = {{"cpu", p.cpu}, {"hardware_threads", p.hardware_threads}, {"compiler", p.compiler},
                    {"flags", p.flags}, {"git", p.git()}};
    return report_text(j);
}

std::string timing_summary(const RenderStats& s, const ReportContext& c) {
    char buf[512];
    std::snprintf(buf, sizeof buf,
                  "%ux%u, %u spp, %s, %u threads: load %.0f ms, build %.0f ms (%.1f %% of build + "
                  "render, %u threads), render %.0f ms (%.2f Mrays/s)",
                  s.width, s.height, s.spp_done, s.isect.c_str(), s.threads, c.load_ms, s.build_ms,
                  s.build_ms + s.render_ms > 0 ? 100.0 * s.build_ms / (s.build_ms + s.render_ms) : 0.0,
                  s.build_threads, s.render_ms, rays_per_second(s) * 1e-6);
    std::string summary = buf;
    if (s.instances > 0) {
        std::snprintf(buf, sizeof buf, "; %zu instances of %zu meshes: %zu unique triangles drawn as %llu",
                      s.instances, s.prototypes, c.triangles, static_cast<unsigned long long>(s.drawn_triangles));
        summary += buf;
    }
    if (!c.env_file.empty()) {
        std::snprintf(buf, sizeof buf, "; environment %ux%u: load %.0f ms, sampling tables %.1f ms", s.environment.width,
                      s.environment.height, c.env_load_ms, s.environment.build_ms);
        summary += buf;
    }
    if (s.phases.signals > 0) {
        const PhaseShares& p = s.phases;
        std::snprintf(buf, sizeof buf, "; render: trace %.0f %%, shade %.0f %%, sample %.0f %%, film %.0f %%, other %.0f %%",
                      100 * p.trace, 100 * p.shade, 100 * p.sample, 100 * p.film, 100 * p.other);
        summary += buf;
    }
    if (s.integrator == "batched") {
        std::snprintf(buf, sizeof buf, "; batched: lanes %.0f %% used, stream %.0f %% full", 100 * s.lane_utilisation,
                      100 * s.stream_occupancy);
        summary += buf;
    } else if (!s.integrator_reason.empty()) {
        summary += "; per-path loop (" + s.integrator_reason + ")";
    }
    const PixelRegion& r = s.region;
    if (r.x0 != 0 || r.y0 != 0 || r.x1 != s.width || r.y1 != s.height || s.sample_first != 0 ||
        s.spp_done != s.spp_requested) {
        std::snprintf(buf, sizeof buf, "; part: pixels x [%u, %u) y [%u, %u), samples [%u, %u) of %u", r.x0, r.x1,
                      r.y0, r.y1, s.sample_first, s.sample_first + s.spp_done, s.spp_requested);
        summary += buf;
    }
    return summary;
}

}  // namespace tripla
