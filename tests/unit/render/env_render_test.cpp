// Whole renders lit by environment maps (render/env_map_light.h) around a flat-shaded white
// Lambertian sphere, which sees nothing but the environment (it is convex), so each facet's
// radiance is known: a uniform map renders the constant environment's image bit for bit; a
// furnace under L(theta) = a + b cos theta has the analytic radiance a + (2/3) b n_y; and a
// single bright texel lights exactly the side of the sphere it faces (the convention).
#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <memory>
#include <numbers>
#include <vector>

#include "render/env_map_light.h"
#include "render/render.h"

namespace tripla {
namespace {

using std::numbers::pi;

/// A unit UV sphere of flat facets (each triangle has its own vertices, normals = facet
/// normal), white Lambertian (metallic 0, specular 0: the LambertBsdf path), no camera (the
/// render frames it, looking along -Z from +Z).
Scene white_sphere(int rings = 24, int segments = 48) {
    Scene s;
    Material m;
    m.base_color = {1, 1, 1};
    m.metallic = 0;
    m.specular = 0;
    s.materials = {m};
    const auto point = [&](int i, int j) {
        const double theta = pi * i / rings, phi = 2 * pi * j / segments;
        return Vec3f{static_cast<float>(std::sin(theta) * std::cos(phi)),
                     static_cast<float>(std::cos(theta)),
                     static_cast<float>(std::sin(theta) * std::sin(phi))};
    };
    const auto add = [&](Vec3f a, Vec3f b, Vec3f c) {
        Vec3f n = normalize(cross(b - a, c - a));
        if (dot(n, a + b + c) < 0) {
            std::swap(b, c);
            n = -n;
        }
        const auto first = static_cast<std::uint32_t>(s.vertex_normal.size());
        s.triangles.push_back({a, b, c});
        s.triangle_material.push_back(0);
        s.raysmd_prim_id.push_back(static_cast<std::uint32_t>(s.triangles.size() - 1));
        s.triangle_vertices.push_back({first, first + 1, first + 2});
        s.vertex_normal.insert(s.vertex_normal.end(), {n, n, n});
        for (const Vec3f p : {a, b, c}) s.bounds = expand(s.bounds, p);
    };
    for (int i = 0; i < rings; ++i)
        for (int j = 0; j < segments; ++j) {
            const Vec3f p00 = point(i, j), p10 = point(i + 1, j), p11 = point(i + 1, j + 1),
                        p01 = point(i, j + 1);
            if (i > 0) add(p00, p10, p01);
            if (i + 1 < rings) add(p10, p11, p01);
        }
    return s;
}

RenderOptions options(std::uint32_t spp) {
    RenderOptions o;
    o.width = o.height = 40;
    o.spp = spp;
    o.threads = 2;
    o.seed = 3;
    o.aovs.albedo = o.aovs.normal = true;
    return o;
}

std::shared_ptr<EnvironmentMap> writable_map_of(std::uint32_t w, std::uint32_t h,
                                                Spectrum fill = {}) {
    auto m = std::make_shared<EnvironmentMap>();
    m->width = w;
    m->height = h;
    m->texels.assign(std::size_t{w} * h, fill);
    return m;
}

/// The pixels every sample of which hit the sphere (albedo AOV exactly 1), with their value
/// (mean of R, G, B) and mean normal.
struct SpherePixel {
    double value;
    Vec3d normal;
};
std::vector<SpherePixel> sphere_pixels(const RenderResult& r) {
    std::vector<SpherePixel> out;
    for (std::size_t p = 0; p < r.rgb.size() / 3; ++p) {
        if (r.albedo[3 * p] != 1.0f) continue;
        const double v =
            (static_cast<double>(r.rgb[3 * p]) + static_cast<double>(r.rgb[3 * p + 1]) +
             static_cast<double>(r.rgb[3 * p + 2])) /
            3.0;
        out.push_back(
            {v,
             {static_cast<double>(r.normal[3 * p]), static_cast<double>(r.normal[3 * p + 1]),
              static_cast<double>(r.normal[3 * p + 2])}});
    }
    return out;
}

TEST(EnvironmentRender, UniformMapIsBitIdenticalToTheConstant) {
    const Scene scene = white_sphere();
    const Spectrum c{0.7f, 0.5f, 0.3f};
    RenderOptions constant = options(8);
    constant.environment = c;
    RenderOptions mapped = options(8);
    mapped.environment_map = writable_map_of(32, 16, c);
    const RenderResult a = render(scene, constant), b = render(scene, mapped);
    EXPECT_TRUE(b.stats.environment.collapsed_uniform);
    ASSERT_EQ(a.rgb.size(), b.rgb.size());
    for (std::size_t i = 0; i < a.rgb.size(); ++i)
        ASSERT_EQ(std::bit_cast<std::uint32_t>(a.rgb[i]), std::bit_cast<std::uint32_t>(b.rgb[i]))
            << "value " << i;
    // And it is the furnace's answer: a white Lambertian under a uniform c reflects c.
    double sum = 0;
    std::size_t n = 0;
    for (std::size_t p = 0; p < a.rgb.size() / 3; ++p)
        if (a.albedo[3 * p] == 1.0f) sum += static_cast<double>(a.rgb[3 * p + 1]), ++n;
    ASSERT_GT(n, 300u);
    EXPECT_NEAR(sum / static_cast<double>(n), 0.5, 5e-3);
}

// L(theta) = a + b cos theta (theta from +Y). A facet of normal n sees the hemisphere about n,
// irradiance a pi + b (2 pi / 3) n_y, so a white Lambertian reflects a + (2/3) b n_y: linear in
// n, so a pixel's expectation is that of its mean normal (the normal AOV). The map stores the
// band average of L over each row, a + b (cos top + cos bottom) / 2; the quadrature below
// bounds what that discretisation changes (under 1e-3 at 256 rows).
TEST(EnvironmentRender, FurnaceUnderALinearSkyMatchesTheAnalyticRadiance) {
    constexpr double a = 1.0, b = 0.8;
    constexpr std::uint32_t kW = 512, kH = 256;
    auto map = writable_map_of(kW, kH);
    for (std::uint32_t y = 0; y < kH; ++y) {
        const double mean_z = 0.5 * (std::cos(pi * y / kH) + std::cos(pi * (y + 1) / kH));
        const float v = static_cast<float>(a + b * mean_z);
        for (std::uint32_t x = 0; x < kW; ++x) map->texels[std::size_t{y} * kW + x] = {v, v, v};
    }
    const EnvironmentLight light(map, 1.0f, 0.0f);
    // The discretised map's exact reflected radiance for a few normals, by a midpoint rule in
    // (phi, cos theta) fine enough (1440 x 1440) that its own error is ~1e-5.
    for (const Vec3d n : {Vec3d{0, 1, 0}, Vec3d{0, -1, 0}, Vec3d{1, 0, 0}, Vec3d{0.6, 0.8, 0}}) {
        constexpr int kQ = 1440;
        double e = 0;
        for (int i = 0; i < kQ; ++i)
            for (int j = 0; j < kQ; ++j) {
                const Vec3f w =
                    latlong_direction(2 * pi * (i + 0.5) / kQ, 1.0 - 2.0 * (j + 0.5) / kQ);
                const double cosine = dot(n, static_cast<Vec3d>(w));
                if (cosine > 0) e += static_cast<double>(light.eval(w).r) * cosine;
            }
        e *= (2 * pi / kQ) * (2.0 / kQ) / pi;
        EXPECT_NEAR(e, a + 2.0 / 3.0 * b * n.y, 1e-3)
            << "normal " << n.x << "," << n.y << "," << n.z;
    }
    RenderOptions o = options(64);
    o.environment_map = map;
    const RenderResult r = render(white_sphere(), o);
    const std::vector<SpherePixel> pixels = sphere_pixels(r);
    // Residuals against the analytic value, over all pixels and over the upper and lower
    // halves separately (a flipped up axis would give a - (2/3) b n_y: off by 0.5 there).
    for (const int part : {0, 1, -1}) {
        double sum = 0, sum2 = 0;
        int count = 0;
        for (const SpherePixel& p : pixels) {
            if (part * p.normal.y < 0.3 * std::abs(part)) continue;
            const double residual = p.value - (a + 2.0 / 3.0 * b * p.normal.y);
            sum += residual, sum2 += residual * residual, ++count;
        }
        ASSERT_GT(count, part == 0 ? 250 : 60) << "part " << part;
        const double mean = sum / count, se = std::sqrt((sum2 / count - mean * mean) / count);
        EXPECT_NEAR(mean, 0.0, 5 * se + 1e-3) << "part " << part << ", standard error " << se;
    }
}

// One bright texel, (16, 15) of 64 x 32: longitudes [90, 95.6) degrees, i.e. from +X a little
// toward +Z, just above the horizon. The sphere is lit where n . l > 0 and exactly black
// where n . l < 0 (nothing else reflects light to it). --env-rotate 180 moves the light to
// -X (the camera looks along -Z, so both sides are in view;
// EnvironmentLight.RotateTurnsTheMapAboutUp pins the rotation's handedness).
TEST(EnvironmentRender, SingleBrightTexelLightsTheSideItFaces) {
    auto map = writable_map_of(64, 32);
    map->texels[15 * 64 + 16] = {2000, 2000, 2000};
    for (const float rotate : {0.0f, 180.0f}) {
        RenderOptions o = options(16);
        o.environment_map = map;
        o.environment_rotate_deg = rotate;
        const RenderResult r = render(white_sphere(), o);
        // The texel's centre direction, turned: (x, y, z) -> (-x, y, -z) for 180 degrees.
        const Vec3d c =
            static_cast<Vec3d>(latlong_direction(2 * pi * 16.5 / 64, std::cos(pi * 15.5 / 32)));
        const Vec3d l = rotate == 0.0f ? c : Vec3d{-c.x, c.y, -c.z};
        int lit = 0, dark = 0;
        for (const SpherePixel& p : sphere_pixels(r)) {
            const double cosine = dot(p.normal, l);
            if (cosine > 0.3) {
                EXPECT_GT(p.value, 0.5) << "rotate " << rotate << ", n.l " << cosine;
                ++lit;
            } else if (cosine < -0.3) {
                EXPECT_EQ(p.value, 0.0) << "rotate " << rotate << ", n.l " << cosine;
                ++dark;
            }
        }
        EXPECT_GT(lit, 50) << "rotate " << rotate;
        EXPECT_GT(dark, 50) << "rotate " << rotate;
    }
}

}  // namespace
}  // namespace tripla
