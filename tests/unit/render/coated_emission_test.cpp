// KHR_materials_clearcoat's coated emission: the coat dims the emission beneath it by its
// Fresnel at the view, emission x (1 - clearcoat x (0.04 + 0.96 (1 - |v.n|)^5)), in the one
// function both strategies that reach an emitter use (render/surface.h,
// coat_emission_share); Cycles' layers (--shading cycles) leave it undimmed.
#include <gtest/gtest.h>

#include <cmath>

#include "render/light_sampler.h"
#include "render/surface.h"
#include "sampling/sampler.h"

namespace tripla {
namespace {

double coated(double clearcoat, double cos_theta) {
    return 1.0 - clearcoat * (0.04 + 0.96 * std::pow(1.0 - std::abs(cos_theta), 5.0));
}

// A triangle emitting 1 (one-sided, normal -z: it faces a receiver at the origin below it).
Scene coated_emitter(float clearcoat, LayerModel model, Vec3f a, Vec3f b, Vec3f c) {
    Scene s;
    s.triangles = {Triangle{a, b, c}};
    s.triangle_material = {0};
    s.triangle_vertices = {{0, 1, 2}};
    const Vec3f n = normalize(cross(b - a, c - a));
    s.vertex_normal = {n, n, n};
    Material m;
    m.emissive = {1, 1, 1};
    m.clearcoat = clearcoat;
    m.layer_model = model;
    s.materials = {m};
    s.emissive_triangles = {0};
    return s;
}

Scene small_emitter(float clearcoat, LayerModel model) {
    return coated_emitter(clearcoat, model, {0, 0, 0}, {0, 1, 0}, {1, 0, 0});
}

TEST(CoatedEmission, GltfCoatDimsTheEmissionByItsFresnelAtTheView) {
    for (const float clearcoat : {1.0f, 0.5f}) {
        const Scene s = small_emitter(clearcoat, LayerModel::gltf);
        const Vec3f ng = normalize(cross(s.triangles[0].v1 - s.triangles[0].v0, s.triangles[0].v2 - s.triangles[0].v0));
        ASSERT_FLOAT_EQ(ng.z, -1.0f);
        // Head-on (0.96 for a full coat) down to grazing (the coat reflects nearly all).
        for (const double cos_theta : {1.0, 0.7, 0.3, 0.1, 0.02}) {
            const double sin_theta = std::sqrt(1.0 - cos_theta * cos_theta);
            const Vec3f wo{static_cast<float>(sin_theta), 0.0f, static_cast<float>(-cos_theta)};
            const Spectrum e = emitted_radiance(s, s.materials[0], TexCoord{}, ng, wo);
            EXPECT_NEAR(static_cast<double>(e.r), coated(static_cast<double>(clearcoat), cos_theta), 2e-6) << clearcoat << " at cos " << cos_theta;
            EXPECT_EQ(e.r, e.g);
        }
        EXPECT_NEAR(static_cast<double>(emitted_radiance(s, s.materials[0], TexCoord{}, ng, {0, 0, -1}).r),
                    1.0 - 0.04 * static_cast<double>(clearcoat), 1e-6);
    }
}

TEST(CoatedEmission, LightSamplesCarryTheSameDimming) {
    const Scene s = small_emitter(1.0f, LayerModel::gltf);
    const LightSampler lights(s);
    // Reference points below the triangle, from head-on to grazing.
    for (const Vec3f p : {Vec3f{0.25f, 0.25f, -1.0f}, Vec3f{3.0f, 0.25f, -1.0f}, Vec3f{20.0f, 0.3f, -0.5f}}) {
        for (int i = 0; i < 64; ++i) {
            SobolSampler sampler(0, static_cast<std::uint32_t>(i), 1);
            LightSample ls;
            ASSERT_TRUE(lights.sample(p, {0, 0, 0}, sampler.get_2d(), sampler.get_2d(), ls));
            const double cos_theta = std::abs(static_cast<double>(ls.wi.z));
            EXPECT_NEAR(static_cast<double>(ls.radiance.r), coated(1.0, cos_theta), 2e-6);
        }
    }
}

TEST(CoatedEmission, CyclesLayersLeaveTheEmissionUndimmed) {
    const Scene s = small_emitter(1.0f, LayerModel::cycles);
    for (const double cos_theta : {1.0, 0.1}) {
        const double sin_theta = std::sqrt(1.0 - cos_theta * cos_theta);
        const Vec3f wo{static_cast<float>(sin_theta), 0.0f, static_cast<float>(-cos_theta)};
        EXPECT_EQ(emitted_radiance(s, s.materials[0], TexCoord{}, {0, 0, -1}, wo).r, 1.0f);
    }
    const LightSampler lights(s);
    SobolSampler sampler(0, 0, 1);
    LightSample ls;
    ASSERT_TRUE(lights.sample({5.0f, 0.2f, -0.3f}, {0, 0, 0}, sampler.get_2d(), sampler.get_2d(), ls));
    EXPECT_EQ(ls.radiance.r, 1.0f);
}

// The irradiance at the origin (normal +z) from a large coated triangle just above it, seen
// from head-on to grazing, three ways: next-event estimation's light samples, cosine-weighted
// direction samples that find the emitter (the BSDF strategy), and a midpoint quadrature of
// the spec's formula over the triangle. MIS needs the first two to estimate the same thing.
TEST(CoatedEmission, LightAndDirectionSamplingOfACoatedEmitterAgree) {
    const Vec3f a{-6, -6, 0.5f}, b{6, -6, 0.5f}, c{0, 8, 0.5f};
    const Scene s = coated_emitter(1.0f, LayerModel::gltf, a, c, b);  // winding: normal -z
    const Vec3f ng = normalize(cross(c - a, b - a));
    ASSERT_LT(ng.z, -0.99f);
    const Vec3f n{0, 0, 1};

    // Quadrature: E = int L cos_receiver cos_emitter / r^2 dA, midpoints of a 1200 x 1200
    // grid of the triangle's barycentric square (cells outside the triangle dropped).
    const auto quadrature = [&](double clearcoat) {
        const int k = 1200;
        const Vec3d da = static_cast<Vec3d>(b - a), dc = static_cast<Vec3d>(c - a);
        const double cell = length(cross(da, dc)) / (static_cast<double>(k) * k);
        double sum = 0;
        for (int i = 0; i < k; ++i)
            for (int j = 0; i + j < k; ++j) {
                const double u = (i + 0.5) / k, v = (j + 0.5) / k;
                if (u + v > 1.0) continue;
                const Vec3d q = static_cast<Vec3d>(a) + da * u + dc * v;
                const double r2 = dot(q, q);
                const double cos_r = q.z / std::sqrt(r2);
                sum += coated(clearcoat, cos_r) * cos_r * cos_r / r2 * cell;
            }
        return sum;
    };
    const double reference = quadrature(1.0);
    // The coat takes a good share here (grazing views dominate the triangle's far part).
    ASSERT_LT(reference, 0.93 * quadrature(0.0));

    const int samples = 1 << 15;
    double light_sum = 0, light_sq = 0;
    const LightSampler lights(s);
    double direction_sum = 0, direction_sq = 0;
    for (int i = 0; i < samples; ++i) {
        SobolSampler sampler(7, static_cast<std::uint32_t>(i), 1);
        LightSample ls;
        double f = 0;
        if (lights.sample({0, 0, 0}, n, sampler.get_2d(), sampler.get_2d(), ls) && ls.pdf > 0)
            f = static_cast<double>(ls.radiance.r) * static_cast<double>(ls.wi.z) / static_cast<double>(ls.pdf);
        light_sum += f;
        light_sq += f * f;

        // A cosine-weighted direction; E = pi x mean of the emitted radiance it meets.
        const Vec2f u = sampler.get_2d();
        const double r = std::sqrt(static_cast<double>(u.x)), phi = 2.0 * M_PI * static_cast<double>(u.y);
        const Vec3f wi{static_cast<float>(r * std::cos(phi)), static_cast<float>(r * std::sin(phi)),
                       static_cast<float>(std::sqrt(std::max(0.0, 1.0 - r * r)))};
        double g = 0;
        // The emitter's plane z = 0.5: the point, and whether it is inside the triangle.
        const Vec3f q = wi * (0.5f / wi.z);
        const Vec3f e1 = c - a, e2 = b - a, d = q - a;
        const float d11 = dot(e1, e1), d12 = dot(e1, e2), d22 = dot(e2, e2), dd1 = dot(d, e1), dd2 = dot(d, e2);
        const float den = d11 * d22 - d12 * d12;
        const float bu = (d22 * dd1 - d12 * dd2) / den, bv = (d11 * dd2 - d12 * dd1) / den;
        if (bu >= 0 && bv >= 0 && bu + bv <= 1)
            g = M_PI * static_cast<double>(emitted_radiance(s, s.materials[0], TexCoord{}, ng, -wi).r);
        direction_sum += g;
        direction_sq += g * g;
    }
    const double nl = samples;
    const double light_mean = light_sum / nl, direction_mean = direction_sum / nl;
    const double light_se = std::sqrt((light_sq / nl - light_mean * light_mean) / nl);
    const double direction_se = std::sqrt((direction_sq / nl - direction_mean * direction_mean) / nl);
    EXPECT_NEAR(light_mean, reference, 4 * light_se + 1e-4 * reference) << "next-event estimation";
    EXPECT_NEAR(direction_mean, reference, 4 * direction_se + 1e-4 * reference) << "direction sampling";
    EXPECT_NEAR(light_mean, direction_mean, 4 * std::hypot(light_se, direction_se)) << "the two strategies";
}

}  // namespace
}  // namespace tripla
