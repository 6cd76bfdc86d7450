#pragma once
/// OpenEXR files written and read through the OpenEXR library itself (no OpenImageIO), so a
/// render that only writes EXR loads 9 shared libraries instead of OpenImageIO's ~260
/// (which cost 0.4 s of dynamic linking in every process, even `tripla --help`).
///
/// Contract: scanline files, one part, ZIP compression, INCREASING_Y; float32 or half
/// channels (half rounds to nearest, values beyond 65504 become +inf, as Imath::half does).
/// Read channels come back as float in a fixed order: channels without a layer first, then
/// layers by name; within a layer R, G, B, A first, then the rest by name (so "R G B" reads
/// back as R, G, B, although the file stores them sorted B, G, R). Metadata: string, int
/// and float attributes, plus "compression" as its name ("zip", "none", ...).
/// Files are encoded into memory; the caller writes the bytes atomically (exr_io.cpp,
/// exr_regions.cpp through image/atomic_file.h). Errors throw std::runtime_error with
/// OpenEXR's message (callers prefix the file name). Thread safe for distinct paths.
#include <cstdint>
#include <filesystem>
#include <span>
#include <vector>

#include "image/exr_io.h"
#include "image/image.h"

namespace tripla::detail {

/// Where the pixels sit in the full image: the data window's top-left corner and the size
/// of the display window, which starts at (0, 0).
struct ExrPlacement {
    int x = 0, y = 0;
    int full_width = 0, full_height = 0;
};

/// True when the file starts with OpenEXR's magic number (20000630 little endian).
bool has_exr_magic(const std::filesystem::path& path);

/// The OpenEXR file of `image` at `placement`, as bytes.
std::vector<unsigned char> encode_openexr(const Image& image, std::span<const ImageAttribute> metadata,
                                          ExrPixelType pixel_type, const ExrPlacement& placement);

/// What a file's header claims, read before any pixel is allocated (a 240 KB file can claim
/// 30000 x 30000 x 4 channels). Before OpenEXR reads the header, what it would allocate for
/// it is checked against the file and `max_header_bytes` (image/exr_header_scan.h); the
/// reason is thrown like OpenEXR's own errors.
struct OpenExrHeader {
    long long width = 0, height = 0;
    int channels = 0;
    ExrPlacement placement;
    int display_x = 0, display_y = 0;
};
OpenExrHeader read_openexr_header(const std::filesystem::path& path, std::uint64_t max_header_bytes);


struct OpenExrFile {
    ImageFile file;
    ExrPlacement placement;
    int display_x = 0, display_y = 0;  ///< display window origin (a tripla file has 0, 0)
};

OpenExrFile read_openexr(const std::filesystem::path& path);

/// Shared by exr_io.cpp and exr_regions.cpp; each throws ImageIoError naming `path`.
/// An empty image or a pixel count that does not match its size.
void check_image_shape(const std::filesystem::path& path, const Image& image);
/// Not a regular file (a FIFO, device or directory would block or stream forever).
void check_regular_file(const std::filesystem::path& path);
/// read_openexr, after the header's claims were checked against `max_header_bytes` and its
/// pixel bytes against `max_pixel_bytes`.
OpenExrFile read_openexr_within(const std::filesystem::path& path, std::uint64_t max_pixel_bytes,
                                std::uint64_t max_header_bytes);

}  // namespace tripla::detail
