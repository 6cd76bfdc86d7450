#include "split/merged_report.h"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cstdio>

#include "io/message_text.h"
#include "render/report_header.h"

namespace tripla {
namespace {

/// What one part costs in wall time: it loads, builds and renders (writing is not recorded).
double part_wall_ms(const PartInfo& p) { return p.load_ms + p.build_ms + p.render_ms; }

const PartInfo& slowest(const MergedRender& m) {
    return *std::max_element(m.parts.begin(), m.parts.end(),
                             [](const PartInfo& a, const PartInfo& b) { return part_wall_ms(a) < part_wall_ms(b); });
}

}  // namespace

std::string merged_report_json(const MergedRender& m, double merge_ms) {
    const PartInfo& w = m.info;
    nlohmann::ordered_json j;
    ReportHeader h;
    h.scene = w.scene;
    h.scene_hash = w.scene_hash;
    h.isect = w.isect;
    h.camera = w.camera;
    h.width = w.width;
    h.height = w.height;
    h.spp = w.spp_total;
    h.seed = w.seed;
    h.max_depth = w.max_depth;
    write_report_header(j, h);
    j["parts"] = nlohmann::ordered_json::array();
    double core_ms = 0;
    for (const PartInfo& p : m.parts) {
        core_ms += part_wall_ms(p) * p.threads;
        j["parts"].push_back({{"file", p.name},
                              {"region", {p.region.x0, p.region.y0, p.region.x1, p.region.y1}},
                              {"samples", {{"first", p.sample_first}, {"count", p.sample_count}}},
                              {"threads", p.threads},
                              {"time_ms", {{"load", p.load_ms}, {"build", p.build_ms}, {"render", p.render_ms}}},
                              {"rays", {{"camera", p.camera_rays}, {"bounce", p.bounce_rays}, {"shadow", p.shadow_rays}}}});
    }
    // Work: what the parts cost together, which splitting can only raise (every part loads
    // the scene and builds the BVH again). Wall: the split render's time when all parts
    // run at once, which is what splitting lowers.
    j["work_ms"] = {{"load", w.load_ms},
                    {"build", w.build_ms},
                    {"render", w.render_ms},
                    {"total", w.load_ms + w.build_ms + w.render_ms},
                    {"thread_ms", core_ms}};
    j["wall_ms_slowest_part"] = part_wall_ms(slowest(m));
    j["slowest_part"] = slowest(m).name;
    j["merge_ms"] = merge_ms;
    const double rays = static_cast<double>(w.camera_rays + w.bounce_rays + w.shadow_rays);
    j["rays"] = {{"camera", w.camera_rays}, {"bounce", w.bounce_rays}, {"shadow", w.shadow_rays},
                 {"mrays_per_s_of_render_work", w.render_ms > 0 ? rays / (w.render_ms * 1e-3) * 1e-6 : 0.0}};
    return report_text(j);
}

std::string merged_summary(const MergedRender& m, double merge_ms) {
    const PartInfo& w = m.info;
    char buf[512];
    std::snprintf(buf, sizeof buf,
                  "%zu parts, %ux%u, %u spp, %s: work %.0f ms (load %.0f, build %.0f, render %.0f), "
                  "slowest part %.0f ms (%s), merge %.0f ms",
                  m.parts.size(), w.width, w.height, w.spp_total, printable(w.isect, 40).c_str(),
                  w.load_ms + w.build_ms + w.render_ms, w.load_ms, w.build_ms, w.render_ms,
                  part_wall_ms(slowest(m)), slowest(m).name.c_str(), merge_ms);
    return buf;
}

}  // namespace tripla
