#pragma once
/// Internal to core/image: the one image encoder behind write_exr, write_exr_window and
/// write_png_preview. Images are encoded into memory with OpenImageIO (its ioproxy) and
/// written with atomic_file.h's PendingFile, so every image output shares one atomic write.
/// Not a public header (it includes OpenImageIO).
#include <OpenImageIO/imageio.h>

#include <filesystem>
#include <span>
#include <vector>

#include "image/exr_io.h"
#include "image/image.h"

namespace tripla::detail {

/// Throws ImageIoError naming `path` when `image` is empty or its pixel count is wrong.
void check_image_shape(const std::filesystem::path& path, const Image& image);

/// The OpenEXR spec of `image`: its channels, ZIP compression, no guessed alpha, and
/// `metadata` as attributes.
OIIO::ImageSpec exr_spec(const Image& image, std::span<const ImageAttribute> metadata,
                         ExrPixelType pixel_type);

/// The encoded file, in the format of `format_name`'s extension (".exr", ".png"). Throws
/// ImageIoError naming `path`.
std::vector<unsigned char> encode_with_oiio(const std::filesystem::path& path,
                                            const char* format_name, const OIIO::ImageSpec& spec,
                                            OIIO::TypeDesc data_type, const void* pixels);

}  // namespace tripla::detail
