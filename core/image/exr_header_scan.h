#pragma once
/// A check of an OpenEXR file's header before OpenEXR reads it: every attribute's declared
/// value size must fit in the bytes that follow it in the file.
///
/// Why: OpenEXR 3.1 (Debian 12) allocates an attribute's value from its declared size
/// before reading it (a string attribute: std::string::resize, zero-filled), so a 1.5 KB part
/// whose header claims a 2 GB attribute would make `tripla merge` allocate and clear 2 GB
/// before failing on the short file, past --max-memory (a tripla_fuzz_exr_part finding;
/// tests/unit/image/exr_header_scan_test.cpp). A valid file's values always fit in it, so
/// the check refuses no valid file.
///
/// Layout (OpenEXR's file layout document): magic 76 2f 31 01, a 4-byte version and flags
/// (0x1000: multi-part), then per part a header of attributes (name NUL, type NUL, int32
/// little-endian size, value), each header ending with a NUL byte, and for multi-part files
/// an empty header (one more NUL) after the last. Anything else that is malformed (a bad
/// magic, a name without NUL before the end) is left to OpenEXR, which reports it.
/// Thread safety: reads the file only.
#include <filesystem>
#include <optional>
#include <string>

namespace tripla {

/// Empty if every attribute value fits in the file (or the file is not EXR-shaped enough to
/// tell); otherwise the reason, naming the attribute, the claimed and the available bytes.
std::optional<std::string> exr_header_overclaim(const std::filesystem::path& path);

}  // namespace tripla
