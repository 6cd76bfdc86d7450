#include "image/exr_io.h"

#include "image/atomic_file.h"

#include <fcntl.h>
#include <unistd.h>

#include "image/exr_openexr.h"
#include "image/oiio_module.h"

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

/// Runs `encode` on a temporary file, then commits it; `encode` throws on failure.
template <typename Encode>
void write_atomically(const fs::path& path, bool overwrite, Encode&& encode) {
    const fs::path tmp = atomic_temp_path(path);
    try {
        encode(tmp);
    } catch (const std::exception& e) {
        std::error_code ec;
        fs::remove(tmp, ec);
        fail(path, std::string("write failed: ") + e.what());
    }
    commit_atomically(tmp, path, overwrite);
}

}  // namespace

void write_exr(const fs::path& path, const Image& image, std::span<const ImageAttribute> metadata,
               ExrPixelType pixel_type, bool overwrite) {
    check_before_write(path, image, overwrite);
    write_atomically(path, overwrite, [&](const fs::path& tmp) {
        detail::write_openexr(tmp, image, metadata, pixel_type,
                              {0, 0, image.width, image.height});
    });
}

const ImageAttribute* ImageFile::find(const std::string& name) const noexcept {
    for (const ImageAttribute& a : metadata)
        if (a.name == name) return &a;
    return nullptr;
}

ImageFile read_exr(const fs::path& path) {
    if (!fs::exists(path)) fail(path, "no such file");
    if (detail::has_exr_magic(path)) {
        try {
            return detail::read_openexr(path).file;
        } catch (const std::exception& e) {
            fail(path, std::string("cannot read as OpenEXR: ") + e.what());
        }
    }
    // Not OpenEXR: any other format goes through the OpenImageIO module.
    detail::DecodedImage d;
    std::string error;
    try {
        error = detail::oiio_codecs().read_file(path.string().c_str(), d);
    } catch (const std::exception& e) {
        error = e.what();
    }
    if (!error.empty()) fail(path, error);
    ImageFile f;
    f.image = Image(d.width, d.height * d.depth, std::move(d.channels));
    f.image.pixels = std::move(d.pixels);
    f.metadata = std::move(d.metadata);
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
    write_atomically(path, overwrite, [&](const fs::path& tmp) {
        const std::string error = detail::oiio_codecs().write_uint8(
            tmp.string().c_str(), image.width, image.height, 3, rgb.data());
        if (!error.empty()) throw std::runtime_error(error);
    });
}

}  // namespace tripla
