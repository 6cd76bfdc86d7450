// shading/lambert_lanes.h: every lane's LambertBsdf sample (direction, pdf, whether it is a
// sample) equal to the scalar class's, bit for bit, wo below, on and above the horizon.
#include "shading/lambert_lanes.h"

#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <cstdint>
#include <random>

#include "shading/bsdf_gltf.h"

namespace tripla {
namespace {

std::uint32_t lambert_lane_bits(float v) { return std::bit_cast<std::uint32_t>(v); }

TEST(LambertLanes, SampleEqualsTheScalarBsdfInEveryLane) {
    std::mt19937 rng(9);
    std::uniform_real_distribution<float> unit(0.0f, 1.0f), signed_unit(-1.0f, 1.0f);
    const LambertBsdf bsdf(Spectrum{0.3f, 0.5f, 0.7f});
    alignas(32) float wo_z[8], ux[8], uy[8], x[8], y[8], z[8], pdf[8];
    int samples = 0, refused = 0;
    for (int round = 0; round < 5000; ++round) {
        for (int l = 0; l < 8; ++l) {
            wo_z[l] = signed_unit(rng);
            ux[l] = unit(rng);
            uy[l] = unit(rng);
        }
        if (round == 0) {
            wo_z[0] = 0.0f, wo_z[1] = -0.0f, wo_z[2] = NAN, wo_z[3] = std::bit_cast<float>(1u);
            ux[4] = 1.0f, uy[4] = 0.5f;  // the disk's rim: wi.z = 0, no sample
            ux[5] = 0.5f, uy[5] = 0.5f;  // the centre: wi = (0, 0, 1)
            wo_z[4] = wo_z[5] = 0.5f;
        }
        __m256 vx, vy, vz, vp;
        const unsigned mask = lambert_sample_x8(_mm256_load_ps(wo_z), _mm256_load_ps(ux), _mm256_load_ps(uy), vx, vy,
                                                vz, vp);
        _mm256_store_ps(x, vx), _mm256_store_ps(y, vy), _mm256_store_ps(z, vz), _mm256_store_ps(pdf, vp);
        for (int l = 0; l < 8; ++l) {
            const BsdfSample s = bsdf.sample({0.1f, 0.2f, wo_z[l]}, {ux[l], uy[l]}, 0.5f);
            const bool sampled = s.pdf > 0.0f;
            ASSERT_EQ((mask >> l & 1u) != 0, sampled) << "wo.z " << wo_z[l] << " lane " << l;
            ASSERT_EQ(lambert_lane_bits(pdf[l]), lambert_lane_bits(s.pdf)) << "lane " << l;
            if (!sampled) {
                ++refused;
                continue;
            }
            ++samples;
            ASSERT_EQ(lambert_lane_bits(x[l]), lambert_lane_bits(s.wi.x)) << "lane " << l;
            ASSERT_EQ(lambert_lane_bits(y[l]), lambert_lane_bits(s.wi.y)) << "lane " << l;
            ASSERT_EQ(lambert_lane_bits(z[l]), lambert_lane_bits(s.wi.z)) << "lane " << l;
        }
    }
    EXPECT_GT(samples, 15000);
    EXPECT_GT(refused, 15000);
}

}  // namespace
}  // namespace tripla
