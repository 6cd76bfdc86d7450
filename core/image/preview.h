#pragma once
/// `--preview`: the render as an 8-bit sRGB image for people to look at, in the format its
/// file name asks for. The formats are those that hold 8-bit display-referred pixels: PNG,
/// JPEG and TIFF (encoded by the OpenImageIO module, image/oiio_module.h). Linear formats
/// (OpenEXR, Radiance HDR) are not among them: their readers take pixels as linear radiance,
/// and the sRGB values would be shown twice encoded; the linear image is the render's EXR.
/// Thread safe (values only).
#include <filesystem>
#include <span>
#include <string_view>
#include <vector>

#include "image/image.h"

namespace tripla {

/// The extensions encode_preview writes, lower case with the dot (".png", ".jpg", ...).
std::span<const std::string_view> preview_extensions() noexcept;

/// Whether `path`'s extension, in any case, is one of preview_extensions().
bool is_preview_format(const std::filesystem::path& path);

/// The bytes of the preview of `image` in the format of `path`'s extension: the R, G, B
/// channels (or the first three; a one-channel image is grey), clamped to [0, 1] (NaN as 0)
/// and encoded with the sRGB transfer function (IEC 61966-2-1) into 8 bits, rounded to
/// nearest. Throws ImageIoError naming `path` when the extension is not a preview format or
/// the encoder fails.
std::vector<unsigned char> encode_preview(const std::filesystem::path& path, const Image& image);

namespace detail {
/// encode_preview's pixels in the format of `extension` (".png"; encode_png_preview's
/// always-PNG encoding), whatever `path`, which names the file in messages.
std::vector<unsigned char> encode_srgb8(const std::filesystem::path& path, const Image& image,
                                        std::string_view extension);
}  // namespace detail

}  // namespace tripla
