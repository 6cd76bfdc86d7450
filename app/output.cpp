#include "output.h"

#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <vector>

#include "image/exr_io.h"

namespace tripla::app {

bool output_writable(const std::string& path, bool force, std::string& why) {
    const std::filesystem::path p(path);
    const std::filesystem::path dir = p.has_parent_path() ? p.parent_path() : std::filesystem::path(".");
    std::error_code ec;
    if (!std::filesystem::is_directory(dir, ec)) {
        why = "the directory " + dir.string() + " does not exist";
        return false;
    }
    if (access(dir.c_str(), W_OK) != 0) {
        why = "the directory " + dir.string() + " is not writable";
        return false;
    }
    if (!force && std::filesystem::exists(p, ec)) {
        why = "exists already (use --force to replace it)";
        return false;
    }
    return true;
}

void write_image(const CliOptions& o, const RenderResult& r) {
    std::vector<std::string> names = {"R", "G", "B"};
    if (!r.albedo.empty()) names.insert(names.end(), {"albedo.R", "albedo.G", "albedo.B"});
    if (!r.normal.empty()) names.insert(names.end(), {"N.X", "N.Y", "N.Z"});
    if (!r.depth.empty()) names.push_back("Z");
    Image image(static_cast<int>(r.width), static_cast<int>(r.height), names);
    const std::size_t pixels = static_cast<std::size_t>(r.width) * r.height;
    const std::size_t nc = names.size();
    for (std::size_t p = 0; p < pixels; ++p) {
        std::size_t c = 0;
        for (int k = 0; k < 3; ++k) image.pixels[p * nc + c++] = r.rgb[3 * p + static_cast<std::size_t>(k)];
        if (!r.albedo.empty())
            for (int k = 0; k < 3; ++k) image.pixels[p * nc + c++] = r.albedo[3 * p + static_cast<std::size_t>(k)];
        if (!r.normal.empty())
            for (int k = 0; k < 3; ++k) image.pixels[p * nc + c++] = r.normal[3 * p + static_cast<std::size_t>(k)];
        if (!r.depth.empty()) image.pixels[p * nc + c++] = r.depth[p];
    }
    const RenderStats& s = r.stats;
    const std::vector<ImageAttribute> metadata = {
        {"tripla:scene", o.scene},
        {"tripla:isect", s.isect},
        {"tripla:camera", s.camera},
        {"tripla:spp", static_cast<int>(s.spp_done)},
        {"tripla:seed", static_cast<int>(o.render.seed)},
        {"tripla:max_depth", static_cast<int>(o.render.max_depth)},
        {"tripla:render_ms", static_cast<float>(s.render_ms)},
        {"tripla:build_ms", static_cast<float>(s.build_ms)}};
    write_exr(o.output, image, metadata, ExrPixelType::float32, o.force);
    if (!o.preview.empty()) write_png_preview(o.preview, image, o.force);
}

void write_text_atomically(const std::string& path, const std::string& text, bool force) {
    const std::filesystem::path p(path);
    const std::filesystem::path tmp = p.string() + ".tmp-" + std::to_string(getpid());
    {
        std::ofstream out(tmp, std::ios::binary);
        out << text;
        out.flush();
        if (!out) {
            std::error_code ec;
            std::filesystem::remove(tmp, ec);
            throw std::runtime_error(path + ": cannot write");
        }
    }
    if (!force && std::filesystem::exists(p)) {
        std::error_code ec;
        std::filesystem::remove(tmp, ec);
        throw std::runtime_error(path + ": exists already (use --force to replace it)");
    }
    std::filesystem::rename(tmp, p);
}

}  // namespace tripla::app
