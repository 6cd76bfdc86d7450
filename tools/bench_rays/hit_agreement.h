#pragma once
/// Ray-by-ray comparison of two tracers' hits (RAYS.md --compare semantics), and of a wide
/// layout against the binary BVH with the same record.
#include <cstddef>
#include <string>
#include <vector>

#include "ray_io.h"
#include "record_bench.h"

namespace tripla::bench {

/// Per-ray agreement of two hit arrays (RAYS.md --compare semantics: an occluded record
/// counts as a hit, and its primID and t are not compared).
struct Agreement {
    std::size_t rays = 0, same_status = 0, both_hit = 0, same_prim = 0, t_within = 0, agree = 0;
    std::size_t t_within_relative = 0;  ///< of both_hit: |dt| <= tol max(t_a, t_b) alone
    double max_scaled_dt = 0.0;         ///< max |dt| / max(t_a, t_b, |O|_inf), same prim
    double max_rel_t = 0.0;             ///< max |dt| / max(t_a, t_b), same prim
    /// Of both_hit beyond the t tolerance: the first (tripla) or the second (Embree) array's
    /// hit is the closer one, i.e. the other tracer passed through that surface (a hole).
    std::size_t first_closer = 0, second_closer = 0;
    double fraction() const { return rays ? static_cast<double>(agree) / static_cast<double>(rays) : 1.0; }
    Json json() const {
        return {{"rays", rays},
                {"same_hit_miss", same_status},
                {"both_hit", both_hit},
                {"same_prim", same_prim},
                {"t_within_tolerance", t_within},
                {"t_within_relative_tolerance", t_within_relative},
                {"agree", agree},
                {"agreement", fraction()},
                {"max_scaled_dt_same_prim", max_scaled_dt},
                {"max_rel_t_same_prim", max_rel_t},
                {"t_beyond_tolerance_first_closer", first_closer},
                {"t_beyond_tolerance_second_closer", second_closer}};
    }
};

/// agree = same hit/miss, and for two real hits |t_a - t_b| <= tol max(t_a, t_b, |O|_inf)
/// (hit_agreement.cpp says why |O| is in the scale).
Agreement compare_hits(const std::vector<HitRecord>& a, const std::vector<HitRecord>& b,
                       const std::vector<Ray>& rays, double tol);

/// Rays where a wide layout and the binary BVH (same record) differ (hit_agreement.cpp);
/// prints the first five under `what`.
std::size_t layout_mismatches(const std::vector<HitRecord>& wide,
                              const std::vector<HitRecord>& binary, const std::vector<Ray>& rays,
                              bool exact, const std::string& what);

/// f as a percentage with four decimals, for the tables.
std::string percent(double f);

}  // namespace tripla::bench
