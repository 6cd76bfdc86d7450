#include "image/exr_regions.h"

#include "image/atomic_file.h"

#include <fcntl.h>
#include <unistd.h>

#include "image/exr_openexr.h"

#include <atomic>
#include <cerrno>
#include <string>
#include <system_error>

namespace tripla {
namespace {

namespace fs = std::filesystem;

[[noreturn]] void fail(const fs::path& path, const std::string& what) {
    throw ImageIoError(path.string() + ": " + what);
}

}  // namespace

void write_exr_window(const fs::path& path, const Image& image, const ExrWindow& window,
                      std::span<const ImageAttribute> metadata, bool overwrite) {
    if (image.width <= 0 || image.height <= 0 || image.channels.empty())
        fail(path, "refusing to write an empty image");
    if (image.pixels.size() != static_cast<std::size_t>(image.width) *
                                   static_cast<std::size_t>(image.height) * image.channels.size())
        fail(path, "pixel buffer size does not match width x height x channels");
    if (window.x < 0 || window.y < 0 || window.x + image.width > window.full_width ||
        window.y + image.height > window.full_height)
        fail(path, "the " + std::to_string(image.width) + " x " + std::to_string(image.height) +
                       " region at (" + std::to_string(window.x) + ", " + std::to_string(window.y) +
                       ") does not lie inside the " + std::to_string(window.full_width) + " x " +
                       std::to_string(window.full_height) + " image");
    if (!overwrite && fs::exists(path)) fail(path, "exists; not overwritten");
    const fs::path dir = path.parent_path().empty() ? fs::path(".") : path.parent_path();
    if (!fs::is_directory(dir)) fail(path, "directory does not exist");

    const fs::path tmp = atomic_temp_path(path);
    try {
        detail::write_openexr(tmp, image, metadata, ExrPixelType::float32,
                              {window.x, window.y, window.full_width, window.full_height});
    } catch (const std::exception& e) {
        std::error_code ec;
        fs::remove(tmp, ec);
        fail(path, std::string("write failed: ") + e.what());
    }
    commit_atomically(tmp, path, overwrite);
}

WindowedImageFile read_exr_window(const fs::path& path) {
    WindowedImageFile f;
    if (!fs::exists(path)) fail(path, "no such file");
    if (!detail::has_exr_magic(path)) fail(path, "not an OpenEXR file");
    detail::OpenExrFile exr;
    try {
        exr = detail::read_openexr(path);
    } catch (const std::exception& e) {
        fail(path, std::string("cannot read as OpenEXR: ") + e.what());
    }
    if (exr.display_x != 0 || exr.display_y != 0)
        fail(path, "the display window does not start at (0, 0)");
    f.file = std::move(exr.file);
    f.window = {exr.placement.x, exr.placement.y, exr.placement.full_width,
                exr.placement.full_height};
    if (f.window.x < 0 || f.window.y < 0 || f.window.x + f.file.image.width > f.window.full_width ||
        f.window.y + f.file.image.height > f.window.full_height)
        fail(path, "the data window does not lie inside the display window");
    return f;
}

}  // namespace tripla
