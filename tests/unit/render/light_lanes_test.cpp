// LightSampler::sample_lanes (render/light_sampler_lanes.cpp) against sample(): for every
// lane of 8, the same answer and, where it carries light, the fields of its LightSample in
// that lane of the rows (LightSampleLanes) bit for bit; lanes outside the active mask never
// reported lit. On receivers everywhere around quads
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

#include "render/integrator.h"
#include "render/light_contribution_lanes.h"
#include "render/light_sampler.h"
#include "shading/bsdf_gltf.h"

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

/// Lane l of the rows as a LightSample: the fields the rows hold (an area light's point is
/// also its light_point.p); point_normal, which the rows do not hold, from `scalar`, and so
/// is a delta light's spawn normal, which sample() does not set and nothing reads.
LightSample lane_of(const LightSampleLanes& rows, int l, const LightSample& scalar) {
    const auto get = [l](const Vec3Lanes& r) { return Vec3f{r.x[l], r.y[l], r.z[l]}; };
    LightSample s = untouched();
    s.wi = get(rows.wi);
    s.distance = rows.distance[l];
    s.point = get(rows.point);
    s.point_normal = scalar.point_normal;
    s.point_spawn_normal = scalar.delta ? scalar.point_spawn_normal : get(rows.spawn_n);
    s.light_point = {get(rows.point), get(rows.error)};
    const Vec3f radiance = get(rows.radiance);
    s.radiance = {radiance.x, radiance.y, radiance.z};
    s.pdf = rows.pdf[l];
    s.delta = (rows.delta >> l & 1u) != 0;
    return s;
}

struct Tally {
    int lanes = 0, lit = 0, mismatches = 0;
};

