#pragma once
// The standard ray sets of shared/RAYS.md: primary camera rays, then diffuse and shadow
// rays from the primary hits, all deterministic (PCG32 seeded per pixel). Double precision
// throughout, each ray component rounded to float once.
#include <cstdint>
#include <functional>
#include <vector>

#include "geom/ray.h"
#include "geom/triangle.h"
#include "math/bounds.h"
#include "ray_io.h"

namespace tripla::bench {

inline constexpr int image_width = 1024;
inline constexpr int image_height = 768;
inline constexpr std::uint64_t default_seed = 0x853c49e6748fea9bULL;

/// The camera frame as RAYS.md defines it: normalised world matrix columns and the eye.
struct CameraFrame {
    Vec3d eye, right, up, back;
    double yfov = 0.0;
};

struct RaySets {
    std::vector<Ray> primary, diffuse, shadow;
    Vec3d light;
};

std::vector<Ray> primary_rays(const CameraFrame& camera);

/// `primary_hits` are the closest hits of `primary` (hit records with RAYS.md primIDs
/// indexing `triangles`).
void secondary_rays(const std::vector<Triangle>& triangles, const Bounds3f& bounds,
                    const std::vector<Ray>& primary, const std::vector<HitRecord>& primary_hits,
                    std::uint64_t seed, RaySets& out);

/// PCG32 (O'Neill 2014, pcg-random.org, the "minimal C" generator), as RAYS.md specifies.
class Pcg32 {
public:
    Pcg32(std::uint64_t initstate, std::uint64_t initseq) noexcept {
        inc_ = (initseq << 1u) | 1u;
        next();
        state_ += initstate;
        next();
    }
    std::uint32_t next() noexcept {
        const std::uint64_t old = state_;
        state_ = old * 6364136223846793005ULL + inc_;
        const auto xorshifted = static_cast<std::uint32_t>(((old >> 18u) ^ old) >> 27u);
        const auto rot = static_cast<std::uint32_t>(old >> 59u);
        return (xorshifted >> rot) | (xorshifted << ((32u - rot) & 31u));
    }

private:
    std::uint64_t state_ = 0;
    std::uint64_t inc_ = 0;
};

}  // namespace tripla::bench
