#pragma once
/// OpenEXR images that cover a region of a larger image: the parts of a split render
/// (`tripla --crop`). The pixels are the region's; the OpenEXR data window places them in
/// the display window, which is the full image, so viewers show a crop where it belongs
/// and `tripla merge` knows where to put it.
///
/// Writes are atomic and never replace an existing file unless `overwrite`, through the
/// same encoder and atomic write as exr_io.h's write_exr (image/exr_openexr.h,
/// image/atomic_file.h). Every error throws ImageIoError whose message starts with the file
/// name. Thread safe for distinct paths.
#include <cstdint>
#include <filesystem>
#include <span>
#include <vector>

#include "image/exr_io.h"
#include "image/image.h"

namespace tripla {

/// Where an image's pixels sit: its top-left pixel is (x, y) of a full_width x full_height
/// image (OpenEXR dataWindow.min and the size of displayWindow, which starts at (0, 0)).
struct ExrWindow {
    int x = 0, y = 0;
    int full_width = 0, full_height = 0;
    friend bool operator==(const ExrWindow&, const ExrWindow&) = default;
};

/// Writes `image` (float32, ZIP) with its data window at `window`. Throws ImageIoError if
/// the image is empty, does not lie inside the full image, the directory does not exist,
/// or (without overwrite) `path` exists.
void write_exr_window(const std::filesystem::path& path, const Image& image, const ExrWindow& window,
                      std::span<const ImageAttribute> metadata = {}, bool overwrite = false);

/// The bytes write_exr_window writes. `path` names the file in error messages only.
std::vector<unsigned char> encode_exr_window(const std::filesystem::path& path, const Image& image,
                                             const ExrWindow& window,
                                             std::span<const ImageAttribute> metadata = {});

struct WindowedImageFile {
    ImageFile file;     ///< the data window's pixels and the metadata, as read_exr gives them
    ExrWindow window;   ///< for a file without a data window offset: {0, 0, width, height}
};

/// What a file's header claims, read without decoding pixels (the merge's memory estimate).
struct ExrHeader {
    int width = 0, height = 0, channels = 0;  ///< of the data window
    ExrWindow window;
};

/// Throws ImageIoError naming the file when it is not a regular file or not an image, or
/// when what OpenEXR would allocate for its header exceeds the file or `max_header_bytes`
/// (image/exr_header_scan.h).
ExrHeader read_exr_header(const std::filesystem::path& path, std::uint64_t max_header_bytes);

/// Reads the first subimage with its window. Throws ImageIoError naming the file (also when
/// its pixels would exceed `max_pixel_bytes`, see read_exr).
WindowedImageFile read_exr_window(const std::filesystem::path& path,
                                  std::uint64_t max_pixel_bytes = ~std::uint64_t{0});

}  // namespace tripla
