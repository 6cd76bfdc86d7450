// A Draco stream's claimed face and vertex counts (scene/draco_stream_claims.h), read as the
// bitstream specification lays them out and as libdraco 1.5.5 reads them
// (PointCloudDecoder::Decode, MetadataDecoder, MeshSequentialDecoder::DecodeConnectivity,
// MeshEdgebreakerDecoderImpl::DecodeConnectivity).
#include "scene/draco_stream_claims.h"

#include <cstddef>

namespace tripla::detail {

namespace {

// Bitstream version as one number, major.minor -> major * 256 + minor.
constexpr int version(int major, int minor) { return major * 256 + minor; }

class Reader {
public:
    explicit Reader(std::span<const unsigned char> s) : s_(s) {}

    bool u8(std::uint32_t& v) {
        if (at_ >= s_.size()) return false;
        v = s_[at_++];
        return true;
    }
    bool u16(std::uint32_t& v) {
        std::uint32_t lo = 0, hi = 0;
        if (!u8(lo) || !u8(hi)) return false;
        v = lo | hi << 8;
        return true;
    }
    bool u32(std::uint32_t& v) {
        std::uint32_t lo = 0, hi = 0;
        if (!u16(lo) || !u16(hi)) return false;
        v = lo | hi << 16;
        return true;
    }
    // The specification's varUI32: 7 bits a byte, least significant first, the top bit saying
    // another byte follows; at most 5 bytes (libdraco's DecodeVarintUnsigned refuses a 6th),
    // the bits past 32 dropped as libdraco's shifts drop them.
    bool varint(std::uint32_t& v) {
        v = 0;
        for (int i = 0; i < 5; ++i) {
            std::uint32_t b = 0;
            if (!u8(b)) return false;
            if (7 * i < 32) v |= (b & 0x7f) << (7 * i);
            if ((b & 0x80) == 0) return true;
        }
        return false;
    }
    bool skip(std::size_t n) {
        if (n > remaining()) return false;
        at_ += n;
        return true;
    }
    std::size_t remaining() const { return s_.size() - at_; }

private:
    std::span<const unsigned char> s_;
    std::size_t at_ = 0;
};

// One metadata element (its entries, then its sub-elements, each a name and an element),
// skipped without recursion as libdraco reads it (MetadataDecoder::DecodeMetadata).
bool skip_metadata_element(Reader& r) {
    std::uint64_t pending = 1;  // elements still to read; the first has no name
    bool named = false;
    while (pending > 0) {
        --pending;
        std::uint32_t len = 0, count = 0;
        if (named && (!r.u8(len) || !r.skip(len))) return false;
        named = true;
        if (!r.varint(count)) return false;
        for (std::uint32_t i = 0; i < count; ++i) {
            std::uint32_t size = 0;
            if (!r.u8(len) || !r.skip(len) || !r.varint(size) || size == 0 || !r.skip(size)) return false;
        }
        if (!r.varint(count) || count > r.remaining()) return false;
        pending += count;
    }
    return true;
}

}  // namespace

std::string read_draco_stream_claims(std::span<const unsigned char> s, DracoStreamClaims& out) {
    const std::string truncated = "is truncated in its header";
    Reader r(s);
    std::uint32_t magic[5] = {};
    for (std::uint32_t& m : magic)
        if (!r.u8(m)) return truncated;
    if (magic[0] != 'D' || magic[1] != 'R' || magic[2] != 'A' || magic[3] != 'C' || magic[4] != 'O')
        return "is not a Draco stream (its first bytes are not DRACO)";
    std::uint32_t major = 0, minor = 0, type = 0, method = 0, flags = 0;
    if (!r.u8(major) || !r.u8(minor) || !r.u8(type) || !r.u8(method) || !r.u16(flags)) return truncated;
    const int v = version(static_cast<int>(major), static_cast<int>(minor));
    if (type == 0) return "holds a point cloud, not a triangle mesh";
    if (type != 1) return "has encoder type " + std::to_string(type) + ", not a triangle mesh (1)";
    if (major < 1 || v > version(2, 2))
        return "has bitstream version " + std::to_string(major) + "." + std::to_string(minor) +
               ", which libdraco 1.5.5 does not decode (1.0 to 2.2)";
    constexpr std::uint32_t kMetadataFlag = 0x8000;
    if (v >= version(1, 3) && (flags & kMetadataFlag) != 0) {
        std::uint32_t attribute_elements = 0, id = 0;
        if (!r.varint(attribute_elements)) return "is truncated in its metadata";
        for (std::uint32_t i = 0; i < attribute_elements; ++i)
            if (!r.varint(id) || !skip_metadata_element(r)) return "is truncated or malformed in its metadata";
        if (!skip_metadata_element(r)) return "is truncated or malformed in its metadata";
    }
    const std::string connectivity = "is truncated in its connectivity header";
    // Counts are uint32 before 2.0 (edgebreaker) or 2.2 (sequential), varUI32 after.
    if (method == 0) {
        out.edgebreaker = false;
        const bool fixed = v < version(2, 2);
        if (fixed ? !r.u32(out.faces) || !r.u32(out.vertices) : !r.varint(out.faces) || !r.varint(out.vertices))
            return connectivity;
        return "";
    }
    if (method != 1)
        return "has encoder method " + std::to_string(method) + ", neither sequential (0) nor edgebreaker (1)";
    out.edgebreaker = true;
    std::uint32_t traversal = 0, ignored = 0;
    if (!r.u8(traversal)) return connectivity;
    const bool fixed = v < version(2, 0);
    const auto count = [&](std::uint32_t& c) { return fixed ? r.u32(c) : r.varint(c); };
    // num_new_vertices, which 2.2 dropped.
    if (v < version(2, 2) && !count(ignored)) return connectivity;
    if (!count(out.vertices) || !count(out.faces)) return connectivity;
    return "";
}

}  // namespace tripla::detail
