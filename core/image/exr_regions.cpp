#include "image/exr_regions.h"

#include <string>

#include "image/atomic_file.h"
#include "image/exr_openexr.h"
#include "io/scene_error.h"

namespace tripla {
namespace fs = std::filesystem;

std::vector<unsigned char> encode_exr_window(const fs::path& path, const Image& image,
                                             const ExrWindow& window,
                                             std::span<const ImageAttribute> metadata) {
    detail::check_image_shape(path, image);
    if (window.x < 0 || window.y < 0 || window.x + image.width > window.full_width ||
        window.y + image.height > window.full_height)
        fail_file<ImageIoError>(path, "the " + std::to_string(image.width) + " x " +
                                          std::to_string(image.height) + " region at (" +
                                          std::to_string(window.x) + ", " + std::to_string(window.y) +
                                          ") does not lie inside the " +
                                          std::to_string(window.full_width) + " x " +
                                          std::to_string(window.full_height) + " image");
    try {
        return detail::encode_openexr(image, metadata, ExrPixelType::float32,
                                      {window.x, window.y, window.full_width, window.full_height});
    } catch (const std::exception& e) {
        fail_file<ImageIoError>(path, std::string("cannot encode the image: ") + e.what());
    }
}

void write_exr_window(const fs::path& path, const Image& image, const ExrWindow& window,
                      std::span<const ImageAttribute> metadata, bool overwrite) {
    check_replaceable(path, overwrite);
    write_file_atomically(path, encode_exr_window(path, image, window, metadata), overwrite);
}

ExrHeader read_exr_header(const fs::path& path, std::uint64_t max_header_bytes) {
    detail::check_regular_file(path);
    if (!detail::has_exr_magic(path)) fail_file<ImageIoError>(path, "not an OpenEXR file");
    detail::OpenExrHeader exr;
    try {
        exr = detail::read_openexr_header(path, max_header_bytes);
    } catch (const std::exception& e) {
        fail_file<ImageIoError>(path, std::string("cannot read as OpenEXR: ") + e.what());
    }
    ExrHeader h;
    h.width = static_cast<int>(exr.width);
    h.height = static_cast<int>(exr.height);
    h.channels = exr.channels;
    h.window = {exr.placement.x, exr.placement.y, exr.placement.full_width, exr.placement.full_height};
    return h;
}

WindowedImageFile read_exr_window(const fs::path& path, std::uint64_t max_pixel_bytes) {
    detail::check_regular_file(path);
    if (!detail::has_exr_magic(path)) fail_file<ImageIoError>(path, "not an OpenEXR file");
    detail::OpenExrFile exr = detail::read_openexr_within(path, max_pixel_bytes, max_pixel_bytes);
    if (exr.display_x != 0 || exr.display_y != 0)
        fail_file<ImageIoError>(path, "the display window does not start at (0, 0)");
    WindowedImageFile f;
    f.file = std::move(exr.file);
    f.window = {exr.placement.x, exr.placement.y, exr.placement.full_width,
                exr.placement.full_height};
    if (f.window.x < 0 || f.window.y < 0 || f.window.x + f.file.image.width > f.window.full_width ||
        f.window.y + f.file.image.height > f.window.full_height)
        fail_file<ImageIoError>(path, "the data window does not lie inside the display window");
    return f;
}

}  // namespace tripla
