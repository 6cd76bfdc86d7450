// The loader's normal maps (normalTexture, TANGENT, MikkTSpace when absent) and
// KHR_materials_transmission / ior / volume: values, what the scene stores, and the bad-input
// rules (wrong types and values are one-line SceneErrors naming the field).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "gltf_test_util.h"
#include "image/exr_io.h"
#include "image/image.h"

namespace tripla {
namespace {

using nlohmann::json;
using test::kSquare;
using test::TestGltf;

std::vector<unsigned char> flat_normal_png() {
    Image img(2, 2, {"R", "G", "B"});
    for (float& v : img.pixels) v = 0.5f;
    return encode_png_preview("normal.png", img);
}

// The unit square with NORMAL +z and upright glTF uvs, material 0 with a normal map; the
// document's image is a PNG in the buffer. `extra` attributes are added to the primitive.
TestGltf normal_mapped_square(json material_extra = json::object(), json extra_attributes = json::object()) {
    TestGltf g;
    const int pos = g.positions(kSquare);
    const std::vector<float> n = {0, 0, 1, 0, 0, 1, 0, 0, 1, 0, 0, 1};
    const int nrm = g.accessor(g.view(n.data(), n.size() * 4), 5126, 4, "VEC3");
    const std::vector<float> uv = {0, 1, 1, 1, 1, 0, 0, 0};
    const int tex = g.accessor(g.view(uv.data(), uv.size() * 4), 5126, 4, "VEC2");
    json attributes = {{"POSITION", pos}, {"NORMAL", nrm}, {"TEXCOORD_0", tex}};
    for (const auto& [k, v] : extra_attributes.items()) attributes[k] = v;
    const int idx = g.indices({0, 1, 2, 0, 2, 3});
    const std::vector<unsigned char> png = flat_normal_png();
    g.doc["images"] = {{{"bufferView", g.view(png.data(), png.size())}, {"mimeType", "image/png"}}};
    g.doc["textures"] = {{{"source", 0}}};
    json material = {{"normalTexture", {{"index", 0}, {"scale", 0.5}}}};
    for (const auto& [k, v] : material_extra.items()) material[k] = v;
    // json::array, not {material}: a braced list of one json is a copy under clang 14 and a
    // one-element array under GCC 12 (checked with both on `d["x"] = {m}`), and the
    // materials must be an array on both.
    g.doc["materials"] = json::array({material});
    g.root({{"mesh", g.mesh(json{{"attributes", attributes}, {"indices", idx}, {"material", 0}})}});
    return g;
}

TEST(LoadGltfNormalMap, NormalTextureAndScaleWithMikkTSpaceTangents) {
    const Scene s = normal_mapped_square().load();
    ASSERT_EQ(s.materials.size(), 1u);
    EXPECT_EQ(s.materials[0].normal_texture, 0);
    EXPECT_EQ(s.materials[0].normal_scale, 0.5f);
    EXPECT_FALSE(s.textures[0].srgb);  // a normal map is data, read linearly
    ASSERT_EQ(s.vertex_tangent.size(), s.vertex_normal.size());
    ASSERT_EQ(s.vertex_tangent.size(), 4u);  // no seam: no vertex was split
    for (const VertexTangent& t : s.vertex_tangent) EXPECT_EQ(t, (VertexTangent{{1, 0, 0}, 1}));
    EXPECT_TRUE(s.warnings.empty()) << s.warnings[0];
}

TEST(LoadGltfNormalMap, TangentAttributeIsUsedAndMirroredWithTheNode) {
    TestGltf g;
    const std::vector<float> t = {0, 1, 0, -1, 0, 1, 0, -1, 0, 1, 0, -1, 0, 1, 0, -1};
    {
        TestGltf probe = normal_mapped_square();
        g = probe;
    }
    const int tan = g.accessor(g.view(t.data(), t.size() * 4), 5126, 4, "VEC4");
    g.doc["meshes"][0]["primitives"][0]["attributes"]["TANGENT"] = tan;
    const Scene plain = g.load();
    for (const VertexTangent& v : plain.vertex_tangent) EXPECT_EQ(v, (VertexTangent{{0, 1, 0}, -1}));
    // A mirroring node (scale -1 in x) flips the handedness; y is unchanged.
    g.doc["nodes"][0]["scale"] = {-1, 1, 1};
    const Scene mirrored = g.load();
    for (const VertexTangent& v : mirrored.vertex_tangent) EXPECT_EQ(v, (VertexTangent{{0, 1, 0}, 1}));
}

// Two squares sharing the edge x = 0 with the same uvs on it; the left one mirrors u, so the
// two shared vertices get two tangents each and are stored twice. `extra_attributes` are
// added to the primitive and `material_extra` to its material.
const std::vector<std::uint16_t> kMirrorSeamIndices = {0, 1, 2, 0, 2, 3, 1, 4, 5, 1, 5, 2};
TestGltf mirror_seam_squares(json extra_attributes = json::object(), json material_extra = json::object()) {
    TestGltf g;
    const std::vector<float> p = {-1, 0, 0, 0, 0, 0, 0, 1, 0, -1, 1, 0, 1, 0, 0, 1, 1, 0};
    const std::vector<float> n(18, 0);
    std::vector<float> nz = n;
    for (int i = 0; i < 6; ++i) nz[3 * i + 2] = 1;
    const std::vector<float> uv = {1, 1, 0, 1, 0, 0, 1, 0, 1, 1, 1, 0};
    const int pos = g.positions(p);
    const int nrm = g.accessor(g.view(nz.data(), nz.size() * 4), 5126, 6, "VEC3");
    const int tex = g.accessor(g.view(uv.data(), uv.size() * 4), 5126, 6, "VEC2");
    const int idx = g.indices(kMirrorSeamIndices);
    const std::vector<unsigned char> png = flat_normal_png();
    g.doc["images"] = {{{"bufferView", g.view(png.data(), png.size())}, {"mimeType", "image/png"}}};
    g.doc["textures"] = {{{"source", 0}}};
    json material = {{"normalTexture", {{"index", 0}}}};
    for (const auto& [k, v] : material_extra.items()) material[k] = v;
    g.doc["materials"] = json::array({material});
    json attributes = {{"POSITION", pos}, {"NORMAL", nrm}, {"TEXCOORD_0", tex}};
    for (const auto& [k, v] : extra_attributes.items()) attributes[k] = v;
    g.root({{"mesh", g.mesh(json{{"attributes", attributes}, {"indices", idx}, {"material", 0}})}});
    return g;
}

TEST(LoadGltfNormalMap, MirrorSeamSplitsSharedVertices) {
    const Scene s = mirror_seam_squares().load();
    EXPECT_EQ(s.vertex_normal.size(), 8u);
    ASSERT_EQ(s.vertex_tangent.size(), 8u);
    for (std::size_t t = 0; t < 4; ++t) {
        const float w = t < 2 ? -1.0f : 1.0f;
        for (const std::uint32_t v : s.triangle_vertices[t]) EXPECT_EQ(s.vertex_tangent[v].w, w) << t;
    }
}

TEST(LoadGltfNormalMap, MirrorSeamCopiesCarryTheVertexColourAndExtraUvs) {
    // The split vertices must keep COLOR_0 and TEXCOORD_1 (read because the base colour
    // texture uses set 1) in step with the normals: every corner's colour and second uv are
    // those of the file vertex it came from.
    TestGltf g = mirror_seam_squares();
    std::vector<float> color, uv1;
    for (int i = 0; i < 6; ++i) {
        color.insert(color.end(), {0.1f * static_cast<float>(i), 0.5f, 1.0f - 0.1f * static_cast<float>(i), 1.0f});
        uv1.insert(uv1.end(), {0.125f * static_cast<float>(i), 0.25f});
    }
    const int col = g.accessor(g.view(color.data(), color.size() * 4), 5126, 6, "VEC4");
    const int tex1 = g.accessor(g.view(uv1.data(), uv1.size() * 4), 5126, 6, "VEC2");
    json& prim = g.doc["meshes"][0]["primitives"][0];
    prim["attributes"]["COLOR_0"] = col;
    prim["attributes"]["TEXCOORD_1"] = tex1;
    g.doc["materials"][0]["pbrMetallicRoughness"] = {{"baseColorTexture", {{"index", 0}, {"texCoord", 1}}}};
    const Scene s = g.load();
    ASSERT_EQ(s.vertex_normal.size(), 8u);  // the seam still splits two vertices
    ASSERT_EQ(s.vertex_color.size(), s.vertex_normal.size());
    ASSERT_GE(s.extra_uv_sets.size(), 1u);
    ASSERT_EQ(s.extra_uv_sets[0].size(), s.vertex_normal.size());
    for (std::size_t t = 0; t < 4; ++t)
        for (std::size_t k = 0; k < 3; ++k) {
            const std::uint32_t v = s.triangle_vertices[t][k];
            const std::size_t src = kMirrorSeamIndices[3 * t + k];
            EXPECT_EQ(s.vertex_color[v].r, color[4 * src]) << t << " " << k;
            EXPECT_EQ(s.vertex_color[v].b, color[4 * src + 2]) << t << " " << k;
            EXPECT_EQ(s.extra_uv_sets[0][v].u, uv1[2 * src]) << t << " " << k;
        }
}

TEST(LoadGltfNormalMap, TangentsFollowTheTexturesTransform) {
    // KHR_texture_transform rotation pi/2: u' = v = 1 - y (kSquare's uvs are u = x,
    // v = 1 - y), so the texture's u axis, and the tangent, point along -y; a rotation keeps
    // the handedness.
    TestGltf g = normal_mapped_square(
        {{"normalTexture", {{"index", 0}, {"extensions", {{"KHR_texture_transform", {{"rotation", M_PI / 2}}}}}}}});
    g.doc["extensionsUsed"] = {"KHR_texture_transform"};
    const Scene s = g.load();
    EXPECT_TRUE(s.warnings.empty()) << s.warnings[0];
    ASSERT_FALSE(s.materials[0].normal_mapping.identity);
    ASSERT_EQ(s.vertex_tangent.size(), 4u);
    for (const VertexTangent& t : s.vertex_tangent) {
        EXPECT_NEAR(t.xyz.x, 0.0f, 1e-6f);
        EXPECT_NEAR(t.xyz.y, -1.0f, 1e-6f);
        EXPECT_EQ(t.w, 1.0f);
    }
}

TEST(LoadGltfNormalMap, TangentsComeFromTheTexturesUvSet) {
    // TEXCOORD_1 = (1 - u, v) of TEXCOORD_0: mirrored in u, so the tangent is -x with the
    // other handedness; TEXCOORD_0 is then read by no texture and not stored.
    const std::vector<float> uv1 = {1, 1, 0, 1, 0, 0, 1, 0};
    TestGltf g = normal_mapped_square({{"normalTexture", {{"index", 0}, {"texCoord", 1}}}});
    const int tex1 = g.accessor(g.view(uv1.data(), uv1.size() * 4), 5126, 4, "VEC2");
    g.doc["meshes"][0]["primitives"][0]["attributes"]["TEXCOORD_1"] = tex1;
    const Scene s = g.load();
    EXPECT_TRUE(s.warnings.empty()) << s.warnings[0];
    EXPECT_EQ(s.materials[0].normal_mapping.uv_set, 1u);
    EXPECT_EQ(s.extra_uv_sets[0].size(), 4u);
    EXPECT_TRUE(s.vertex_uv.empty());
    ASSERT_EQ(s.vertex_tangent.size(), 4u);
    for (const VertexTangent& t : s.vertex_tangent) EXPECT_EQ(t, (VertexTangent{{-1, 0, 0}, -1}));
}

TEST(LoadGltfNormalMap, SceneWithoutNormalMapsStoresNoTangents) {
    TestGltf g;
    g.root({{"mesh", g.mesh_of(kSquare, {0, 1, 2, 0, 2, 3})}});
    EXPECT_TRUE(g.load().vertex_tangent.empty());
    // A normal-mapped material that no primitive uses stores none either.
    TestGltf unused = normal_mapped_square();
    unused.doc["materials"].push_back(json::object());
    unused.doc["meshes"][0]["primitives"][0]["material"] = 1;
    const Scene s = unused.load();
    EXPECT_TRUE(s.vertex_tangent.empty());
    EXPECT_EQ(s.materials[0].normal_texture, 0);
}

TEST(LoadGltfNormalMap, BadFieldsAreOneLineErrors) {
    EXPECT_EQ(normal_mapped_square({{"normalTexture", {{"index", 0}, {"scale", "big"}}}}).error(),
              "test.gltf: wrong type: materials[0].normalTexture.scale must be a number");
    EXPECT_EQ(normal_mapped_square({{"normalTexture", {{"index", 0}, {"texCoord", -1}}}}).error(),
              "test.gltf: wrong type: materials[0].normalTexture.texCoord must be a non-negative integer");
    EXPECT_EQ(normal_mapped_square({{"normalTexture", {{"index", 7}}}}).error(),
              "test.gltf: material 0 normalTexture refers to texture 7, but the file has 1 textures");
    EXPECT_EQ(normal_mapped_square({{"normalTexture", {{"index", 0}, {"scale", 1e300}}}}).error(),
              "test.gltf: material 0 normalTexture.scale 1e+300 does not fit in a float (max 3.4e38)");

    TestGltf vec3 = normal_mapped_square();
    const std::vector<float> t3(12, 0);
    vec3.doc["meshes"][0]["primitives"][0]["attributes"]["TANGENT"] =
        vec3.accessor(vec3.view(t3.data(), 48), 5126, 4, "VEC3");
    EXPECT_NE(vec3.error().find("(TANGENT): must be VEC4"), std::string::npos) << vec3.error();

    TestGltf nan = normal_mapped_square();
    std::vector<float> t4 = {1, 0, 0, 1, 1, 0, 0, 1, NAN, 0, 0, 1, 1, 0, 0, 1};
    const int acc = nan.accessor(nan.view(t4.data(), 64), 5126, 4, "VEC4");
    nan.doc["meshes"][0]["primitives"][0]["attributes"]["TANGENT"] = acc;
    EXPECT_EQ(nan.error(), "test.gltf: accessor " + std::to_string(acc) + ": TANGENT of vertex 2 is not finite");

    TestGltf few = normal_mapped_square();
    const int acc2 = few.accessor(few.view(t4.data(), 32), 5126, 2, "VEC4");
    few.doc["meshes"][0]["primitives"][0]["attributes"]["TANGENT"] = acc2;
    EXPECT_EQ(few.error(), "test.gltf: mesh 0 primitive 0: TANGENT has 2 vertices, POSITION 4");
}

TestGltf glass_square(json extensions) {
    TestGltf g;
    g.doc["materials"] = {{{"extensions", extensions}}};
    g.root({{"mesh", g.mesh(json{{"attributes", {{"POSITION", g.positions(kSquare)}}},
                                 {"indices", g.indices({0, 1, 2})},
                                 {"material", 0}})}});
    return g;
}

TEST(LoadGltfTransmission, FactorsOfTheThreeExtensions) {
    TestGltf g = glass_square({{"KHR_materials_transmission", {{"transmissionFactor", 0.75}}},
                               {"KHR_materials_ior", {{"ior", 1.33}}},
                               {"KHR_materials_volume",
                                {{"thicknessFactor", 0.5},
                                 {"attenuationDistance", 2},
                                 {"attenuationColor", {0.5, 1, 0.25}}}}});
    g.doc["extensionsUsed"] = {"KHR_materials_transmission", "KHR_materials_ior", "KHR_materials_volume"};
    g.doc["extensionsRequired"] = {"KHR_materials_transmission"};
    const Scene s = g.load();
    const Material& m = s.materials[0];
    EXPECT_EQ(m.transmission, 0.75f);
    EXPECT_EQ(m.ior, 1.33f);
    EXPECT_NEAR(m.dielectric_f0, 0.0200593f, 1e-7f);  // (0.33 / 2.33)^2
    EXPECT_EQ(m.thickness, 0.5f);
    EXPECT_FALSE(m.thin_walled());
    EXPECT_EQ(m.attenuation_distance, 2.0f);
    EXPECT_EQ(m.attenuation_color, (Vec3f{0.5f, 1, 0.25f}));
    EXPECT_TRUE(m.has_transmission());
    EXPECT_TRUE(s.warnings.empty()) << s.warnings[0];
}

TEST(LoadGltfTransmission, TextureReadsItsUvSetAndTransform) {
    TestGltf g = normal_mapped_square();  // the square with a PNG texture 0 and TEXCOORD_0
    g.doc["materials"][0] = {{"extensions",
                              {{"KHR_materials_transmission",
                                {{"transmissionFactor", 1},
                                 {"transmissionTexture",
                                  {{"index", 0},
                                   {"texCoord", 2},
                                   {"extensions", {{"KHR_texture_transform", {{"scale", {2, 2}}}}}}}}}}}}};
    g.doc["extensionsUsed"] = {"KHR_materials_transmission", "KHR_texture_transform"};
    g.doc["meshes"][0]["primitives"][0]["attributes"]["TEXCOORD_2"] =
        g.doc["meshes"][0]["primitives"][0]["attributes"]["TEXCOORD_0"];
    const Scene s = g.load();
    EXPECT_TRUE(s.warnings.empty()) << s.warnings[0];
    const Material& m = s.materials[0];
    EXPECT_EQ(m.transmission_texture, 0);
    EXPECT_EQ(m.transmission_mapping.uv_set, 2u);
    const TexCoord scaled = m.transmission_mapping.apply({0.25f, 0.5f});
    EXPECT_EQ(scaled.u, 0.5f);
    EXPECT_EQ(scaled.v, 1.0f);
    EXPECT_EQ(s.extra_uv_sets[1].size(), 4u);  // TEXCOORD_2 stored, TEXCOORD_0 not
    EXPECT_TRUE(s.vertex_uv.empty());
}

TEST(LoadGltfTransmission, DefaultsAreThinWalledWithoutAttenuation) {
    const Scene s = glass_square({{"KHR_materials_transmission", {{"transmissionFactor", 1}}}}).load();
    const Material& m = s.materials[0];
    EXPECT_EQ(m.ior, 1.5f);
    EXPECT_TRUE(m.thin_walled());
    EXPECT_TRUE(std::isinf(m.attenuation_distance));
    // No extension at all: nothing transmits.
    TestGltf plain;
    plain.root({{"mesh", plain.mesh_of(kSquare, {0, 1, 2})}});
    EXPECT_FALSE(plain.load().materials[0].has_transmission());
}

TEST(LoadGltfTransmission, OutOfRangeValuesAreClampedWithAWarning) {
    const Scene s = glass_square({{"KHR_materials_transmission", {{"transmissionFactor", 2}}},
                                  {"KHR_materials_ior", {{"ior", 0.5}}},
                                  {"KHR_materials_volume", {{"attenuationDistance", 0}, {"thicknessFactor", -1}}}})
                        .load();
    EXPECT_EQ(s.materials[0].transmission, 1.0f);
    EXPECT_EQ(s.materials[0].ior, 1.0f);
    EXPECT_TRUE(s.materials[0].thin_walled());
    EXPECT_TRUE(std::isinf(s.materials[0].attenuation_distance));
    EXPECT_EQ(s.warnings.size(), 4u);
}

TEST(LoadGltfTransmission, WrongTypesAreOneLineErrors) {
    const auto error = [](json ext) { return glass_square(ext).error(); };
    EXPECT_EQ(error({{"KHR_materials_transmission", {{"transmissionFactor", "1"}}}}),
              "test.gltf: wrong type: materials[0].extensions.KHR_materials_transmission.transmissionFactor "
              "must be a number");
    EXPECT_EQ(error({{"KHR_materials_transmission", {{"transmissionTexture", 3}}}}),
              "test.gltf: wrong type: materials[0].extensions.KHR_materials_transmission.transmissionTexture "
              "must be an object");
    EXPECT_EQ(error({{"KHR_materials_ior", {{"ior", true}}}}),
              "test.gltf: wrong type: materials[0].extensions.KHR_materials_ior.ior must be a number");
    EXPECT_EQ(error({{"KHR_materials_volume", {{"attenuationColor", {1, 1}}}}}),
              "test.gltf: wrong type: materials[0].extensions.KHR_materials_volume.attenuationColor must be "
              "an array of 3 numbers");
    EXPECT_EQ(error({{"KHR_materials_volume", {{"attenuationDistance", {1}}}}}),
              "test.gltf: wrong type: materials[0].extensions.KHR_materials_volume.attenuationDistance must "
              "be a number");
    EXPECT_EQ(error({{"KHR_materials_volume", {{"thicknessFactor", nullptr}}}}),
              "test.gltf: wrong type: materials[0].extensions.KHR_materials_volume.thicknessFactor must be a "
              "number");
    EXPECT_EQ(error({{"KHR_materials_ior", {{"ior", 1e300}}}}),
              "test.gltf: material 0 KHR_materials_ior ior 1e+300 does not fit in a float (max 3.4e38)");
    EXPECT_EQ(error({{"KHR_materials_transmission", {{"transmissionTexture", {{"index", 4}}}}}}),
              "test.gltf: material 0 KHR_materials_transmission transmissionTexture refers to texture 4, but "
              "the file has 0 textures");
}

}  // namespace
}  // namespace tripla
