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

void write_image(const CliOptions& o, const RenderResult& r, const RenderProvenance& provenance) {
    const RenderPart part = render_part(r, provenance);
    write_render_part(o.output, part, o.force);
    if (!o.preview.empty()) write_png_preview(o.preview, part.image, o.force);
}

}  // namespace tripla::app
