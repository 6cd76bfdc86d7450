#pragma once
/// Bounded reads of input files (the scene, its buffers and images, and the scene hash).
/// Only regular files are read: a directory, FIFO, socket or device (/dev/zero,
/// /dev/urandom, a terminal), also behind a symlink, is refused by fstat(2) after an
/// O_NONBLOCK open, so a FIFO can neither block the open nor feed an endless stream. The
/// size is taken from fstat and checked against the caller's limit before anything is
/// allocated; a file that changes size while being read is an error. Thread safe.
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

namespace tripla {

/// The whole of `path`, at most `max_bytes`. Throws SceneError "<path>: <reason>" ("is a
/// directory", "is not a regular file (a character device)", "is 5000000000 bytes, over the
/// limit of 4294967295", or the system's reason for a failed open or read).
std::vector<unsigned char> read_regular_file(const std::filesystem::path& path,
                                             std::uint64_t max_bytes);

/// The same without throwing: false with the reason (without the path) in `why`.
bool try_read_regular_file(const std::filesystem::path& path, std::uint64_t max_bytes,
                           std::vector<unsigned char>& bytes, std::string& why);

/// "a directory", "a FIFO", "a character device", ... for a st_mode (for messages).
std::string file_type_name(unsigned mode);

}  // namespace tripla
