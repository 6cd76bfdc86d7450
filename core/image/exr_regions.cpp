#include "image/exr_regions.h"

#include "image/atomic_file.h"
#include "image/oiio_encode.h"

#include <OpenImageIO/imageio.h>

#include <string>

namespace tripla {
namespace {

namespace fs = std::filesystem;

[[noreturn]] void fail(const fs::path& path, const std::string& what) {
    throw ImageIoError(path.string() + ": " + what);
}

}  // namespace

std::vector<unsigned char> encode_exr_window(const fs::path& path, const Image& image,
                                             const ExrWindow& window,
                                             std::span<const ImageAttribute> metadata) {
    detail::check_image_shape(path, image);
    if (window.x < 0 || window.y < 0 || window.x + image.width > window.full_width ||
        window.y + image.height > window.full_height)
        fail(path, "the " + std::to_string(image.width) + " x " + std::to_string(image.height) +
                       " region at (" + std::to_string(window.x) + ", " + std::to_string(window.y) +
                       ") does not lie inside the " + std::to_string(window.full_width) + " x " +
                       std::to_string(window.full_height) + " image");
    OIIO::ImageSpec spec = detail::exr_spec(image, metadata, ExrPixelType::float32);
    spec.x = window.x;
    spec.y = window.y;
    spec.full_x = 0;
    spec.full_y = 0;
    spec.full_width = window.full_width;
    spec.full_height = window.full_height;
    return detail::encode_with_oiio(path, "image.exr", spec, OIIO::TypeDesc::FLOAT,
                                    image.pixels.data());
}

void write_exr_window(const fs::path& path, const Image& image, const ExrWindow& window,
                      std::span<const ImageAttribute> metadata, bool overwrite) {
    check_replaceable(path, overwrite);
    write_file_atomically(path, encode_exr_window(path, image, window, metadata), overwrite);
}

ExrHeader read_exr_header(const fs::path& path) {
    std::error_code ec;
    if (!fs::is_regular_file(path, ec)) fail(path, "not a regular file");
    auto in = OIIO::ImageInput::open(path.string());
    if (!in) fail(path, "cannot open as an image: " + OIIO::geterror());
    const OIIO::ImageSpec& spec = in->spec();
    ExrHeader h;
    h.width = spec.width;
    h.height = spec.height;
    h.channels = spec.nchannels;
    h.window = {spec.x, spec.y, spec.full_width, spec.full_height};
    in->close();
    return h;
}

WindowedImageFile read_exr_window(const fs::path& path, std::uint64_t max_pixel_bytes) {
    WindowedImageFile f;
    f.file = read_exr(path, max_pixel_bytes);  // data window pixels, metadata; throws naming the file
    auto in = OIIO::ImageInput::open(path.string());
    if (!in) fail(path, "cannot open as an image: " + OIIO::geterror());
    const OIIO::ImageSpec& spec = in->spec();
    if (spec.full_x != 0 || spec.full_y != 0)
        fail(path, "the display window does not start at (0, 0)");
    f.window = {spec.x, spec.y, spec.full_width, spec.full_height};
    in->close();
    if (f.window.x < 0 || f.window.y < 0 || f.window.x + f.file.image.width > f.window.full_width ||
        f.window.y + f.file.image.height > f.window.full_height)
        fail(path, "the data window does not lie inside the display window");
    return f;
}

}  // namespace tripla
