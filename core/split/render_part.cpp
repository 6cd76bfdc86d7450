#include "split/render_part.h"

#include "io/message_text.h"
#include "scene/environment_map.h"

#include <cinttypes>
#include <cstdio>

namespace tripla {
namespace {

std::string environment_text(Spectrum e) {
    // Hex floats: the text round-trips the exact radiance, so equal settings compare equal.
    char buf[128];
    std::snprintf(buf, sizeof buf, "%a,%a,%a", static_cast<double>(e.r), static_cast<double>(e.g),
                  static_cast<double>(e.b));
    return buf;
}

// Not io/scene_error.h's fail_file: a part's name may be any label rather than a path, and
// PartError is what merge reports for parts that do not belong together.
[[noreturn]] void fail(const RenderPart& part, const std::string& what) {
    throw PartError(part.name + ": " + printable(what, 400));  // `what` may quote the file's metadata
}

const ImageAttribute& find(const RenderPart& part, const char* key) {
    for (const ImageAttribute& a : part.metadata)
        if (a.name == key) return a;
    fail(part, std::string("not a tripla render part: no ") + key + " attribute");
}

std::string get_string(const RenderPart& part, const char* key) {
    const auto* s = std::get_if<std::string>(&find(part, key).value);
    if (!s) fail(part, std::string(key) + " is not a string");
    return *s;
}

int get_int(const RenderPart& part, const char* key) {
    const auto* i = std::get_if<int>(&find(part, key).value);
    if (!i) fail(part, std::string(key) + " is not an int");
    return *i;
}

std::uint32_t get_count(const RenderPart& part, const char* key) {
    const int i = get_int(part, key);
    if (i < 0) fail(part, std::string(key) + " is negative");
    return static_cast<std::uint32_t>(i);
}

double get_float(const RenderPart& part, const char* key) {
    const auto* f = std::get_if<float>(&find(part, key).value);
    if (!f) fail(part, std::string(key) + " is not a float");
    return static_cast<double>(*f);
}

// An attribute that older parts lack: empty when absent.
std::string get_optional_string(const RenderPart& part, const char* key) {
    for (const ImageAttribute& a : part.metadata)
        if (a.name == key) {
            const auto* s = std::get_if<std::string>(&a.value);
            if (!s) fail(part, std::string(key) + " is not a string");
            return *s;
        }
    return {};
}

int as_int(std::uint32_t v) { return static_cast<int>(v); }  // seeds above 2^31 wrap and come back

}  // namespace

std::string environment_provenance(const EnvironmentMap& map, float scale, float rotate_deg) {
    char buf[192];
    std::snprintf(buf, sizeof buf, "map %s %ux%u scale %a rotate %a", map.content_hash.c_str(), map.width, map.height,
                  static_cast<double>(scale), static_cast<double>(rotate_deg));
    return buf;
}

RenderPart render_part(const RenderResult& r, const RenderProvenance& prov) {
    const RenderStats& s = r.stats;
    const bool all_samples = s.sample_first == 0 && s.spp_done == s.spp_requested;
    const bool with_hits = !r.depth.empty() && !all_samples;
    std::vector<std::string> names = {"R", "G", "B"};
    if (!r.albedo.empty()) names.insert(names.end(), {"albedo.R", "albedo.G", "albedo.B"});
    if (!r.normal.empty()) names.insert(names.end(), {"N.X", "N.Y", "N.Z"});
    if (!r.depth.empty()) names.push_back("Z");
    if (with_hits) names.push_back(depth_hits_channel);

    RenderPart part;
    part.name = prov.scene;
    part.image = Image(static_cast<int>(r.width), static_cast<int>(r.height), names);
    const std::size_t pixels = static_cast<std::size_t>(r.width) * r.height;
    const std::size_t nc = names.size();
    for (std::size_t p = 0; p < pixels; ++p) {
        float* out = &part.image.pixels[p * nc];
        for (std::size_t k = 0; k < 3; ++k) *out++ = r.rgb[3 * p + k];
        if (!r.albedo.empty())
            for (std::size_t k = 0; k < 3; ++k) *out++ = r.albedo[3 * p + k];
        if (!r.normal.empty())
            for (std::size_t k = 0; k < 3; ++k) *out++ = r.normal[3 * p + k];
        if (!r.depth.empty()) *out++ = r.depth[p];
        // Exact: counts are at most spp <= 2^24 (the command line's limit), which float holds.
        if (with_hits) *out++ = static_cast<float>(r.depth_hits[p]);
    }
    part.window = {static_cast<int>(s.region.x0), static_cast<int>(s.region.y0), static_cast<int>(s.width),
                   static_cast<int>(s.height)};

    PartInfo info;
    info.scene = prov.scene;
    info.scene_hash = prov.scene_hash;
    info.isect = s.isect;
    info.camera = s.camera;
    info.environment = prov.environment_map.empty() ? environment_text(prov.environment) : prov.environment_map;
    info.light_units = prov.light_units;
    info.shading = prov.shading;
    info.instancing = prov.instancing;
    info.bvh_quality = prov.bvh_quality;
    info.light_pick = prov.light_pick;
    char ev[64];
    std::snprintf(ev, sizeof ev, "%a", prov.exposure_ev);
    info.exposure = ev;
    info.seed = prov.seed;
    info.max_depth = prov.max_depth;
    info.width = s.width;
    info.height = s.height;
    info.region = s.region;
    info.spp_total = s.spp_requested;
    info.sample_first = s.sample_first;
    info.sample_count = s.spp_done;
    info.threads = s.threads;
    info.load_ms = prov.load_ms;
    info.build_ms = s.build_ms;
    info.render_ms = s.render_ms;
    info.camera_rays = s.camera_rays;
    info.bounce_rays = s.bounce_rays;
    info.shadow_rays = s.shadow_rays;
    part.metadata = part_metadata(info);
    return part;
}

std::vector<ImageAttribute> part_metadata(const PartInfo& i) {
    const std::string region = std::to_string(i.region.x0) + "," + std::to_string(i.region.y0) + "," +
                               std::to_string(i.region.x1) + "," + std::to_string(i.region.y1);
    const std::string rays = std::to_string(i.camera_rays) + "," + std::to_string(i.bounce_rays) + "," +
                             std::to_string(i.shadow_rays);
    return {{"tripla:scene", i.scene},
            {"tripla:scene_hash", i.scene_hash},
            {"tripla:isect", i.isect},
            {"tripla:camera", i.camera},
            {"tripla:environment", i.environment},
            {"tripla:resolution", std::to_string(i.width) + " x " + std::to_string(i.height)},
            {"tripla:region", region},
            {"tripla:spp", as_int(i.sample_count)},
            {"tripla:spp_total", as_int(i.spp_total)},
            {"tripla:sample_first", as_int(i.sample_first)},
            {"tripla:seed", as_int(i.seed)},
            {"tripla:max_depth", as_int(i.max_depth)},
            {"tripla:threads", as_int(i.threads)},
            {"tripla:parts", as_int(i.parts)},
            {"tripla:load_ms", static_cast<float>(i.load_ms)},
            {"tripla:build_ms", static_cast<float>(i.build_ms)},
            {"tripla:render_ms", static_cast<float>(i.render_ms)},
            {"tripla:rays", rays},
            {"tripla:light_units", i.light_units},
            {"tripla:shading", i.shading},
            {"tripla:exposure", i.exposure},
            {"tripla:instancing", i.instancing},
            {"tripla:bvh_quality", i.bvh_quality},
            {"tripla:light_pick", i.light_pick}};
}

void write_render_part(const std::filesystem::path& path, const RenderPart& part, bool overwrite) {
    write_exr_window(path, part.image, part.window, part.metadata, overwrite);
}

std::vector<unsigned char> encode_render_part(const std::filesystem::path& path, const RenderPart& part) {
    return encode_exr_window(path, part.image, part.window, part.metadata);
}

RenderPart read_render_part(const std::filesystem::path& path, std::uint64_t max_pixel_bytes) {
    WindowedImageFile f = read_exr_window(path, max_pixel_bytes);
    return {path.string(), std::move(f.file.image), f.window, std::move(f.file.metadata)};
}

PartInfo part_info(const RenderPart& part) {
    PartInfo i;
    i.name = part.name;
    i.scene = get_string(part, "tripla:scene");
    i.scene_hash = get_string(part, "tripla:scene_hash");
    i.isect = get_string(part, "tripla:isect");
    i.camera = get_string(part, "tripla:camera");
    i.environment = get_string(part, "tripla:environment");
    i.light_units = get_optional_string(part, "tripla:light_units");
    i.shading = get_optional_string(part, "tripla:shading");
    i.exposure = get_optional_string(part, "tripla:exposure");
    i.instancing = get_optional_string(part, "tripla:instancing");
    i.bvh_quality = get_optional_string(part, "tripla:bvh_quality");
    i.light_pick = get_optional_string(part, "tripla:light_pick");
    const std::string resolution = get_string(part, "tripla:resolution");
    if (std::sscanf(resolution.c_str(), "%u x %u", &i.width, &i.height) != 2)
        fail(part, "tripla:resolution \"" + resolution + "\" is not \"W x H\"");
    const std::string region = get_string(part, "tripla:region");
    PixelRegion& g = i.region;
    if (std::sscanf(region.c_str(), "%u,%u,%u,%u", &g.x0, &g.y0, &g.x1, &g.y1) != 4 || g.empty())
        fail(part, "tripla:region \"" + region + "\" is not \"x0,y0,x1,y1\" with x0 < x1, y0 < y1");
    i.sample_count = get_count(part, "tripla:spp");
    i.spp_total = get_count(part, "tripla:spp_total");
    i.sample_first = get_count(part, "tripla:sample_first");
    i.seed = static_cast<std::uint32_t>(get_int(part, "tripla:seed"));
    i.max_depth = get_count(part, "tripla:max_depth");
    i.threads = get_count(part, "tripla:threads");
    i.parts = get_count(part, "tripla:parts");
    i.load_ms = get_float(part, "tripla:load_ms");
    i.build_ms = get_float(part, "tripla:build_ms");
    i.render_ms = get_float(part, "tripla:render_ms");
    const std::string rays = get_string(part, "tripla:rays");
    if (std::sscanf(rays.c_str(), "%" SCNu64 ",%" SCNu64 ",%" SCNu64, &i.camera_rays, &i.bounce_rays,
                    &i.shadow_rays) != 3)
        fail(part, "tripla:rays \"" + rays + "\" is not \"camera,bounce,shadow\"");

    // The metadata must describe these pixels: a file edited or renamed by hand is refused
    // here rather than merged into the wrong place.
    const ExrWindow want{static_cast<int>(g.x0), static_cast<int>(g.y0), static_cast<int>(i.width),
                         static_cast<int>(i.height)};
    if (part.window != want || part.image.width != static_cast<int>(g.width()) ||
        part.image.height != static_cast<int>(g.height()))
        fail(part, "its data window does not match tripla:region " + region + " of a " + resolution + " image");
    if (g.x1 > i.width || g.y1 > i.height) fail(part, "tripla:region " + region + " lies outside the " + resolution + " image");
    if (i.sample_count == 0 || static_cast<std::uint64_t>(i.sample_first) + i.sample_count > i.spp_total)
        fail(part, "its samples [" + std::to_string(i.sample_first) + ", " +
                       std::to_string(static_cast<std::uint64_t>(i.sample_first) + i.sample_count) +
                       ") are not a non-empty range inside [0, " + std::to_string(i.spp_total) + ")");
    const bool all_samples = i.sample_first == 0 && i.sample_count == i.spp_total;
    if (part.image.channel_index("Z") >= 0 && !all_samples && part.image.channel_index(depth_hits_channel) < 0)
        fail(part, std::string("it holds some of the samples and a Z channel but no ") + depth_hits_channel +
                       " channel to weight it by");
    return i;
}

}  // namespace tripla
