// The SoA packs (PlanesPack4/8, ProjectionPack4/8) against their scalar records. A lane runs
// the scalar operations in the scalar order without FMA, so the claim is bit-for-bit
// agreement: the same hit mask as W scalar tests, and t, beta, gamma with ulp_distance 0.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <span>
#include <vector>

#include "geom/tri_planes_simd.h"
#include "geom/tri_projection_simd.h"
#include "math/float_bits.h"
#include "simd_cases.h"
#include "support/infinity.h"
#include "support/random_geometry.h"
#include "support/record_types.h"

namespace tripla {
namespace {

using test::inf;

using test::Case;

template <class Pack>
class PackSimd : public ::testing::Test {};

using PackTypes = test::PackTypeList;
TYPED_TEST_SUITE(PackSimd, PackTypes);

/// W triangles and one ray for a pack test: the ray of the seed's case aims at lane
/// seed % W; the other lanes hold random triangles (hit sometimes).
template <int W>
struct PackCase {
    std::array<Triangle, W> tris;
    Ray ray;
};

template <int W>
PackCase<W> random_pack_case(std::uint64_t seed, Case (*make)(std::uint64_t)) {
    PackCase<W> pc;
    const Case aimed = make(seed);
    test::Rng rng(seed + 0x9e3779b97f4a7c15ull);
    for (int i = 0; i < W; ++i) pc.tris[i] = test::random_triangle(rng);
    pc.tris[seed % W] = aimed.tri;
    pc.ray = aimed.ray;
    return pc;
}

/// Checks lanes [0, count) against the scalar record and lanes [count, W) for no hit.
template <class Pack>
::testing::AssertionResult lanes_match_scalar(std::span<const Triangle> tris, const Ray& ray,
                                              std::uint64_t seed) {
    using R = typename Pack::Record;
    constexpr int W = Pack::width;
    DegenerateCount degenerate;
    const Pack pack = Pack::from_vertices(tris, degenerate);
    const auto prep = Pack::prepare(ray);
    PackHits<W> lanes;
    const unsigned mask = pack.intersect_lanes(prep, ray.t_max, lanes);
    const auto scalar_prep = R::prepare(ray);
    DegenerateCount scalar_degenerate;
    for (int i = 0; i < W; ++i) {
        const bool lane_hit = (mask >> i) & 1u;
        if (static_cast<std::size_t>(i) >= tris.size()) {
            if (lane_hit)
                return ::testing::AssertionFailure() << "seed " << seed << ": padding lane " << i
                                                     << " hit, " << test::hex(ray);
            continue;
        }
        const R r = R::from_vertices(tris[i].v0, tris[i].v1, tris[i].v2, scalar_degenerate);
        TriHit h;
        const bool scalar_hit = r.intersect(scalar_prep, ray.t_max, h);
        if (lane_hit != scalar_hit)
            return ::testing::AssertionFailure()
                   << "seed " << seed << " lane " << i << ": pack " << lane_hit << " scalar "
                   << scalar_hit << ", " << test::hex(tris[i]) << " " << test::hex(ray);
        if (scalar_hit && (ulp_distance(lanes.t[i], h.t) != 0 ||
                           ulp_distance(lanes.beta[i], h.beta) != 0 ||
                           ulp_distance(lanes.gamma[i], h.gamma) != 0))
            return ::testing::AssertionFailure()
                   << "seed " << seed << " lane " << i << ": t/beta/gamma differ: pack "
                   << lanes.t[i] << " " << lanes.beta[i] << " " << lanes.gamma[i] << " scalar "
                   << h.t << " " << h.beta << " " << h.gamma << ", " << test::hex(tris[i]) << " "
                   << test::hex(ray);
    }
    if (degenerate.count != scalar_degenerate.count)
        return ::testing::AssertionFailure() << "seed " << seed << ": degenerate count differs";
    return ::testing::AssertionSuccess();
}

constexpr int random_trials = 20000;

TYPED_TEST(PackSimd, PackMatchesScalarOnRandomCases) {
    constexpr int W = TypeParam::width;
    int hits = 0;
    for (int seed = 0; seed < random_trials; ++seed) {
        const auto pc = random_pack_case<W>(static_cast<std::uint64_t>(seed), test::random_case);
        ASSERT_TRUE(lanes_match_scalar<TypeParam>(pc.tris, pc.ray, static_cast<std::uint64_t>(seed)));
        DegenerateCount degenerate;
        hits += TypeParam::from_vertices(pc.tris, degenerate).hit_mask(TypeParam::prepare(pc.ray),
                                                                         pc.ray.t_max) != 0;
    }
    // The aimed lane hits with probability about 1/2 (simd_cases.h); both outcomes must be
    // well represented for the comparison to mean anything.
    EXPECT_GT(hits, random_trials / 3);
    EXPECT_LT(hits, random_trials * 3 / 4);
}

TYPED_TEST(PackSimd, PackMatchesScalarWithZeroDirectionComponents) {
    constexpr int W = TypeParam::width;
    int hits = 0, zero_components = 0;
    for (int seed = 0; seed < random_trials / 2; ++seed) {
        const auto pc = random_pack_case<W>(static_cast<std::uint64_t>(seed), test::zero_dir_case);
        for (int a = 0; a < 3; ++a) zero_components += pc.ray.d[a] == 0.0f;
        ASSERT_TRUE(lanes_match_scalar<TypeParam>(pc.tris, pc.ray, static_cast<std::uint64_t>(seed)));
        DegenerateCount degenerate;
        hits += TypeParam::from_vertices(pc.tris, degenerate).hit_mask(TypeParam::prepare(pc.ray),
                                                                         pc.ray.t_max) != 0;
    }
    EXPECT_GE(zero_components, random_trials / 2);  // at least one per ray, half have two
    EXPECT_GT(hits, random_trials / 8);
}

TYPED_TEST(PackSimd, PartialPacksNeverHitInPaddingLanes) {
    constexpr int W = TypeParam::width;
    for (int seed = 0; seed < 2000; ++seed) {
        const auto pc = random_pack_case<W>(static_cast<std::uint64_t>(seed), test::random_case);
        const std::size_t count = static_cast<std::size_t>(seed % W);  // 0..W-1 triangles
        ASSERT_TRUE(lanes_match_scalar<TypeParam>(std::span<const Triangle>(pc.tris.data(), count),
                                                  pc.ray, static_cast<std::uint64_t>(seed)));
    }
    // An empty pack: all lanes hold the never-hit record; rays from every direction.
    const TypeParam pack = TypeParam::from_records({});
    test::Rng rng(1);
    for (int i = 0; i < 1000; ++i) {
        const Ray ray{test::to_float(rng.uniform_in_cube(2.0)), 0.0f,
                      test::to_float(rng.unit_vector()), std::numeric_limits<float>::infinity()};
        EXPECT_EQ(pack.hit_mask(TypeParam::prepare(ray), ray.t_max), 0u) << test::hex(ray);
    }
}

TYPED_TEST(PackSimd, DegenerateLanesNeverHitAndAreCounted) {
    constexpr int W = TypeParam::width;
    // Dyadic coordinates, so a + 2 (b - a) is exact and the third triangle exactly collinear.
    const Vec3f a{0.25f, 0.5f, 0.75f}, b{1.0f, -0.5f, 0.25f};
    const float nan = std::numeric_limits<float>::quiet_NaN();
    // Repeated vertex, exactly collinear, all equal, NaN vertex, infinite vertex.
    const Triangle degenerate_tris[] = {{a, a, b},
                                        {a, b, a + 2.0f * (b - a)},
                                        {a, a, a},
                                        {a, b, {nan, 0.0f, 0.0f}},
                                        {a, b, {0.0f, inf, 0.0f}}};
    std::array<Triangle, W> tris;
    for (int i = 0; i < W; ++i) tris[i] = degenerate_tris[i % 5];
    DegenerateCount degenerate;
    const TypeParam pack = TypeParam::from_vertices(tris, degenerate);
    EXPECT_EQ(degenerate.count, static_cast<std::size_t>(W));
    test::Rng rng(7);
    for (int i = 0; i < 2000; ++i) {
        // Rays through a, b and points near them, where a real triangle would be.
        const Vec3d target = Vec3d(i % 2 ? a : b) + 1e-3 * rng.uniform_in_cube(1.0);
        const Ray ray = test::ray_towards(rng, target, rng.unit_vector());
        EXPECT_EQ(pack.hit_mask(TypeParam::prepare(ray), ray.t_max), 0u) << test::hex(ray);
    }
}

TYPED_TEST(PackSimd, NanInputsReject) {
    constexpr int W = TypeParam::width;
    const float nan = std::numeric_limits<float>::quiet_NaN();
    int checked = 0;
    for (int seed = 0; seed < 500; ++seed) {
        auto pc = random_pack_case<W>(static_cast<std::uint64_t>(seed), test::random_case);
        // Make every lane the aimed triangle, so without the NaN all lanes hit or all miss.
        for (auto& t : pc.tris) t = pc.tris[seed % W];
        DegenerateCount degenerate;
        const TypeParam pack = TypeParam::from_vertices(pc.tris, degenerate);
        if (pack.hit_mask(TypeParam::prepare(pc.ray), pc.ray.t_max) == 0) continue;
        ++checked;
        // NaN in each origin and direction component, in t_min and in t_max.
        for (int slot = 0; slot < 8; ++slot) {
            Ray ray = pc.ray;
            float t_max = ray.t_max;
            if (slot < 3) ray.o[slot] = nan;
            else if (slot < 6) ray.d[slot - 3] = nan;
            else if (slot == 6) ray.t_min = nan;
            else t_max = nan;
            EXPECT_EQ(pack.hit_mask(TypeParam::prepare(ray), t_max), 0u)
                << "seed " << seed << " slot " << slot;
            TriHit hit{-1.0f, -1.0f, -1.0f};
            EXPECT_EQ(pack.intersect(TypeParam::prepare(ray), t_max, hit), -1);
            EXPECT_EQ(hit.t, -1.0f) << "hit written on a miss";
        }
    }
    EXPECT_GT(checked, 150);
}

TYPED_TEST(PackSimd, ClosestLaneIsTheScalarMinimum) {
    constexpr int W = TypeParam::width;
    using R = typename TypeParam::Record;
    int multi_hit = 0;
    for (int seed = 0; seed < 5000; ++seed) {
        test::Rng rng(static_cast<std::uint64_t>(seed));
        // W triangles stacked across one ray, so several lanes hit at different t.
        const Vec3d target = rng.uniform_in_cube(0.2);
        const Vec3d dir = rng.unit_vector();
        std::array<Triangle, W> tris;
        for (int i = 0; i < W; ++i) {
            const Vec3d center = target + rng.uniform(-1.0, 1.0) * dir;
            tris[i] = Triangle{test::to_float(center + rng.uniform_in_cube(0.6)),
                               test::to_float(center + rng.uniform_in_cube(0.6)),
                               test::to_float(center + rng.uniform_in_cube(0.6))};
        }
        const Ray ray{test::to_float(target - 2.0 * dir), 0.0f, test::to_float(dir),
                      seed % 3 == 0 ? 2.0f : std::numeric_limits<float>::infinity()};
        DegenerateCount degenerate;
        const TypeParam pack = TypeParam::from_vertices(tris, degenerate);
        TriHit pack_hit;
        const int lane = pack.intersect(TypeParam::prepare(ray), ray.t_max, pack_hit);
        // Scalar reference: the first lane with the smallest t.
        int best = -1;
        TriHit best_hit;
        int scalar_hits = 0;
        for (int i = 0; i < W; ++i) {
            const R r = R::from_vertices(tris[i].v0, tris[i].v1, tris[i].v2, degenerate);
            TriHit h;
            if (r.intersect(R::prepare(ray), ray.t_max, h)) {
                ++scalar_hits;
                if (best < 0 || h.t < best_hit.t) {
                    best = i;
                    best_hit = h;
                }
            }
        }
        multi_hit += scalar_hits > 1;
        ASSERT_EQ(lane, best) << "seed " << seed;
        if (lane >= 0) {
            EXPECT_EQ(pack_hit.t, best_hit.t);
            EXPECT_EQ(pack_hit.beta, best_hit.beta);
            EXPECT_EQ(pack_hit.gamma, best_hit.gamma);
        }
        EXPECT_EQ(pack.hit_mask(TypeParam::prepare(ray), ray.t_max) != 0, best >= 0);
    }
    EXPECT_GT(multi_hit, 1000);  // the stacking does give several hits per pack
}

TYPED_TEST(PackSimd, TMaxIsInclusiveAndTMinToo) {
    constexpr int W = TypeParam::width;
    int checked = 0;
    for (int seed = 0; seed < 2000; ++seed) {
        const auto pc = random_pack_case<W>(static_cast<std::uint64_t>(seed), test::random_case);
        DegenerateCount degenerate;
        const TypeParam pack = TypeParam::from_vertices(pc.tris, degenerate);
        TriHit hit;
        const int lane = pack.intersect(TypeParam::prepare(pc.ray), pc.ray.t_max, hit);
        if (lane < 0) continue;
        ++checked;
        const unsigned bit = 1u << lane;
        EXPECT_TRUE(pack.hit_mask(TypeParam::prepare(pc.ray), hit.t) & bit);
        EXPECT_FALSE(pack.hit_mask(TypeParam::prepare(pc.ray), next_float_down(hit.t)) & bit);
        Ray ray = pc.ray;
        ray.t_min = hit.t;
        EXPECT_TRUE(pack.hit_mask(TypeParam::prepare(ray), ray.t_max) & bit);
        ray.t_min = next_float_up(hit.t);
        EXPECT_FALSE(pack.hit_mask(TypeParam::prepare(ray), ray.t_max) & bit);
    }
    EXPECT_GT(checked, 1000);
}

TYPED_TEST(PackSimd, LanesRoundTripTheScalarRecords) {
    constexpr int W = TypeParam::width;
    using R = typename TypeParam::Record;
    test::Rng rng(3);
    std::array<Triangle, W> tris;
    for (auto& t : tris) t = test::random_triangle(rng);
    std::vector<R> records;
    DegenerateCount degenerate;
    for (const auto& t : tris) records.push_back(R::from_vertices(t.v0, t.v1, t.v2, degenerate));
    const TypeParam pack = TypeParam::from_records(records);
    for (int i = 0; i < W; ++i) {
        const R lane = pack.lane(i);
        EXPECT_EQ(std::memcmp(&lane, &records[static_cast<std::size_t>(i)], sizeof(R)), 0)
            << "lane " << i;
    }
}

}  // namespace
}  // namespace tripla
