// The light sampler's pdfs: area samples integrate to the light's solid angle, pdf_area
// reproduces the pdf of sample(), and punctual lights follow the inverse square law.
#include "render/light_sampler.h"

#include <gtest/gtest.h>

#include <cmath>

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
        ASSERT_TRUE(lights.sample({0, 0, 0}, sampler.get_2d(), sampler.get_2d(), ls));
        EXPECT_NEAR(lights.pdf_area(0, {0, 0, 0}, ls.point, ls.point_normal), ls.pdf, 1e-4f * ls.pdf);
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
    EXPECT_FALSE(lights.sample({0, 0, 0}, sampler.get_2d(), sampler.get_2d(), ls));
    EXPECT_TRUE(lights.sample({0.2f, 0.2f, 5}, sampler.get_2d(), sampler.get_2d(), ls));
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
    ASSERT_TRUE(lights.sample({0, 0, 0}, {0.5f, 0.5f}, {0.5f, 0.5f}, ls));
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
    EXPECT_TRUE(lights.sample({0, 0, -1}, {0.5f, 0.5f}, {0.5f, 0.5f}, ls));   // on the axis
    EXPECT_FLOAT_EQ(ls.radiance.r, 1.0f);
    EXPECT_FALSE(lights.sample({1, 0, -1}, {0.5f, 0.5f}, {0.5f, 0.5f}, ls));  // 45°: outside
}

}  // namespace
}  // namespace tripla
