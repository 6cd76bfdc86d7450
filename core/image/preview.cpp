#include "image/preview.h"

#include <algorithm>
#include <array>
#include <cctype>
#include <cmath>
#include <string>

#include "color/srgb.h"
#include "image/exr_io.h"
#include "image/exr_openexr.h"
#include "image/oiio_module.h"
#include "io/scene_error.h"

namespace tripla {
namespace {

constexpr std::array<std::string_view, 5> kPreviewExtensions = {".png", ".jpg", ".jpeg", ".tif", ".tiff"};

std::string lower_extension(const std::filesystem::path& path) {
    std::string ext = path.extension().string();
    std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return std::tolower(c); });
    return ext;
}

}  // namespace

std::span<const std::string_view> preview_extensions() noexcept { return kPreviewExtensions; }

bool is_preview_format(const std::filesystem::path& path) {
    const std::string ext = lower_extension(path);
    return std::find(kPreviewExtensions.begin(), kPreviewExtensions.end(), ext) != kPreviewExtensions.end();
}

std::vector<unsigned char> encode_preview(const std::filesystem::path& path, const Image& image) {
    if (!is_preview_format(path))
        fail_file<ImageIoError>(path, "not a preview format (" + lower_extension(path) + ")");
    return detail::encode_srgb8(path, image, lower_extension(path));
}

std::vector<unsigned char> detail::encode_srgb8(const std::filesystem::path& path, const Image& image,
                                                std::string_view extension) {
    check_image_shape(path, image);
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
    // The module picks the encoder from this name's extension; the real path may hold
    // bytes that OpenImageIO's name handling does not expect.
    const std::string name = "image" + std::string(extension);
    std::vector<unsigned char> bytes;
    std::string error;
    try {
        error = detail::oiio_codecs().encode_uint8(name.c_str(), image.width, image.height, 3, rgb.data(), bytes);
    } catch (const std::exception& e) {
        error = e.what();
    }
    if (!error.empty()) fail_file<ImageIoError>(path, "cannot encode the image: " + error);
    return bytes;
}

}  // namespace tripla
