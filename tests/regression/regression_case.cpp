#include "regression_case.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <map>
#include <stdexcept>

#include "image/box_downsample.h"
#include "image/image_metrics.h"
#include "scene/gltf_load.h"

namespace tripla::regression {

namespace {

// Thresholds: README.md, table 1 gives each metric's noise at test_spp, measured by
// `tripla_regression_refs noise --pairs 8` (8 test renders against the reference, and 8
// seed pairs). rel_mse's threshold is 1.5 x the largest of the 8 test-vs-reference values
// (rel_mse averages every pixel, so its spread over seeds is within ~10 % of its mean);
// block_rel_mse and mean_ratio, which a few blocks or pixels can dominate, get 2 x.
constexpr std::array kCases = {
    //   name          scene               camera  depth  w   h   test   ref spp
    Case{"cornell-box", "cornell-box.gltf", "", 8, 64, 64, 64, 4096, {3.4e-3, 1.1e-4, 6.1e-3}},
    Case{"furnace", "furnace.gltf", "", 8, 64, 64, 64, 4096, {1.3e-4, 2.7e-6, 3.6e-4}},
    // Direct light only (max_depth 1): with indirect light, diffuse -> smooth metal -> point
    // light paths are caustics that a unidirectional path tracer can reach only by chance,
    // and their fireflies make every metric heavy-tailed (README.md, "Why materials is
    // rendered with direct light"). Indirect light is the Cornell box's and furnace's job.
    Case{"materials", "materials.gltf", "", 1, 96, 72, 256, 16384, {1.2e-3, 1.3e-2, 4.7e-2}},
    Case{"materials-top", "materials.gltf", "top", 1, 96, 72, 256, 16384, {1.4e-3, 5.2e-3, 2.5e-2}},
    // KHR_materials_clearcoat and KHR_materials_sheen as the extensions layer them (the
    // default --shading gltf), in Blender's export of the layers scene: the Blender case
    // against Cycles cannot see a dropped layer behind the 10 % model difference, this
    // one can (regression_test.cpp, LayerBias). Direct light only, as for materials: the
    // smooth coat's caustics (floor -> coat -> point light) are fireflies at any depth > 1.
    Case{"layers", "blender/layers.glb", "", 1, 96, 72, 64, 4096, {8.4e-4, 5.9e-3, 2.2e-2}},
};

}  // namespace

std::span<const Case> cases() { return kCases; }

const Case& find_case(std::string_view name) {
    for (const Case& c : kCases)
        if (c.name == name) return c;
    throw std::invalid_argument("no regression case named " + std::string(name));
}

std::filesystem::path scene_path(const Case& c) {
    return std::filesystem::path(TRIPLA_SOURCE_DIR) / "scenes" / c.scene;
}

std::filesystem::path reference_path(const Case& c) {
    return std::filesystem::path(TRIPLA_SOURCE_DIR) / "tests" / "regression" / "refs" /
           (std::string(c.name) + ".exr");
}

const Scene& cached_scene(std::string_view file) {
    static std::map<std::string, Scene, std::less<>> cache;
    auto it = cache.find(file);
    if (it == cache.end())
        it = cache
                 .emplace(std::string(file),
                          load_gltf(std::filesystem::path(TRIPLA_SOURCE_DIR) / "scenes" / file))
                 .first;
    return it->second;
}

RenderOptions options(const Case& c, IsectKind isect, std::uint32_t spp, std::uint32_t seed) {
    RenderOptions o;
    o.isect = isect;
    o.width = c.width;
    o.height = c.height;
    o.spp = spp;
    o.seed = seed;
    o.max_depth = c.max_depth;
    o.camera = std::string(c.camera);
    return o;
}

Image rgb_image(const RenderResult& r) {
    Image image(static_cast<int>(r.width), static_cast<int>(r.height), {"R", "G", "B"});
    std::copy(r.rgb.begin(), r.rgb.end(), image.pixels.begin());
    return image;
}

Image render_case(const Case& c, IsectKind isect, std::uint32_t spp, std::uint32_t seed) {
    return render_case(c, cached_scene(c.scene), isect, spp, seed);
}

Image render_case(const Case& c, const Scene& scene, IsectKind isect, std::uint32_t spp,
                  std::uint32_t seed) {
    return rgb_image(render(scene, options(c, isect, spp, seed)));
}

Metrics compare(const Image& test, const Image& reference) {
    const ImageDiff full = compare_images(test, reference);
    const ImageDiff block =
        compare_images(box_downsample(test, kBlock), box_downsample(reference, kBlock));
    Metrics m;
    m.rel_mse = full.rel_mse;
    m.block_rel_mse = block.rel_mse;
    m.nonfinite_pixels = full.nonfinite_pixels;
    for (double ratio : full.mean_ratio)
        m.mean_ratio = std::max(m.mean_ratio, std::isfinite(ratio) ? std::abs(ratio - 1.0)
                                                                    : HUGE_VAL);
    return m;
}

std::string failures(const Metrics& m, const Thresholds& t) {
    std::string out;
    char line[160];
    const auto check = [&](const char* what, double value, double limit) {
        // Written as !(value <= limit) so that a NaN fails.
        if (!(value <= limit)) {
            std::snprintf(line, sizeof line, "%s %.3e > threshold %.3e\n", what, value, limit);
            out += line;
        }
    };
    check("rel_mse", m.rel_mse, t.rel_mse);
    check("block_rel_mse", m.block_rel_mse, t.block_rel_mse);
    check("mean_ratio", m.mean_ratio, t.mean_ratio);
    if (m.nonfinite_pixels > 0) out += std::to_string(m.nonfinite_pixels) + " non-finite pixels\n";
    return out;
}

std::string to_string(const Metrics& m) {
    char s[160];
    std::snprintf(s, sizeof s, "rel_mse %.3e block_rel_mse %.3e mean_ratio %.3e", m.rel_mse,
                  m.block_rel_mse, m.mean_ratio);
    return s;
}

}  // namespace tripla::regression
