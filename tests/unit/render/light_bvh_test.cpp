// The light BVH's pick: pmf() returns the probability sample() reports, the probabilities
// of all lights sum to 1 (with one-sided lights: to 1 minus the walks that end where no
// light below can reach the point), the picks' frequencies follow them (chi-square, with a
// power check against a pmf 5 % wrong), lights that cannot reach a point are never picked,
// and a tree that the cost would make deep still fits every trail in 64 bits. Then the light sampler
// with the BVH: pdf_triangle() gives back every sample's pdf, and its irradiance estimate
// agrees with the power pick's; and --light-pick auto's choice by the divergence of the two.
#include "render/light_bvh.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <string>
#include <random>
#include <vector>

#include "render/light_sampler.h"
#include "scene/gltf_load.h"
#include "sampling/sampler.h"
#include "unit/sampling/chi_square.h"

namespace tripla {
namespace {

Vec3f random_unit(std::mt19937& rng) {
    std::normal_distribution<float> g;
    for (;;) {
        const Vec3f v{g(rng), g(rng), g(rng)};
        if (dot(v, v) > 1e-6f) return normalize(v);
    }
}

/// A mix of what a scene gives the tree: small one- and two-sided triangles of varied
/// power, size and orientation spread over a 10-unit box, point lights and spot lights
/// (all_two_sided: two-sided triangles and point lights only).
std::vector<LightBounds> mixed_lights(unsigned seed, int count, bool all_two_sided = false) {
    std::mt19937 rng(seed);
    std::uniform_real_distribution<float> pos(-5.0f, 5.0f), size(0.01f, 0.5f), power(0.1f, 10.0f);
    std::vector<LightBounds> lights;
    for (int i = 0; i < count; ++i) {
        LightBounds b;
        const Vec3f c{pos(rng), pos(rng), pos(rng)};
        b.power = power(rng);
        switch (all_two_sided && i % 6 == 5 ? 4 : i % 6) {
            case 4:  // point light
                b.box = Bounds3f(c);
                b.cos_theta_o = -1.0f;
                b.cos_theta_e = 0.0f;
                break;
            case 5:  // spot light, 30 degrees
                b.box = Bounds3f(c);
                b.axis = random_unit(rng);
                b.cos_theta_o = 1.0f;
                b.cos_theta_e = std::cos(0.5236f);
                break;
            default: {  // triangle
                const float s = size(rng);
                const Vec3f v1 = c + random_unit(rng) * s, v2 = c + random_unit(rng) * s;
                b.box = expand(expand(Bounds3f(c), v1), v2);
                b.axis = normalize(cross(v1 - c, v2 - c));
                b.cos_theta_o = 1.0f;
                b.cos_theta_e = 0.0f;
                b.two_sided = all_two_sided || i % 6 == 3;
            }
        }
        lights.push_back(b);
    }
    return lights;
}

struct Receiver {
    Vec3f p, n;
};

std::vector<Receiver> receivers(unsigned seed, int count) {
    std::mt19937 rng(seed);
    std::uniform_real_distribution<float> pos(-7.0f, 7.0f);
    std::vector<Receiver> r;
    for (int i = 0; i < count; ++i) r.push_back({{pos(rng), pos(rng), pos(rng)}, i % 4 == 0 ? Vec3f{0, 0, 0} : random_unit(rng)});
    return r;
}

// Two-sided triangles and points (no spots: a spot's cone is one-sided): a light that a node's bound admits is admitted by
// some leaf below it (but for measure-zero grazing cases), so no walk ends early.
TEST(LightBvh, PickProbabilitiesSumToOne) {
    const std::vector<LightBounds> lights = mixed_lights(1, 300, true);
    const LightBvh bvh(lights);
    for (const Receiver& r : receivers(2, 200)) {
        double sum = 0;
        for (std::uint32_t i = 0; i < lights.size(); ++i) sum += static_cast<double>(bvh.pmf(r.p, r.n, i));
        EXPECT_NEAR(sum, 1.0, 1e-5) << "at " << r.p.x << " " << r.p.y << " " << r.p.z;
    }
}

// With one-sided lights a node's cone may admit p while both children's exclude it: the
// walk ends there (pbrt-v4 does the same) and sample() picks nothing. The probabilities
// then sum to at most 1; the chi-square tests below count the misses as a cell of their own.
TEST(LightBvh, PickProbabilitiesOfOneSidedLightsSumToAtMostOne) {
    const std::vector<LightBounds> lights = mixed_lights(1, 300);
    const LightBvh bvh(lights);
    int below_one = 0;
    for (const Receiver& r : receivers(2, 200)) {
        double sum = 0;
        for (std::uint32_t i = 0; i < lights.size(); ++i) sum += static_cast<double>(bvh.pmf(r.p, r.n, i));
        EXPECT_LE(sum, 1.0 + 1e-5);
        EXPECT_GT(sum, 0.5);
        below_one += sum < 1.0 - 1e-5;
    }
    EXPECT_GT(below_one, 0);  // the case the chi-square's miss cell covers does occur
}

TEST(LightBvh, SampleReportsThePmfOfItsPick) {
    const std::vector<LightBounds> lights = mixed_lights(3, 300);
    const LightBvh bvh(lights);
    std::mt19937 rng(4);
    std::uniform_real_distribution<double> u01(0.0, 1.0);
    for (const Receiver& r : receivers(5, 100))
        for (int k = 0; k < 100; ++k) {
            const LightBvh::Pick pick = bvh.sample(r.p, r.n, u01(rng));
            if (pick.pmf == 0.0f) continue;  // a walk that ended early (see above)
            EXPECT_EQ(pick.pmf, bvh.pmf(r.p, r.n, pick.light));  // the same bits
        }
}

/// Chi-square of 200k picks at r against the pmf, scaled per light by (1 + wrong) for
/// even lights and (1 - wrong) for odd ones, renormalised to the lights' total; the last
/// cell counts the picks that found no light, expected 1 - the sum of the pmfs.
test::ChiSquareResult pick_chi_square(const LightBvh& bvh, std::size_t lights, Receiver r, double wrong,
                                      unsigned seed) {
    std::vector<double> observed(lights + 1, 0.0), expected(lights + 1, 0.0);
    const int n = 200000;
    std::mt19937_64 rng(seed);
    std::uniform_real_distribution<double> u01(0.0, 1.0);
    for (int k = 0; k < n; ++k) {
        const LightBvh::Pick pick = bvh.sample(r.p, r.n, u01(rng));
        observed[pick.pmf > 0.0f ? pick.light : lights] += 1.0;
    }
    double sum = 0, scaled = 0;
    for (std::uint32_t i = 0; i < lights; ++i) {
        const double pmf = static_cast<double>(bvh.pmf(r.p, r.n, i));
        sum += pmf;
        expected[i] = pmf * (i % 2 == 0 ? 1.0 + wrong : 1.0 - wrong);
        scaled += expected[i];
    }
    for (std::uint32_t i = 0; i < lights; ++i) expected[i] *= n * sum / scaled;
    expected[lights] = n * std::max(0.0, 1.0 - sum);
    return test::chi_square(observed, expected);
}

TEST(LightBvh, PickFrequenciesFollowThePmf) {
    const std::vector<LightBounds> lights = mixed_lights(6, 60);
    const LightBvh bvh(lights);
    unsigned seed = 7;
    for (const Receiver& r : receivers(8, 4)) {
        const test::ChiSquareResult c = pick_chi_square(bvh, lights.size(), r, 0.0, seed++);
        EXPECT_GT(c.p_value, test::kChiSquareSignificance) << "chi2 " << c.statistic << " dof " << c.dof;
    }
}

TEST(LightBvh, ChiSquareDetectsAPmfFivePercentWrong) {
    const std::vector<LightBounds> lights = mixed_lights(6, 60);
    const LightBvh bvh(lights);
    unsigned seed = 7;
    for (const Receiver& r : receivers(8, 4)) {
        const test::ChiSquareResult c = pick_chi_square(bvh, lights.size(), r, 0.05, seed++);
        EXPECT_LT(c.p_value, test::kChiSquareSignificance) << "chi2 " << c.statistic << " dof " << c.dof;
    }
}

TEST(LightBvh, LightsThatCannotReachThePointAreNeverPicked) {
    // Two one-sided triangles facing +z at z = 1 and one facing -z at z = 3; a point
    // light. From below (z = 0) only the -z facing one and the point light can light p.
    std::vector<LightBounds> lights(4);
    for (int i = 0; i < 3; ++i) {
        const float z = i < 2 ? 1.0f : 3.0f;
        lights[static_cast<std::size_t>(i)].box = {{static_cast<float>(i), 0, z}, {static_cast<float>(i) + 0.5f, 0.5f, z}};
        lights[static_cast<std::size_t>(i)].axis = {0, 0, i < 2 ? 1.0f : -1.0f};
        lights[static_cast<std::size_t>(i)].power = 1.0f;
    }
    lights[3].box = Bounds3f(Vec3f{0, 0, -4});
    lights[3].cos_theta_o = -1.0f;
    lights[3].power = 1.0f;
    const LightBvh bvh(lights);
    const Vec3f p{0.3f, 0.2f, 0.0f};
    EXPECT_EQ(bvh.pmf(p, {0, 0, 0}, 0), 0.0f);
    EXPECT_EQ(bvh.pmf(p, {0, 0, 0}, 1), 0.0f);
    EXPECT_GT(bvh.pmf(p, {0, 0, 0}, 2), 0.0f);
    EXPECT_GT(bvh.pmf(p, {0, 0, 0}, 3), 0.0f);
    EXPECT_NEAR(static_cast<double>(bvh.pmf(p, {0, 0, 0}, 2) + bvh.pmf(p, {0, 0, 0}, 3)), 1.0, 1e-6);
    for (int k = 0; k < 1000; ++k) {
        const LightBvh::Pick pick = bvh.sample(p, {0, 0, 0}, (k + 0.5) / 1000.0);
        EXPECT_TRUE(pick.light == 2 || pick.light == 3);
    }
    // Above everything (z = 5) with a normal along the lights' plane... nothing faces p but
    // the -z triangle's back and the point light: only the point light remains.
    const Vec3f above{0.3f, 0.2f, 5.0f};
    EXPECT_EQ(bvh.pmf(above, {0, 0, 0}, 2), 0.0f);
    EXPECT_GT(bvh.pmf(above, {0, 0, 0}, 0), 0.0f);
    // A BVH of a single light that faces away picks nothing.
    const LightBvh lone(std::span<const LightBounds>(lights.data(), 1));
    EXPECT_EQ(lone.sample(p, {0, 0, 0}, 0.5).pmf, 0.0f);
    EXPECT_EQ(lone.pmf(p, {0, 0, 0}, 0), 0.0f);
    EXPECT_EQ(lone.pmf(above, {0, 0, 0}, 0), 1.0f);
}

TEST(LightBvh, DeepTreeStillFitsItsTrails) {
    // Point lights at x = 1.7^i with power x^2: each split's cheapest boundary cuts off the
    // few farthest, a chain 80 binary levels deep without the depth limit (42 wide levels,
    // 84 trail bits), until the limit halves by count.
    std::vector<LightBounds> lights;
    for (int i = 0; i < 160; ++i) {
        LightBounds b;
        const float x = std::pow(1.7f, static_cast<float>(i));
        b.box = Bounds3f(Vec3f{x, 0, 0});
        b.cos_theta_o = -1.0f;
        b.power = std::min(x * x, 1e30f);
        lights.push_back(b);
    }
    const LightBvh bvh(lights);
    EXPECT_LE(bvh.depth(), 32u);  // 2 bits per level
    for (const Vec3f p : {Vec3f{0, 1, 0}, Vec3f{50, 1, 0}, Vec3f{1e15f, 5, 0}}) {
        double sum = 0;
        for (std::uint32_t i = 0; i < lights.size(); ++i) sum += static_cast<double>(bvh.pmf(p, {0, 0, 0}, i));
        EXPECT_NEAR(sum, 1.0, 1e-5) << p.x;
    }
}

// The bound is conservative: a one-sided triangle that p sees from the front (and, with a
// receiver normal, not edge-on) gets a pick probability above 0, however near its plane p
// lies. Without the spread of the box's directions (theta_b) the box centre, which is off
// a tilted triangle's plane, would put p behind it.
TEST(LightBvh, EveryLightThatCanReachThePointCanBePicked) {
    std::mt19937 rng(21);
    std::uniform_real_distribution<float> pos(-3.0f, 3.0f), size(0.05f, 0.8f);
    struct Tri {
        Vec3f v0, v1, v2, n;
    };
    std::vector<Tri> tris;
    std::vector<LightBounds> lights;
    for (int i = 0; i < 200; ++i) {
        const Vec3f c{pos(rng), pos(rng), pos(rng)};
        const Vec3f v1 = c + random_unit(rng) * size(rng), v2 = c + random_unit(rng) * size(rng);
        const Vec3f n = normalize(cross(v1 - c, v2 - c));
        tris.push_back({c, v1, v2, n});
        LightBounds b;
        b.box = expand(expand(Bounds3f(c), v1), v2);
        b.axis = n;
        b.power = 1.0f;
        lights.push_back(b);
    }
    const LightBvh bvh(lights);
    int checked = 0;
    for (int k = 0; k < 400; ++k) {
        // Points near the triangles' planes, where the bound is tight.
        const Tri& t = tris[static_cast<std::size_t>(k) % tris.size()];
        const float off = (k % 2 ? 1.0f : -1.0f) * 1e-3f * static_cast<float>(1 + k % 7);
        const Vec3f p = (t.v0 + t.v1 + t.v2) / 3.0f + (t.v1 - t.v0) * 1.5f + t.n * off;
        const Vec3f n = k % 3 == 0 ? Vec3f{0, 0, 0} : random_unit(rng);
        for (std::uint32_t i = 0; i < tris.size(); ++i) {
            const Tri& l = tris[i];
            if (!(dot(l.n, p - l.v0) > 1e-6f)) continue;  // behind or in the plane
            const Vec3f to = normalize((l.v0 + l.v1 + l.v2) / 3.0f - p);
            if (n != Vec3f{0, 0, 0} && !(std::abs(dot(n, to)) > 1e-3f)) continue;  // edge-on
            ++checked;
            EXPECT_GT(bvh.pmf(p, n, i), 0.0f) << "light " << i << " from point " << k;
        }
    }
    EXPECT_GT(checked, 10000);
}

// A scene of 48 small emissive triangles over a floor-sized area at heights 1-3, facing
// random ways (a third two-sided), with varied emission.
Scene many_triangle_lights() {
    Scene s;
    std::mt19937 rng(11);
    std::uniform_real_distribution<float> pos(-2.0f, 2.0f), h(1.0f, 3.0f), e(0.5f, 5.0f);
    for (std::uint32_t i = 0; i < 48; ++i) {
        const Vec3f c{pos(rng), h(rng), pos(rng)};
        const Vec3f a = random_unit(rng) * 0.3f, b = random_unit(rng) * 0.3f;
        s.triangles.push_back(Triangle{c, c + a, c + b});
        s.triangle_material.push_back(i);
        s.triangle_vertices.push_back({3 * i, 3 * i + 1, 3 * i + 2});
        const Vec3f nrm = normalize(cross(a, b));
        for (int k = 0; k < 3; ++k) s.vertex_normal.push_back(nrm);
        Material m;
        m.emissive = {e(rng), e(rng), e(rng)};
        m.double_sided = i % 3 == 0;
        s.materials.push_back(m);
        s.emissive_triangles.push_back(i);
    }
    return s;
}

/// The scene triangle whose plane holds q within its edges (brute force: the test scene is small).
std::uint32_t triangle_at(const Scene& s, Vec3f q) {
    std::uint32_t best = 0;
    float best_d = INFINITY;
    for (std::uint32_t t = 0; t < s.triangles.size(); ++t) {
        const Triangle& tri = s.triangles[t];
        const Vec3f n = normalize(cross(tri.v1 - tri.v0, tri.v2 - tri.v0));
        const float d = std::abs(dot(n, q - tri.v0));
        const float inside = std::max({0.0f, -dot(cross(tri.v1 - tri.v0, q - tri.v0), n),
                                       -dot(cross(tri.v2 - tri.v1, q - tri.v1), n),
                                       -dot(cross(tri.v0 - tri.v2, q - tri.v2), n)});
        if (d + inside < best_d) {
            best_d = d + inside;
            best = t;
        }
    }
    return best;
}

TEST(LightSampler, AutomaticPickChoosesTheBvhWhereItPays) {
    // The room of 160 lights: each point sees a few lights near it, the BVH pays. The
    // furnace (an emitting sphere around a sphere): every light sees every receiver point
    // alike, the BVH's walk costs twice the render for little less noise. The Cornell box:
    // one quad, one light.
    const Scene many = load_gltf(TRIPLA_SOURCE_DIR "/scenes/many-lights.gltf");
    const Scene furnace = load_gltf(TRIPLA_SOURCE_DIR "/scenes/furnace.gltf");
    const Scene cornell = load_gltf(TRIPLA_SOURCE_DIR "/scenes/cornell-box.gltf");
    const LightSampler many_auto(many), furnace_auto(furnace), cornell_auto(cornell);
    RecordProperty("divergence_many_lights", std::to_string(many_auto.light_bvh_divergence()));
    RecordProperty("divergence_furnace", std::to_string(furnace_auto.light_bvh_divergence()));
    std::printf("divergence: many-lights %.4g, furnace %.4g, cornell %.4g\n", many_auto.light_bvh_divergence(),
                furnace_auto.light_bvh_divergence(), cornell_auto.light_bvh_divergence());
    EXPECT_TRUE(many_auto.uses_light_bvh());
    EXPECT_FALSE(furnace_auto.uses_light_bvh());
    EXPECT_FALSE(cornell_auto.uses_light_bvh());
    EXPECT_GT(many_auto.light_bvh_divergence(), LightSampler::kLightBvhMinDivergence);
    EXPECT_LT(furnace_auto.light_bvh_divergence(), LightSampler::kLightBvhMinDivergence);
    // A function of the scene alone.
    EXPECT_EQ(LightSampler(many).light_bvh_divergence(), many_auto.light_bvh_divergence());
}

TEST(LightSampler, ForcedPicksIgnoreTheDivergence) {
    const Scene s = many_triangle_lights();
    EXPECT_FALSE(LightSampler(s, nullptr, LightPick::power).uses_light_bvh());
    EXPECT_TRUE(LightSampler(s, nullptr, LightPick::light_bvh).uses_light_bvh());
    EXPECT_EQ(LightSampler(s, nullptr, LightPick::power).light_bvh_divergence(), 0.0);
}

TEST(LightSampler, BvhPdfTriangleReturnsThePdfOfEverySample) {
    const Scene s = many_triangle_lights();
    const LightSampler lights(s, nullptr, LightPick::light_bvh);
    ASSERT_TRUE(lights.uses_light_bvh());
    std::mt19937 rng(12);
    std::uniform_real_distribution<float> pos(-3.0f, 3.0f), u01(0.0f, 1.0f);
    int sampled = 0, by_solid_angle = 0;
    for (int k = 0; k < 20000; ++k) {
        const Vec3f p{pos(rng), pos(rng) * 0.5f + 1.5f, pos(rng)};
        const Vec3f n = k % 5 == 0 ? Vec3f{0, 0, 0} : random_unit(rng);
        LightSample ls;
        const Vec2f us{u01(rng), u01(rng)}, up{u01(rng), u01(rng)};
        if (!lights.sample(p, n, us, up, ls)) continue;
        ++sampled;
        const std::uint32_t t = triangle_at(s, ls.point);
        const float pdf = lights.pdf_triangle(t, p, n, ls.point, ls.point_normal);
        if (lights.samples_by_solid_angle(t, p)) {
            ++by_solid_angle;
            EXPECT_NEAR(pdf, ls.pdf, 2e-3f * ls.pdf);  // the inverted map, to rounding
        } else {
            EXPECT_EQ(pdf, ls.pdf);  // the same operations: the same bits
        }
    }
    EXPECT_GT(sampled, 15000);
    EXPECT_GT(by_solid_angle, 100);  // both strategies are exercised
}

// The triangles' pick probabilities and the share of samples that pick nothing sum to 1.
TEST(LightSampler, BvhPickProbabilitiesAndMissesSumToOne) {
    const Scene s = many_triangle_lights();
    const LightSampler lights(s, nullptr, LightPick::light_bvh);
    std::mt19937 rng(13);
    std::uniform_real_distribution<float> pos(-3.0f, 3.0f);
    for (int k = 0; k < 20; ++k) {
        const Vec3f p{pos(rng), pos(rng), pos(rng)};
        const Vec3f n = random_unit(rng);
        // A sample fails when the walk ends early, or when it picks a one-sided triangle that
        // p sees from behind (its box's bound cannot tell, so its pick probability may be > 0).
        double sum = 0, behind = 0;
        for (std::uint32_t t = 0; t < s.triangles.size(); ++t) {
            const double pmf = static_cast<double>(lights.triangle_pick_pmf(t, p, n));
            sum += pmf;
            const Triangle& tri = s.triangles[t];
            if (!s.materials[t].double_sided && dot(cross(tri.v1 - tri.v0, tri.v2 - tri.v0), p - tri.v0) <= 0.0f)
                behind += pmf;
        }
        EXPECT_LE(sum, 1.0 + 1e-5);
        const int m = 20000;
        int missed = 0;
        for (int i = 0; i < m; ++i) {
            SobolSampler sampler(0, static_cast<std::uint32_t>(i), 5);
            const Vec2f us = sampler.get_2d(), up = sampler.get_2d();
            LightSample ls;
            missed += !lights.sample(p, n, us, up, ls);
        }
        const double miss = 1.0 - sum + behind;
        EXPECT_NEAR(missed / static_cast<double>(m), miss, 4.0 * std::sqrt(std::max(miss, 1e-4) / m) + 1e-4);
    }
}

// A directional light beside the BVH's triangles keeps the share of the power estimate the
// power pick gives it: the triangles' pick probabilities sum to 1 minus it, and the share
// of delta samples matches the power pick's.
TEST(LightSampler, BvhKeepsTheInfiniteLightsPowerShare) {
    Scene s = many_triangle_lights();
    s.bounds = {{-3, 0, -3}, {3, 3, 3}};
    PunctualLight sun;
    sun.type = PunctualLight::Type::directional;
    sun.direction = {0, -1, 0};
    sun.intensity = 0.3f;
    s.lights = {sun};
    const LightSampler bvh(s, nullptr, LightPick::light_bvh), alias(s, nullptr, LightPick::power);
    ASSERT_TRUE(bvh.uses_light_bvh());
    const Vec3f p{0.2f, 0.1f, -0.3f}, n{0, 1, 0};
    const int m = 40000;
    int delta_bvh = 0, delta_alias = 0;
    for (int i = 0; i < m; ++i) {
        SobolSampler sampler(0, static_cast<std::uint32_t>(i), 7);
        const Vec2f us = sampler.get_2d(), up = sampler.get_2d();
        LightSample lb, la;
        delta_bvh += bvh.sample(p, n, us, up, lb) && lb.delta;
        delta_alias += alias.sample(p, n, us, up, la) && la.delta;
    }
    const double share = delta_alias / static_cast<double>(m);
    ASSERT_GT(share, 0.05);
    ASSERT_LT(share, 0.95);
    EXPECT_NEAR(delta_bvh / static_cast<double>(m), share, 4.0 * std::sqrt(share * (1 - share) / m) + 1e-3);
    double sum = 0;
    for (std::uint32_t t = 0; t < s.triangles.size(); ++t) sum += static_cast<double>(bvh.triangle_pick_pmf(t, p, n));
    EXPECT_NEAR(sum, 1.0 - share, 4.0 * std::sqrt(share * (1 - share) / m) + 1e-3);
}

/// The estimate of irradiance at (p, n) from `count` light samples (no visibility: the
/// sampler does not trace), and its standard error.
std::pair<double, double> irradiance(const LightSampler& lights, Vec3f p, Vec3f n, int count) {
    double sum = 0, sum2 = 0;
    for (int i = 0; i < count; ++i) {
        SobolSampler sampler(0, static_cast<std::uint32_t>(i), 3);
        const Vec2f us = sampler.get_2d(), up = sampler.get_2d();
        LightSample ls;
        double v = 0;
        if (lights.sample(p, n, us, up, ls)) {
            const double cos_r = std::max(0.0, static_cast<double>(dot(ls.wi, n)));
            v = static_cast<double>(ls.radiance.g) * cos_r / static_cast<double>(ls.pdf);
        }
        sum += v;
        sum2 += v * v;
    }
    const double mean = sum / count;
    return {mean, std::sqrt(std::max(0.0, sum2 / count - mean * mean) / count)};
}

TEST(LightSampler, BvhAndPowerPickEstimateTheSameIrradiance) {
    const Scene s = many_triangle_lights();
    const LightSampler bvh(s, nullptr, LightPick::light_bvh), alias(s, nullptr, LightPick::power);
    double total_bvh_error = 0, total_alias_error = 0;
    for (const Receiver r : {Receiver{{0, 0, 0}, {0, 1, 0}}, Receiver{{1, 2, 0.5f}, {0.6f, 0, 0.8f}},
                             Receiver{{-1.5f, 1.2f, 1}, {0, -1, 0}}}) {
        const auto [eb, sb] = irradiance(bvh, r.p, r.n, 1 << 16);
        const auto [ea, sa] = irradiance(alias, r.p, r.n, 1 << 16);
        EXPECT_NEAR(eb, ea, 4.0 * std::sqrt(sb * sb + sa * sa)) << "bvh " << eb << " +- " << sb << ", alias " << ea << " +- " << sa;
        total_bvh_error += sb;
        total_alias_error += sa;
    }
    EXPECT_LT(total_bvh_error, total_alias_error);  // and the BVH's estimates are the less noisy
}

}  // namespace
}  // namespace tripla
