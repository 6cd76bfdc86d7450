#pragma once
/// What a Draco stream says about its mesh's size before libdraco allocates for it, read
/// by hand from the stream's header and connectivity header (Draco bitstream specification,
/// https://google.github.io/draco/spec/: "Header", "Metadata", "Sequential connectivity",
/// "EdgeBreaker decoder"; versions 1.0 to 2.2, as libdraco 1.5.5 decodes them).
///
/// Why: libdraco sizes its connectivity from these counts before it reads the data they
/// describe. Its edgebreaker decoder assigns 24 bytes per claimed face (a corner table of
/// 3 corners, each with a vertex and an opposite corner) with only `faces < 2^32 / 3` as a
/// bound, so a stream of a few bytes can make it write gigabytes, past --max-memory, before
/// the decoded mesh can be compared with the glTF's accessors. The loader compares these
/// claims with the accessors first (gltf_mesh_compression.cpp). Not a public header.
#include <cstdint>
#include <span>
#include <string>

namespace tripla::detail {

struct DracoStreamClaims {
    bool edgebreaker = false;  // else sequential
    std::uint32_t faces = 0;
    /// Sequential: the number of points, which the decoded mesh has exactly. Edgebreaker: the
    /// number of encoded vertices, which every decoded point maps to one of, so the decoded
    /// mesh has at least this many points.
    std::uint32_t vertices = 0;
};

/// Reads the claims of the Draco mesh stream `s`; returns "" and fills `out`, or returns why
/// the stream cannot be a Draco triangle mesh (for one line: "is not a Draco stream (its
/// first bytes are not DRACO)", "holds a point cloud, not a triangle mesh", ...).
std::string read_draco_stream_claims(std::span<const unsigned char> s, DracoStreamClaims& out);

}  // namespace tripla::detail
