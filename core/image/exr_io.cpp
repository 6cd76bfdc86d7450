#include "image/exr_io.h"

#include "image/atomic_file.h"

#include <fcntl.h>
#include <unistd.h>

#include <OpenImageIO/imageio.h>

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <system_error>

namespace tripla {

namespace {

namespace fs = std::filesystem;

[[noreturn]] void fail(const fs::path& path, const std::string& what) {
    throw ImageIoError(path.string() + ": " + what);
}

void check_before_write(const fs::path& path, const Image& image, bool overwrite) {
    if (image.width <= 0 || image.height <= 0 || image.channels.empty())
        fail(path, "refusing to write an empty image");
    if (image.pixels.size() != static_cast<std::size_t>(image.width) *
                                   static_cast<std::size_t>(image.height) *
                                   image.channels.size())
        fail(path, "pixel buffer size does not match width x height x channels");
    if (!overwrite && fs::exists(path)) fail(path, "exists; not overwritten");
    const fs::path dir = path.parent_path().empty() ? fs::path(".") : path.parent_path();
    if (!fs::is_directory(dir)) fail(path, "directory does not exist");
}

/// Writes `pixels` (format `data_type`) with `spec` to a temporary file, then commits.
void write_atomically(const fs::path& path, const OIIO::ImageSpec& spec, OIIO::TypeDesc data_type,
                      const void* pixels, bool overwrite) {
    const fs::path tmp = atomic_temp_path(path);
    auto out = OIIO::ImageOutput::create(tmp.string());
    if (!out) fail(path, "no writer for this extension: " + OIIO::geterror());
    bool ok = out->open(tmp.string(), spec);
    ok = ok && out->write_image(data_type, pixels);
    const std::string error = ok ? std::string() : out->geterror();
    ok = out->close() && ok;
    if (!ok) {
        std::error_code ec;
        fs::remove(tmp, ec);
        fail(path, "write failed: " + (error.empty() ? out->geterror() : error));
    }
    commit_atomically(tmp, path, overwrite);
}

}  // namespace

void write_exr(const fs::path& path, const Image& image, std::span<const ImageAttribute> metadata,
               ExrPixelType pixel_type, bool overwrite) {
    check_before_write(path, image, overwrite);
    OIIO::ImageSpec spec(image.width, image.height, image.channel_count(),
                         pixel_type == ExrPixelType::half ? OIIO::TypeDesc::HALF
                                                          : OIIO::TypeDesc::FLOAT);
    spec.channelnames = image.channels;
    // OpenImageIO guesses alpha from a channel named "A"; tripla images have none unless
    // a caller adds it, and then it is straight, not premultiplied, coverage.
    spec.alpha_channel = image.channel_index("A");
    spec.attribute("compression", "zip");
    for (const ImageAttribute& a : metadata) {
        if (const auto* s = std::get_if<std::string>(&a.value)) spec.attribute(a.name, *s);
        else if (const auto* i = std::get_if<int>(&a.value)) spec.attribute(a.name, *i);
        else spec.attribute(a.name, std::get<float>(a.value));
    }
    write_atomically(path, spec, OIIO::TypeDesc::FLOAT, image.pixels.data(), overwrite);
}

const ImageAttribute* ImageFile::find(const std::string& name) const noexcept {
    for (const ImageAttribute& a : metadata)
        if (a.name == name) return &a;
    return nullptr;
}

ImageFile read_exr(const fs::path& path) {
    if (!fs::exists(path)) fail(path, "no such file");
    auto in = OIIO::ImageInput::open(path.string());
    if (!in) fail(path, "cannot open as an image: " + OIIO::geterror());
    const OIIO::ImageSpec& spec = in->spec();
    ImageFile f;
    f.image = Image(spec.width, spec.height, spec.channelnames);
    if (!in->read_image(0, 0, 0, spec.nchannels, OIIO::TypeDesc::FLOAT, f.image.pixels.data()))
        fail(path, "cannot read pixels: " + in->geterror());
    for (const OIIO::ParamValue& p : spec.extra_attribs) {
        const std::string name = p.name().string();
        if (p.type() == OIIO::TypeDesc::STRING)
            f.metadata.push_back({name, std::string(p.get_string())});
        else if (p.type() == OIIO::TypeDesc::INT)
            f.metadata.push_back({name, p.get_int()});
        else if (p.type() == OIIO::TypeDesc::FLOAT)
            f.metadata.push_back({name, p.get_float()});
    }
    in->close();
    return f;
}

float linear_to_srgb(float c) noexcept {
    // IEC 61966-2-1, the inverse of scene/texture.h's srgb_to_linear.
    return c <= 0.0031308f ? 12.92f * c : 1.055f * std::pow(c, 1.0f / 2.4f) - 0.055f;
}

void write_png_preview(const fs::path& path, const Image& image, bool overwrite) {
    check_before_write(path, image, overwrite);
    int src[3] = {image.channel_index("R"), image.channel_index("G"), image.channel_index("B")};
    if (src[0] < 0 || src[1] < 0 || src[2] < 0) {
        for (int c = 0; c < 3; ++c) src[c] = std::min(c, image.channel_count() - 1);
    }
    std::vector<unsigned char> rgb(static_cast<std::size_t>(image.width) *
                                   static_cast<std::size_t>(image.height) * 3);
    std::size_t k = 0;
    for (int y = 0; y < image.height; ++y)
        for (int x = 0; x < image.width; ++x)
            for (int c = 0; c < 3; ++c) {
                float v = image.at(x, y, src[c]);
                v = std::isnan(v) ? 0.0f : std::clamp(v, 0.0f, 1.0f);
                // Round to nearest: 255 * v + 0.5 truncated.
                rgb[k++] = static_cast<unsigned char>(255.0f * linear_to_srgb(v) + 0.5f);
            }
    OIIO::ImageSpec spec(image.width, image.height, 3, OIIO::TypeDesc::UINT8);
    write_atomically(path, spec, OIIO::TypeDesc::UINT8, rgb.data(), overwrite);
}

}  // namespace tripla
