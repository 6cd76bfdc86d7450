#pragma once
// Raw little-endian ray, hit and triangle files of shared/RAYS.md (no header; the record
// count is the file size over the record size). Throws std::runtime_error naming the file.
#include <cstdint>
#include <filesystem>
#include <limits>
#include <vector>

#include "geom/ray.h"
#include "geom/triangle.h"

namespace tripla::bench {

/// The 16-byte hit record: t, primID, u (weight of vertex 1), v (weight of vertex 2).
struct HitRecord {
    static constexpr std::uint32_t miss_id = 0xFFFFFFFFu;
    static constexpr std::uint32_t occluded_id = 0xFFFFFFFEu;
    float t = std::numeric_limits<float>::infinity();
    std::uint32_t prim = miss_id;
    float u = 0.0f;
    float v = 0.0f;
    bool hit() const noexcept { return prim != miss_id; }
    static constexpr HitRecord occluded() noexcept { return {0.0f, occluded_id, 0.0f, 0.0f}; }
};
static_assert(sizeof(HitRecord) == 16);

std::vector<Ray> read_rays(const std::filesystem::path& file);
void write_rays(const std::filesystem::path& file, const std::vector<Ray>& rays);
std::vector<HitRecord> read_hits(const std::filesystem::path& file);
void write_hits(const std::filesystem::path& file, const std::vector<HitRecord>& hits);
std::vector<Triangle> read_triangles(const std::filesystem::path& file);
void write_triangles(const std::filesystem::path& file, const std::vector<Triangle>& tris);

}  // namespace tripla::bench
