#include "image/exr_io.h"

#include "image/atomic_file.h"
#include "image/oiio_encode.h"
#include "scene/memory_budget.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <OpenImageIO/filesystem.h>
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

}  // namespace

namespace detail {

void check_image_shape(const fs::path& path, const Image& image) {
    if (image.width <= 0 || image.height <= 0 || image.channels.empty())
        fail(path, "refusing to write an empty image");
    if (image.pixels.size() != static_cast<std::size_t>(image.width) *
                                   static_cast<std::size_t>(image.height) *
                                   image.channels.size())
        fail(path, "pixel buffer size does not match width x height x channels");
}

OIIO::ImageSpec exr_spec(const Image& image, std::span<const ImageAttribute> metadata,
                         ExrPixelType pixel_type) {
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
    return spec;
}

std::vector<unsigned char> encode_with_oiio(const fs::path& path, const char* format_name,
                                            const OIIO::ImageSpec& spec, OIIO::TypeDesc data_type,
                                            const void* pixels) {
    auto out = OIIO::ImageOutput::create(format_name);
    if (!out) fail(path, "no writer for this extension: " + OIIO::geterror());
    std::vector<unsigned char> bytes;
    OIIO::Filesystem::IOVecOutput memory(bytes);
    OIIO::ImageSpec with_proxy = spec;
    void* proxy = &memory;
    with_proxy.attribute("oiio:ioproxy", OIIO::TypeDesc::PTR, &proxy);
    bool ok = out->open(format_name, with_proxy);
    ok = ok && out->write_image(data_type, pixels);
    const std::string error = ok ? std::string() : out->geterror();
    ok = out->close() && ok;
    if (!ok) fail(path, "cannot encode the image: " + (error.empty() ? out->geterror() : error));
    return bytes;
}

}  // namespace detail

std::vector<unsigned char> encode_exr(const fs::path& path, const Image& image,
                                      std::span<const ImageAttribute> metadata,
                                      ExrPixelType pixel_type) {
    detail::check_image_shape(path, image);
    return detail::encode_with_oiio(path, "image.exr", detail::exr_spec(image, metadata, pixel_type),
                                    OIIO::TypeDesc::FLOAT, image.pixels.data());
}

void write_exr(const fs::path& path, const Image& image, std::span<const ImageAttribute> metadata,
               ExrPixelType pixel_type, bool overwrite) {
    check_replaceable(path, overwrite);
    write_file_atomically(path, encode_exr(path, image, metadata, pixel_type), overwrite);
}

const ImageAttribute* ImageFile::find(const std::string& name) const noexcept {
    for (const ImageAttribute& a : metadata)
        if (a.name == name) return &a;
    return nullptr;
}

ImageFile read_exr(const fs::path& path, std::uint64_t max_pixel_bytes) {
    struct stat st {};
    if (::stat(path.c_str(), &st) != 0) {
        const int error = errno;
        fail(path, error == ENOENT ? std::string("no such file") : std::strerror(error));
    }
    // A FIFO or device would block or stream forever inside the decoder.
    if (!S_ISREG(st.st_mode)) fail(path, S_ISDIR(st.st_mode) ? "is a directory" : "is not a regular file");
    auto in = OIIO::ImageInput::open(path.string());
    if (!in) fail(path, "cannot open as an image: " + OIIO::geterror());
    const OIIO::ImageSpec& spec = in->spec();
    // The header's claim is checked before the pixels are allocated (a 240 KB file can
    // claim 30000 x 30000 x 4 channels: 13 GiB).
    const std::uint64_t pixel_bytes = static_cast<std::uint64_t>(std::max(spec.width, 0)) *
                                      static_cast<std::uint64_t>(std::max(spec.height, 0)) *
                                      static_cast<std::uint64_t>(std::max(spec.nchannels, 0)) *
                                      sizeof(float);
    if (spec.width <= 0 || spec.height <= 0 || spec.nchannels <= 0)
        fail(path, "the header gives an empty image");
    if (pixel_bytes > max_pixel_bytes)
        fail(path, "the header claims " + std::to_string(spec.width) + " x " +
                       std::to_string(spec.height) + " x " + std::to_string(spec.nchannels) +
                       " channels, an estimated " + format_bytes(pixel_bytes) +
                       " of pixels, over the memory limit of " + format_bytes(max_pixel_bytes) +
                       " (--max-memory)");
    ImageFile f;
    try {
        f.image = Image(spec.width, spec.height, spec.channelnames);
    } catch (const std::bad_alloc&) {
        fail(path, "out of memory for " + format_bytes(pixel_bytes) + " of pixels");
    }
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

bool has_image_writer(const fs::path& path) {
    return OIIO::ImageOutput::create(path.string()) != nullptr;
}

float linear_to_srgb(float c) noexcept {
    // IEC 61966-2-1, the inverse of scene/texture.h's srgb_to_linear.
    return c <= 0.0031308f ? 12.92f * c : 1.055f * std::pow(c, 1.0f / 2.4f) - 0.055f;
}

std::vector<unsigned char> encode_png_preview(const fs::path& path, const Image& image) {
    detail::check_image_shape(path, image);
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
    return detail::encode_with_oiio(path, "image.png", spec, OIIO::TypeDesc::UINT8, rgb.data());
}

void write_png_preview(const fs::path& path, const Image& image, bool overwrite) {
    check_replaceable(path, overwrite);
    write_file_atomically(path, encode_png_preview(path, image), overwrite);
}

}  // namespace tripla
