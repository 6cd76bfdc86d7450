#include "render/report_header.h"

#include <nlohmann/json.hpp>

#include <optional>
#include <string>

namespace tripla {

namespace {

// The length of the valid UTF-8 sequence at `s[i]`, or 0 (RFC 3629: no overlong forms, no
// surrogates, nothing past U+10FFFF).
std::size_t utf8_sequence(const std::string& s, std::size_t i) {
    const auto byte = [&](std::size_t k) { return static_cast<unsigned char>(s[k]); };
    const unsigned char c = byte(i);
    if (c < 0x80) return 1;
    std::size_t n = 0;
    unsigned char lo = 0x80, hi = 0xBF;
    if (c >= 0xC2 && c <= 0xDF) n = 2;
    else if (c == 0xE0) n = 3, lo = 0xA0;
    else if (c == 0xED) n = 3, hi = 0x9F;
    else if (c >= 0xE1 && c <= 0xEF) n = 3;
    else if (c == 0xF0) n = 4, lo = 0x90;
    else if (c >= 0xF1 && c <= 0xF3) n = 4;
    else if (c == 0xF4) n = 4, hi = 0x8F;
    else return 0;
    if (i + n > s.size()) return 0;
    if (byte(i + 1) < lo || byte(i + 1) > hi) return 0;
    for (std::size_t k = 2; k < n; ++k)
        if (byte(i + k) < 0x80 || byte(i + k) > 0xBF) return 0;
    return n;
}

// Nothing when `s` is valid UTF-8; else `s` with U+FFFD for each invalid byte.
std::optional<std::string> replaced_if_invalid(const std::string& s) {
    std::string out;
    bool invalid = false;
    for (std::size_t i = 0; i < s.size();) {
        const std::size_t n = utf8_sequence(s, i);
        if (n == 0) {
            out += "\xEF\xBF\xBD";
            invalid = true;
            ++i;
        } else {
            out.append(s, i, n);
            i += n;
        }
    }
    if (!invalid) return std::nullopt;
    return out;
}

std::string hex_bytes(const std::string& s) {
    static const char digits[] = "0123456789abcdef";
    std::string out;
    for (unsigned char c : s) {
        out += digits[c >> 4];
        out += digits[c & 15];
    }
    return out;
}

nlohmann::ordered_json utf8_safe(const nlohmann::ordered_json& j) {
    if (j.is_string()) {
        const auto replaced = replaced_if_invalid(j.get_ref<const std::string&>());
        return replaced ? nlohmann::ordered_json(*replaced) : j;
    }
    if (j.is_array()) {
        nlohmann::ordered_json out = nlohmann::ordered_json::array();
        for (const auto& v : j) out.push_back(utf8_safe(v));
        return out;
    }
    if (!j.is_object()) return j;
    nlohmann::ordered_json out = nlohmann::ordered_json::object();
    for (const auto& [key, value] : j.items()) {
        const std::string safe_key = replaced_if_invalid(key).value_or(key);
        out[safe_key] = utf8_safe(value);
        if (value.is_string() && replaced_if_invalid(value.get_ref<const std::string&>()))
            out[safe_key + "_hex"] = hex_bytes(value.get_ref<const std::string&>());
    }
    return out;
}

}  // namespace

std::string report_text(const nlohmann::ordered_json& report) { return utf8_safe(report).dump(2) + "\n"; }

void write_report_header(nlohmann::ordered_json& j, const ReportHeader& h) {
    j["scene"] = h.scene;
    if (h.output) j["output"] = *h.output;
    if (h.scene_hash) j["scene_hash"] = *h.scene_hash;
    j["isect"] = h.isect;
    if (h.bsdf) j["bsdf"] = *h.bsdf;
    j["camera"] = h.camera;
    j["width"] = h.width;
    j["height"] = h.height;
    if (h.spp_requested) j["spp_requested"] = *h.spp_requested;
    j["spp"] = h.spp;
    if (h.region) {
        // A part of a split render says which pixels and samples it holds (the whole image
        // and [0, spp) otherwise); tripla merge sums the parts' reports (split/merged_report.h).
        const PixelRegion& r = *h.region;
        j["region"] = {r.x0, r.y0, r.x1, r.y1};
        j["samples"] = {{"first", h.sample_first}, {"count", h.spp}};
    }
    j["seed"] = h.seed;
    j["max_depth"] = h.max_depth;
}

}  // namespace tripla
