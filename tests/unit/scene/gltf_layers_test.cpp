// The loader's KHR_materials_clearcoat and KHR_materials_sheen: every factor and texture
// (with its uv set, transform and colour space), the defaults, what a factor of 0 keeps,
// tangents for a clearcoat normal map, clamping, and no "not implemented" warning.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "gltf_test_util.h"
#include "image/exr_io.h"
#include "image/image.h"

namespace tripla::layers_loader_test {
namespace {

using nlohmann::json;
using test::kSquare;
using test::TestGltf;

// The unit square with NORMAL +z and TEXCOORD_0 and _1, one PNG image and `textures`
// glTF textures on it; material 0 has `extensions`.
TestGltf layered_square(json extensions, int textures = 5) {
    TestGltf g;
    const int pos = g.positions(kSquare);
    const std::vector<float> n = {0, 0, 1, 0, 0, 1, 0, 0, 1, 0, 0, 1};
    const int nrm = g.accessor(g.view(n.data(), n.size() * 4), 5126, 4, "VEC3");
    const std::vector<float> uv = {0, 1, 1, 1, 1, 0, 0, 0};
    const int tex0 = g.accessor(g.view(uv.data(), uv.size() * 4), 5126, 4, "VEC2");
    const int tex1 = g.accessor(g.view(uv.data(), uv.size() * 4), 5126, 4, "VEC2");
    const int idx = g.indices({0, 1, 2, 0, 2, 3});
    Image img(2, 2, {"R", "G", "B"});
    for (float& v : img.pixels) v = 0.5f;
    const std::vector<unsigned char> png = encode_png_preview("layer.png", img);
    g.doc["images"] = {{{"bufferView", g.view(png.data(), png.size())}, {"mimeType", "image/png"}}};
    g.doc["textures"] = json::array();
    for (int t = 0; t < textures; ++t) g.doc["textures"].push_back({{"source", 0}});
    g.doc["materials"] = json::array({json{{"extensions", extensions}}});
    json used = json::array();
    for (const auto& [k, v] : extensions.items()) used.push_back(k);
    g.doc["extensionsUsed"] = used;
    g.root({{"mesh", g.mesh(json{{"attributes", {{"POSITION", pos}, {"NORMAL", nrm}, {"TEXCOORD_0", tex0},
                                                  {"TEXCOORD_1", tex1}}},
                                 {"indices", idx},
                                 {"material", 0}})}});
    return g;
}

json offset_transform(double u) { return {{"KHR_texture_transform", {{"offset", {u, 0}}}}}; }

TEST(LoadGltfLayers, ClearcoatFactorsAndTextures) {
    TestGltf g = layered_square(
        {{"KHR_materials_clearcoat",
          {{"clearcoatFactor", 0.8},
           {"clearcoatTexture", {{"index", 0}, {"extensions", offset_transform(0.25)}}},
           {"clearcoatRoughnessFactor", 0.3},
           {"clearcoatRoughnessTexture", {{"index", 1}, {"texCoord", 1}}},
           {"clearcoatNormalTexture", {{"index", 2}, {"scale", 0.5}, {"extensions", offset_transform(0.5)}}}}}});
    g.doc["extensionsUsed"].push_back("KHR_texture_transform");
    const Scene s = g.load();
    EXPECT_TRUE(s.warnings.empty()) << s.warnings[0];
    const Material& m = s.materials[0];
    EXPECT_EQ(m.clearcoat, 0.8f);
    EXPECT_TRUE(m.has_clearcoat());
    EXPECT_EQ(m.clearcoat_roughness, 0.3f);
    ASSERT_GE(m.clearcoat_texture, 0);
    ASSERT_GE(m.clearcoat_roughness_texture, 0);
    ASSERT_GE(m.clearcoat_normal_texture, 0);
    // All three are linear (the extension), so they share the image's one linear decode.
    for (std::int32_t t : {m.clearcoat_texture, m.clearcoat_roughness_texture, m.clearcoat_normal_texture})
        EXPECT_FALSE(s.textures[static_cast<std::size_t>(t)].srgb);
    EXPECT_EQ(m.clearcoat_mapping.apply({0, 0}).u, 0.25f);
    EXPECT_EQ(m.clearcoat_roughness_mapping.uv_set, 1u);
    EXPECT_EQ(m.clearcoat_normal_scale, 0.5f);
    EXPECT_EQ(m.clearcoat_normal_mapping.apply({0, 0}).u, 0.5f);
    // The clearcoat normal map needs tangents, made on its uv set (no base normal map).
    EXPECT_EQ(s.vertex_tangent.size(), s.vertex_normal.size());
    EXPECT_EQ(m.tangent_mapping().apply({0, 0}).u, 0.5f);
    EXPECT_EQ(s.extra_uv_sets[0].size(), 4u);  // TEXCOORD_1 stored for the roughness texture
}

TEST(LoadGltfLayers, SheenFactorsAndTextures) {
    const Scene s = layered_square({{"KHR_materials_sheen",
                                     {{"sheenColorFactor", {0.9, 0.5, 0.25}},
                                      {"sheenColorTexture", {{"index", 3}}},
                                      {"sheenRoughnessFactor", 0.4},
                                      {"sheenRoughnessTexture", {{"index", 4}, {"texCoord", 1}}}}}})
                        .load();
    EXPECT_TRUE(s.warnings.empty()) << s.warnings[0];
    const Material& m = s.materials[0];
    EXPECT_EQ(m.sheen_color, (Vec3f{0.9f, 0.5f, 0.25f}));
    EXPECT_TRUE(m.has_sheen());
    EXPECT_EQ(m.sheen_roughness, 0.4f);
    ASSERT_GE(m.sheen_color_texture, 0);
    ASSERT_GE(m.sheen_roughness_texture, 0);
    EXPECT_TRUE(s.textures[static_cast<std::size_t>(m.sheen_color_texture)].srgb);  // "sRGB transfer function"
    EXPECT_FALSE(s.textures[static_cast<std::size_t>(m.sheen_roughness_texture)].srgb);
    EXPECT_EQ(m.sheen_roughness_mapping.uv_set, 1u);
    EXPECT_TRUE(s.vertex_tangent.empty());
}

TEST(LoadGltfLayers, DefaultsDisableBothLayers) {
    // clearcoatFactor and sheenColorFactor default to 0, which disables the layer; its
    // textures are then not read (they only multiply the factor).
    const Scene s = layered_square({{"KHR_materials_clearcoat",
                                     {{"clearcoatTexture", {{"index", 0}}},
                                      {"clearcoatNormalTexture", {{"index", 2}}}}},
                                    {"KHR_materials_sheen", {{"sheenColorTexture", {{"index", 3}}}}}})
                        .load();
    EXPECT_TRUE(s.warnings.empty()) << s.warnings[0];
    const Material& m = s.materials[0];
    EXPECT_FALSE(m.has_clearcoat());
    EXPECT_FALSE(m.has_sheen());
    EXPECT_EQ(m.clearcoat_roughness, 0.0f);
    EXPECT_EQ(m.sheen_roughness, 0.0f);
    EXPECT_EQ(m.clearcoat_texture, -1);
    EXPECT_EQ(m.clearcoat_normal_texture, -1);
    EXPECT_EQ(m.sheen_color_texture, -1);
    EXPECT_TRUE(s.vertex_tangent.empty());
    EXPECT_TRUE(s.textures.empty());
}

TEST(LoadGltfLayers, OutOfRangeFactorsAreClampedWithAWarning) {
    const Scene s = layered_square({{"KHR_materials_clearcoat", {{"clearcoatFactor", 1.5}, {"clearcoatRoughnessFactor", -1}}},
                                    {"KHR_materials_sheen", {{"sheenColorFactor", {2, 0.5, -1}}, {"sheenRoughnessFactor", 3}}}})
                        .load();
    const Material& m = s.materials[0];
    EXPECT_EQ(m.clearcoat, 1.0f);
    EXPECT_EQ(m.clearcoat_roughness, 0.0f);
    EXPECT_EQ(m.sheen_color, (Vec3f{1, 0.5f, 0}));
    EXPECT_EQ(m.sheen_roughness, 1.0f);
    EXPECT_GE(s.warnings.size(), 4u);
    for (const std::string& w : s.warnings) EXPECT_NE(w.find("clamped"), std::string::npos) << w;
}

TEST(LoadGltfLayers, BadFieldsAreOneLineErrors) {
    EXPECT_EQ(layered_square({{"KHR_materials_sheen", {{"sheenColorFactor", {1, 1}}}}}).error(),
              "test.gltf: material 0 KHR_materials_sheen: sheenColorFactor must be 3 numbers");
    EXPECT_EQ(layered_square({{"KHR_materials_clearcoat", {{"clearcoatFactor", 1}, {"clearcoatTexture", {{"index", 9}}}}}})
                  .error(),
              "test.gltf: material 0 KHR_materials_clearcoat clearcoatTexture refers to texture 9, but the file has 5 "
              "textures");
}

TEST(LoadGltfLayers, BothAreSupportedExtensions) {
    // Required is accepted, and used gives no "not implemented" warning.
    TestGltf g = layered_square({{"KHR_materials_clearcoat", {{"clearcoatFactor", 1}}},
                                 {"KHR_materials_sheen", {{"sheenColorFactor", {1, 1, 1}}}}});
    g.doc["extensionsRequired"] = {"KHR_materials_clearcoat", "KHR_materials_sheen"};
    const Scene s = g.load();
    EXPECT_TRUE(s.warnings.empty()) << s.warnings[0];
    EXPECT_TRUE(s.materials[0].has_clearcoat());
    EXPECT_TRUE(s.materials[0].has_sheen());
}

TEST(LoadGltfLayers, CyclesShadingSelectsCyclesLayers) {
    LoadOptions o;
    o.shading = ShadingConvention::cycles;
    const TestGltf g = layered_square({{"KHR_materials_clearcoat", {{"clearcoatFactor", 1}}}});
    EXPECT_EQ(g.load(o).materials[0].layer_model, LayerModel::cycles);
    EXPECT_EQ(g.load().materials[0].layer_model, LayerModel::gltf);
}

}  // namespace
}  // namespace tripla::layers_loader_test
