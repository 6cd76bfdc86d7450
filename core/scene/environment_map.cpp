#include "scene/environment_map.h"

#include <cmath>
#include <cstdio>
#include <exception>

#include "image/exr_io.h"
#include "image/exr_openexr.h"
#include "image/oiio_module.h"
#include "sampling/distribution_2d.h"
#include "io/memory_budget.h"
#include "io/regular_file.h"
#include "io/scene_error.h"
#include "scene/scene_hash.h"

namespace tripla {
namespace {

namespace fs = std::filesystem;

/// 2^15 per side, OpenEXR's reader's cap (image/exr_openexr.cpp) for both formats.
constexpr long long kMaxSide = 1 << 15;

bool is_openexr(const std::vector<unsigned char>& b) {
    return b.size() >= 4 && b[0] == 0x76 && b[1] == 0x2f && b[2] == 0x31 && b[3] == 0x01;
}

/// Radiance RGBE files start with "#?" and a program name ("#?RADIANCE", "#?RGBE").
bool is_radiance(const std::vector<unsigned char>& b) {
    return b.size() >= 2 && b[0] == '#' && b[1] == '?';
}

/// The bytes the header's size needs while loading: the decoder's floats, then the texels
/// and sampling tables kept for the render.
std::uint64_t decoded_bytes(long long width, long long height, long long channels) {
    return static_cast<std::uint64_t>(width) * static_cast<std::uint64_t>(height) *
           static_cast<std::uint64_t>(channels) * sizeof(float);
}

void check_size(const fs::path& path, long long width, long long height, long long channels) {
    if (width <= 0 || height <= 0 || channels <= 0 || width > kMaxSide || height > kMaxSide)
        fail_file(path, "unsupported image size " + std::to_string(width) + " x " +
                            std::to_string(height) + " with " + std::to_string(channels) +
                            " channels (at most " + std::to_string(kMaxSide) + " per side)");
}

std::string texels_label(const fs::path& path, long long width, long long height) {
    return path.string() + " (" + std::to_string(width) + " x " + std::to_string(height) +
           " texels)";
}

std::uint64_t budget_room(const MemoryBudget& budget) {
    return budget.limit() > budget.used() ? budget.limit() - budget.used() : 0;
}

/// OpenEXR through OpenEXR itself: the header first, for the budget. What OpenEXR allocates
/// for the header (image/exr_header_scan.h) must fit in what is left of the budget.
Image read_exr_map(const fs::path& path, MemoryBudget& budget, std::uint64_t& temporary) {
    detail::OpenExrHeader h;
    try {
        h = detail::read_openexr_header(path, budget_room(budget));
    } catch (const std::exception& e) {
        fail_file(path, std::string("cannot read as OpenEXR: ") + e.what());
    }
    check_size(path, h.width, h.height, h.channels);
    temporary = decoded_bytes(h.width, h.height, h.channels);
    budget.reserve(temporary + environment_render_bytes(static_cast<std::uint64_t>(h.width),
                                                        static_cast<std::uint64_t>(h.height)),
                   texels_label(path, h.width, h.height));
    try {
        return read_exr(path, temporary, budget_room(budget)).image;
    } catch (const ImageIoError& e) {
        throw SceneError(e.what());  // already "<path>: <reason>"
    }
}

/// Radiance RGBE through the OpenImageIO module, from the bytes in memory: the header is
/// probed before any pixel is decoded (a few bytes can claim 30000 x 30000).
Image read_radiance_map(const fs::path& path, const std::vector<unsigned char>& bytes,
                        MemoryBudget& budget, std::uint64_t& temporary) {
    const detail::OiioCodecs* codecs = nullptr;
    detail::DecodedImage d;
    std::string error;
    try {
        codecs = &detail::oiio_codecs();
        error = codecs->probe_memory(bytes.data(), bytes.size(), "environment.hdr", d);
    } catch (const std::exception& e) {
        error = e.what();
    }
    if (!error.empty()) fail_file(path, "cannot read as Radiance HDR: " + error);
    const long long channels = static_cast<long long>(d.channels.size());
    if (d.depth != 1) fail_file(path, "a volume image (depth " + std::to_string(d.depth) + ")");
    check_size(path, d.width, d.height, channels);
    temporary = decoded_bytes(d.width, d.height, channels);
    budget.reserve(temporary + environment_render_bytes(static_cast<std::uint64_t>(d.width),
                                                        static_cast<std::uint64_t>(d.height)),
                   texels_label(path, d.width, d.height));
    const int width = d.width, height = d.height;
    error = codecs->decode_memory(bytes.data(), bytes.size(), "environment.hdr",
                                  static_cast<int>(kMaxSide), d);
    if (!error.empty()) fail_file(path, "cannot read as Radiance HDR: " + error);
    if (d.width != width || d.height != height ||
        static_cast<long long>(d.channels.size()) != channels ||
        d.pixels.size() !=
            static_cast<std::size_t>(decoded_bytes(width, height, channels) / sizeof(float)))
        fail_file(path, "the decoded image differs from its header");
    Image image(width, height, std::move(d.channels));
    image.pixels = std::move(d.pixels);
    return image;
}

}  // namespace

std::uint64_t environment_render_bytes(std::uint64_t width, std::uint64_t height) noexcept {
    // Texels, the distribution, and per row the cosine at its top (a double, one more for the
    // bottom row's end) and the texel solid angle (a float).
    return width * height * sizeof(Spectrum) + Distribution2D::bytes_for(width, height) +
           (height + 1) * sizeof(double) + height * sizeof(float);
}

EnvironmentMap load_environment_map(const fs::path& path, MemoryBudget& budget) {
    const std::uint64_t room = budget.limit() > budget.used() ? budget.limit() - budget.used() : 0;
    std::vector<unsigned char> bytes;
    std::string why;
    if (!try_read_regular_file(path, room, bytes, why)) fail_file(path, why);
    // The file's bytes are held while reading (the RGBE decoder reads them from memory).
    const std::uint64_t file_bytes = bytes.size();
    budget.reserve(file_bytes, path.string() + " (the file)");
    char hash[32];
    std::snprintf(hash, sizeof hash, "fnv1a64:%016llx",
                  static_cast<unsigned long long>(fnv1a64(bytes)));

    std::uint64_t temporary = 0;
    Image image;
    if (is_openexr(bytes)) {
        bytes = {};
        budget.release(file_bytes);
        image = read_exr_map(path, budget, temporary);
    } else if (is_radiance(bytes)) {
        image = read_radiance_map(path, bytes, budget, temporary);
        bytes = {};
        budget.release(file_bytes);
    } else {
        fail_file(path,
                  "not an environment map: neither OpenEXR nor Radiance HDR (RGBE) by its first bytes");
    }

    int channel[3] = {image.channel_index("R"), image.channel_index("G"), image.channel_index("B")};
    if (channel[0] < 0 || channel[1] < 0 || channel[2] < 0) {
        const int grey = image.channel_index("Y") >= 0 ? image.channel_index("Y")
                         : image.channel_count() == 1  ? 0
                                                       : -1;
        if (grey < 0) {
            std::string names;
            for (const std::string& c : image.channels) names += (names.empty() ? "" : ", ") + c;
            fail_file(path, "no R, G, B (or Y) channels; the file has " + names);
        }
        channel[0] = channel[1] = channel[2] = grey;
    }
    EnvironmentMap map;
    map.width = static_cast<std::uint32_t>(image.width);
    map.height = static_cast<std::uint32_t>(image.height);
    map.source = path.string();
    map.content_hash = hash;
    map.texels.resize(std::size_t{map.width} * map.height);
    static const char* const names[3] = {"R", "G", "B"};
    for (int y = 0; y < image.height; ++y)
        for (int x = 0; x < image.width; ++x) {
            float v[3];
            for (int c = 0; c < 3; ++c) {
                v[c] = image.at(x, y, channel[c]);
                if (!std::isfinite(v[c]) || v[c] < 0.0f) {
                    char value[32];
                    std::snprintf(value, sizeof value, "%g", static_cast<double>(v[c]));
                    fail_file(path, "texel (" + std::to_string(x) + ", " + std::to_string(y) + ") " +
                                        names[c] + " is " + value +
                                        ": an environment map holds radiance, finite and >= 0");
                }
            }
            map.texels[static_cast<std::size_t>(y) * map.width + static_cast<std::size_t>(x)] = {
                v[0], v[1], v[2]};
        }
    budget.release(temporary);
    return map;
}

}  // namespace tripla
