#include "io/message_text.h"

#include <cctype>
#include <cstdio>

namespace tripla {

std::string one_line(std::string_view text, std::size_t max_chars, std::size_t max_quoted) {
    std::string out;
    bool quoted = false;
    std::size_t quoted_bytes = 0;
    std::size_t i = 0;
    for (; i < text.size() && out.size() < max_chars; ++i) {
        const auto c = static_cast<unsigned char>(text[i]);
        // An apostrophe inside a word ("camera's") opens no quote.
        const bool opens = c == '\'' && !quoted &&
                           (i == 0 || !std::isalnum(static_cast<unsigned char>(text[i - 1])));
        if (opens || (c == '\'' && quoted)) {
            quoted = opens;
            quoted_bytes = 0;
        } else if (quoted && ++quoted_bytes > max_quoted) {
            const std::size_t close = text.find('\'', i);
            i = (close == std::string_view::npos ? text.size() : close) - 1;
            out += "...";
            continue;
        }
        if (c >= 0x20 && c < 0x7f) {
            out.push_back(static_cast<char>(c));
        } else {
            char hex[8];
            std::snprintf(hex, sizeof hex, "\\x%02x", c);
            out += hex;
        }
    }
    if (i < text.size()) out += "... (" + std::to_string(text.size() - i) + " more bytes)";
    return out;
}

std::string printable(std::string_view name, std::size_t max_chars) {
    return one_line(name, max_chars, std::string_view::npos);
}

}  // namespace tripla
