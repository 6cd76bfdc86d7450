// spawn_reintersect (STYLE §7): rays spawned from a hit with offset_ray_origin never hit the
// surface they leave, for every record, near and far from the origin, in all directions
// including grazing ones.
#include "geom/spawn.h"
#include "geom/spawn_lanes.h"

#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <cstdint>
#include <limits>

#include "geom/records.h"
#include "support/infinity.h"
#include "support/random_geometry.h"
#include "support/record_types.h"

namespace tripla {
namespace {

using test::inf;

template <class R>
class SpawnTest : public ::testing::Test {};
using ScalarRecords = test::ScalarRecordTypes;
TYPED_TEST_SUITE(SpawnTest, ScalarRecords);

TYPED_TEST(SpawnTest, SpawnedRaysNeverReintersect) {
    using R = TypeParam;
    int grazing = 0, tested = 0;
    for (double offset : {0.0, 1e2, 1e4, 1e6}) {
        for (double size : {1e-4, 1.0, 1e3}) {
            for (int seed = 0; seed < 2000; ++seed) {
                test::Rng rng(static_cast<std::uint64_t>(seed) * 7919u + static_cast<std::uint64_t>(offset + size));
                const Vec3d shift = offset * rng.unit_vector();
                const Triangle tri{test::to_float(shift + size * rng.uniform_in_cube(1)),
                                   test::to_float(shift + size * rng.uniform_in_cube(1)),
                                   test::to_float(shift + size * rng.uniform_in_cube(1))};
                DegenerateCount degenerate;
                const R record = R::from_vertices(tri.v0, tri.v1, tri.v2, degenerate);
                if (degenerate.count) continue;
                double b1 = rng.uniform(), b2 = rng.uniform();
                if (b1 + b2 > 1) b1 = 1 - b1, b2 = 1 - b2;
                const SurfacePoint sp = surface_point(tri.v0, tri.v1, tri.v2, static_cast<float>(b1),
                                                      static_cast<float>(b2));
                const Vec3f ng = cross(tri.v1 - tri.v0, tri.v2 - tri.v0);
                // Leave on either side; a third of the rays within 1e-3 rad of the plane.
                Vec3d w = rng.unit_vector();
                const Vec3d n = normalize(Vec3d(ng));
                if (seed % 3 == 0) {
                    w = normalize(w - dot(w, n) * n + (rng.uniform(-1e-3, 1e-3)) * n);
                    ++grazing;
                }
                const Vec3f wf = test::to_float(w);
                if (dot(Vec3d(wf), n) == 0.0) continue;  // exactly in the plane: no side to leave by
                const Ray ray{offset_ray_origin(sp, ng, wf), 0.0f, wf, std::numeric_limits<float>::infinity()};
                TriHit hit;
                ++tested;
                ASSERT_FALSE(record.intersect(R::prepare(ray), ray.t_max, hit))
                    << "offset " << offset << " size " << size << " seed " << seed << " " << test::hex(tri)
                    << " " << test::hex(ray) << " t=" << hit.t;
            }
        }
    }
    EXPECT_GT(grazing, 5000);
    EXPECT_GT(tested, 20000);
}

// Found rendering the Cornell box: the floor lies in y = 0, so a hit point on it has an error
// bound of exactly 0 in y and the first version of offset_ray_origin did not move it; the
// shadow ray then hit the floor at t = -0 and the whole floor was black.
TYPED_TEST(SpawnTest, ExactPointOnAxisAlignedPlane) {
    using R = TypeParam;
    const Triangle floor{{0.5528f, 0, 0}, {0, 0, 0}, {0, 0, 0.5592f}};
    DegenerateCount degenerate;
    const R record = R::from_vertices(floor.v0, floor.v1, floor.v2, degenerate);
    const SurfacePoint sp = surface_point(floor.v0, floor.v1, floor.v2, 0.25f, 0.5f);
    ASSERT_EQ(sp.error.y, 0.0f);
    const Vec3f ng = cross(floor.v1 - floor.v0, floor.v2 - floor.v0);
    for (const Vec3f w : {Vec3f{-0.0416f, 0.9119f, 0.4084f}, Vec3f{0.3f, 1e-3f, 0.7f}}) {
        const Ray ray{offset_ray_origin(sp, ng, w), 0.0f, w, std::numeric_limits<float>::infinity()};
        EXPECT_GT(ray.o.y, 0.0f);
        TriHit hit;
        EXPECT_FALSE(record.intersect(R::prepare(ray), ray.t_max, hit)) << "t = " << hit.t;
    }
    // A shadow ray to a point light 5 m away: the direction is the unnormalised segment
    // target - origin with t_max = 1, so a 1-ulp (2^-149) offset made t underflow to -0 and
    // the floor shadowed every point light (found on the materials scene's ground).
    const Vec3f light{2, 4, 3};
    const Vec3f o = offset_ray_origin(sp, ng, normalize(light - sp.p));
    const Ray shadow{o, 0.0f, light - o, 1.0f};
    TriHit hit;
    EXPECT_FALSE(record.intersect(R::prepare(shadow), shadow.t_max, hit)) << "t = " << hit.t;
}

TEST(OffsetRayOrigin, MovesToTheSideTheRayLeavesBy) {
    const SurfacePoint sp{{1, 2, 3}, {1e-3f, 1e-3f, 1e-3f}};
    const Vec3f up = offset_ray_origin(sp, {0, 0, 2}, {0, 0.5f, 1});
    const Vec3f down = offset_ray_origin(sp, {0, 0, 2}, {0, 0.5f, -1});
    EXPECT_GT(up.z, 3.0f + 1e-3f * 0.999f);
    EXPECT_LT(down.z, 3.0f - 1e-3f * 0.999f);
    EXPECT_EQ(up.x, 1.0f);  // no offset along x: no rounding step either
}

// The renderer normalises a normal once and spawns several rays from it; the result must be
// offset_ray_origin's bit for bit, for normals of any length, any direction and either side.
TEST(OffsetRayOrigin, NormalizedFormGivesTheSameBits) {
    int trials = 0, below = 0;
    for (std::uint32_t i = 0; i < 20000; ++i) {
        const auto f = [i](std::uint32_t k) {
            return static_cast<float>(static_cast<std::int32_t>((i * 2654435761u + k * 40503u) % 2001u) - 1000) / 97.0f;
        };
        const Vec3f ng{f(1), f(2), f(3) + 0.5f}, w{f(4), f(5), f(6)};
        const SurfacePoint sp{{f(7) * 100.0f, f(8), f(9) * 0.01f}, {f(10) * 1e-6f, 0.0f, std::abs(f(11)) * 1e-7f}};
        const Vec3f a = offset_ray_origin(sp, ng, w);
        const Vec3f b = offset_ray_origin_normalized(sp, normalize(ng), w);
        ASSERT_EQ(std::bit_cast<std::uint32_t>(a.x), std::bit_cast<std::uint32_t>(b.x)) << i;
        ASSERT_EQ(std::bit_cast<std::uint32_t>(a.y), std::bit_cast<std::uint32_t>(b.y)) << i;
        ASSERT_EQ(std::bit_cast<std::uint32_t>(a.z), std::bit_cast<std::uint32_t>(b.z)) << i;
        below += dot(w, ng) < 0.0f ? 1 : 0;
        ++trials;
    }
    EXPECT_GT(below, trials / 4);  // both sides of the surface were exercised
}

// The SIMD rounding step against the scalar definition, next_float_up/down per component,
// on the values where the definition has a special case (both zeros, subnormals, the
// largest floats, infinities, NaN) and on every sign of the direction, in every lane.
TEST(StepAwayFromSurface, EqualsNextFloatUpAndDown) {
    const float values[] = {0.0f, -0.0f, 1.0f, -1.0f, 0x1p-149f, -0x1p-149f, 0x1p-126f, -0x1p-126f,
                            std::numeric_limits<float>::max(), -std::numeric_limits<float>::max(), inf, -inf,
                            std::numeric_limits<float>::quiet_NaN(), 3.5e-20f, -123456.7f, 8388608.0f};
    const float aways[] = {1.0f, -1.0f, 0.0f, -0.0f, 1e-30f, -inf, std::numeric_limits<float>::quiet_NaN()};
    const auto definition = [](float p, float away) {
        if (away > 0.0f) return next_float_up(p);
        if (away < 0.0f) return next_float_down(p);
        return p;
    };
    const auto bits = [](float v) { return std::bit_cast<std::uint32_t>(v); };
    int cases = 0;
    for (const float p : values)
        for (const float away : aways)
            for (int lane = 0; lane < 3; ++lane) {
                Vec3f pv{2.0f, -2.0f, 0.5f}, av{1.0f, -1.0f, 0.0f};
                pv[lane] = p;
                av[lane] = away;
                const Vec3f r = step_away_from_surface(pv, av);
                for (int k = 0; k < 3; ++k)
                    ASSERT_EQ(bits(r[k]), bits(definition(pv[k], av[k])))
                        << "p " << p << " away " << away << " lane " << lane << " component " << k;
                ++cases;
            }
    EXPECT_EQ(cases, 16 * 7 * 3);
}

// The 8-lane origin (geom/spawn_lanes.h) against the scalar one lane by lane: random points,
// error bounds, normals and directions on both sides, with points on the axes (zero error,
// the floor term), at both zeros and at the largest floats, and lanes whose every input is
// zero (an idle lane of a shading group).
TEST(SpawnLanes, EqualsTheScalarOriginInEveryLane) {
    const auto bits = [](float v) { return std::bit_cast<std::uint32_t>(v); };
    const float specials[] = {0.0f, -0.0f, 1.0f, -3.0f, 1e30f, -std::numeric_limits<float>::max(), 1e-38f};
    int lanes = 0, below = 0;
    for (std::uint32_t i = 0; i < 4000; ++i) {
        const auto f = [i](std::uint32_t k) {
            return static_cast<float>(static_cast<std::int32_t>((i * 2654435761u + k * 40503u) % 2001u) - 1000) / 97.0f;
        };
        Vec3Lanes p, error, n, w, out;
        SurfacePoint sp[8];
        Vec3f nl[8], wl[8];
        for (int l = 0; l < 8; ++l) {
            const std::uint32_t k = 13u * static_cast<std::uint32_t>(l);
            sp[l] = {{f(k + 1) * 100.0f, f(k + 2), f(k + 3) * 0.01f}, {f(k + 4) * 1e-6f, 0.0f, std::abs(f(k + 5)) * 1e-7f}};
            if ((i + static_cast<std::uint32_t>(l)) % 5 == 0) {  // on an axis plane, zero error
                sp[l].p[static_cast<int>(i % 3)] = specials[(i / 3 + static_cast<std::uint32_t>(l)) % 7];
                sp[l].error = {};
            }
            nl[l] = normalize(Vec3f{f(k + 6), f(k + 7), f(k + 8) + 0.5f});
            wl[l] = {f(k + 9), f(k + 10), f(k + 11)};
            if (l == 7 && i % 4 == 0) sp[l] = {}, nl[l] = {}, wl[l] = {};  // an idle lane
            p.x[l] = sp[l].p.x, p.y[l] = sp[l].p.y, p.z[l] = sp[l].p.z;
            error.x[l] = sp[l].error.x, error.y[l] = sp[l].error.y, error.z[l] = sp[l].error.z;
            n.x[l] = nl[l].x, n.y[l] = nl[l].y, n.z[l] = nl[l].z;
            w.x[l] = wl[l].x, w.y[l] = wl[l].y, w.z[l] = wl[l].z;
        }
        offset_ray_origins_normalized(p, error, n, w, out);
        for (int l = 0; l < 8; ++l) {
            const Vec3f want = offset_ray_origin_normalized(sp[l], nl[l], wl[l]);
            ASSERT_EQ(bits(out.x[l]), bits(want.x)) << i << " lane " << l;
            ASSERT_EQ(bits(out.y[l]), bits(want.y)) << i << " lane " << l;
            ASSERT_EQ(bits(out.z[l]), bits(want.z)) << i << " lane " << l;
            below += dot(wl[l], nl[l]) < 0.0f ? 1 : 0;
            ++lanes;
        }
    }
    EXPECT_GT(below, lanes / 4);
}

// The 8-lane rounding step against the 4-lane one on the special values of the test above.
TEST(SpawnLanes, StepAwayEqualsTheFourLaneStep) {
    const float values[] = {0.0f, -0.0f, 1.0f, -1.0f, 0x1p-149f, -0x1p-149f, 0x1p-126f, -0x1p-126f,
                            std::numeric_limits<float>::max(), -std::numeric_limits<float>::max(), inf, -inf,
                            std::numeric_limits<float>::quiet_NaN(), 3.5e-20f, -123456.7f, 8388608.0f};
    const float aways[] = {1.0f, -1.0f, 0.0f, -0.0f, 1e-30f, -inf, std::numeric_limits<float>::quiet_NaN()};
    const auto bits = [](float v) { return std::bit_cast<std::uint32_t>(v); };
    int cases = 0;
    for (const float away : aways) {
        for (int start = 0; start < 16; start += 8) {
            alignas(32) float v[8], a[8], r[8];
            for (int l = 0; l < 8; ++l) v[l] = values[start + l], a[l] = l % 2 ? away : -away;
            _mm256_store_ps(r, detail::step_away_from_surface_x8(_mm256_load_ps(v), _mm256_load_ps(a)));
            for (int l = 0; l < 8; ++l) {
                const Vec3f want = step_away_from_surface({v[l], 0.0f, 0.0f}, {a[l], 0.0f, 0.0f});
                ASSERT_EQ(bits(r[l]), bits(want.x)) << "p " << v[l] << " away " << a[l];
                ++cases;
            }
        }
    }
    EXPECT_EQ(cases, 7 * 16);
}

// The 8 x 8 transpose (geom/lane_rows.h) moves each value bit for bit, NaN payloads and
// both zeros included, and leaves a row whose destination is null unwritten.
TEST(LaneRows, TransposeMovesEveryValue) {
    float lane_values[8][10];
    const float* lanes[8];
    for (int l = 0; l < 8; ++l) {
        for (int k = 0; k < 10; ++k)
            lane_values[l][k] = std::bit_cast<float>(0x7fc00001u + static_cast<std::uint32_t>(100 * l + k));
        lane_values[l][1] = l % 2 ? -0.0f : 0.0f;
        lane_values[l][2] = static_cast<float>(l);
        lanes[l] = &lane_values[l][1];  // unaligned on purpose
    }
    alignas(32) float rows[8][8] = {};
    float* out[8];
    for (int r = 0; r < 8; ++r) out[r] = r == 5 ? nullptr : rows[r];
    transpose_lanes(lanes, out);
    for (int r = 0; r < 8; ++r)
        for (int l = 0; l < 8; ++l) {
            const std::uint32_t want = r == 5 ? 0u : std::bit_cast<std::uint32_t>(lane_values[l][1 + r]);
            ASSERT_EQ(std::bit_cast<std::uint32_t>(rows[r][l]), want) << "row " << r << " lane " << l;
        }
}

}  // namespace
}  // namespace tripla
