// draw_lanes (sampling/sobol_lanes.h) against eight scalar samplers: each lane's draw is the
// one its own sampler's get_1d / get_2d / get_3d makes, bit for bit, for many (pixel, sample)
// pairs and dimensions, with and without seed caches, lanes at different dimensions, and
// lanes that draw nothing.
#include "sampling/sobol_lanes.h"

#include <gtest/gtest.h>

#include <bit>
#include <cstdint>
#include <memory>
#include <vector>

namespace tripla {
namespace {

std::uint32_t bits(float v) { return std::bit_cast<std::uint32_t>(v); }

// A group of 8 paths as the batched integrator has them: lane l samples pixel `pixel[l]`,
// sample `sample[l]`; the lane samplers and their scalar twins share no cache, so a cache
// bug shows as a difference. Returns the number of lane draws compared.
int compare_group(std::uint32_t trial, bool caches) {
    std::vector<std::unique_ptr<SobolSeedCache>> lane_caches, twin_caches;
    std::vector<SobolSampler> lane, twin;
    for (int l = 0; l < 8; ++l) {
        // Pairs of lanes share a pixel (several samples of a pixel are in flight at once).
        const std::uint64_t pixel = detail::mix32(trial * 4u + static_cast<std::uint32_t>(l / 2)) % 70000u;
        const std::uint32_t sample = trial < 64 ? trial + static_cast<std::uint32_t>(l) : detail::mix32(~trial + l);
        lane_caches.push_back(std::make_unique<SobolSeedCache>());
        twin_caches.push_back(std::make_unique<SobolSeedCache>());
        lane.emplace_back(pixel, sample, 7u, caches ? lane_caches.back().get() : nullptr);
        twin.emplace_back(pixel, sample, 7u, caches ? twin_caches.back().get() : nullptr);
    }
    SobolSampler* samplers[8];
    for (int l = 0; l < 8; ++l) samplers[l] = &lane[static_cast<std::size_t>(l)];
    // Lanes start at different dimensions (paths of different depths).
    for (int l = 0; l < 8; ++l)
        for (std::uint32_t k = 0; k < (trial + static_cast<std::uint32_t>(l)) % 5; ++k) {
            lane[static_cast<std::size_t>(l)].get_1d();
            twin[static_cast<std::size_t>(l)].get_1d();
        }
    int compared = 0;
    for (std::uint32_t draw = 0; draw < 40; ++draw) {
        const unsigned active = (detail::mix32(trial * 977u + draw) | (draw % 3 == 0 ? 0xffu : 0u)) & 0xffu;
        float one[1][8], two[2][8], three[3][8];
        const int components = static_cast<int>(draw % 3) + 1;
        if (components == 1) draw_lanes(samplers, active, one);
        if (components == 2) draw_lanes(samplers, active, two);
        if (components == 3) draw_lanes(samplers, active, three);
        for (int l = 0; l < 8; ++l) {
            SobolSampler& t = twin[static_cast<std::size_t>(l)];
            if (!(active >> l & 1u)) {
                EXPECT_EQ(lane[static_cast<std::size_t>(l)].patterns_used(), t.patterns_used());
                continue;
            }
            if (components == 1) {
                EXPECT_EQ(bits(one[0][l]), bits(t.get_1d())) << trial << " draw " << draw << " lane " << l;
            } else if (components == 2) {
                const Vec2f v = t.get_2d();
                EXPECT_EQ(bits(two[0][l]), bits(v.x)) << trial << " draw " << draw << " lane " << l;
                EXPECT_EQ(bits(two[1][l]), bits(v.y)) << trial << " draw " << draw << " lane " << l;
            } else {
                const Vec3f v = t.get_3d();
                EXPECT_EQ(bits(three[0][l]), bits(v.x)) << trial << " draw " << draw << " lane " << l;
                EXPECT_EQ(bits(three[1][l]), bits(v.y)) << trial << " draw " << draw << " lane " << l;
                EXPECT_EQ(bits(three[2][l]), bits(v.z)) << trial << " draw " << draw << " lane " << l;
            }
            EXPECT_EQ(lane[static_cast<std::size_t>(l)].patterns_used(), t.patterns_used());
            ++compared;
        }
        // Now and then a scalar draw between lane draws, as the camera's jitter is.
        if (draw % 7 == 3) {
            for (int l = 0; l < 8; ++l) {
                EXPECT_EQ(bits(lane[static_cast<std::size_t>(l)].get_1d()), bits(twin[static_cast<std::size_t>(l)].get_1d()));
            }
        }
    }
    return compared;
}

TEST(SobolLanes, DrawsEqualEightScalarSamplers) {
    int compared = 0;
    for (std::uint32_t trial = 0; trial < 300; ++trial) compared += compare_group(trial, trial % 2 == 0);
    EXPECT_GT(compared, 300 * 40 * 4);  // about 5 of 8 lanes draw on average
}

// Samples of one pixel one after another through one cache each side, as the stream's
// per-pixel caches are used: the later samples read the seeds the first one memoised, and
// draws beyond the cache's capacity are hashed.
TEST(SobolLanes, SharedCacheAcrossSamplesAndPastItsCapacity) {
    SobolSeedCache lane_cache, twin_cache;
    for (std::uint32_t sample = 0; sample < 6; ++sample) {
        std::vector<SobolSampler> lane, twin;
        for (int l = 0; l < 8; ++l) {
            lane.emplace_back(1234u, sample * 8u + static_cast<std::uint32_t>(l), 3u, &lane_cache);
            twin.emplace_back(1234u, sample * 8u + static_cast<std::uint32_t>(l), 3u, &twin_cache);
        }
        SobolSampler* samplers[8];
        for (int l = 0; l < 8; ++l) samplers[l] = &lane[static_cast<std::size_t>(l)];
        const std::uint32_t draws = sample == 5 ? SobolSeedCache::capacity + 20 : 30;
        for (std::uint32_t d = 0; d < draws; ++d) {
            float v[2][8];
            draw_lanes(samplers, 0xffu, v);
            for (int l = 0; l < 8; ++l) {
                const Vec2f t = twin[static_cast<std::size_t>(l)].get_2d();
                ASSERT_EQ(bits(v[0][l]), bits(t.x)) << "sample " << sample << " draw " << d << " lane " << l;
                ASSERT_EQ(bits(v[1][l]), bits(t.y)) << "sample " << sample << " draw " << d << " lane " << l;
            }
        }
    }
}

// draw_lanes_run: three draws of 2 components (a Lambertian vertex's light pick, light point
// and BSDF draws) and two of 1 in one pass, against the scalar twins' successive draws;
// pixels' samples through shared caches (the later samples read what the first memoised),
// without caches, and past the cache's capacity.
TEST(SobolLanes, RunsOfDrawsEqualSuccessiveDrawsOfEightScalarSamplers) {
    int compared = 0;
    for (std::uint32_t trial = 0; trial < 40; ++trial) {
        const bool caches = trial % 3 != 0;
        SobolSeedCache lane_cache[4], twin_cache[4];
        for (std::uint32_t sample = 0; sample < 3; ++sample) {
            std::vector<SobolSampler> lane, twin;
            for (int l = 0; l < 8; ++l) {
                const std::uint64_t pixel = detail::mix32(trial * 4u + static_cast<std::uint32_t>(l % 4)) % 70000u;
                const std::uint32_t index = sample * 8u + static_cast<std::uint32_t>(l);
                lane.emplace_back(pixel, index, 5u, caches ? &lane_cache[l % 4] : nullptr);
                twin.emplace_back(pixel, index, 5u, caches ? &twin_cache[l % 4] : nullptr);
            }
            SobolSampler* samplers[8];
            for (int l = 0; l < 8; ++l) samplers[l] = &lane[static_cast<std::size_t>(l)];
            const std::uint32_t rounds = trial == 7 ? SobolSeedCache::capacity / 3 + 10 : 12;
            for (std::uint32_t r = 0; r < rounds; ++r) {
                const unsigned active = (detail::mix32(trial * 131u + sample * 17u + r) | (r % 4 == 0 ? 0xffu : 0u)) & 0xffu;
                float three[3][2][8], two[2][1][8];
                const bool pairs = r % 2 == 0;
                if (pairs) draw_lanes_run(samplers, active, three);
                else draw_lanes_run(samplers, active, two);
                for (int l = 0; l < 8; ++l) {
                    SobolSampler& t = twin[static_cast<std::size_t>(l)];
                    if (active >> l & 1u) {
                        for (int k = 0; k < (pairs ? 3 : 2); ++k) {
                            if (pairs) {
                                const Vec2f v = t.get_2d();
                                EXPECT_EQ(bits(three[k][0][l]), bits(v.x)) << trial << " round " << r << " lane " << l;
                                EXPECT_EQ(bits(three[k][1][l]), bits(v.y)) << trial << " round " << r << " lane " << l;
                            } else {
                                EXPECT_EQ(bits(two[k][0][l]), bits(t.get_1d())) << trial << " round " << r << " lane " << l;
                            }
                            ++compared;
                        }
                    }
                    EXPECT_EQ(lane[static_cast<std::size_t>(l)].patterns_used(), t.patterns_used());
                }
            }
        }
    }
    EXPECT_GT(compared, 40 * 3 * 12 * 4);
}

// draw_lanes_successive: a glTF vertex's draws (light pick, light point, BSDF sample with its
// lobe choice: 2, 2 and 3 components) from one read of each lane's sampler, then Russian
// roulette's for some of the lanes, against the scalar twins' get_2d, get_2d, get_3d, get_1d
// in that order: pixels anywhere in 64 bits, lanes at different dimensions (some past the
// seed caches' capacity), shared, private or no caches, scalar draws of the lane samplers
// in between (their two-pattern block must not go stale), masks with idle lanes (null
// samplers) and none.
TEST(SobolLanes, VertexDrawsFromOneReadEqualTheScalarDrawsInOrder) {
    int compared = 0;
    for (std::uint32_t trial = 0; trial < 120; ++trial) {
        // Caches: none, one per pair of lanes (pixels' samples in flight together), or one
        // per lane; the twins have their own, so a draw that misreads or misfills a cache
        // shows as a difference.
        const int caching = static_cast<int>(trial % 3);
        std::vector<std::unique_ptr<SobolSeedCache>> caches;
        for (int c = 0; c < 16; ++c) caches.push_back(std::make_unique<SobolSeedCache>());
        std::vector<SobolSampler> lane, twin;
        for (int l = 0; l < 8; ++l) {
            const std::uint32_t h = detail::mix32(trial * 8u + static_cast<std::uint32_t>(caching == 1 ? l / 2 : l));
            const std::uint64_t pixel = trial % 4 == 0 ? (std::uint64_t{h} << 32 | detail::mix32(h)) : h % 90000u;
            const std::uint32_t sample = trial % 5 == 0 ? detail::mix32(h + static_cast<std::uint32_t>(l))
                                                        : static_cast<std::uint32_t>(l);
            const std::size_t c = static_cast<std::size_t>(caching == 1 ? l / 2 : l);
            lane.emplace_back(pixel, sample, trial, caching == 0 ? nullptr : caches[c].get());
            twin.emplace_back(pixel, sample, trial, caching == 0 ? nullptr : caches[8 + c].get());
        }
        // Lanes at different depths: up to 300 patterns in, past the caches' 256.
        for (std::size_t l = 0; l < 8; ++l) {
            const std::uint32_t skip = detail::mix32(trial * 31u + static_cast<std::uint32_t>(l)) % (trial % 7 == 0 ? 300u : 12u);
            for (std::uint32_t k = 0; k < skip; ++k) {
                lane[l].get_1d();
                twin[l].get_1d();
            }
        }
        for (std::uint32_t round = 0; round < 12; ++round) {
            const std::uint32_t h = detail::mix32(trial * 613u + round);
            const unsigned active = round == 0 ? 0u : round == 1 ? 0xffu : h & 0xffu;
            const unsigned roulette = active & (h >> 8);
            SobolSampler* samplers[8] = {};
            for (std::size_t l = 0; l < 8; ++l)
                if (active >> l & 1u) samplers[l] = &lane[l];
            float pick[2][8], point[2][8], bsdf[3][8], rr[1][8];
            draw_lanes_successive(samplers, active, pick, point, bsdf);
            draw_lanes_successive(samplers, roulette, rr);
            for (int l = 0; l < 8; ++l) {
                const std::size_t i = static_cast<std::size_t>(l);
                SobolSampler& t = twin[i];
                if (active >> l & 1u) {
                    const Vec2f a = t.get_2d(), b = t.get_2d();
                    const Vec3f c = t.get_3d();
                    EXPECT_EQ(bits(pick[0][l]), bits(a.x)) << trial << " round " << round << " lane " << l;
                    EXPECT_EQ(bits(pick[1][l]), bits(a.y)) << trial << " round " << round << " lane " << l;
                    EXPECT_EQ(bits(point[0][l]), bits(b.x)) << trial << " round " << round << " lane " << l;
                    EXPECT_EQ(bits(point[1][l]), bits(b.y)) << trial << " round " << round << " lane " << l;
                    EXPECT_EQ(bits(bsdf[0][l]), bits(c.x)) << trial << " round " << round << " lane " << l;
                    EXPECT_EQ(bits(bsdf[1][l]), bits(c.y)) << trial << " round " << round << " lane " << l;
                    EXPECT_EQ(bits(bsdf[2][l]), bits(c.z)) << trial << " round " << round << " lane " << l;
                    ++compared;
                }
                if (roulette >> l & 1u) {
                    EXPECT_EQ(bits(rr[0][l]), bits(t.get_1d())) << trial << " round " << round;
                }
                EXPECT_EQ(lane[i].patterns_used(), t.patterns_used()) << trial << " round " << round << " lane " << l;
                // A scalar draw of the lane sampler now and then (the camera's is one).
                if ((h >> (16 + l)) % 5 == 0) {
                    EXPECT_EQ(bits(lane[i].get_1d()), bits(t.get_1d())) << trial;
                }
            }
        }
    }
    EXPECT_GT(compared, 120 * 10 * 3);
}

// Sobol dimensions 0 and 1 by bit operations (detail::sobol_reversed_01_x8) against the
// sampler's tables: every single-bit and every all-ones-below-k input (each column of the
// generator matrices and their sums), and random words.
TEST(SobolLanes, DimensionsZeroAndOneByBitsEqualTheTables) {
    std::vector<std::uint32_t> inputs;
    for (int k = 0; k < 32; ++k) {
        inputs.push_back(1u << k);
        inputs.push_back((2u << k) - 1u);
    }
    for (std::uint32_t i = 0; i < 4000; ++i) inputs.push_back(detail::mix32(i * 2654435761u + 1u));
    while (inputs.size() % 8 != 0) inputs.push_back(0xffffffffu);
    int mismatches = 0;
    for (std::size_t at = 0; at < inputs.size(); at += 8) {
        __m256i dim0, dim1;
        detail::sobol_reversed_01_x8(_mm256_loadu_si256(reinterpret_cast<const __m256i*>(&inputs[at])), dim0, dim1);
        alignas(32) std::uint32_t d0[8], d1[8];
        _mm256_store_si256(reinterpret_cast<__m256i*>(d0), dim0);
        _mm256_store_si256(reinterpret_cast<__m256i*>(d1), dim1);
        for (int l = 0; l < 8; ++l) {
            const std::uint32_t y = inputs[at + static_cast<std::size_t>(l)];
            if (d0[l] != detail::sobol_reversed(y, 0) && ++mismatches <= 5) ADD_FAILURE() << "dimension 0 of " << y;
            if (d1[l] != detail::sobol_reversed(y, 1) && ++mismatches <= 5) ADD_FAILURE() << "dimension 1 of " << y;
        }
    }
    EXPECT_EQ(mismatches, 0);
}

}  // namespace
}  // namespace tripla
