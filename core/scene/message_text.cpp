#include "scene/message_text.h"

#include <cstdio>

namespace tripla {

std::string one_line(std::string_view text, std::size_t max_chars) {
    std::string out;
    std::size_t i = 0;
    for (; i < text.size() && out.size() < max_chars; ++i) {
        const auto c = static_cast<unsigned char>(text[i]);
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

}  // namespace tripla
