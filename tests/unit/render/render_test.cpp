// Whole renders of the project's scenes at low resolution: determinism across thread counts,
// the furnace scene's analytic radiance, and agreement of the two records.
#include "render/render.h"
#include "small_render.h"

#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <map>
#include <string>

#include "scene/gltf_load.h"

namespace tripla {
namespace {

const Scene& scene(const char* name) {
    static std::map<std::string, Scene> cache;
    auto it = cache.find(name);
    if (it == cache.end())
        it = cache.emplace(name, load_gltf(std::string(TRIPLA_SOURCE_DIR "/scenes/") + name)).first;
    return it->second;
}

RenderOptions small(std::uint32_t spp, std::uint32_t threads) {
    return test::small_render(48, 36, spp, threads, 7);
}

TEST(Render, SameImageForAnyThreadCount) {
    // materials.gltf and many-lights.gltf pick their lights with the light BVH.
    for (const char* name : {"cornell-box.gltf", "materials.gltf", "normal-glass.gltf", "many-lights.gltf"}) {
        const RenderResult one = render(scene(name), small(4, 1));
        const RenderResult two = render(scene(name), small(4, 2));
        ASSERT_EQ(one.rgb.size(), two.rgb.size());
        for (std::size_t i = 0; i < one.rgb.size(); ++i)
            ASSERT_EQ(std::bit_cast<std::uint32_t>(one.rgb[i]), std::bit_cast<std::uint32_t>(two.rgb[i]))
                << name << " value " << i;
    }
}

TEST(Render, SeedChangesTheNoiseOnly) {
    RenderOptions a = small(4, 2), b = small(4, 2);
    b.seed = 8;
    const RenderResult ra = render(scene("cornell-box.gltf"), a);
    const RenderResult rb = render(scene("cornell-box.gltf"), b);
    std::size_t differ = 0;
    double sum = 0, sum2 = 0;
    for (std::size_t i = 0; i < ra.rgb.size(); ++i) {
        differ += ra.rgb[i] != rb.rgb[i];
        const double d = static_cast<double>(ra.rgb[i]) - static_cast<double>(rb.rgb[i]);
        sum += d, sum2 += d * d;
    }
    EXPECT_GT(differ, ra.rgb.size() / 2);
    // Same expectation: the mean difference is within 5 standard errors of 0 (the pixels'
    // differences are independent: different seeds give unrelated sample streams).
    const double n = static_cast<double>(ra.rgb.size());
    const double mean = sum / n, standard_error = std::sqrt((sum2 / n - mean * mean) / n);
    EXPECT_LT(std::abs(mean), 5 * standard_error) << "standard error " << standard_error;
}

// scenes/README.md, furnace: an inward-facing emitter of radiance 1 around a Lambertian
// sphere of albedo 0.5 that sees only the emitter, so every pixel has radiance exactly 1
// (emitter) or exactly 0.5 (sphere) in expectation; pixels straddling the silhouette mix
// the two.
TEST(Render, FurnaceMatchesItsAnalyticRadiance) {
    RenderOptions o = small(64, 2);
    o.width = o.height = 32;
    o.aovs.albedo = true;
    const RenderResult r = render(scene("furnace.gltf"), o);
    double sphere_sum = 0, sphere_sum2 = 0;
    int sphere_pixels = 0, emitter_pixels = 0;
    for (std::size_t p = 0; p < r.rgb.size() / 3; ++p) {
        const double albedo = static_cast<double>(r.albedo[3 * p]);
        const double v = static_cast<double>(r.rgb[3 * p] + r.rgb[3 * p + 1] + r.rgb[3 * p + 2]) / 3.0;
        if (albedo == 0.5) {  // every sample of the pixel hit the sphere
            sphere_sum += v, sphere_sum2 += v * v, ++sphere_pixels;
        } else if (albedo == 0.0) {  // every sample hit the emitter: exact
            EXPECT_FLOAT_EQ(r.rgb[3 * p], 1.0f) << "pixel " << p;
            ++emitter_pixels;
        }
    }
    ASSERT_GT(sphere_pixels, 50);
    ASSERT_GT(emitter_pixels, 200);
    const double mean = sphere_sum / sphere_pixels;
    const double var = sphere_sum2 / sphere_pixels - mean * mean;
    const double standard_error = std::sqrt(var / sphere_pixels);
    // 5 standard errors, plus the bias of the tessellated emitter (none: it encloses the
    // sphere completely, so the sphere sees radiance 1 in every direction).
    EXPECT_NEAR(mean, 0.5, 5 * standard_error + 1e-3) << "standard error " << standard_error;
}

// Every shipped record (the registry's, isect_kinds()) renders the Cornell box within noise
// of the default record: the same hits up to rounding near edges (the robust records accept
// a superset of the plain test's hits there; the local ones round differently), and the
// report names the record.
TEST(Render, EveryRecordAgreesWithTheDefaultWithinNoise) {
    RenderOptions o = small(16, 2);
    const RenderResult reference = render(scene("cornell-box.gltf"), o);
    double a = 0;
    for (float v : reference.rgb) a += static_cast<double>(v);
    EXPECT_EQ(reference.stats.isect, isect_name(IsectKind{}));
    std::size_t others = 0;
    for (const IsectKind k : isect_kinds()) {
        if (k == IsectKind{}) continue;
        o.isect = k;
        const RenderResult other = render(scene("cornell-box.gltf"), o);
        double b = 0;
        for (float v : other.rgb) b += static_cast<double>(v);
        EXPECT_NEAR(b / a, 1.0, 0.01) << isect_name(k);
        EXPECT_EQ(other.stats.isect, isect_name(k));
        ++others;
    }
    EXPECT_GE(others, 1u);
}

TEST(Render, HighQualityBvhTracesTheSameScene) {
    // --bvh-quality high (spatial splits) changes the tree, not the surfaces: every ray finds
    // the same hit unless it ties on a shared edge, so nearly every value is the same bits.
    for (const char* name : {"materials.gltf", "instanced.gltf"}) {
        RenderOptions o = small(4, 2);
        const RenderResult fast = render(scene(name), o);
        o.bvh_quality = BvhQuality::high;
        const RenderResult high = render(scene(name), o);
        EXPECT_EQ(fast.stats.bvh_spatial_splits, 0u);
        EXPECT_GT(high.stats.bvh_spatial_splits, 0u) << name;
        ASSERT_EQ(fast.rgb.size(), high.rgb.size());
        std::size_t same = 0;
        double a = 0, b = 0;
        for (std::size_t i = 0; i < fast.rgb.size(); ++i) {
            same += std::bit_cast<std::uint32_t>(fast.rgb[i]) == std::bit_cast<std::uint32_t>(high.rgb[i]);
            a += static_cast<double>(fast.rgb[i]);
            b += static_cast<double>(high.rgb[i]);
        }
        EXPECT_GE(same, fast.rgb.size() * 99 / 100) << name;
        EXPECT_NEAR(b / a, 1.0, 0.005) << name;
    }
}

}  // namespace
}  // namespace tripla
