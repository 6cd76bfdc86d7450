// Blender 3.4's glTF exports (scenes/blender) rendered by tripla against Cycles rendering
// the same files (refs/blender), and the proof that the comparison catches the errors it
// guards against: the 683x unit error, a texture without its KHR_texture_transform or on the wrong
// uv set, lost vertex colours, an ignored normal map, thin-walled Blender glass and a dropped
// clearcoat or sheen layer. Numbers and commands: README.md here, "Blender scenes".
#include <gtest/gtest.h>

#include <cstdio>
#include <ostream>
#include <string>
#include <utility>
#include <vector>

#include "blender_case.h"
#include "image/exr_io.h"

namespace tripla::regression {
namespace {

Image blender_reference(const BlenderCase& c) {
    const Image ref = read_exr(blender_reference_path(c)).image;
    EXPECT_EQ(ref.width, static_cast<int>(kBlenderWidth)) << "regenerate with tools/blender_scenes/make_scenes.sh";
    EXPECT_EQ(ref.height, static_cast<int>(kBlenderHeight));
    EXPECT_EQ(ref.channels, (std::vector<std::string>{"R", "G", "B"}));
    return ref;
}

class BlenderScenes : public ::testing::TestWithParam<const BlenderCase*> {};

TEST_P(BlenderScenes, MatchCycles) {
    const BlenderCase& c = *GetParam();
    const Metrics m = compare(render_blender(blender_scene(c), IsectKind{}, kBlenderTestSpp, kTestSeed),
                              blender_reference(c));
    EXPECT_EQ(failures(m, c.thresholds), "") << to_string(m);
}

std::vector<const BlenderCase*> all_cases() {
    std::vector<const BlenderCase*> out;
    for (const BlenderCase& c : blender_cases()) out.push_back(&c);
    return out;
}

INSTANTIATE_TEST_SUITE_P(Exports, BlenderScenes, ::testing::ValuesIn(all_cases()),
                         [](const ::testing::TestParamInfo<const BlenderCase*>& param_info) {
                             std::string n(param_info.param->name);
                             for (char& ch : n)
                                 if (ch == '-') ch = '_';
                             return n;
                         });

// An edited copy of a case's scene must fail the case's thresholds.
void expect_fails(const BlenderCase& c, const Scene& edited, const char* what) {
    const Metrics m =
        compare(render_blender(edited, IsectKind{}, kBlenderTestSpp, kTestSeed), blender_reference(c));
    std::printf("%s: %s\n", what, to_string(m).c_str());  // README.md here, "Blender scenes"
    EXPECT_NE(failures(m, c.thresholds), "") << what << " passed: " << to_string(m);
}

// Applies `edit` to every material; true when it changed one (it returns whether it did).
template <class Edit>
bool edit_materials(Scene& s, Edit edit) {
    bool edited = false;
    for (Material& m : s.materials) edited = edit(m) || edited;
    return edited;
}

TEST(BlenderBias, LightsReadAsRadiometricFail) {
    // The error this guards against: candela used as W/sr, 683 x too bright.
    const BlenderCase& c = find_blender_case("product");
    Scene s = blender_scene(c);
    for (PunctualLight& l : s.lights) l.intensity = static_cast<float>(l.file_intensity);
    expect_fails(c, s, "683 x brighter lights");
}

TEST(BlenderBias, TextureWithoutItsTransformFails) {
    const BlenderCase& c = find_blender_case("textured");
    Scene s = blender_scene(c);
    ASSERT_TRUE(edit_materials(s, [](Material& m) {
        if (m.base_color_texture < 0 || m.base_color_mapping.identity) return false;
        m.base_color_mapping = TextureMapping{};
        return true;
    })) << "the textured scene has no KHR_texture_transform";
    expect_fails(c, s, "KHR_texture_transform ignored");
}

TEST(BlenderBias, TextureOnTheFirstUvSetFails) {
    const BlenderCase& c = find_blender_case("vertex-colours");
    Scene s = blender_scene(c);
    ASSERT_FALSE(s.extra_uv_sets.empty()) << "the scene stores no TEXCOORD_1";
    ASSERT_TRUE(edit_materials(s, [](Material& m) {
        if (m.base_color_texture < 0 || m.base_color_mapping.uv_set != 1) return false;
        m.base_color_mapping.uv_set = 0;
        return true;
    }));
    // The file's TEXCOORD_0 is not stored (no texture reads it); make_scenes.py wrote
    // TEXCOORD_1 = 2 x TEXCOORD_0 with u and v swapped, and the checker is symmetric in u
    // and v, so TEXCOORD_1 / 2 reads what TEXCOORD_0 would.
    s.vertex_uv = s.extra_uv_sets[0];
    for (TexCoord& t : s.vertex_uv) t = {0.5f * t.u, 0.5f * t.v};
    expect_fails(c, s, "texture read from another uv set");
}

TEST(BlenderBias, LostVertexColoursFail) {
    const BlenderCase& c = find_blender_case("vertex-colours");
    Scene s = blender_scene(c);
    ASSERT_FALSE(s.vertex_color.empty()) << "the scene has no COLOR_0";
    s.vertex_color.clear();
    expect_fails(c, s, "COLOR_0 ignored");
}

// Under --shading cycles the gates are noise-sized, so a few per cent of bias fails, where
// the glTF cases' gates must admit the 5-10 % model difference.
TEST(BlenderBias, CyclesCasesCatchThreePercentBrighterLights) {
    for (const char* name : {"product-cycles", "textured-cycles", "vertex-colours-cycles", "glass-cycles",
                             "duplicates-cycles", "layers-cycles"}) {
        const BlenderCase& c = find_blender_case(name);
        Scene s = blender_scene(c);
        for (PunctualLight& l : s.lights) l.intensity *= 1.03f;
        expect_fails(c, s, name);
    }
}

TEST(BlenderInstancing, LinkedDuplicatesAreInstancedNotCopied) {
    const Scene& s = blender_scene(find_blender_case("duplicates-cycles"));
    ASSERT_EQ(s.prototypes.size(), 1u);
    EXPECT_EQ(s.instances.size(), 500u);
    EXPECT_EQ(world_triangle_count(s), 2u);  // the floor; the icosahedron's 20 are stored once
    EXPECT_EQ(s.triangles.size(), 22u);
}

TEST(BlenderBias, IgnoredNormalMapFails) {
    // The error this guards against: the normal texture dropped, geometric shading normals.
    const BlenderCase& c = find_blender_case("normal-map-cycles");
    Scene s = blender_scene(c);
    ASSERT_TRUE(edit_materials(s, [](Material& m) { return std::exchange(m.normal_texture, -1) >= 0; }))
        << "the normal-map scene has no normal texture";
    expect_fails(c, s, "normal map ignored");
}

TEST(BlenderBias, ThinWalledGlassFails) {
    // Blender's glass (no KHR_materials_volume) read by the extension's rule, thin-walled,
    // where Cycles refracts it as a solid.
    const BlenderCase& c = find_blender_case("glass-cycles");
    Scene s = blender_scene(c);
    ASSERT_TRUE(edit_materials(s, [](Material& m) {
        if (!m.has_transmission()) return false;
        m.thickness = 0;
        return true;
    })) << "the glass scene has no transmitting material";
    expect_fails(c, s, "glass thin-walled");
}

// The layers scene without one of its layers under --shading cycles, whose gates are
// Cycles-sized (the glTF-shaded layers are regression_test.cpp's LayerBias).
TEST(BlenderBias, DroppedClearcoatFails) {
    for (const char* name : {"layers-cycles"}) {
        const BlenderCase& c = find_blender_case(name);
        Scene s = blender_scene(c);
        ASSERT_TRUE(edit_materials(s, [](Material& m) { return std::exchange(m.clearcoat, 0.0f) > 0; }))
            << "the layers scene has no clearcoat";
        expect_fails(c, s, (std::string(name) + " without clearcoat").c_str());
    }
}

TEST(BlenderBias, DroppedSheenFails) {
    for (const char* name : {"layers-cycles"}) {
        const BlenderCase& c = find_blender_case(name);
        Scene s = blender_scene(c);
        ASSERT_TRUE(edit_materials(s, [](Material& m) { return std::exchange(m.sheen_color, Vec3f{0, 0, 0}).x > 0; }))
            << "the layers scene has no sheen";
        expect_fails(c, s, (std::string(name) + " without sheen").c_str());
    }
}

TEST(BlenderBias, LayersCyclesCatchesGltfLayers) {
    // The spec's layering (the coat dims the base and reflects 4 x more; Charlie sheen with
    // albedo scaling) where Cycles adds its Principled v1 coat and a Velvet BSDF.
    const BlenderCase& c = find_blender_case("layers-cycles");
    Scene s = blender_scene(c);
    for (Material& m : s.materials) m.layer_model = LayerModel::gltf;
    expect_fails(c, s, "layers-cycles with the glTF layers");
}

TEST(BlenderBias, CyclesCasesCatchGltfShading) {
    // The same files shaded by glTF's model: what --shading cycles changes is measurable.
    const BlenderCase& c = find_blender_case("textured-cycles");
    expect_fails(c, blender_scene(find_blender_case("textured")), "textured with --shading gltf");
}

}  // namespace
}  // namespace tripla::regression
