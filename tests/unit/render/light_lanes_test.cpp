// LightSampler::sample_lanes (render/light_sampler_lanes.cpp) against sample(): for every
// lane of 8, the same answer and, where it carries light, the same LightSample bit for bit;
// lanes outside the active mask left as they were. On receivers everywhere around quads
// and triangles (one- and two-sided, so some are seen from behind), on the lights' planes,
// at their corners, far away (area strategy) and near (solid angle), with and without a
// normal; on degenerate quads (tiny, a sliver, far from the origin); with lights that stay
// per lane (a clearcoat emitter, a point light) picked in the same groups.
#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <random>
#include <string>
#include <vector>

#include "render/light_sampler.h"

namespace tripla {
// A named namespace: the unity build joins this file with the other render tests.
namespace light_lanes_test {

struct Rect {
    Vec3f c00, x, y;
};

/// Adds the rectangle c00 + [0, 1] x + [0, 1] y as two triangles of material m.
void add_rect(Scene& s, const Rect& r, std::uint32_t m) {
    const Vec3f c10 = r.c00 + r.x, c01 = r.c00 + r.y, c11 = r.c00 + r.x + r.y;
    const auto t = static_cast<std::uint32_t>(s.triangles.size());
    s.triangles.push_back({r.c00, c10, c11});
    s.triangles.push_back({r.c00, c11, c01});
    s.triangle_material.push_back(m);
    s.triangle_material.push_back(m);
    s.emissive_triangles.push_back(t);
    s.emissive_triangles.push_back(t + 1);
}

void add_triangle(Scene& s, Vec3f a, Vec3f b, Vec3f c, std::uint32_t m) {
    s.emissive_triangles.push_back(static_cast<std::uint32_t>(s.triangles.size()));
    s.triangles.push_back({a, b, c});
    s.triangle_material.push_back(m);
}

Material emitter(Vec3f e, bool double_sided) {
    Material m;
    m.emissive = e;
    m.double_sided = double_sided;
    return m;
}

/// The scene's lights; `offset` moves all of them (far from the origin: rounding).
Scene lights_scene(Vec3f offset, bool with_per_lane_lights) {
    Scene s;
    s.materials = {emitter({1, 1, 1}, true), emitter({2, 0.5f, 0.25f}, false)};
    add_rect(s, {offset + Vec3f{-1, -1, 2}, {2, 0, 0}, {0, 2, 0}}, 0);                // ceiling, two-sided
    add_rect(s, {offset + Vec3f{1.5f, -0.5f, -0.5f}, {0, 0, 1.2f}, {0, 0.9f, 0}}, 1);  // a wall, one-sided
    add_rect(s, {offset + Vec3f{-2, 0.3f, 0.1f}, {2e-6f, 0, 0}, {0, 0, 3e-6f}}, 0);   // tiny
    add_rect(s, {offset + Vec3f{-1, -2, 0.5f}, {2.5f, 0, 0}, {0, 1e-5f, 1e-5f}}, 1);  // a sliver
    add_triangle(s, offset + Vec3f{0, -1.5f, -1}, offset + Vec3f{1, -1.5f, -1}, offset + Vec3f{0, -0.5f, -1.2f}, 1);
    add_triangle(s, offset + Vec3f{-1.5f, 1, -1}, offset + Vec3f{-0.5f, 1.2f, -1}, offset + Vec3f{-1.5f, 1.5f, 0}, 0);
    if (with_per_lane_lights) {
        Material coated = emitter({0.5f, 1, 1}, true);
        coated.clearcoat = 1.0f;
        s.materials.push_back(coated);
        add_rect(s, {offset + Vec3f{-1, 1.8f, -1}, {1, 0, 0}, {0, 0, 1}}, 2);
        PunctualLight point;
        point.position = static_cast<Vec3d>(offset + Vec3f{0.2f, 0.1f, 0.3f});
        point.intensity = 3;
        s.lights.push_back(point);
    }
    s.bounds = Bounds3f(offset + Vec3f{-3, -3, -3});
    s.bounds = expand(s.bounds, offset + Vec3f{3, 3, 3});
    return s;
}

std::uint32_t bits(float v) { return std::bit_cast<std::uint32_t>(v); }

/// Field by field, bit for bit (NaN payloads included): the fields sample() sets.
std::string differences(const LightSample& a, const LightSample& b) {
    std::string d;
    const auto vec = [&](const char* name, Vec3f x, Vec3f y) {
        if (bits(x.x) != bits(y.x) || bits(x.y) != bits(y.y) || bits(x.z) != bits(y.z)) d += std::string(name) + " ";
    };
    vec("wi", a.wi, b.wi);
    vec("point", a.point, b.point);
    vec("point_normal", a.point_normal, b.point_normal);
    vec("point_spawn_normal", a.point_spawn_normal, b.point_spawn_normal);
    vec("light_point.p", a.light_point.p, b.light_point.p);
    vec("light_point.error", a.light_point.error, b.light_point.error);
    vec("radiance", {a.radiance.r, a.radiance.g, a.radiance.b}, {b.radiance.r, b.radiance.g, b.radiance.b});
    if (bits(a.distance) != bits(b.distance)) d += "distance ";
    if (bits(a.pdf) != bits(b.pdf)) d += "pdf ";
    if (a.delta != b.delta) d += "delta ";
    return d;
}

/// A LightSample no sampler writes: every float a signalling-NaN-like pattern, and delta
/// true (a bool must hold 0 or 1; area lights write false).
LightSample untouched() {
    LightSample s;
    std::memset(static_cast<void*>(&s), 0x7b, sizeof s);
    s.delta = true;
    return s;
}

struct Tally {
    int lanes = 0, lit = 0, mismatches = 0;
};

/// Groups of 8 receivers from `receiver`, random active masks: each lane against sample().
template <class Receiver>
Tally compare(const LightSampler& lights, int groups, std::uint32_t seed, Receiver&& receiver) {
    std::mt19937 rng(seed);
    std::uniform_real_distribution<float> u01(0.0f, 1.0f);
    Tally t;
    for (int g = 0; g < groups; ++g) {
        Vec3Lanes p, n;
        float u_select[2][8], u_point[2][8];
        for (int l = 0; l < 8; ++l) {
            Vec3f pl, nl;
            receiver(rng, pl, nl);
            p.x[l] = pl.x, p.y[l] = pl.y, p.z[l] = pl.z;
            n.x[l] = nl.x, n.y[l] = nl.y, n.z[l] = nl.z;
            u_select[0][l] = u01(rng), u_select[1][l] = u01(rng);
            u_point[0][l] = u01(rng), u_point[1][l] = u01(rng);
            // The unit square's edges and corners now and then (the maps' ends).
            if (rng() % 8 == 0) u_point[0][l] = static_cast<float>(rng() % 2);
            if (rng() % 8 == 0) u_point[1][l] = static_cast<float>(rng() % 2);
        }
        const unsigned active = g % 5 == 0 ? 0xffu : static_cast<unsigned>(rng() & 0xffu);
        LightSample lanes[8];
        for (LightSample& s : lanes) s = untouched();
        const unsigned ok = lights.sample_lanes(p, n, u_select, u_point, active, lanes);
        for (int l = 0; l < 8; ++l) {
            const std::string where = " group " + std::to_string(g) + " lane " + std::to_string(l);
            if (!(active >> l & 1u)) {
                if ((ok >> l & 1u) || !differences(lanes[l], untouched()).empty()) {
                    ++t.mismatches;
                    ADD_FAILURE() << "idle lane written" << where;
                }
                continue;
            }
            ++t.lanes;
            LightSample one = untouched();
            const bool scalar = lights.sample({p.x[l], p.y[l], p.z[l]}, {n.x[l], n.y[l], n.z[l]},
                                              {u_select[0][l], u_select[1][l]}, {u_point[0][l], u_point[1][l]}, one);
            if (scalar != ((ok >> l & 1u) != 0)) {
                if (++t.mismatches <= 5) ADD_FAILURE() << "answer " << scalar << " vs lanes" << where;
                continue;
            }
            if (!scalar) continue;
            ++t.lit;
            const std::string d = differences(one, lanes[l]);
            if (!d.empty() && ++t.mismatches <= 5) ADD_FAILURE() << d << where;
        }
    }
    return t;
}

Vec3f random_unit(std::mt19937& rng) {
    std::normal_distribution<float> g;
    return normalize(Vec3f{g(rng), g(rng), g(rng)});
}

TEST(LightLanes, EveryLaneEqualsTheScalarSampleAroundQuadsAndTriangles) {
    for (const bool per_lane : {false, true}) {
        const Scene s = lights_scene({0, 0, 0}, per_lane);
        const LightSampler lights(s, nullptr, LightPick::power);
        ASSERT_EQ(lights.quad_count(), per_lane ? 5u : 4u);
        std::uniform_real_distribution<float> box(-3.0f, 3.0f);
        const Tally t = compare(lights, 3000, per_lane ? 5 : 3, [&](std::mt19937& rng, Vec3f& p, Vec3f& n) {
            p = {box(rng), box(rng), box(rng)};
            n = rng() % 10 == 0 ? Vec3f{} : random_unit(rng);
        });
        EXPECT_EQ(t.mismatches, 0);
        EXPECT_GT(t.lit, t.lanes / 4);  // most lanes see a light: the comparison is not empty
    }
}

// Points on the lights' planes (the ceiling's z = 2, the wall's x = 1.5), inside the
// rectangles, on their edges and outside; the corners themselves (distance 0).
TEST(LightLanes, EveryLaneEqualsTheScalarSampleOnTheLightsPlanes) {
    const Scene s = lights_scene({0, 0, 0}, false);
    const LightSampler lights(s, nullptr, LightPick::power);
    std::uniform_real_distribution<float> wide(-2.0f, 2.0f);
    const Tally t = compare(lights, 2000, 9, [&](std::mt19937& rng, Vec3f& p, Vec3f& n) {
        const int kind = static_cast<int>(rng() % 4);
        if (kind == 0) p = {wide(rng), wide(rng), 2.0f};
        if (kind == 1) p = {1.5f, wide(rng), wide(rng)};
        if (kind == 2) p = {static_cast<float>(rng() % 2) * 2.0f - 1.0f, wide(rng), 2.0f};  // the ceiling's edges' lines
        if (kind == 3) {
            const Vec3f corners[4] = {{-1, -1, 2}, {1, -1, 2}, {-1, 1, 2}, {1, 1, 2}};
            p = corners[rng() % 4];
        }
        n = random_unit(rng);
    });
    EXPECT_EQ(t.mismatches, 0);
    EXPECT_GT(t.lit, 0);
}

// The same lights 1e4 away from the origin (vertices and receivers rounded to 1e-3) and
// receivers near the tiny and the thin quads.
TEST(LightLanes, EveryLaneEqualsTheScalarSampleOnDegenerateAndFarQuads) {
    const Vec3f offset{1e4f, -2e4f, 5e3f};
    const Scene far = lights_scene(offset, true);
    const LightSampler far_lights(far, nullptr, LightPick::power);
    std::uniform_real_distribution<float> box(-3.0f, 3.0f), near(-1e-5f, 1e-5f);
    Tally t = compare(far_lights, 1500, 13, [&](std::mt19937& rng, Vec3f& p, Vec3f& n) {
        p = offset + Vec3f{box(rng), box(rng), box(rng)};
        n = random_unit(rng);
    });
    EXPECT_EQ(t.mismatches, 0);
    // Only the tiny and the thin quad, so that they are picked.
    Scene s = lights_scene({0, 0, 0}, false);
    s.triangles = {s.triangles[4], s.triangles[5], s.triangles[6], s.triangles[7]};
    s.triangle_material = {0, 0, 1, 1};
    s.emissive_triangles = {0, 1, 2, 3};
    const LightSampler lights(s, nullptr, LightPick::power);
    ASSERT_EQ(lights.quad_count(), 2u);
    t = compare(lights, 1500, 17, [&](std::mt19937& rng, Vec3f& p, Vec3f& n) {
        p = rng() % 2 ? Vec3f{-2, 0.3f, 0.1f} + Vec3f{near(rng), near(rng), near(rng)}
                      : Vec3f{0.25f, -2, 0.5f} + 100.0f * Vec3f{near(rng), near(rng), near(rng)};
        n = random_unit(rng);
    });
    EXPECT_EQ(t.mismatches, 0);
    EXPECT_GT(t.lit, 0);
}

}  // namespace light_lanes_test
}  // namespace tripla
