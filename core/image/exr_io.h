#pragma once
/// Reading and writing images: float or half OpenEXR with metadata through OpenEXR itself
/// (image/exr_openexr.h), and an 8-bit sRGB PNG preview and other formats through the
/// OpenImageIO module, loaded only when one of those is used (image/oiio_module.h).
///
/// Writes are atomic (image/atomic_file.h): the image is encoded into memory, written to an
/// unnamed file in the destination's directory, flushed, and only then given the
/// destination's name. A failed or interrupted write (even SIGKILL) therefore leaves no
/// file behind and never damages an existing one. Without `overwrite`, an existing
/// destination is never replaced, also not by a race; with it, only a regular file is.
/// The encode_* functions give the file's bytes for a caller that writes several outputs
/// and commits them together. Every error throws ImageIoError whose message starts with
/// the file name. Functions are thread safe for distinct paths.
#include <cstdint>
#include <filesystem>
#include <span>
#include <stdexcept>
#include <string>
#include <variant>
#include <vector>

#include "image/image.h"
#include "image/preview.h"  // the preview in the format its name asks for

namespace tripla {

class ImageIoError : public std::runtime_error {
public:
    using std::runtime_error::runtime_error;
};

/// A metadata attribute (the timing report and provenance: spp, seed, intersector,
/// render_ms, git revision...). Stored as an OpenEXR attribute of the same name and type.
struct ImageAttribute {
    std::string name;
    std::variant<std::string, int, float> value;
    friend bool operator==(const ImageAttribute&, const ImageAttribute&) = default;
};

enum class ExrPixelType { float32, half };

/// Writes all channels of `image` (lossless ZIP compression). Half stores values above
/// 65504 as +inf (IEEE half's range). Throws ImageIoError if the image is empty, the
/// directory does not exist or is not writable, or (without overwrite) `path` exists.
void write_exr(const std::filesystem::path& path, const Image& image,
               std::span<const ImageAttribute> metadata = {},
               ExrPixelType pixel_type = ExrPixelType::float32, bool overwrite = false);

/// The bytes write_exr writes. `path` names the file in error messages only.
std::vector<unsigned char> encode_exr(const std::filesystem::path& path, const Image& image,
                                      std::span<const ImageAttribute> metadata = {},
                                      ExrPixelType pixel_type = ExrPixelType::float32);

struct ImageFile {
    Image image;
    /// The file's string, int and float attributes (OpenEXR's own standard attributes
    /// included, e.g. "compression" comes back as a string); other types are skipped.
    std::vector<ImageAttribute> metadata;

    const ImageAttribute* find(const std::string& name) const noexcept;
};

/// Reads the first subimage of an EXR (or any format OpenImageIO reads) as float. EXR
/// channels come in exr_openexr.h's order (R, G, B, A first in each layer). Throws ImageIoError naming the file on any failure:
/// not a regular file, or a header whose pixels (width x height x channels floats) exceed
/// `max_pixel_bytes` (checked before they are allocated), or an EXR header whose claims
/// (attribute values, offset tables, chunk buffers: image/exr_header_scan.h) exceed the file
/// or `max_header_bytes` (checked before OpenEXR reads the header; by default the pixel limit).
ImageFile read_exr(const std::filesystem::path& path,
                   std::uint64_t max_pixel_bytes = ~std::uint64_t{0});
ImageFile read_exr(const std::filesystem::path& path, std::uint64_t max_pixel_bytes,
                   std::uint64_t max_header_bytes);

/// Writes an 8-bit PNG for people to look at: the R, G, B channels (or the first three;
/// a one-channel image is shown as grey), clamped to [0, 1] (NaN as 0) and encoded with
/// the sRGB transfer function (IEC 61966-2-1). Atomic like write_exr.
void write_png_preview(const std::filesystem::path& path, const Image& image,
                       bool overwrite = false);

/// The bytes write_png_preview writes. `path` names the file in error messages only.
std::vector<unsigned char> encode_png_preview(const std::filesystem::path& path, const Image& image);

/// True when there is a writer for `path`'s extension: OpenEXR for .exr, else the
/// OpenImageIO module's (checked before rendering).
bool has_image_writer(const std::filesystem::path& path);

}  // namespace tripla
