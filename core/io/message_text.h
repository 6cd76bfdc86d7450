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

/// A name that came from a file, ready to print anywhere (a listing, a warning, an error): a
/// camera, light, material, mesh, node or image name, a URI, an EXR metadata string. The
/// bytes are escaped as one_line escapes them, so a newline or an ESC sequence in the file
/// can neither break a line nor drive the terminal; non-ASCII bytes (UTF-8 included) show as
/// \xNN too. Cut past `max_chars` as one_line cuts; no quote rule (a name is all one part).
std::string printable(std::string_view name, std::size_t max_chars = 120);

}  // namespace tripla
