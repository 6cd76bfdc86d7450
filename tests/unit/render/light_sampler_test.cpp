// The light sampler's pdfs: area samples integrate to the light's solid angle, pdf_triangle
// reproduces the pdf of sample(), and punctual lights follow the inverse square law.
#include "render/light_sampler.h"

#include <gtest/gtest.h>

#include <cmath>

#include "render/spot_falloff.h"
#include "sampling/sampler.h"

namespace tripla {
namespace {

Scene one_triangle_light(bool double_sided) {
    Scene s;
    s.triangles = {Triangle{{0, 0, 2}, {1, 0, 2}, {0, 1, 2}}};  // normal +z (faces away from 0)
    s.triangle_material = {0};
    s.triangle_vertices = {{0, 1, 2}};
    s.vertex_normal = {{0, 0, 1}, {0, 0, 1}, {0, 0, 1}};
    Material m;
    m.emissive = {2, 2, 2};
    m.double_sided = double_sided;
    s.materials = {m};
    s.emissive_triangles = {0};
    return s;
}

// Van Oosterom & Strackee (1983): the solid angle of triangle (a, b, c) seen from the origin.
double solid_angle(Vec3d a, Vec3d b, Vec3d c) {
    const double la = length(a), lb = length(b), lc = length(c);
    const double num = std::abs(dot(a, cross(b, c)));
    const double den = la * lb * lc + dot(a, b) * lc + dot(a, c) * lb + dot(b, c) * la;
    return 2.0 * std::atan2(num, den);
}

TEST(LightSampler, AreaSamplesIntegrateToTheSolidAngle) {
    const Scene s = one_triangle_light(true);
    const LightSampler lights(s);
    double sum = 0;
    const int n = 1 << 16;
    for (int i = 0; i < n; ++i) {
        SobolSampler sampler(0, static_cast<std::uint32_t>(i), 1);
        LightSample ls;
        ASSERT_TRUE(lights.sample({0, 0, 0}, {0, 0, 0}, sampler.get_2d(), sampler.get_2d(), ls));
        EXPECT_NEAR(lights.pdf_triangle(0, {0, 0, 0}, {0, 0, 0}, ls.point, ls.point_normal), ls.pdf, 1e-4f * ls.pdf);
        EXPECT_FLOAT_EQ(ls.radiance.r, 2.0f);
        sum += 1.0 / static_cast<double>(ls.pdf);
    }
    const double expected = solid_angle({0, 0, 2}, {1, 0, 2}, {0, 1, 2});
    EXPECT_NEAR(sum / n, expected, 1e-3 * expected);
}

TEST(LightSampler, OneSidedEmitterIsDarkFromBehind) {
    const Scene s = one_triangle_light(false);
    const LightSampler lights(s);
    SobolSampler sampler(0, 0, 1);
    LightSample ls;
    // The triangle faces +z; the origin is behind it.
    EXPECT_FALSE(lights.sample({0, 0, 0}, {0, 0, 0}, sampler.get_2d(), sampler.get_2d(), ls));
    EXPECT_TRUE(lights.sample({0.2f, 0.2f, 5}, {0, 0, 0}, sampler.get_2d(), sampler.get_2d(), ls));
}

TEST(LightSampler, PointLightFollowsTheInverseSquareLaw) {
    Scene s;
    PunctualLight l;
    l.type = PunctualLight::Type::point;
    l.position = {0, 3, 0};
    l.intensity = 9;
    s.lights = {l};
    const LightSampler lights(s);
    LightSample ls;
    ASSERT_TRUE(lights.sample({0, 0, 0}, {0, 0, 0}, {0.5f, 0.5f}, {0.5f, 0.5f}, ls));
    EXPECT_TRUE(ls.delta);
    EXPECT_FLOAT_EQ(ls.radiance.g, 1.0f);  // 9 cd at 3 m
    EXPECT_FLOAT_EQ(ls.pdf, 1.0f);
    EXPECT_FLOAT_EQ(ls.wi.y, 1.0f);
}

TEST(LightSampler, SpotConeCutsOff) {
    Scene s;
    PunctualLight l;
    l.type = PunctualLight::Type::spot;
    l.position = {0, 0, 0};
    l.direction = {0, 0, -1};
    l.inner_cone_angle = 0.1f;
    l.outer_cone_angle = 0.2f;
    s.lights = {l};
    const LightSampler lights(s);
    LightSample ls;
    EXPECT_TRUE(lights.sample({0, 0, -1}, {0, 0, 0}, {0.5f, 0.5f}, {0.5f, 0.5f}, ls));   // on the axis
    EXPECT_FLOAT_EQ(ls.radiance.r, 1.0f);
    EXPECT_FALSE(lights.sample({1, 0, -1}, {0, 0, 0}, {0.5f, 0.5f}, {0.5f, 0.5f}, ls));  // 45°: outside
}

// The two spot models of render/spot_falloff.h, inner 0.1 and outer 0.2 rad.
PunctualLight test_spot(SpotFalloff model) {
    PunctualLight l;
    l.type = PunctualLight::Type::spot;
    l.inner_cone_angle = 0.1f;
    l.outer_cone_angle = 0.2f;
    l.spot_falloff = model;
    return l;
}

TEST(SpotFalloff, GltfRampIsFlatInsideTheInnerCone) {
    const PunctualLight l = test_spot(SpotFalloff::gltf);
    EXPECT_FLOAT_EQ(spot_falloff(l, std::cos(0.05f)), 1.0f);
    EXPECT_EQ(spot_falloff(l, std::cos(0.25f)), 0.0f);
    // Half way between the cones' cosines: 0.5^2.
    const float mid = 0.5f * (std::cos(0.1f) + std::cos(0.2f));
    EXPECT_NEAR(spot_falloff(l, mid), 0.25f, 1e-3f);
}

TEST(SpotFalloff, CyclesIsCosineTimesSmoothstepOverTheBlendBand) {
    // Blender's importer: spot_blend = 1 - 0.1 / 0.2 = 0.5, so the band is
    // (1 - cos 0.2) * 0.5 wide in cosine, above cos 0.2.
    const PunctualLight l = test_spot(SpotFalloff::cycles);
    const float cos_outer = std::cos(0.2f), band = (1.0f - cos_outer) * 0.5f;
    EXPECT_FLOAT_EQ(spot_falloff(l, 1.0f), 1.0f);
    const float inside = std::cos(0.05f);  // above the band: cos itself, not 1
    EXPECT_FLOAT_EQ(spot_falloff(l, inside), inside);
    const float half = cos_outer + 0.5f * band;  // smoothstep(0.5) = 0.5
    EXPECT_NEAR(spot_falloff(l, half), 0.5f * half, 1e-4f);
    const float quarter = cos_outer + 0.25f * band;  // smoothstep(0.25) = 0.15625
    EXPECT_NEAR(spot_falloff(l, quarter), 0.15625f * quarter, 1e-3f);
    EXPECT_EQ(spot_falloff(l, std::cos(0.21f)), 0.0f);
}

TEST(SpotFalloff, LightSamplerUsesTheLightsModel) {
    // A point 0.05 rad off the axis at distance 1: inside the inner cone, where the glTF
    // ramp is 1 and Cycles gives cos 0.05.
    for (const SpotFalloff model : {SpotFalloff::gltf, SpotFalloff::cycles}) {
        Scene s;
        PunctualLight l = test_spot(model);
        l.direction = {0, 0, -1};
        s.lights = {l};
        const LightSampler lights(s);
        LightSample ls;
        ASSERT_TRUE(lights.sample({std::sin(0.05f), 0, -std::cos(0.05f)}, {0, 0, 0}, {0.5f, 0.5f}, {0.5f, 0.5f}, ls));
        EXPECT_NEAR(ls.radiance.r, model == SpotFalloff::gltf ? 1.0f : std::cos(0.05f), 1e-5f);
    }
}

}  // namespace
}  // namespace tripla

