// Whole renders with normal maps and transmission, on an in-memory UV sphere in a constant
// white environment (test_sphere_scene.h): a flat map renders bit-identically to no map, a
// strongly perturbed map never gains energy in the white furnace nor leaves black pixels,
// and glass spheres conserve energy (smooth, thin-walled) or lose it (rough, absorbing).
#include <gtest/gtest.h>

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdio>
#include <limits>
#include <random>

#include "render/render.h"
#include "scene/scene_summary.h"
#include "unit/render/test_sphere_scene.h"

namespace tripla {
namespace {

RenderOptions furnace_options(std::uint32_t spp) {
    RenderOptions o;
    o.width = 40;
    o.height = 30;
    o.spp = spp;
    o.threads = 2;
    o.seed = 11;
    o.max_depth = 64;
    o.environment = {1, 1, 1};
    o.aovs.albedo = true;
    return o;
}

Texture normal_texture(std::vector<Rgba> texels, int side) {
    Texture t;
    t.width = t.height = side;
    t.texels = std::move(texels);
    t.filter = Filter::nearest;
    t.name = "normal map";
    return t;
}

// 8 x 8 texels tilted by up to ~80 degrees (x, y in [0.05, 0.95], z in [0.55, 1]), which
// normalTexture.scale 2 tilts further.
Texture strong_normal_texture() {
    std::mt19937 rng(17);
    std::uniform_real_distribution<float> xy(0.05f, 0.95f), z(0.55f, 1.0f);
    std::vector<Rgba> texels(64);
    for (Rgba& t : texels) t = {xy(rng), xy(rng), z(rng), 1};
    return normal_texture(std::move(texels), 8);
}

// Pixels whose every sample hit the sphere (the albedo AOV is the base colour there, 0 on
// the environment).
struct SphereStats {
    int pixels = 0;
    double mean = 0, std_error = 0, min = std::numeric_limits<double>::infinity(),
           max = -std::numeric_limits<double>::infinity();
};
SphereStats sphere_stats(const RenderResult& r, float base) {
    SphereStats s;
    double sum = 0, sum2 = 0;
    for (std::size_t p = 0; p < r.rgb.size() / 3; ++p) {
        if (r.albedo[3 * p] != base) continue;
        const double v = static_cast<double>(r.rgb[3 * p]);
        sum += v, sum2 += v * v, ++s.pixels;
        s.min = std::min(s.min, v), s.max = std::max(s.max, v);
    }
    s.mean = sum / s.pixels;
    s.std_error = std::sqrt(std::max(0.0, sum2 / s.pixels - s.mean * s.mean) / s.pixels);
    return s;
}

Material white(float metallic, float roughness) {
    Material m;
    m.metallic = metallic;
    m.roughness = roughness;
    if (metallic == 0) m.specular = 0;  // Lambertian: energy conserving by construction
    return m;
}

TEST(NormalMapRender, FlatMapIsBitIdenticalToNoMap) {
    // A glossy dielectric-metal mix (the GltfBsdf path with both lobes) and a point light,
    // so the map would change both the BSDF sampling and next-event estimation.
    Material m = white(0.5f, 0.4f);
    m.base_color = {0.8f, 0.5f, 0.3f};
    Scene plain = test::sphere_scene(m, false);
    plain.lights.push_back({});
    plain.lights.back().position = {2, 3, 4};
    plain.lights.back().intensity = 20;
    Scene mapped = test::sphere_scene(m, true);
    mapped.lights = plain.lights;
    mapped.materials[0].normal_texture = 0;
    mapped.materials[0].normal_scale = 3;  // scale only multiplies x and y, which are 0
    mapped.textures.push_back(normal_texture({{0.5f, 0.5f, 1.0f, 1.0f}}, 1));
    RenderOptions o = furnace_options(8);
    o.environment = {0.2f, 0.2f, 0.2f};
    const RenderResult a = render(plain, o), b = render(mapped, o);
    ASSERT_EQ(a.rgb.size(), b.rgb.size());
    for (std::size_t i = 0; i < a.rgb.size(); ++i)
        ASSERT_EQ(std::bit_cast<std::uint32_t>(a.rgb[i]), std::bit_cast<std::uint32_t>(b.rgb[i])) << i;
    // The map is used: a tilted one changes the image.
    mapped.textures[0].texels[0] = {0.8f, 0.5f, 0.9f, 1};
    const RenderResult c = render(mapped, o);
    EXPECT_NE(a.rgb, c.rgb);
}

TEST(NormalMapRender, FurnaceDoesNotGainEnergyNorTurnsBlack) {
    // White Lambertian and white rough metal: every BSDF-sampled weight is <= 1 about the
    // shading normal, and directions below the geometric surface end the path (Veach's
    // rule, normal_mapping.h), so the white furnace's expectation is <= 1 everywhere. The
    // constant environment is also sampled by next-event estimation (render/env_map_light.h),
    // and a single MIS-weighted estimate may exceed 1 though its mean cannot, so
    // a pixel's bound is statistical: measured max 1.03 at 32 spp; an energy-gaining normal
    // map shifts whole regions above 1, which the 1.1 bound and the mean catch.
    for (const Material& base : {white(0.0f, 1.0f), white(1.0f, 0.5f)}) {
        Scene s = test::sphere_scene(base, true);
        s.materials[0].normal_texture = 0;
        s.materials[0].normal_scale = 2;
        s.textures.push_back(strong_normal_texture());
        const RenderResult r = render(s, furnace_options(32));
        const SphereStats st = sphere_stats(r, 1.0f);
        std::printf("metallic %.0f: %d sphere pixels, mean %.4f +- %.4f, min %.4f, max %.6f\n",
                    static_cast<double>(base.metallic), st.pixels, st.mean, st.std_error, st.min,
                    st.max);
        ASSERT_GT(st.pixels, 150);
        for (const float v : r.rgb) ASSERT_LE(v, 1.1f) << "metallic " << base.metallic;
        // No black pixel: wo below a tilted shading normal falls back to the geometric
        // normal (math/frame.h). Pixels do get dark where a texel tilts the normal by up to
        // ~87 degrees (x, y up to 1.8 after the scale) and most reflections about it point
        // into the surface: measured min 0.56 (Lambert) and 0.096 (metal) at 32 spp. That
        // loss is the limit of this approach; Schuessler et al. 2017 would remove it.
        EXPECT_GT(st.min, 0.05) << "a black (or nearly) pixel, metallic " << base.metallic;
        // The perturbation costs energy (paths below the geometric surface end): the
        // furnace is below 1, which the unperturbed sphere reaches exactly.
        EXPECT_LT(st.mean, 0.99);
    }
}

Material glass(float roughness, bool volume) {
    Material m;
    m.metallic = 0;
    m.roughness = roughness;
    m.transmission = 1;
    m.ior = 1.5f;
    if (volume) m.thickness = 1;
    return m;
}

TEST(TransmissionRender, SmoothGlassSphereFurnaceIsOne) {
    // A closed non-absorbing dielectric in a uniform environment: every escaping path
    // carries exactly 1 (entering divides by eta^2, leaving multiplies back), so the image
    // is 1 up to Russian roulette noise and the paths cut at max_depth (64).
    const RenderResult r = render(test::sphere_scene(glass(0.0f, true), false), furnace_options(64));
    const SphereStats st = sphere_stats(r, 1.0f);
    std::printf("smooth glass: %d pixels, mean %.5f +- %.5f\n", st.pixels, st.mean, st.std_error);
    ASSERT_GT(st.pixels, 150);
    EXPECT_NEAR(st.mean, 1.0, 5 * st.std_error + 2e-3);
    EXPECT_EQ(r.stats.bsdf, "gltf-transmission");
}

TEST(TransmissionRender, ThinWalledSphereFurnaceIsOneUpToShadingNormalLoss) {
    // Thin-walled smooth glass: weights are exactly 1 (reflection F / F, transmission
    // (1 - F) / (1 - F), no eta^2), so no pixel exceeds 1, and the only loss is a mirror
    // reflection about the interpolated normal that points into the geometric surface at
    // the silhouette (ended by the integrator): measured at 16 spp, every full-sphere pixel
    // is 1 and one silhouette pixel 0.9375 (one sample of 16 lost).
    const RenderResult r = render(test::sphere_scene(glass(0.0f, false), false), furnace_options(16));
    for (const float v : r.rgb) ASSERT_LE(v, 1.0f + 1e-5f);
    const SphereStats st = sphere_stats(r, 1.0f);
    std::printf("thin-walled glass: %d pixels, mean %.5f, min %.4f\n", st.pixels, st.mean, st.min);
    EXPECT_GT(st.mean, 0.995);
}

TEST(TransmissionRender, RoughAndAbsorbingGlassNeverExceedOne) {
    const RenderResult rough = render(test::sphere_scene(glass(0.3f, true), false), furnace_options(64));
    const SphereStats sr = sphere_stats(rough, 1.0f);
    Material absorbing = glass(0.0f, true);
    absorbing.attenuation_color = {0.5f, 0.5f, 0.5f};
    absorbing.attenuation_distance = 1;
    const RenderResult abs = render(test::sphere_scene(absorbing, false), furnace_options(64));
    const SphereStats sa = sphere_stats(abs, 1.0f);
    std::printf("rough glass: mean %.5f +- %.5f; absorbing: mean %.5f +- %.5f\n", sr.mean,
                sr.std_error, sa.mean, sa.std_error);
    EXPECT_LE(sr.mean, 1.0 + 5 * sr.std_error);
    EXPECT_GT(sr.mean, 0.8);  // single-scattering loss at roughness 0.3 is a few percent
    // Chords through a unit sphere are up to 2 long: transmittance 0.5^2 .. 1 per pass.
    EXPECT_LT(sa.mean, 0.9);
    EXPECT_GT(sa.mean, 0.2);
}

TEST(SceneSummary, BytesPerTriangleCountTangentsOnlyWhenStored) {
    const Scene plain = test::sphere_scene(white(0, 1), false);
    const Scene mapped = test::sphere_scene(white(0, 1), true);
    const MeshBytesPerTriangle a = mesh_bytes_per_triangle(plain), b = mesh_bytes_per_triangle(mapped);
    EXPECT_EQ(a.tangents, 0.0);
    EXPECT_EQ(b.tangents, 3.0 * sizeof(VertexTangent));  // one vertex per corner here
    EXPECT_EQ(a.triangle, b.triangle);
    EXPECT_NE(scene_summary(mapped, 0).find(", tangents)"), std::string::npos);
    EXPECT_EQ(scene_summary(plain, 0).find(", tangents)"), std::string::npos);
}

}  // namespace
}  // namespace tripla
