// Frame (Duff et al. 2017) and the shading-normal helpers of math/frame.h.
#include "math/frame.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

namespace tripla {
namespace {

// Orthonormality to 1e-6: each dot product is three roundings of values <= 1 plus the
// frame's own ~10 operations, i.e. a few 1e-7.
constexpr float kOrthoTol = 1e-6f;

void expect_orthonormal(const Frame& f, Vec3f n) {
    EXPECT_NEAR(dot(f.x, f.x), 1.0f, kOrthoTol) << n.x << " " << n.y << " " << n.z;
    EXPECT_NEAR(dot(f.y, f.y), 1.0f, kOrthoTol);
    EXPECT_NEAR(dot(f.x, f.y), 0.0f, kOrthoTol);
    EXPECT_NEAR(dot(f.x, f.z), 0.0f, kOrthoTol);
    EXPECT_NEAR(dot(f.y, f.z), 0.0f, kOrthoTol);
    // Right-handed: x cross y = z.
    const Vec3f c = cross(f.x, f.y);
    EXPECT_NEAR(c.z, f.z.z, 2 * kOrthoTol);
    EXPECT_NEAR(c.x, f.z.x, 2 * kOrthoTol);
}

TEST(Frame, OrthonormalForRandomNormals) {
    std::mt19937 rng(21);
    std::normal_distribution<float> g(0.0f, 1.0f);
    for (int i = 0; i < 10000; ++i) {
        const Vec3f n = normalize(Vec3f{g(rng), g(rng), g(rng)});
        expect_orthonormal(Frame::from_z(n), n);
    }
}

TEST(Frame, OrthonormalNearPoles) {
    // Frisvad 2012's basis loses all accuracy as n.z -> -1; Duff et al.'s must not.
    for (float z : {1.0f, -1.0f, -0.9999999f, 0.9999999f, -0.99999f}) {
        const float r = std::sqrt(1.0f - z * z);
        for (float phi : {0.0f, 1.0f, 2.5f}) {
            const Vec3f n{r * std::cos(phi), r * std::sin(phi), z};
            expect_orthonormal(Frame::from_z(n), n);
        }
    }
    const Vec3f negz{-0.0f, 0.0f, -1.0f};
    expect_orthonormal(Frame::from_z(negz), negz);
}

TEST(Frame, LocalWorldRoundTrip) {
    const Frame f = Frame::from_z(normalize(Vec3f{0.3f, -0.5f, 0.8f}));
    const Vec3f w = normalize(Vec3f{-0.2f, 0.9f, 0.1f});
    const Vec3f back = f.to_world(f.to_local(w));
    EXPECT_NEAR(back.x, w.x, 1e-6f);
    EXPECT_NEAR(back.y, w.y, 1e-6f);
    EXPECT_NEAR(back.z, w.z, 1e-6f);
    EXPECT_NEAR(f.to_local(f.z).z, 1.0f, 1e-6f);
}

TEST(ShadingFrame, FlipsNormalsToTheViewer) {
    const Vec3f ng{0, 0, 1};
    const Vec3f wo = normalize(Vec3f{0.1f, 0.2f, -1.0f});  // seen from below
    const ShadingFrame s = make_shading_frame(ng, ng, wo);
    EXPECT_EQ(s.ng, (Vec3f{-0.0f, -0.0f, -1.0f}));
    EXPECT_GT(s.frame.to_local(wo).z, 0.0f);
    EXPECT_FALSE(s.used_geometric_fallback);
}

TEST(ShadingFrame, FallsBackToGeometricNormal) {
    const Vec3f ng{0, 0, 1};
    const Vec3f wo = normalize(Vec3f{1.0f, 0.0f, 0.05f});  // grazing, above the surface
    // A shading normal tilted away from wo leaves wo below its horizon.
    const Vec3f ns = normalize(Vec3f{-0.5f, 0.0f, 1.0f});
    const ShadingFrame a = make_shading_frame(ns, ng, wo);
    EXPECT_TRUE(a.used_geometric_fallback);
    EXPECT_EQ(a.frame.z, ng);
    // A missing (zero) or non-finite shading normal.
    EXPECT_TRUE(make_shading_frame(Vec3f{0, 0, 0}, ng, wo).used_geometric_fallback);
    EXPECT_TRUE(make_shading_frame(Vec3f{NAN, 0, 1}, ng, wo).used_geometric_fallback);
    // A usable one is kept.
    const Vec3f good = normalize(Vec3f{0.3f, 0.0f, 1.0f});
    const ShadingFrame b = make_shading_frame(good, ng, wo);
    EXPECT_FALSE(b.used_geometric_fallback);
    EXPECT_EQ(b.frame.z, good);
}

TEST(ShadingFrame, DetectsLeaksBelowGeometry) {
    const Vec3f ng{0, 0, 1};
    const Vec3f ns = normalize(Vec3f{0.6f, 0.0f, 0.8f});
    const ShadingFrame s = make_shading_frame(ns, ng, Vec3f{0, 0, 1});
    // Above the shading horizon, below the geometric one.
    const Vec3f wi = normalize(Vec3f{1.0f, 0.0f, -0.2f});
    EXPECT_GT(dot(wi, s.frame.z), 0.0f);
    EXPECT_FALSE(reflects_above_geometry(s, wi));
    EXPECT_TRUE(reflects_above_geometry(s, Vec3f{0, 0, 1}));
}

}  // namespace
}  // namespace tripla
