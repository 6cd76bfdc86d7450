#pragma once
/// Scenes exported by Blender 3.4's glTF exporter (scenes/blender, made by
/// tools/blender_scenes/make_scenes.py) and their Cycles references
/// (refs/blender/<name>.exr, Cycles 3.4 rendering the same .glb re-imported by Blender's
/// importer). What differs between tripla and Cycles is mostly the material model (Cycles'
/// Principled BSDF is not glTF's Appendix B BRDF) and the spot falloff, so the thresholds
/// are the measured tripla-vs-Cycles distance plus noise (README.md here, "Blender scenes"),
/// not seed-to-seed noise alone; what they must catch is a unit error (683x), a texture on
/// the wrong uv set or without its transform, and lost vertex colours
/// (blender_test.cpp, BlenderBias). The comparison is regression_case.h's.
#include <cstdint>
#include <filesystem>
#include <span>
#include <string_view>

#include "regression_case.h"
#include "scene/light_units.h"

namespace tripla::regression {

struct BlenderCase {
    std::string_view name;       ///< the test's name
    std::string_view glb;        ///< file in scenes/blender
    std::string_view reference;  ///< refs/blender/<reference>.exr
    LightUnits light_units = LightUnits::photometric;
    Thresholds thresholds;
    /// --shading: glTF's BRDF and spot falloff, or Cycles' (scene/shading_convention.h).
    ShadingConvention shading = ShadingConvention::gltf;
};

/// Cycles' max_bounces 4 (make_scenes.py): direct light plus 4 bounces is tripla's
/// max_depth 5 (render_options.h counts path vertices after the camera).
inline constexpr std::uint32_t kBlenderMaxDepth = 5;
inline constexpr std::uint32_t kBlenderWidth = 128, kBlenderHeight = 96;
inline constexpr std::uint32_t kBlenderTestSpp = 64;

std::span<const BlenderCase> blender_cases();
const BlenderCase& find_blender_case(std::string_view name);

std::filesystem::path blender_scene_path(const BlenderCase& c);
std::filesystem::path blender_reference_path(const BlenderCase& c);

/// Loads the case's .glb with its light units and shading, instancing shared meshes as
/// `tripla` does (once per process; not thread safe).
const Scene& blender_scene(const BlenderCase& c);

/// Renders `scene` as the case's test does: the file's camera, kBlenderWidth x height,
/// kBlenderMaxDepth, `spp`, `seed`, `isect`.
Image render_blender(const Scene& scene, IsectKind isect, std::uint32_t spp, std::uint32_t seed);

}  // namespace tripla::regression
