// Alpha BLEND as stochastic transparency (render/alpha_blend.h): the ray hash is uniform,
// and a BLEND surface of coverage alpha in front of an emitter lets 1 - alpha of its light
// through, for camera rays and for shadow rays alike.
#include "render/alpha_blend.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numeric>

#include "../scene/gltf_test_util.h"
#include "render/render.h"

namespace tripla {
namespace {

TEST(RayHashFloat, IsUniformAndDeterministic) {
    // Rays on a grid of origins and directions, as a camera makes them: the fraction below
    // each threshold t is t within 5 standard deviations (sqrt(t (1 - t) / n)).
    constexpr int n = 1 << 16;
    int below[3] = {0, 0, 0};
    const float thresholds[3] = {0.1f, 0.5f, 0.9f};
    for (int i = 0; i < n; ++i) {
        const Vec3f o{static_cast<float>(i % 256) * 0.01f, static_cast<float>(i / 256) * 0.01f, 3};
        const Vec3f d = normalize(Vec3f{o.x - 1, o.y - 1, -3});
        const float u = ray_hash_float(o, d);
        ASSERT_GE(u, 0.0f);
        ASSERT_LT(u, 1.0f);
        ASSERT_EQ(u, ray_hash_float(o, d));
        for (int k = 0; k < 3; ++k) below[k] += u < thresholds[k];
    }
    for (int k = 0; k < 3; ++k) {
        const double t = static_cast<double>(thresholds[k]), sigma = std::sqrt(t * (1 - t) / n);
        EXPECT_NEAR(below[k] / static_cast<double>(n), t, 5 * sigma) << "threshold " << t;
    }
}

// An emissive unit square (radiance 1, both sides) at z = 0 and, at z = 0.5, a black square
// of `alpha_mode` and coverage 0.25; a narrow camera at z = 3 sees only their middle.
test::TestGltf veiled_emitter(const char* alpha_mode) {
    test::TestGltf g;
    g.doc["materials"] = {{{"emissiveFactor", {1, 1, 1}},
                           {"doubleSided", true},
                           {"pbrMetallicRoughness", {{"baseColorFactor", {0, 0, 0, 1}}, {"metallicFactor", 0}}}},
                          {{"alphaMode", alpha_mode},
                           {"doubleSided", true},
                           {"pbrMetallicRoughness",
                            {{"baseColorFactor", {0, 0, 0, 0.25}}, {"metallicFactor", 0}, {"roughnessFactor", 1}}}}};
    const int emitter = g.mesh_of(test::kSquare, {0, 1, 2, 0, 2, 3});
    g.doc["meshes"][static_cast<std::size_t>(emitter)]["primitives"][0]["material"] = 0;
    const int veil = g.mesh_of(test::kSquare, {0, 1, 2, 0, 2, 3});
    g.doc["meshes"][static_cast<std::size_t>(veil)]["primitives"][0]["material"] = 1;
    g.root({{"mesh", emitter}});
    g.root({{"mesh", veil}, {"translation", {0, 0, 0.5}}});
    g.doc["cameras"] = {{{"type", "perspective"}, {"perspective", {{"yfov", 0.1}, {"znear", 0.01}, {"aspectRatio", 1}}}}};
    g.root({{"camera", 0}, {"translation", {0.5, 0.5, 3}}});
    return g;
}

double mean_red(const RenderResult& r) {
    double sum = 0;
    for (std::size_t i = 0; i < r.rgb.size(); i += 3) sum += static_cast<double>(r.rgb[i]);
    return sum / static_cast<double>(r.rgb.size() / 3);
}

TEST(AlphaBlend, PassesOneMinusAlphaOfTheLightBehind) {
    RenderOptions o;
    o.width = o.height = 16;
    o.spp = 64;
    o.max_depth = 1;
    const double blend = mean_red(render(veiled_emitter("BLEND").load(), o));
    // 16 x 16 x 64 Bernoulli(0.75) decisions: sigma of the mean 0.0034; 0.02 is 6 sigma.
    EXPECT_NEAR(blend, 0.75, 0.02);
    EXPECT_EQ(mean_red(render(veiled_emitter("OPAQUE").load(), o)), 0.0);
}

TEST(AlphaBlend, ShadowRaysPassTheSameFraction) {
    // A white floor lit only through the veil by a point light above it: the floor's
    // direct light is 1 - alpha of what it is without the veil's material being BLEND.
    test::TestGltf g;
    g.doc["materials"] = {{{"pbrMetallicRoughness", {{"baseColorFactor", {1, 1, 1, 1}}, {"metallicFactor", 0}}}},
                          {{"alphaMode", "BLEND"},
                           {"doubleSided", true},
                           {"pbrMetallicRoughness", {{"baseColorFactor", {0, 0, 0, 0.25}}, {"metallicFactor", 0}}}}};
    const std::vector<float> big = {-5, -5, 0, 5, -5, 0, 5, 5, 0, -5, 5, 0};
    const int floor = g.mesh_of(big, {0, 1, 2, 0, 2, 3});
    g.doc["meshes"][static_cast<std::size_t>(floor)]["primitives"][0]["material"] = 0;
    const int veil = g.mesh_of(big, {0, 1, 2, 0, 2, 3});
    g.doc["meshes"][static_cast<std::size_t>(veil)]["primitives"][0]["material"] = 1;
    g.root({{"mesh", floor}});
    g.doc["extensionsUsed"] = {"KHR_lights_punctual"};
    g.doc["extensions"] = {{"KHR_lights_punctual", {{"lights", {{{"type", "point"}, {"intensity", 683}}}}}}};
    g.root({{"extensions", {{"KHR_lights_punctual", {{"light", 0}}}}}, {"translation", {0, 0, 2}}});
    g.doc["cameras"] = {{{"type", "perspective"}, {"perspective", {{"yfov", 0.1}, {"znear", 0.01}, {"aspectRatio", 1}}}}};
    g.root({{"camera", 0}, {"translation", {0, 0, 1}}});
    RenderOptions o;
    o.width = o.height = 16;
    o.spp = 64;
    o.max_depth = 1;
    const double open = mean_red(render(g.load(), o));
    // The veil at z = 1.5: between the floor and the light, behind the camera (z = 1,
    // looking down), so only shadow rays cross it.
    g.root({{"mesh", veil}, {"translation", {0, 0, 1.5}}});
    const double veiled = mean_red(render(g.load(), o));
    ASSERT_GT(open, 0.0);
    EXPECT_NEAR(veiled / open, 0.75, 0.02);
}

}  // namespace
}  // namespace tripla
