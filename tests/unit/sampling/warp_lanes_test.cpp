// sampling/warp_lanes.h: every lane's disk point and cosine-weighted direction equal to the
// scalar warp's (sampling/warp.h), bit for bit.
#include "sampling/warp_lanes.h"

#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <cstdint>
#include <random>
#include <vector>

#include "sampling/warp.h"

namespace tripla {
namespace {

std::uint32_t warp_lane_bits(float v) { return std::bit_cast<std::uint32_t>(v); }

// Points of the square that hit each branch and edge of the concentric map: the centre
// (ox = oy = 0), the wedges' borders |ox| = |oy|, the axes, the corners, values just below 1,
// subnormals, NaN and values outside [0, 1).
std::vector<Vec2f> square_points() {
    std::vector<Vec2f> u;
    const float special[] = {0.0f, 0.5f, 1.0f, std::nextafter(1.0f, 0.0f), std::nextafter(0.5f, 0.0f),
                             std::nextafter(0.5f, 1.0f), 0.25f, 0.75f, std::bit_cast<float>(1u), 1e-30f,
                             NAN, -0.25f, 1.5f};
    for (const float a : special)
        for (const float b : special) u.push_back({a, b});
    std::mt19937 rng(11);
    std::uniform_real_distribution<float> unit(0.0f, 1.0f);
    for (int i = 0; i < 20000; ++i) {
        const float a = unit(rng);
        u.push_back({a, unit(rng)});
        u.push_back({a, a});         // |ox| = |oy|
        u.push_back({a, 1.0f - a});  // the other diagonal
    }
    return u;
}

TEST(WarpLanes, CosineHemisphereEqualsTheScalarWarpInEveryLane) {
    const std::vector<Vec2f> u = square_points();
    std::mt19937 rng(5);
    alignas(32) float ux[8], uy[8], dx[8], dy[8], hx[8], hy[8], hz[8];
    for (std::size_t first = 0; first < u.size(); first += 8) {
        // Lanes in a shuffled order, so each lane position sees every kind of point.
        int pick[8];
        for (int l = 0; l < 8; ++l) {
            pick[l] = static_cast<int>((first + static_cast<std::size_t>(l) * 3 + rng() % 8) % u.size());
            ux[l] = u[static_cast<std::size_t>(pick[l])].x;
            uy[l] = u[static_cast<std::size_t>(pick[l])].y;
        }
        __m256 a, b, x, y, z;
        sample_uniform_disk_concentric_x8(_mm256_load_ps(ux), _mm256_load_ps(uy), a, b);
        sample_cosine_hemisphere_x8(_mm256_load_ps(ux), _mm256_load_ps(uy), x, y, z);
        _mm256_store_ps(dx, a), _mm256_store_ps(dy, b);
        _mm256_store_ps(hx, x), _mm256_store_ps(hy, y), _mm256_store_ps(hz, z);
        for (int l = 0; l < 8; ++l) {
            const Vec2f d = sample_uniform_disk_concentric({ux[l], uy[l]});
            const Vec3f h = sample_cosine_hemisphere({ux[l], uy[l]});
            ASSERT_EQ(warp_lane_bits(dx[l]), warp_lane_bits(d.x)) << ux[l] << ", " << uy[l] << " lane " << l;
            ASSERT_EQ(warp_lane_bits(dy[l]), warp_lane_bits(d.y)) << ux[l] << ", " << uy[l] << " lane " << l;
            ASSERT_EQ(warp_lane_bits(hx[l]), warp_lane_bits(h.x)) << ux[l] << ", " << uy[l] << " lane " << l;
            ASSERT_EQ(warp_lane_bits(hy[l]), warp_lane_bits(h.y)) << ux[l] << ", " << uy[l] << " lane " << l;
            ASSERT_EQ(warp_lane_bits(hz[l]), warp_lane_bits(h.z)) << ux[l] << ", " << uy[l] << " lane " << l;
        }
    }
}

TEST(WarpLanes, TheConcentricMapStaysOnTheDiskWithThePolynomialSincos) {
    // The polynomial's error moves a rim point off the circle by at most a few ulps.
    std::mt19937 rng(3);
    std::uniform_real_distribution<float> unit(0.0f, 1.0f);
    for (int i = 0; i < 100000; ++i) {
        const Vec2f d = sample_uniform_disk_concentric({unit(rng), unit(rng)});
        ASSERT_LE(d.x * d.x + d.y * d.y, 1.0f + 4e-7f);
    }
    const Vec2f rim = sample_uniform_disk_concentric({1.0f, 0.5f});  // ox = 1, oy = 0: (1, 0)
    EXPECT_EQ(rim.x, 1.0f);
    EXPECT_EQ(rim.y, 0.0f);
}

}  // namespace
}  // namespace tripla
