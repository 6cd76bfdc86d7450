#pragma once
/// The fields that open both timing reports, a render's (render/timing_report.h) and a
/// merge's (split/merged_report.h): what was rendered, at which size and with how many
/// samples, with which seed and depth. One writer, so that both reports name and order
/// them alike; the fields only one of them has are optional and written in their place.
#include <cstdint>
#include <optional>
#include <string>

#include <nlohmann/json_fwd.hpp>

#include "render/render_options.h"

namespace tripla {

struct ReportHeader {
    std::string scene;                      ///< the scene path as given
    std::optional<std::string> output;      ///< a render's image file
    std::optional<std::string> scene_hash;  ///< a merge's: the scene hash its parts share
    std::string isect;
    std::optional<std::string> bsdf;  ///< a render's BSDF set
    std::string camera;
    std::uint32_t width = 0, height = 0;         ///< the full image
    std::optional<std::uint32_t> spp_requested;  ///< a render's samples of the whole render
    std::uint32_t spp = 0;                       ///< samples per pixel the report covers
    /// A render's pixels and first sample (the whole image and 0 unless it is a part of a
    /// split render); written with its sample range [sample_first, sample_first + spp).
    std::optional<PixelRegion> region;
    std::uint32_t sample_first = 0;
    std::uint32_t seed = 0;
    std::uint32_t max_depth = 0;
};

/// Appends the header's fields to `report`, which should hold nothing yet.
void write_report_header(nlohmann::ordered_json& report, const ReportHeader& header);

/// `report` as text (indented by 2, with a final newline). File names are bytes, not
/// necessarily UTF-8, and JSON holds only UTF-8: a member whose string is not valid UTF-8 is
/// written with each invalid byte as U+FFFD, followed by a member of the same key with
/// "_hex" appended that holds the string's exact bytes in hex, so nothing is lost. An
/// invalid string in an array is written with U+FFFD only.
std::string report_text(const nlohmann::ordered_json& report);

}  // namespace tripla
