#include "image/exr_header_scan.h"

#include <algorithm>
#include <cstdint>
#include <fstream>
#include <vector>

#include "io/memory_budget.h"

namespace tripla {

namespace {

constexpr unsigned char exr_magic[4] = {0x76, 0x2f, 0x31, 0x01};
constexpr std::uint32_t single_part_tiled_flag = 0x200;
constexpr std::uint32_t multi_part_flag = 0x1000;
// Attribute and type names hold at most 255 characters with the long-names flag (31
// without): a longer run without NUL is malformed, for OpenEXR to report.
constexpr int max_name_length = 255;
// The values read to size the offset tables and buffers are small (a box2i is 16 bytes): a
// longer `type` string is no part type OpenEXR knows.
constexpr std::int64_t max_parsed_value = 1 << 10;
// OpenEXR 3.1 keeps one line or tile buffer per decoding thread (one without a pool) and its
// decompressor about two more of the same size (ImfScanLineInputFile.cpp, ImfZip.cpp).
constexpr std::uint64_t chunk_buffers = 3;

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

std::uint32_t u32_at(const unsigned char* b) {
    return std::uint32_t{b[0]} | std::uint32_t{b[1]} << 8 | std::uint32_t{b[2]} << 16 |
           std::uint32_t{b[3]} << 24;
}
std::int32_t i32_at(const unsigned char* b) { return static_cast<std::int32_t>(u32_at(b)); }

bool read_u32(std::istream& in, std::uint32_t& value) {
    unsigned char b[4];
    if (!in.read(reinterpret_cast<char*>(b), 4)) return false;
    value = u32_at(b);
    return true;
}

// Saturating arithmetic: a hostile header's products (2^32 lines of 2^32 tiles) overflow.
std::uint64_t sat_add(std::uint64_t a, std::uint64_t b) {
    std::uint64_t r = 0;
    return __builtin_add_overflow(a, b, &r) ? ~std::uint64_t{0} : r;
}
std::uint64_t sat_mul(std::uint64_t a, std::uint64_t b) {
    std::uint64_t r = 0;
    return __builtin_mul_overflow(a, b, &r) ? ~std::uint64_t{0} : r;
}
std::uint64_t ceil_div(std::uint64_t a, std::uint64_t b) { return a / b + (a % b != 0); }

/// What one part's header says about its chunks. An attribute the header lacks keeps the
/// value of OpenEXR's default Imf::Header, which the file's attributes overwrite: a 64 x 64
/// data window and ZIP compression.
struct PartLayout {
    std::int64_t width = 64, height = 64;
    int compression = 3;
    std::uint64_t bytes_per_pixel = 0;
    bool tiled = false;
    bool has_tiles = false;
    std::uint32_t tile_x = 0, tile_y = 0;
    int level_mode = 0, rounding = 0;
};

/// Scanlines per chunk of each OpenEXR compression (ImfCompression.h order); an unknown one
/// (which OpenEXR refuses) counts as one line, the largest table.
std::uint64_t lines_per_chunk(int compression) {
    switch (compression) {
        case 3: case 5: return 16;                  // ZIP, PXR24
        case 4: case 6: case 7: case 8: return 32;  // PIZ, B44, B44A, DWAA
        case 9: return 256;                         // DWAB
        default: return 1;                          // NONE, RLE, ZIPS
    }
}

/// OpenEXR's level count along one axis (ImfTiledMisc.cpp): floor or ceil of log2, plus one.
int level_count(std::uint64_t size, int rounding) {
    int log = 0;
    if (rounding == 1) {  // ROUND_UP
        while ((std::uint64_t{1} << log) < size && log < 63) ++log;
    } else {
        while ((size >> (log + 1)) > 0) ++log;
    }
    return log + 1;
}

std::uint64_t level_size(std::uint64_t size, int level, int rounding) {
    const std::uint64_t s = rounding == 1 ? (size + (std::uint64_t{1} << level) - 1) >> level : size >> level;
    return std::max<std::uint64_t>(s, 1);
}

/// The chunks of the part's offset table, and the bytes of one chunk's decoded pixels.
void chunk_claims(const PartLayout& p, std::uint64_t& chunks, std::uint64_t& chunk_bytes) {
    chunks = 0;
    chunk_bytes = 0;
    // A tile's buffers are sized by the tile, whatever the data window.
    if (p.tiled && p.has_tiles) chunk_bytes = sat_mul(sat_mul(p.tile_x, p.tile_y), p.bytes_per_pixel);
    if (p.width <= 0 || p.height <= 0) return;  // OpenEXR refuses it
    const auto w = static_cast<std::uint64_t>(p.width), h = static_cast<std::uint64_t>(p.height);
    if (!p.tiled) {
        const std::uint64_t lines = lines_per_chunk(p.compression);
        chunks = ceil_div(h, lines);
        // OpenEXR sizes its buffers by the lines of a chunk, even past a shorter image.
        chunk_bytes = sat_mul(sat_mul(w, p.bytes_per_pixel), lines);
        return;
    }
    if (!p.has_tiles || p.tile_x == 0 || p.tile_y == 0) return;  // OpenEXR refuses it
    const auto tiles = [&](std::uint64_t lw, std::uint64_t lh) {
        return sat_mul(ceil_div(lw, p.tile_x), ceil_div(lh, p.tile_y));
    };
    if (p.level_mode == 1) {  // MIPMAP_LEVELS
        const int levels = level_count(std::max(w, h), p.rounding);
        for (int l = 0; l < levels; ++l)
            chunks = sat_add(chunks, tiles(level_size(w, l, p.rounding), level_size(h, l, p.rounding)));
    } else if (p.level_mode == 2) {  // RIPMAP_LEVELS
        const int x_levels = level_count(w, p.rounding), y_levels = level_count(h, p.rounding);
        for (int ly = 0; ly < y_levels; ++ly)
            for (int lx = 0; lx < x_levels; ++lx)
                chunks = sat_add(chunks, tiles(level_size(w, lx, p.rounding), level_size(h, ly, p.rounding)));
    } else {
        chunks = tiles(w, h);
    }
}

/// A stringvector's elements, which OpenEXR sizes from their own lengths; `value` holds its
/// bytes (the preview, the other such type, is read from the stream).
std::optional<std::string> check_value(const std::string& name, const std::string& type,
                                       const std::vector<unsigned char>& value) {
    const std::string what = "header attribute '" + name + "' (" + type + ")";
    if (type == "stringvector") {
        // Elements of (int32 length, bytes); OpenEXR resizes each string to its length.
        std::size_t at = 0;
        while (at < value.size()) {
            // OpenEXR reads a length while any byte of the value is left, past its end too.
            if (value.size() - at < 4)
                return what + " ends in a partial element length (" + std::to_string(value.size() - at) +
                       " bytes)";
            const std::int32_t length = i32_at(value.data() + at);
            at += 4;
            if (length < 0 || static_cast<std::uint64_t>(length) > value.size() - at)
                return what + " has an element claiming " + std::to_string(length) + " bytes, but only " +
                       std::to_string(value.size() - at) + " follow in the attribute";
            at += static_cast<std::size_t>(length);
        }
    }
    return std::nullopt;
}

/// The bytes OpenEXR 3.1 reads for a value of a fixed-size type, or 0 for any other type.
/// Its readers (ImfHeader.cpp, Imf*Attribute.cpp) read what the type holds whatever the
/// declared size says, so the next attribute starts where the value's reader stopped.
std::int64_t fixed_value_bytes(const std::string& type) {
    struct Fixed {
        const char* type;
        std::int64_t bytes;
    };
    static constexpr Fixed fixed[] = {
        {"box2i", 16}, {"box2f", 16}, {"chromaticities", 32}, {"compression", 1}, {"deepImageState", 1},
        {"double", 8}, {"envmap", 1}, {"float", 4}, {"int", 4}, {"keycode", 28}, {"lineOrder", 1},
        {"m33f", 36}, {"m33d", 72}, {"m44f", 64}, {"m44d", 128}, {"rational", 8}, {"tiledesc", 9},
        {"timecode", 8}, {"v2i", 8}, {"v2f", 8}, {"v2d", 16}, {"v3i", 12}, {"v3f", 12}, {"v3d", 24},
    };
    for (const Fixed& f : fixed)
        if (type == f.type) return f.bytes;
    return 0;
}

/// Records what `part` needs from the attributes that size its chunks.
void note_layout(const std::string& name, const std::string& type, const std::vector<unsigned char>& v,
                 PartLayout& part) {
    if (name == "dataWindow" && type == "box2i" && v.size() == 16) {
        part.width = std::int64_t{i32_at(v.data() + 8)} - i32_at(v.data()) + 1;
        part.height = std::int64_t{i32_at(v.data() + 12)} - i32_at(v.data() + 4) + 1;
    } else if (name == "compression" && type == "compression" && v.size() == 1) {
        part.compression = v[0];
    } else if (name == "tiles" && type == "tiledesc" && v.size() == 9) {
        part.has_tiles = true;
        part.tile_x = u32_at(v.data());
        part.tile_y = u32_at(v.data() + 4);
        part.level_mode = v[8] & 0x0f;
        part.rounding = v[8] >> 4;
    } else if (name == "type" && type == "string") {
        const std::string t(v.begin(), v.end());
        part.tiled = t == "tiledimage" || t == "deeptile";
    }
}

bool parsed(const std::string& name, const std::string& type) {
    return type == "stringvector" || name == "dataWindow" || name == "compression" || name == "tiles" ||
           name == "type";
}

/// Reads a channel list as OpenEXR does, up to its empty name whatever the declared size;
/// adds each channel's bytes per pixel to `part`. False where OpenEXR would fail.
bool read_channels(std::istream& in, PartLayout& part) {
    std::string channel;
    unsigned char rest[16];
    for (;;) {
        if (!read_name(in, channel)) return false;
        if (channel.empty()) return true;
        // int32 pixel type (0 uint, 1 half, 2 float), pLinear, 3 reserved, x and y sampling.
        if (!in.read(reinterpret_cast<char*>(rest), 16)) return false;
        part.bytes_per_pixel += i32_at(rest) == 1 ? 2 : 4;
    }
}

}  // namespace

std::optional<std::string> exr_header_overclaim(const std::filesystem::path& path, std::uint64_t max_bytes) {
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
    const auto over_budget = [&](std::uint64_t total, const std::string& what) {
        return what + ", bringing what the header makes OpenEXR allocate to " + format_bytes(total) +
               ", over the memory limit of " + format_bytes(max_bytes) + " (--max-memory)";
    };
    std::uint64_t claimed = 0;  // attribute values, offset tables and chunk buffers
    std::uint64_t chunks = 0;
    std::uint64_t largest_chunk = 0;
    std::string largest_chunk_part;
    std::string name, type;
    std::vector<unsigned char> value;
    for (int part_index = 0;; ++part_index) {
        // One header: attributes until an empty name (its terminating NUL).
        PartLayout part;
        part.tiled = !multi_part && (version & single_part_tiled_flag) != 0;
        bool empty_header = true;
        for (;;) {
            if (!read_name(in, name)) return std::nullopt;
            if (name.empty()) break;
            empty_header = false;
            std::uint32_t size_bits = 0;
            if (!read_name(in, type) || !read_u32(in, size_bits)) return std::nullopt;
            const auto size = static_cast<std::int32_t>(size_bits);
            const std::int64_t left = file_size - static_cast<std::int64_t>(in.tellg());
            const std::string what = "header attribute '" + name + "' (" + type + ")";
            if (size < 0 || size > left)
                return what + " claims " + std::to_string(size) + " bytes, but only " + std::to_string(left) +
                       " follow in the file";
            const std::int64_t start = in.tellg();
            if (type == "chlist") {
                if (!read_channels(in, part)) return std::nullopt;
                claimed = sat_add(claimed, static_cast<std::uint64_t>(static_cast<std::int64_t>(in.tellg()) - start));
                if (claimed > max_bytes) return over_budget(claimed, what + " holds channels");
                continue;
            }
            if (type == "preview") {
                // Width and height, then 4 bytes per pixel: OpenEXR allocates the pixels from
                // the first two before it reads them.
                unsigned char wh[8];
                if (!in.read(reinterpret_cast<char*>(wh), 8)) return std::nullopt;
                const std::uint64_t bytes = sat_mul(sat_mul(u32_at(wh), u32_at(wh + 4)), 4);
                if (bytes > static_cast<std::uint64_t>(std::max<std::int64_t>(left - 8, 0)))
                    return what + " claims " + std::to_string(u32_at(wh)) + " x " + std::to_string(u32_at(wh + 4)) +
                           " pixels (" + std::to_string(bytes) + " bytes), but only " +
                           std::to_string(std::max<std::int64_t>(left - 8, 0)) + " follow in the file";
                claimed = sat_add(claimed, sat_add(bytes, 8));
                if (claimed > max_bytes) return over_budget(claimed, what + " claims " + format_bytes(bytes));
                in.seekg(static_cast<std::streamoff>(bytes), std::ios::cur);
                continue;
            }
            const std::int64_t fixed = fixed_value_bytes(type);
            // floatvector reads whole floats; the other variable types read the declared size.
            const std::int64_t consumed = fixed > 0 ? fixed : type == "floatvector" ? size - size % 4 : size;
            if (consumed > left)
                return what + " needs " + std::to_string(consumed) + " bytes, but only " + std::to_string(left) +
                       " follow in the file";
            claimed = sat_add(claimed, static_cast<std::uint64_t>(consumed));
            if (claimed > max_bytes)
                return over_budget(claimed, what + " claims " + format_bytes(static_cast<std::uint64_t>(consumed)));
            // Every stringvector, whatever its size (it fits in the budget: checked above).
            if (parsed(name, type) && (type == "stringvector" || consumed <= max_parsed_value)) {
                value.resize(static_cast<std::size_t>(consumed));
                if (!in.read(reinterpret_cast<char*>(value.data()), consumed)) return std::nullopt;
                if (auto why = check_value(name, type, value)) return why;
                note_layout(name, type, value, part);
            } else {
                in.seekg(consumed, std::ios::cur);
            }
        }
        if (!empty_header) {
            std::uint64_t part_chunks = 0, chunk_bytes = 0;
            chunk_claims(part, part_chunks, chunk_bytes);
            chunks = sat_add(chunks, part_chunks);
            if (chunk_bytes >= largest_chunk) {
                largest_chunk = chunk_bytes;
                largest_chunk_part = std::string(part.tiled ? "'tiles'" : "'dataWindow'") + " and 'channels'" +
                                     (multi_part ? " of part " + std::to_string(part_index) : "");
            }
        }
        // A single-part file has one header; a multi-part file ends with an empty one.
        if (!multi_part || empty_header) break;
    }
    // The offset tables follow the headers: 8 bytes per chunk, allocated (and cleared) when
    // the file is opened.
    const std::uint64_t table_bytes = sat_mul(chunks, 8);
    const std::int64_t left = file_size - static_cast<std::int64_t>(in.tellg());
    if (left < 0 || table_bytes > static_cast<std::uint64_t>(left))
        return "header attribute 'dataWindow' gives offset tables of " + std::to_string(chunks) + " chunks (" +
               std::to_string(table_bytes) + " bytes), but only " + std::to_string(std::max<std::int64_t>(left, 0)) +
               " bytes follow the header in the file";
    claimed = sat_add(claimed, table_bytes);
    if (claimed > max_bytes)
        return over_budget(claimed, "header attribute 'dataWindow' gives offset tables of " +
                                        format_bytes(table_bytes));
    claimed = sat_add(claimed, sat_mul(largest_chunk, chunk_buffers));
    if (claimed > max_bytes)
        return over_budget(claimed, "header attributes " + largest_chunk_part +
                                        " give chunks of " + format_bytes(largest_chunk) +
                                        " to decode");
    return std::nullopt;
}

}  // namespace tripla
