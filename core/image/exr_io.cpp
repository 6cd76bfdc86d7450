#include "image/exr_io.h"

#include <sys/stat.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstring>

#include "image/atomic_file.h"
#include "image/exr_openexr.h"
#include "image/oiio_module.h"
#include "image/preview.h"
#include "io/memory_budget.h"
#include "io/scene_error.h"

namespace tripla {

namespace fs = std::filesystem;

namespace detail {

void check_image_shape(const fs::path& path, const Image& image) {
    if (image.width <= 0 || image.height <= 0 || image.channels.empty())
        fail_file<ImageIoError>(path, "refusing to write an empty image");
    if (image.pixels.size() != static_cast<std::size_t>(image.width) *
                                   static_cast<std::size_t>(image.height) *
                                   image.channels.size())
        fail_file<ImageIoError>(path, "pixel buffer size does not match width x height x channels");
}

void check_regular_file(const fs::path& path) {
    struct stat st {};
    if (::stat(path.c_str(), &st) != 0) {
        const int error = errno;
        fail_file<ImageIoError>(path,
                                error == ENOENT ? std::string("no such file") : std::strerror(error));
    }
    // A FIFO or device would block or stream forever inside the decoder.
    if (!S_ISREG(st.st_mode))
        fail_file<ImageIoError>(path, S_ISDIR(st.st_mode) ? "is a directory" : "is not a regular file");
}

OpenExrFile read_openexr_within(const fs::path& path, std::uint64_t max_pixel_bytes,
                                std::uint64_t max_header_bytes) {
    OpenExrHeader h;
    try {
        h = read_openexr_header(path, max_header_bytes);
    } catch (const std::exception& e) {
        fail_file<ImageIoError>(path, std::string("cannot read as OpenEXR: ") + e.what());
    }
    // The header's claim is checked before the pixels are allocated (a 240 KB file can
    // claim 30000 x 30000 x 4 channels: 13 GiB).
    if (h.width <= 0 || h.height <= 0 || h.channels <= 0)
        fail_file<ImageIoError>(path, "the header gives an empty image");
    const std::uint64_t pixel_bytes = static_cast<std::uint64_t>(h.width) *
                                      static_cast<std::uint64_t>(h.height) *
                                      static_cast<std::uint64_t>(h.channels) * sizeof(float);
    if (pixel_bytes > max_pixel_bytes)
        fail_file<ImageIoError>(path, "the header claims " + std::to_string(h.width) + " x " +
                                          std::to_string(h.height) + " x " + std::to_string(h.channels) +
                                          " channels, an estimated " + format_bytes(pixel_bytes) +
                                          " of pixels, over the memory limit of " +
                                          format_bytes(max_pixel_bytes) + " (--max-memory)");
    try {
        return read_openexr(path);
    } catch (const std::bad_alloc&) {
        fail_file<ImageIoError>(path, "out of memory for " + format_bytes(pixel_bytes) + " of pixels");
    } catch (const std::exception& e) {
        fail_file<ImageIoError>(path, std::string("cannot read as OpenEXR: ") + e.what());
    }
}

}  // namespace detail

std::vector<unsigned char> encode_exr(const fs::path& path, const Image& image,
                                      std::span<const ImageAttribute> metadata,
                                      ExrPixelType pixel_type) {
    detail::check_image_shape(path, image);
    try {
        return detail::encode_openexr(image, metadata, pixel_type, {0, 0, image.width, image.height});
    } catch (const std::exception& e) {
        fail_file<ImageIoError>(path, std::string("cannot encode the image: ") + e.what());
    }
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
    return read_exr(path, max_pixel_bytes, max_pixel_bytes);
}

ImageFile read_exr(const fs::path& path, std::uint64_t max_pixel_bytes, std::uint64_t max_header_bytes) {
    detail::check_regular_file(path);
    if (detail::has_exr_magic(path))
        return detail::read_openexr_within(path, max_pixel_bytes, max_header_bytes).file;
    // Not OpenEXR: any other format goes through the OpenImageIO module, whose decoder
    // allocates before the size is known; the size is checked on the result.
    detail::DecodedImage d;
    std::string error;
    try {
        error = detail::oiio_codecs().read_file(path.string().c_str(), d);
    } catch (const std::exception& e) {
        error = e.what();
    }
    if (!error.empty()) fail_file<ImageIoError>(path, error);
    if (d.pixels.size() * sizeof(float) > max_pixel_bytes)
        fail_file<ImageIoError>(path, "an estimated " + format_bytes(d.pixels.size() * sizeof(float)) +
                                          " of pixels, over the memory limit of " +
                                          format_bytes(max_pixel_bytes) + " (--max-memory)");
    ImageFile f;
    f.image = Image(d.width, d.height * d.depth, std::move(d.channels));
    f.image.pixels = std::move(d.pixels);
    f.metadata = std::move(d.metadata);
    return f;
}

bool has_image_writer(const fs::path& path) {
    // OpenEXR is written without the OpenImageIO module; other formats only through it.
    std::string ext = path.extension().string();
    std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return std::tolower(c); });
    if (ext == ".exr") return true;
    try {
        return detail::oiio_codecs().has_writer(path.filename().string().c_str());
    } catch (const std::exception&) {
        return false;
    }
}

std::vector<unsigned char> encode_png_preview(const fs::path& path, const Image& image) {
    return detail::encode_srgb8(path, image, ".png");
}

void write_png_preview(const fs::path& path, const Image& image, bool overwrite) {
    check_replaceable(path, overwrite);
    write_file_atomically(path, encode_png_preview(path, image), overwrite);
}

}  // namespace tripla
