#include "scene/scene_hash.h"

#include <cstdio>

#include "scene/gltf_load.h"

namespace tripla {

std::uint64_t fnv1a64(std::span<const unsigned char> bytes, std::uint64_t state) noexcept {
    constexpr std::uint64_t prime = 0x100000001b3ull;  // the 64-bit FNV prime
    for (const unsigned char b : bytes) state = (state ^ b) * prime;
    return state;
}

std::string scene_hash(const Scene& scene) {
    char text[32];
    std::snprintf(text, sizeof text, "fnv1a64:%016llx",
                  static_cast<unsigned long long>(scene.content_hash));
    return text;
}

std::string scene_hash(const std::filesystem::path& scene_file) {
    LoadOptions options;
    options.load_textures = false;  // the images' bytes are read and hashed either way
    return scene_hash(load_gltf(scene_file, options));
}

}  // namespace tripla
