// Russian roulette (render/russian_roulette.h): the survival rule, and whole renders of a
// glowing box, where every path goes deep: unbiased against the box's analytic radiance,
// the same bits from both integrators, and the noise the rule leaves.
#include "render/russian_roulette.h"

#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <cstdint>

#include "../scene/gltf_test_util.h"
#include "render/integrator_choice.h"
#include "render/render.h"
#include "small_render.h"

namespace tripla {
namespace {

TEST(RussianRoulette, SurvivalIsTheSquareRootOfTheLargestThroughputComponent) {
    EXPECT_FLOAT_EQ(russian_roulette_survival({0.25f, 0.01f, 0.04f}), 0.5f);
    EXPECT_FLOAT_EQ(russian_roulette_survival({0.01f, 0.0625f, 0.04f}), 0.25f);
    EXPECT_FLOAT_EQ(russian_roulette_survival({0.0f, 0.0f, 0.81f}), 0.9f);
    // Never above 1, so a bright path is never weighted down.
    EXPECT_EQ(russian_roulette_survival({4.0f, 0.5f, 0.5f}), 1.0f);
    EXPECT_EQ(russian_roulette_survival({1.0f, 1.0f, 1.0f}), 1.0f);
    // The floor keeps the weight of a survivor at most 1 / 0.05 = 20.
    EXPECT_FLOAT_EQ(russian_roulette_survival({1e-4f, 1e-4f, 1e-4f}), 0.05f);
    EXPECT_FLOAT_EQ(russian_roulette_survival({0.0f, 0.0f, 0.0f}), 0.05f);
}

TEST(RussianRoulette, StartsAtTheFourthVertex) {
    EXPECT_FALSE(russian_roulette_applies(1));
    EXPECT_FALSE(russian_roulette_applies(2));
    EXPECT_TRUE(russian_roulette_applies(3));
    EXPECT_TRUE(russian_roulette_applies(30));
}

// The inside of a cube whose walls emit radiance 1 and reflect albedo a = 0.5 (Lambertian,
// both sides): every ray inside sees the same radiance, the geometric series of the
// bounces, sum_{k=0}^{D} a^k = (1 - a^{D+1}) / (1 - a) with D = --max-depth (vertex D's
// light sample and BSDF sample still find the wall's emission at vertex D + 1).
Scene glowing_box() {
    test::TestGltf g;
    g.doc["materials"] = {{{"emissiveFactor", {1, 1, 1}},
                           {"doubleSided", true},
                           {"pbrMetallicRoughness", {{"baseColorFactor", {0.5, 0.5, 0.5, 1}}, {"metallicFactor", 0}}}}};
    const std::vector<float> corners = {-1, -1, -1, 1, -1, -1, 1, 1, -1, -1, 1, -1,
                                        -1, -1, 1,  1, -1, 1,  1, 1, 1,  -1, 1, 1};
    const std::vector<std::uint16_t> faces = {0, 1, 2, 0, 2, 3, 4, 6, 5, 4, 7, 6, 0, 4, 5, 0, 5, 1,
                                              3, 2, 6, 3, 6, 7, 0, 3, 7, 0, 7, 4, 1, 5, 6, 1, 6, 2};
    const int box = g.mesh_of(corners, faces);
    g.doc["meshes"][static_cast<std::size_t>(box)]["primitives"][0]["material"] = 0;
    g.root({{"mesh", box}});
    g.doc["cameras"] = {{{"type", "perspective"}, {"perspective", {{"yfov", 1.2}, {"znear", 0.01}, {"aspectRatio", 1}}}}};
    g.root({{"camera", 0}, {"translation", {0.2, -0.1, 0.3}}});
    Scene s = g.load();
    for (Material& m : s.materials) m.specular = 0.0f;  // Lambertian: the batched integrator takes it
    return s;
}

struct PixelStats {
    double mean = 0, relative_variance = 0, standard_error = 0;
};

PixelStats pixel_stats(const RenderResult& r) {
    double sum = 0, sum2 = 0;
    const std::size_t n = r.rgb.size() / 3;
    for (std::size_t p = 0; p < n; ++p) {
        const double v = static_cast<double>(r.rgb[3 * p]);
        sum += v, sum2 += v * v;
    }
    PixelStats s;
    s.mean = sum / static_cast<double>(n);
    const double var = sum2 / static_cast<double>(n) - s.mean * s.mean;
    s.relative_variance = var / (s.mean * s.mean);
    s.standard_error = std::sqrt(var / static_cast<double>(n));
    return s;
}

TEST(RussianRoulette, GlowingBoxMatchesItsGeometricSeries) {
    const Scene box = glowing_box();
    for (const std::uint32_t depth : {3u, 8u}) {
        RenderOptions o = test::small_render(32, 32, 8, 2, 4);
        o.max_depth = depth;
        const PixelStats s = pixel_stats(render(box, o));
        const double expected = (1.0 - std::pow(0.5, depth + 1)) / 0.5;
        EXPECT_NEAR(s.mean, expected, 5 * s.standard_error) << "max depth " << depth << ", standard error "
                                                            << s.standard_error;
    }
}

// The noise the rule leaves where every path goes deep: the relative variance of 4-spp
// pixels at max depth 8 is 0.0062 with the square root (seed 4), 0.020 with the survival
// probability the throughput itself (the rule before), 0.0008 without roulette. Both
// integrators give the same bits here, every path running through the roulette.
TEST(RussianRoulette, GlowingBoxNoiseStaysLowAndBothIntegratorsAgree) {
    const Scene box = glowing_box();
    RenderOptions o = test::small_render(32, 32, 4, 2, 4);
    o.max_depth = 8;
    o.integrator = IntegratorKind::path;
    const RenderResult path = render(box, o);
    o.integrator = IntegratorKind::batched;
    const RenderResult batched = render(box, o);
    ASSERT_EQ(batched.stats.integrator, "batched") << batched.stats.integrator_reason;
    EXPECT_LT(pixel_stats(path).relative_variance, 0.01);
    ASSERT_EQ(path.rgb.size(), batched.rgb.size());
    for (std::size_t i = 0; i < path.rgb.size(); ++i)
        ASSERT_EQ(std::bit_cast<std::uint32_t>(path.rgb[i]), std::bit_cast<std::uint32_t>(batched.rgb[i])) << "value " << i;
    // The roulette ended paths: fewer bounce rays than the 8 vertices every path could reach.
    EXPECT_LT(path.stats.bounce_rays, 7 * path.stats.camera_rays);
    EXPECT_EQ(path.stats.bounce_rays, batched.stats.bounce_rays);
}

}  // namespace
}  // namespace tripla
