#include "render/report_header.h"

#include <nlohmann/json.hpp>

namespace tripla {

void write_report_header(nlohmann::ordered_json& j, const ReportHeader& h) {
    j["scene"] = h.scene;
    if (h.output) j["output"] = *h.output;
    if (h.scene_hash) j["scene_hash"] = *h.scene_hash;
    j["isect"] = h.isect;
    if (h.bsdf) j["bsdf"] = *h.bsdf;
    j["camera"] = h.camera;
    j["width"] = h.width;
    j["height"] = h.height;
    if (h.spp_requested) j["spp_requested"] = *h.spp_requested;
    j["spp"] = h.spp;
    if (h.region) {
        // A part of a split render says which pixels and samples it holds (the whole image
        // and [0, spp) otherwise); tripla merge sums the parts' reports (split/merged_report.h).
        const PixelRegion& r = *h.region;
        j["region"] = {r.x0, r.y0, r.x1, r.y1};
        j["samples"] = {{"first", h.sample_first}, {"count", h.spp}};
    }
    j["seed"] = h.seed;
    j["max_depth"] = h.max_depth;
}

}  // namespace tripla
