#pragma once
/// Decoded textures: RGBA float texels in linear space (sRGB textures are converted at
/// load), row 0 at the top, since glTF puts uv (0, 0) at the image's top-left corner.
/// `sample_texture` honours the glTF sampler's wrap modes and magnification filter; a NaN
/// uv samples texel (0, 0) rather than reading out of bounds. Decoding uses OpenImageIO
/// through its dlopen'ed module (image/oiio_module.h), loaded by the first texture.
/// Textures are immutable after load: sampling is thread safe.
#include <cstdint>
#include <span>
#include <string>
#include <vector>

namespace tripla {

class MemoryBudget;

struct Rgba {
    float r = 0, g = 0, b = 0, a = 1;
};

enum class Wrap { repeat, clamp_to_edge, mirrored_repeat };
enum class Filter { nearest, linear };

struct Texture {
    int width = 0, height = 0;
    std::vector<Rgba> texels;  // width × height, row-major from the top
    Wrap wrap_s = Wrap::repeat, wrap_t = Wrap::repeat;
    Filter filter = Filter::linear;  // glTF magFilter; minification is not filtered
    bool srgb = false;               // was converted from sRGB at load
    std::string name;
};

/// The texel value at (u, v) with the texture's wrap modes and filter.
Rgba sample_texture(const Texture& t, float u, float v) noexcept;

/// The image types a texture may hold: glTF 2.0's core PNG and JPEG, and WebP for the
/// image an EXT_texture_webp names.
enum class TextureImageTypes { png_jpeg, png_jpeg_webp };

/// Decodes a PNG or JPEG image (or, with TextureImageTypes::png_jpeg_webp, a WebP image)
/// held in memory into RGBA texels (grey expands to RGB, a missing alpha is 1); with
/// `srgb`, RGB (not alpha) is converted to linear. Throws SceneError naming `what` when the
/// bytes are not a decodable image. With a `budget`, the decoded size (from the header,
/// before any pixel is decoded) is reserved in it, and MemoryBudgetError is thrown when it
/// does not fit.
Texture decode_texture(std::span<const unsigned char> bytes, bool srgb, const std::string& what,
                       MemoryBudget* budget = nullptr,
                       TextureImageTypes types = TextureImageTypes::png_jpeg);

/// Empty when OpenImageIO (image/oiio_module.h) decodes WebP, else why not: the module does
/// not load, or its OpenImageIO was built without WebP. Found once per process, by decoding
/// a 1 x 1 WebP image.
const std::string& webp_unreadable_reason();

}  // namespace tripla
