#include "image/exr_header_scan.h"

#include <algorithm>
#include <cstdint>
#include <fstream>

namespace tripla {

namespace {

constexpr unsigned char exr_magic[4] = {0x76, 0x2f, 0x31, 0x01};
constexpr std::uint32_t multi_part_flag = 0x1000;
// Attribute and type names hold at most 255 characters with the long-names flag (31
// without): a longer run without NUL is malformed, for OpenEXR to report.
constexpr int max_name_length = 255;

/// Reads a NUL-terminated name; false at the end of the file or past the longest name.
bool read_name(std::istream& in, std::string& name) {
    name.clear();
    for (int i = 0; i <= max_name_length; ++i) {
        const int c = in.get();
        if (c == std::char_traits<char>::eof()) return false;
        if (c == 0) return true;
        name.push_back(static_cast<char>(c));
    }
    return false;
}

bool read_u32(std::istream& in, std::uint32_t& value) {
    unsigned char b[4];
    if (!in.read(reinterpret_cast<char*>(b), 4)) return false;
    value = std::uint32_t{b[0]} | std::uint32_t{b[1]} << 8 | std::uint32_t{b[2]} << 16 |
            std::uint32_t{b[3]} << 24;
    return true;
}

}  // namespace

std::optional<std::string> exr_header_overclaim(const std::filesystem::path& path) {
    std::ifstream in(path, std::ios::binary);
    if (!in) return std::nullopt;
    in.seekg(0, std::ios::end);
    const auto file_size = static_cast<std::int64_t>(in.tellg());
    in.seekg(0);
    unsigned char magic[4];
    std::uint32_t version = 0;
    if (!in.read(reinterpret_cast<char*>(magic), 4) || !std::equal(magic, magic + 4, exr_magic) ||
        !read_u32(in, version))
        return std::nullopt;
    const bool multi_part = (version & multi_part_flag) != 0;
    std::string name, type;
    for (;;) {
        // One header: attributes until an empty name (its terminating NUL).
        bool empty_header = true;
        for (;;) {
            if (!read_name(in, name)) return std::nullopt;
            if (name.empty()) break;
            empty_header = false;
            std::uint32_t size_bits = 0;
            if (!read_name(in, type) || !read_u32(in, size_bits)) return std::nullopt;
            const auto size = static_cast<std::int32_t>(size_bits);
            const std::int64_t left = file_size - static_cast<std::int64_t>(in.tellg());
            if (size < 0 || size > left)
                return "header attribute '" + name + "' (" + type + ") claims " +
                       std::to_string(size) + " bytes, but only " + std::to_string(left) +
                       " follow in the file";
            in.seekg(size, std::ios::cur);
        }
        // A single-part file has one header; a multi-part file ends with an empty one.
        if (!multi_part || empty_header) return std::nullopt;
    }
}

}  // namespace tripla
