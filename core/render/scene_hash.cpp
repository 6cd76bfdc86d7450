#include "render/scene_hash.h"

#include <nlohmann/json.hpp>

#include <cstdio>
#include <fstream>
#include <iterator>
#include <stdexcept>
#include <vector>

namespace tripla {
namespace {

bool read_bytes(const std::filesystem::path& path, std::vector<unsigned char>& bytes) {
    std::ifstream in(path, std::ios::binary);
    if (!in) return false;
    bytes.assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
    return !in.bad();
}

/// glTF URIs are percent-encoded (RFC 3986); the file name is the decoded one.
std::string percent_decode(const std::string& uri) {
    std::string out;
    for (std::size_t i = 0; i < uri.size(); ++i) {
        unsigned value = 0;
        if (uri[i] == '%' && i + 2 < uri.size() && std::sscanf(uri.c_str() + i + 1, "%2x", &value) == 1) {
            out.push_back(static_cast<char>(value));
            i += 2;
        } else {
            out.push_back(uri[i]);
        }
    }
    return out;
}

std::uint64_t hash_string(const std::string& s, std::uint64_t state) noexcept {
    return fnv1a64({reinterpret_cast<const unsigned char*>(s.data()), s.size() + 1}, state);  // with its NUL
}

}  // namespace

std::uint64_t fnv1a64(std::span<const unsigned char> bytes, std::uint64_t state) noexcept {
    constexpr std::uint64_t prime = 0x100000001b3ull;  // the 64-bit FNV prime
    for (const unsigned char b : bytes) state = (state ^ b) * prime;
    return state;
}

std::string scene_hash(const std::filesystem::path& scene_file) {
    std::vector<unsigned char> bytes;
    if (!read_bytes(scene_file, bytes)) throw std::runtime_error(scene_file.string() + ": cannot read the scene file");
    std::uint64_t h = fnv1a64(bytes);
    if (scene_file.extension() == ".gltf") {
        // Invalid JSON hashes as its bytes alone: the loader rejects it anyway.
        const nlohmann::json j = nlohmann::json::parse(bytes.begin(), bytes.end(), nullptr, false);
        for (const char* array : {"buffers", "images"}) {
            if (!j.is_object() || !j.contains(array) || !j[array].is_array()) continue;
            for (const auto& entry : j[array]) {
                if (!entry.is_object() || !entry.contains("uri") || !entry["uri"].is_string()) continue;
                const std::string uri = entry["uri"].get<std::string>();
                if (uri.rfind("data:", 0) == 0) continue;  // inside the file's bytes already
                h = hash_string(uri, h);
                if (read_bytes(scene_file.parent_path() / percent_decode(uri), bytes)) h = fnv1a64(bytes, h);
            }
        }
    }
    char text[32];
    std::snprintf(text, sizeof text, "fnv1a64:%016llx", static_cast<unsigned long long>(h));
    return text;
}

}  // namespace tripla