/// Groups of 8 receivers from `receiver`, random active masks: each lane against sample().
/// With `edge_selects`, a third of the lanes take u_select from the pick's edges: 0 and the
/// last float below 1 in either dimension (pick()'s u = u.x + u.y 2^-24 from 0 to just
/// below 1), and u.x one float step (2^-24) below 1/4 and 1/2, where equal lights' steps
/// end and u.y's digits decide the light.
template <class Receiver>
Tally compare(const LightSampler& lights, int groups, std::uint32_t seed, Receiver&& receiver,
              bool edge_selects = false) {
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
            if (edge_selects && rng() % 3 == 0) {
                const float edges[5] = {0.0f, 0x1.fffffep-1f, u01(rng), 0.25f - 0x1p-24f, 0.5f - 0x1p-24f};
                u_select[0][l] = edges[rng() % 5], u_select[1][l] = edges[rng() % 3];
            }
            // The unit square's edges and corners now and then (the maps' ends).
            if (rng() % 8 == 0) u_point[0][l] = static_cast<float>(rng() % 2);
            if (rng() % 8 == 0) u_point[1][l] = static_cast<float>(rng() % 2);
        }
        const unsigned active = g % 5 == 0 ? 0xffu : static_cast<unsigned>(rng() & 0xffu);
        LightSampleLanes lanes;
        std::memset(static_cast<void*>(&lanes), 0x7b, sizeof lanes);
        const unsigned ok = lights.sample_lanes(p, n, u_select, u_point, active, lanes);
        for (int l = 0; l < 8; ++l) {
            const std::string where = " group " + std::to_string(g) + " lane " + std::to_string(l);
            if (!(active >> l & 1u)) {
                if (ok >> l & 1u) {
                    ++t.mismatches;
                    ADD_FAILURE() << "idle lane lit" << where;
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
            // The rows hold light_point.p once, as `point`: the scalar sample has them equal.
            std::string d = differences(one, lane_of(lanes, l, one));
            if (bits(one.point.x) != bits(one.light_point.p.x) || bits(one.point.y) != bits(one.light_point.p.y) ||
                bits(one.point.z) != bits(one.light_point.p.z))
                d += "point != light_point.p ";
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

// A scene with one light (the Cornell box's case): the lanes skip the pick's CDF. A
// two-sided quad, a one-sided quad seen from both sides, a triangle (near: solid angle, per
// lane; far: area, on the rows), and a point light alone (per lane).
TEST(LightLanes, EveryLaneEqualsTheScalarSampleWithOneLight) {
    const Scene all = lights_scene({0, 0, 0}, true);
    std::uniform_real_distribution<float> box(-3.0f, 3.0f);
    for (int which = 0; which < 4; ++which) {
        Scene s = all;
        s.lights.clear();
        s.emissive_triangles.clear();
        if (which == 0) s.emissive_triangles = {0, 1};  // the ceiling
        if (which == 1) s.emissive_triangles = {2, 3};  // the one-sided wall
        if (which == 2) s.emissive_triangles = {8};     // a triangle
        if (which == 3) s.lights = all.lights;          // the point light
        const LightSampler lights(s, nullptr, LightPick::power);
        const Tally t = compare(lights, 800, 31 + static_cast<std::uint32_t>(which), [&](std::mt19937& rng, Vec3f& p, Vec3f& n) {
            p = {box(rng), box(rng), box(rng)};
            n = rng() % 10 == 0 ? Vec3f{} : random_unit(rng);
        });
        EXPECT_EQ(t.mismatches, 0) << "light " << which;
        EXPECT_GT(t.lit, t.lanes / 5) << "light " << which;
    }
}

// Many lights, as the furnace's: an emitter sphere of 192 triangles (one-sided, facing in,
// and two-sided halves) around the receivers, with zero-area emitters among them (weight 0:
// never picked), and u_select at the pick's edges. The power pick is DiscreteCdf's lanes
// search here; near triangles go per lane (solid angle), far ones on the rows.
TEST(LightLanes, EveryLaneEqualsTheScalarSampleWithManyLightsAndEdgeSelects) {
    Scene s;
    s.materials = {emitter({1, 1, 1}, true), emitter({0.5f, 2, 1}, false)};
    constexpr int kAround = 16, kUp = 6;
    constexpr float kPi = 3.14159265f;
    const auto at = [](int i, int j) {
        const float phi = 2.0f * kPi * static_cast<float>(i) / kAround, theta = kPi * static_cast<float>(j) / kUp;
        return 3.0f * Vec3f{std::sin(theta) * std::cos(phi), std::sin(theta) * std::sin(phi), std::cos(theta)};
    };
    for (int j = 0; j < kUp; ++j)
        for (int i = 0; i < kAround; ++i) {
            const std::uint32_t m = i < kAround / 2 ? 0u : 1u;
            // Wound so that the one-sided half faces the centre.
            add_triangle(s, at(i, j), at(i, j + 1), at(i + 1, j + 1), m);
            add_triangle(s, at(i, j), at(i + 1, j + 1), at(i + 1, j), m);
            if (i == 5 && j % 2 == 0) add_triangle(s, at(i, j), at(i, j), at(i, j), 0);  // zero area
        }
    s.bounds = Bounds3f(Vec3f{-3, -3, -3});
    s.bounds = expand(s.bounds, Vec3f{3, 3, 3});
    const LightSampler lights(s, nullptr, LightPick::power);
    ASSERT_FALSE(lights.uses_light_bvh());
    std::uniform_real_distribution<float> inside(-2.9f, 2.9f);
    const Tally t = compare(
        lights, 3000, 41,
        [&](std::mt19937& rng, Vec3f& p, Vec3f& n) {
            p = {inside(rng), inside(rng), inside(rng)};
            n = rng() % 10 == 0 ? Vec3f{} : random_unit(rng);
        },
        true);
    EXPECT_EQ(t.mismatches, 0);
    EXPECT_GT(t.lit, t.lanes / 4);
    // Four equal triangles (integer vertices: the same area, the same power) and a zero-area
    // one: the CDF's steps end at 1/4 and 1/2 exactly, next to the edge numbers above.
    Scene equal;
    equal.materials = {emitter({1, 1, 1}, true)};
    for (int k = 0; k < 4; ++k) {
        const Vec3f o{2.0f * static_cast<float>(k) - 3.0f, 0, 2};
        add_triangle(equal, o, o + Vec3f{1, 0, 0}, o + Vec3f{0, 1, 0}, 0);
        if (k == 1) add_triangle(equal, o, o, o, 0);
    }
    equal.bounds = s.bounds;
    const LightSampler equal_lights(equal, nullptr, LightPick::power);
    const Tally te = compare(
        equal_lights, 1500, 43,
        [&](std::mt19937& rng, Vec3f& p, Vec3f& n) {
            p = {inside(rng), inside(rng), inside(rng) - 1.0f};
            n = random_unit(rng);
        },
        true);
    EXPECT_EQ(te.mismatches, 0);
    EXPECT_GT(te.lit, te.lanes / 4);
}

// lambert_light_contributions_x8 (render/light_contribution_lanes.h) against the per-path
// loop's sample_lights from the light sample on (render/integrator.h): the same lanes queued
// and, in each, the same contribution bit for bit. Shading frames of random normals seen
// from random sides (some wo below the shading horizon), light directions on both sides of
// both normals and grazing, reflectances with black channels, delta and area lights, light
// pdfs from tiny to huge (the power heuristic's weight 0, 1 and between).
TEST(LightLanes, LambertContributionsEqualTheScalarCode) {
    std::mt19937 rng(21);
    std::uniform_real_distribution<float> u01(0.0f, 1.0f);
    int queued_lanes = 0, delta_lanes = 0, mismatches = 0;
    for (int g = 0; g < 4000; ++g) {
        ShadingFrameLanes frame;
        Vec3Lanes wo_local, reflectance, throughput, contribution;
        LightSampleLanes ls;
        ShadingFrame sf[8];
        Vec3f wo_l[8];
        unsigned lit = 0;
        for (int l = 0; l < 8; ++l) {
            const Vec3f ng = random_unit(rng);
            const Vec3f ns = rng() % 4 == 0 ? ng : normalize(ng + 0.5f * random_unit(rng));
            const Vec3f wo = random_unit(rng);
            sf[l] = make_shading_frame(ns, ng, wo);
            wo_l[l] = sf[l].frame.to_local(wo);
            // Light directions: random, or grazing the geometric or the shading normal.
            Vec3f wi = random_unit(rng);
            if (rng() % 6 == 0) wi = normalize(cross(sf[l].ng, random_unit(rng)));
            if (rng() % 6 == 0) wi = normalize(cross(sf[l].frame.z, random_unit(rng)));
            const auto put = [l](Vec3Lanes& r, Vec3f v) { r.x[l] = v.x, r.y[l] = v.y, r.z[l] = v.z; };
            put(frame.x, sf[l].frame.x), put(frame.y, sf[l].frame.y), put(frame.z, sf[l].frame.z);
            put(frame.ng, sf[l].ng);
            put(wo_local, wo_l[l]);
            put(ls.wi, wi);
            const auto channel = [&] { return rng() % 5 == 0 ? 0.0f : u01(rng); };
            put(reflectance, {channel(), channel(), channel()});
            put(throughput, {4.0f * u01(rng), u01(rng), rng() % 7 == 0 ? 0.0f : u01(rng)});
            put(ls.radiance, {10.0f * u01(rng), u01(rng), 3.0f});
            const int scale = static_cast<int>(rng() % 5);
            const float pdf_scales[5] = {1e-30f, 1e-3f, 1.0f, 1e3f, 1e30f};
            ls.pdf[l] = pdf_scales[scale] * (0.5f + u01(rng));
            if (rng() % 4 == 0) ls.delta |= 1u << l;
            if (rng() % 8 != 0) lit |= 1u << l;
        }
        const unsigned queued =
            lambert_light_contributions_x8(frame, wo_local.z, reflectance, throughput, ls, lit, contribution);
        for (int l = 0; l < 8; ++l) {
            // sample_lights, from `lights_.sample` returning (lit) on.
            bool expect = false;
            Spectrum c{};
            if (lit >> l & 1u) {
                const Vec3f wi{ls.wi.x[l], ls.wi.y[l], ls.wi.z[l]};
                const Vec3f wi_local = sf[l].frame.to_local(wi);
                const LambertBsdf bsdf(Spectrum{reflectance.x[l], reflectance.y[l], reflectance.z[l]});
                const Spectrum f = bsdf.eval(wo_l[l], wi_local);
                if (reflects_above_geometry(sf[l], wi) && !is_black(f)) {
                    expect = true;
                    const Spectrum t{throughput.x[l], throughput.y[l], throughput.z[l]};
                    const Spectrum radiance{ls.radiance.x[l], ls.radiance.y[l], ls.radiance.z[l]};
                    if (ls.delta >> l & 1u) {
                        c = t * f * radiance / ls.pdf[l];
                    } else {
                        const float w = power_heuristic(ls.pdf[l], bsdf.pdf(wo_l[l], wi_local));
                        c = t * f * radiance * (w / ls.pdf[l]);
                    }
                }
            }
            const std::string where = " group " + std::to_string(g) + " lane " + std::to_string(l);
            if (expect != ((queued >> l & 1u) != 0)) {
                if (++mismatches <= 5) ADD_FAILURE() << "queued " << expect << " vs lanes" << where;
                continue;
            }
            if (!expect) continue;
            ++queued_lanes;
            if (ls.delta >> l & 1u) ++delta_lanes;
            if ((bits(c.r) != bits(contribution.x[l]) || bits(c.g) != bits(contribution.y[l]) ||
                 bits(c.b) != bits(contribution.z[l])) &&
                ++mismatches <= 5)
                ADD_FAILURE() << "contribution (" << c.r << ", " << c.g << ", " << c.b << ") vs ("
                              << contribution.x[l] << ", " << contribution.y[l] << ", " << contribution.z[l] << ")"
                              << where;
        }
    }
    EXPECT_EQ(mismatches, 0);
    EXPECT_GT(queued_lanes, 4000);  // a good share of lanes gets a shadow ray
    EXPECT_GT(delta_lanes, 500);
}

}  // namespace light_lanes_test
}  // namespace tripla
