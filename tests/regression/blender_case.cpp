#include "blender_case.h"

#include <map>
#include <stdexcept>
#include <string>

#include "scene/gltf_load.h"

namespace tripla::regression {

namespace {

// Thresholds: README.md here, table "Blender scenes", from `tripla_blender_match --seeds 8`
// (64-spp renders with seeds 100..107 against the 4096-spp Cycles reference). rel_mse gets
// 1.5 x its largest measured value, as the regression cases do. block_rel_mse and
// mean_ratio are here a systematic tripla-vs-Cycles distance (the material model), the
// same for every seed (max within 3 % of the mean), so they get 1.25 x the largest value:
// the regression cases' 2 x is for noise, which would only widen the gate here.
constexpr BlenderCase kBlenderCases[] = {
    {"product", "product.glb", "product", LightUnits::photometric, {2.7e-2, 7.0e-3, 1.01e-1}},
    {"textured", "textured.glb", "textured", LightUnits::photometric, {3.2e-2, 2.4e-2, 6.2e-2}},
    // The same scene exported in Blender's "Unitless" and "Raw" lighting modes: the same
    // Cycles scene after import, so the same reference, read with the matching units.
    {"textured-unitless", "textured-unitless.glb", "textured", LightUnits::radiometric, {3.2e-2, 2.4e-2, 6.2e-2}},
    {"textured-raw", "textured-raw.glb", "textured", LightUnits::blender_raw, {3.2e-2, 2.4e-2, 6.2e-2}},
    {"vertex-colours", "vertex-colours.glb", "vertex-colours", LightUnits::photometric, {1.15e-2, 9.0e-3, 1.24e-1}},
    {"normal-map", "normal-map.glb", "normal-map", LightUnits::photometric, {3.1e-2, 3.0e-3, 6.3e-2}},
    // Blender's glass has no KHR_materials_volume: thin-walled by the extension's rule under
    // --shading gltf, where Cycles refracts a solid sphere, hence the wide gates.
    {"glass", "glass.glb", "glass", LightUnits::photometric, {2.0, 5.1e-1, 8.7e-2}},
    // --shading cycles (scene/shading_convention.h): Cycles' diffuse and spot falloff. What
    // is left is noise (the max over seeds is up to 40 % above the mean), so these get the
    // regression cases' 1.5 x / 2 x / 2 x of the largest measured value.
    {"product-cycles", "product.glb", "product", LightUnits::photometric, {2.4e-2, 7.2e-4, 1.7e-2}, ShadingConvention::cycles},
    {"textured-cycles", "textured.glb", "textured", LightUnits::photometric, {9.0e-4, 4.0e-5, 4.6e-3}, ShadingConvention::cycles},
    {"vertex-colours-cycles", "vertex-colours.glb", "vertex-colours", LightUnits::photometric, {5.3e-4, 9.8e-5, 4.8e-3}, ShadingConvention::cycles},
    // 500 linked duplicates (one glTF mesh, 500 nodes, every seventh mirrored): traced as
    // instances of one prototype, against Cycles' own copies.
    {"duplicates-cycles", "duplicates.glb", "duplicates", LightUnits::photometric, {2.8e-3, 6.4e-5, 7.5e-3}, ShadingConvention::cycles},
    {"glass-cycles", "glass.glb", "glass", LightUnits::photometric, {1.0e-2, 2.3e-4, 5.1e-3}, ShadingConvention::cycles},
    // Except the normal map: a systematic 2.5 % in the blue (most specular) channel, the same
    // for every seed, so it gets the systematic rule. The likely cause (not isolated): the two
    // keep a mapped normal consistent with the surface differently, Cycles by bending the
    // normal, tripla by counting only directions above the geometric surface
    // (shading/normal_mapping.h), which differ at the grazing light.
    {"normal-map-cycles", "normal-map.glb", "normal-map", LightUnits::photometric, {3.6e-2, 3.9e-3, 3.3e-2}, ShadingConvention::cycles},
    // KHR_materials_clearcoat (a glossy coat, a striped clearcoatTexture) and
    // KHR_materials_sheen (Blender writes its Velvet BSDF as sheen). Under --shading gltf the
    // extensions' layers are not Cycles' (a coat 4 x stronger that dims the base, Charlie
    // sheen for Velvet): a model difference with heavy-tailed caustics from the coat (the
    // block metric's max is 2 x its mean), so block_rel_mse gets the noise rule's 2 x, the
    // rest the systematic rule. A dropped layer is regression_case.cpp's "layers" job.
    {"layers", "layers.glb", "layers", LightUnits::photometric, {1.65e-1, 3.2e-1, 1.2e-1}},
    // --shading cycles, with the base's GGX masked as Cycles' (separable Smith): rel_mse and
    // mean_ratio the same for every seed (max within 16 % of the mean), so the systematic
    // rule; block_rel_mse's max is 48 % above its mean, so the noise rule (2 x). The glTF
    // model's height-correlated masking (the low sun grazing the cube's top face, +5-8 %)
    // is 4.7e-4 in block_rel_mse and fails it.
    {"layers-cycles", "layers.glb", "layers", LightUnits::photometric, {2.1e-3, 3.3e-4, 5.5e-3}, ShadingConvention::cycles},
};

}  // namespace

std::span<const BlenderCase> blender_cases() { return kBlenderCases; }

const BlenderCase& find_blender_case(std::string_view name) {
    for (const BlenderCase& c : kBlenderCases)
        if (c.name == name) return c;
    throw std::invalid_argument("no Blender case named " + std::string(name));
}

std::filesystem::path blender_scene_path(const BlenderCase& c) {
    return std::filesystem::path(TRIPLA_SOURCE_DIR) / "scenes" / "blender" / c.glb;
}

std::filesystem::path blender_reference_path(const BlenderCase& c) {
    return std::filesystem::path(TRIPLA_SOURCE_DIR) / "tests" / "regression" / "refs" / "blender" /
           (std::string(c.reference) + ".exr");
}

const Scene& blender_scene(const BlenderCase& c) {
    static std::map<std::string, Scene, std::less<>> cache;
    auto it = cache.find(c.name);
    if (it == cache.end()) {
        LoadOptions o;
        o.light_units = c.light_units;
        o.shading = c.shading;
        o.instancing = Instancing::automatic;  // as `tripla` loads it (--instancing auto)
        it = cache.emplace(std::string(c.name), load_gltf(blender_scene_path(c), o)).first;
    }
    return it->second;
}

Image render_blender(const Scene& scene, IsectKind isect, std::uint32_t spp, std::uint32_t seed) {
    RenderOptions o;
    o.isect = isect;
    o.width = kBlenderWidth;
    o.height = kBlenderHeight;
    o.spp = spp;
    o.seed = seed;
    o.max_depth = kBlenderMaxDepth;
    return rgb_image(render(scene, o));
}

}  // namespace tripla::regression
