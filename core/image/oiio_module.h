#pragma once
/// The boundary to OpenImageIO. OpenImageIO pulls in ~260 shared libraries (0.4 s of dynamic
/// linking per process), so tripla does not link it: the OpenImageIO code lives in
/// a separate module, libtripla_oiio.so (core/image/oiio_plugin.cpp), which is dlopen'ed on
/// first use: when a scene has textures, when a PNG preview is written, or when a file that
/// is not OpenEXR is read. Writing and reading OpenEXR goes through OpenEXR directly
/// (image/exr_openexr.h) and never loads the module.
///
/// Where the module is looked for: $TRIPLA_OIIO_MODULE if set, else the path CMake built it
/// at (TRIPLA_OIIO_MODULE_PATH), else libtripla_oiio.so next to the running executable.
/// A missing module is an error naming each path tried and dlerror's reason.
/// Thread safety: loading happens once (std::call_once); the functions are reentrant.
#include <cstddef>
#include <string>
#include <vector>

#include "image/exr_io.h"

namespace tripla::detail {

/// An image as OpenImageIO decoded it: float pixels, interleaved, rows from the top.
struct DecodedImage {
    int width = 0, height = 0, depth = 1;
    std::vector<std::string> channels;
    std::vector<float> pixels;
    std::vector<ImageAttribute> metadata;  ///< string, int and float attributes
};

/// The module's function table. Every function returns an empty string on success and the
/// reason (OpenImageIO's message) on failure; none throws.
struct OiioCodecs {
    /// Bumped whenever the table changes, so a stale module is refused, not called.
    int abi_version;
    /// Reads the first subimage of any file OpenImageIO reads.
    std::string (*read_file)(const char* path, DecodedImage& out);
    /// The size and channels of an image held in memory, from its header only (no pixels
    /// decoded), so a caller can budget before decoding; `name` picks the reader.
    std::string (*probe_memory)(const unsigned char* bytes, std::size_t size, const char* name,
                                DecodedImage& out);
    /// Decodes an image held in memory; `name` (e.g. "image.png") picks the reader. Pixels
    /// are read only when the size passes `max_side` (0: no limit) and depth is 1.
    std::string (*decode_memory)(const unsigned char* bytes, std::size_t size, const char* name,
                                 int max_side, DecodedImage& out);
    /// Encodes 8-bit interleaved pixels into `bytes`; the extension of `name` (e.g.
    /// "p.png") picks the format.
    std::string (*encode_uint8)(const char* name, int width, int height, int channels,
                                const unsigned char* pixels, std::vector<unsigned char>& bytes);
    /// Whether OpenImageIO has a writer for the extension of `name`.
    bool (*has_writer)(const char* name);
};
inline constexpr int kOiioCodecsAbi = 2;

/// The module's table, loading the module on the first call. Throws std::runtime_error when
/// the module cannot be loaded.
const OiioCodecs& oiio_codecs();

}  // namespace tripla::detail

/// The module's one exported symbol.
extern "C" const tripla::detail::OiioCodecs* tripla_oiio_codecs();
