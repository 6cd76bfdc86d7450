#pragma once
/// A check of an OpenEXR file's header before OpenEXR reads it: what the header makes
/// OpenEXR allocate must fit in the file and in the memory budget (--max-memory).
///
/// Why: OpenEXR 3.1 (Debian 12) allocates from the header's claims before reading what they
/// describe. An attribute's value is allocated from its declared size (a string attribute:
/// std::string::resize, zero-filled), so a 781-byte file whose header claims a 2 GB string
/// made `tripla merge` and `--env` allocate and clear 2 GB before failing on the short file
/// (a tripla_fuzz_exr_part finding; tests/unit/image/exr_header_scan_test.cpp). Inside a
/// value, a `stringvector` element and a `preview` image are allocated from their own
/// claimed sizes too. Opening the file then allocates every part's offset table (8 bytes per
/// chunk, from the data window, the compression and the tiles) and the decoder's buffers of
/// one chunk (lines per chunk x width x bytes per pixel, or one tile).
///
/// What is refused, each naming the attribute:
/// - an attribute (or a `stringvector` element, or a `preview`'s pixels) larger than the
///   bytes that follow it in the file;
/// - offset tables larger than the bytes that follow the headers;
/// - the sum of the attributes' sizes, the offset tables and the chunk buffers over
///   `max_bytes`.
/// A valid file's values and offset tables always lie in it, so the first two refuse no
/// valid file; the third refuses what would not fit in the budget anyway.
///
/// Layout (OpenEXR's file layout document): magic 76 2f 31 01, a 4-byte version and flags
/// (0x200: single-part tiled, 0x1000: multi-part), then per part a header of attributes
/// (name NUL, type NUL, int32 little-endian size, value), each header ending with a NUL
/// byte, and for multi-part files an empty header (one more NUL) after the last; then the
/// offset tables. Anything else that is malformed (a bad magic, a name without NUL before
/// the end) is left to OpenEXR, which reports it.
/// Thread safety: reads the file only.
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>

namespace tripla {

/// Empty if the header's claims fit in the file and in `max_bytes` (or the file is not
/// EXR-shaped enough to tell); otherwise the reason, naming the attribute and the sizes.
std::optional<std::string> exr_header_overclaim(const std::filesystem::path& path,
                                                std::uint64_t max_bytes);

}  // namespace tripla
