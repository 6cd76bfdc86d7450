#pragma once
// The speed-vs-error study of the ray-triangle intersectors (docs/intersectors.md): shared
// declarations of the study's parts.
#include <nlohmann/json.hpp>

#include <cstddef>
#include <string>
#include <vector>

#include "case_eval.h"
#include "hard_cases.h"

namespace tripla::study {

struct SpeedOptions {
    int runs = 7;                 ///< counted runs (median reported); one more warm-up run
    int small_rays = 256;         ///< small working set: 256 x 16 records (192 KiB of planes)
    int large_rays = 1 << 18;     ///< large working set: 2^18 x 16 = 4 Mi records (192 MiB)
    int tris_per_ray = 16;
    double min_seconds = 0.25;    ///< each run repeats the set until it lasts this long
};

struct SpeedResult {
    double small_mtests_per_s = 0;  ///< median over runs
    double small_min = 0, small_max = 0;
    double large_mtests_per_s = 0;
    double large_min = 0, large_max = 0;
    std::size_t bytes_per_record = 0;
    double hit_fraction = 0;
};

/// Times every method on the same sets (small and large working set); key = method name.
nlohmann::ordered_json run_speed(const SpeedOptions& options, std::uint64_t seed);

/// Errors and misclassifications of every method on every named case.
nlohmann::ordered_json run_accuracy(bool quick, std::uint64_t seed);

/// Writes study.md (markdown tables) from the JSON.
std::string markdown_report(const nlohmann::ordered_json& study);

}  // namespace tripla::study
