#include "image/exr_regions.h"

#include "image/atomic_file.h"

#include <fcntl.h>
#include <unistd.h>

#include <OpenImageIO/imageio.h>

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

    OIIO::ImageSpec spec(image.width, image.height, image.channel_count(), OIIO::TypeDesc::FLOAT);
    spec.x = window.x;
    spec.y = window.y;
    spec.full_x = 0;
    spec.full_y = 0;
    spec.full_width = window.full_width;
    spec.full_height = window.full_height;
    spec.channelnames = image.channels;
    spec.alpha_channel = image.channel_index("A");  // as write_exr: no guessed alpha
    spec.attribute("compression", "zip");
    for (const ImageAttribute& a : metadata) {
        if (const auto* s = std::get_if<std::string>(&a.value)) spec.attribute(a.name, *s);
        else if (const auto* i = std::get_if<int>(&a.value)) spec.attribute(a.name, *i);
        else spec.attribute(a.name, std::get<float>(a.value));
    }

    const fs::path tmp = atomic_temp_path(path);
    auto out = OIIO::ImageOutput::create(tmp.string());
    if (!out) fail(path, "no writer for this extension: " + OIIO::geterror());
    bool ok = out->open(tmp.string(), spec);
    ok = ok && out->write_image(OIIO::TypeDesc::FLOAT, image.pixels.data());
    const std::string error = ok ? std::string() : out->geterror();
    ok = out->close() && ok;
    if (!ok) {
        std::error_code ec;
        fs::remove(tmp, ec);
        fail(path, "write failed: " + (error.empty() ? out->geterror() : error));
    }
    commit_atomically(tmp, path, overwrite);
}

WindowedImageFile read_exr_window(const fs::path& path) {
    WindowedImageFile f;
    f.file = read_exr(path);  // pixels of the data window, metadata; throws naming the file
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