namespace tripla {
namespace {

/// `count` small one-sided triangles facing down, the i-th (in emissive_triangles order)
/// over x in [i, i + 0.5], of varied power.
Scene row_of_triangle_lights(std::uint32_t count) {
    Scene s;
    for (std::uint32_t i = 0; i < count; ++i) {
        const float x = static_cast<float>(i);
        s.triangles.push_back(Triangle{{x, 0, 2}, {x, 0.5f, 2}, {x + 0.5f, 0, 2}});
        s.triangle_material.push_back(i);
        s.triangle_vertices.push_back({3 * i, 3 * i + 1, 3 * i + 2});
        for (int k = 0; k < 3; ++k) s.vertex_normal.push_back({0, 0, -1});
        Material m;
        const float e = 0.5f + static_cast<float>((i * 7) % 11);
        m.emissive = {e, e, e};
        s.materials.push_back(m);
        s.emissive_triangles.push_back(i);
    }
    return s;
}

TEST(LightSampler, PowerPickIsMonotoneInTheSelectNumber) {
    // The power pick inverts a CDF in the lights' order: a larger select number never picks
    // an earlier light, so stratified numbers cover the lights in order (an alias table
    // sends neighbouring numbers to unrelated lights).
    const Scene s = row_of_triangle_lights(40);
    const LightSampler lights(s, nullptr, LightPick::power);
    ASSERT_FALSE(lights.uses_light_bvh());
    int previous = -1;
    std::vector<int> picked(40, 0);
    for (int k = 0; k < 4096; ++k) {
        LightSample ls;
        const Vec2f u_select{(static_cast<float>(k) + 0.5f) / 4096.0f, 0.37f};
        ASSERT_TRUE(lights.sample({20, 0.2f, 0}, {0, 0, 1}, u_select, {0.3f, 0.3f}, ls));
        const int light = static_cast<int>(std::floor(ls.point.x));
        ASSERT_LE(previous, light) << "select number " << u_select.x;
        previous = light;
        ++picked[static_cast<std::size_t>(light)];
        // The pick's probability is the one the MIS side gets back.
        EXPECT_EQ(ls.pdf, lights.pdf_triangle(static_cast<std::uint32_t>(light), {20, 0.2f, 0}, {0, 0, 1},
                                              ls.point, ls.point_normal));
    }
    for (int count : picked) EXPECT_GT(count, 0);
}

}  // namespace
}  // namespace tripla
