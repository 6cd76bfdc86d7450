#pragma once
/// Untrusted text inside error messages: a message stays one readable line whatever the
/// file contains (binary bytes, megabytes of base64 echoed by a parser). Thread safe.
#include <cstddef>
#include <string>
#include <string_view>

namespace tripla {

/// `text` with every byte outside printable ASCII (0x20..0x7e) written as \xNN, every
/// single-quoted part (a parser's "last read: '...'") cut after `max_quoted` bytes with
/// "...", and past `max_chars` output characters, cut and ended with "... (N more bytes)".
std::string one_line(std::string_view text, std::size_t max_chars, std::size_t max_quoted = 60);

}  // namespace tripla
