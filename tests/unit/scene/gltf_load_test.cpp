#include "scene/gltf_load.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>

#include "color/srgb.h"
#include "gltf_test_util.h"

namespace tripla {
namespace {

using nlohmann::json;
using test::kSquare;
using test::TestGltf;

const std::filesystem::path kScenes = std::filesystem::path(TRIPLA_SOURCE_DIR) / "scenes";

// Expects the load to fail with a message that names the file and contains `part`.
void expect_error(const TestGltf& g, const std::string& part) {
    const std::string e = g.error();
    EXPECT_EQ(e.rfind("test.gltf: ", 0), 0u) << e;
    EXPECT_NE(e.find(part), std::string::npos) << "message: " << e;
    EXPECT_EQ(e.find('\n'), std::string::npos) << "one line: " << e;
}

TEST(LoadGltf, SquareFromIndexedTriangles) {
    TestGltf g;
    g.root({{"mesh", g.mesh_of(kSquare, {0, 1, 2, 0, 2, 3})}});
    const Scene s = g.load();
    ASSERT_EQ(s.triangles.size(), 2u);
    EXPECT_EQ(s.triangles[1].v2, (Vec3f{0, 1, 0}));
    EXPECT_EQ(s.raysmd_prim_id, (std::vector<std::uint32_t>{0, 1}));
    // No NORMAL: computed per face, counter-clockwise front (+z).
    for (const auto& tv : s.triangle_vertices)
        for (const std::uint32_t v : tv) EXPECT_EQ(s.vertex_normal[v], (Vec3f{0, 0, 1}));
    EXPECT_EQ(s.bounds, Bounds3f({0, 0, 0}, {1, 1, 0}));
    // No material: the default one, appended after the file's (none here).
    ASSERT_EQ(s.materials.size(), 1u);
    EXPECT_EQ(s.triangle_material, (std::vector<std::uint32_t>{0, 0}));
    EXPECT_EQ(s.materials[0].metallic, 1.0f);
    EXPECT_TRUE(s.vertex_uv.empty());
}

TEST(LoadGltf, InstancedMeshAppearsOncePerNodeInWalkOrder) {
    TestGltf g;
    const int m = g.mesh_of(kSquare, {0, 1, 2, 0, 2, 3});
    // Root 0 has child 2; root 1 comes after the whole subtree of root 0 (pre-order).
    g.root({{"mesh", m}, {"translation", {10, 0, 0}}, {"children", {2}}});
    g.root({{"mesh", m}, {"translation", {20, 0, 0}}});
    g.doc["nodes"].push_back({{"mesh", m}, {"translation", {0, 5, 0}}});
    const Scene s = g.load();
    ASSERT_EQ(s.triangles.size(), 6u);
    EXPECT_EQ(s.mesh_count, 1u);
    EXPECT_EQ(s.instance_count, 3u);
    EXPECT_EQ(s.triangles[0].v0, (Vec3f{10, 0, 0}));
    EXPECT_EQ(s.triangles[2].v0, (Vec3f{10, 5, 0}));  // child: parent T then child T
    EXPECT_EQ(s.triangles[4].v0, (Vec3f{20, 0, 0}));
}

TEST(LoadGltf, TrsIsTranslateRotateScale) {
    TestGltf g;
    const double h = std::sqrt(0.5);
    g.root({{"mesh", g.mesh_of(kSquare, {0, 1, 2})},
            {"translation", {1, 2, 3}},
            {"rotation", {0, 0, h, h}},  // 90° about z
            {"scale", {2, 1, 1}}});
    const Scene s = g.load();
    // (1, 0, 0) scaled to (2, 0, 0), rotated to (0, 2, 0), translated to (1, 4, 3).
    EXPECT_NEAR(s.triangles[0].v1.x, 1.0f, 1e-6f);
    EXPECT_NEAR(s.triangles[0].v1.y, 4.0f, 1e-6f);
    EXPECT_NEAR(s.triangles[0].v1.z, 3.0f, 1e-6f);
}

TEST(LoadGltf, MatrixIsColumnMajor) {
    TestGltf g;
    g.root({{"mesh", g.mesh_of(kSquare, {0, 1, 2})},
            {"matrix", {1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 7, 8, 9, 1}}});
    EXPECT_EQ(g.load().triangles[0].v0, (Vec3f{7, 8, 9}));
}

TEST(LoadGltf, StripAndFanFollowTheSpecAndHaveNoRaysPrimId) {
    TestGltf g;
    const int pos = g.positions({0, 0, 0, 1, 0, 0, 0, 1, 0, 1, 1, 0});
    const int tri = g.mesh(pos, g.indices({0, 1, 2}));
    const int strip = g.mesh(pos, -1, 5);
    const int fan = g.mesh(pos, g.indices({0, 1, 3, 2}), 6);
    g.root({{"mesh", strip}});
    g.root({{"mesh", tri}});
    g.root({{"mesh", fan}});
    const Scene s = g.load();
    ASSERT_EQ(s.triangles.size(), 5u);
    // Strip (0,1,2), (1,3,2): triangle i = (i, i+1+i%2, i+2-i%2).
    EXPECT_EQ(s.triangles[1].v0, (Vec3f{1, 0, 0}));
    EXPECT_EQ(s.triangles[1].v1, (Vec3f{1, 1, 0}));
    EXPECT_EQ(s.triangles[1].v2, (Vec3f{0, 1, 0}));
    // Fan over indices (0,1,3,2): triangle i = (i+1, i+2, 0) -> (1,3,0), (3,2,0).
    EXPECT_EQ(s.triangles[3].v0, (Vec3f{1, 0, 0}));
    EXPECT_EQ(s.triangles[4].v0, (Vec3f{1, 1, 0}));
    EXPECT_EQ(s.triangles[4].v2, (Vec3f{0, 0, 0}));
    // RAYS.md counts only mode-4 triangles: the single TRIANGLES triangle gets primID 0.
    EXPECT_EQ(s.raysmd_prim_id, (std::vector<std::uint32_t>{kNoRaysPrimId, kNoRaysPrimId, 0,
                                                             kNoRaysPrimId, kNoRaysPrimId}));
    EXPECT_EQ(s.strip_fan_triangles, 4u);
    // All five are counter-clockwise seen from +z, so their computed normals are +z.
    for (const auto& tv : s.triangle_vertices) EXPECT_EQ(s.vertex_normal[tv[0]], (Vec3f{0, 0, 1}));
}

TEST(LoadGltf, PointsAndLinesAreSkippedWithOneWarning) {
    TestGltf g;
    const int pos = g.positions(kSquare);
    g.root({{"mesh", g.mesh(pos, -1, 0)}});
    g.root({{"mesh", g.mesh(pos, -1, 1)}});
    g.root({{"mesh", g.mesh(pos, g.indices({0, 1, 2}))}});
    const Scene s = g.load();
    EXPECT_EQ(s.triangles.size(), 1u);
    EXPECT_EQ(s.skipped_primitives, 2u);
    EXPECT_EQ(std::count_if(s.warnings.begin(), s.warnings.end(),
                            [](const std::string& w) { return w.find("points and lines") == 0; }),
              1);
}

TEST(LoadGltf, DegenerateTrianglesAreKeptInPlaceAndCounted) {
    TestGltf g;
    // Triangle 0 repeats a vertex, triangle 1 is collinear, triangle 2 is fine.
    g.root({{"mesh", g.mesh(g.positions({0, 0, 0, 1, 0, 0, 2, 0, 0, 0, 1, 0}),
                            g.indices({0, 0, 1, 0, 1, 2, 0, 1, 3}))}});
    const Scene s = g.load();
    ASSERT_EQ(s.triangles.size(), 3u);
    EXPECT_EQ(s.degenerate_triangles, 2u);
    EXPECT_EQ(s.triangles[2].v2, (Vec3f{0, 1, 0}));
    EXPECT_EQ(s.vertex_normal[s.triangle_vertices[0][0]], (Vec3f{0, 0, 0}));
}

TEST(LoadGltf, MirroredTransformFlipsComputedNormals) {
    TestGltf g;
    g.root({{"mesh", g.mesh_of(kSquare, {0, 1, 2})}, {"scale", {1, 1, -1}}});
    const Scene s = g.load();
    // Scaling z by -1 leaves the square where it was (z = 0), but det < 0 makes clockwise
    // the front face (glTF 2.0 3.7.2.1), so the computed normal is -z.
    EXPECT_EQ(s.vertex_normal[s.triangle_vertices[0][0]], (Vec3f{0, 0, -1}));
}

TEST(LoadGltf, NormalsUseTheInverseTranspose) {
    TestGltf g;
    const int pos = g.positions({0, 0, 0, 1, 0, 0, 0, 1, 0});
    const std::vector<float> n = {1, 1, 0, 1, 1, 0, 1, 1, 0};
    const int nrm = g.accessor(g.view(n.data(), n.size() * 4), 5126, 3, "VEC3");
    g.root({{"mesh", g.mesh(json{{"attributes", {{"POSITION", pos}, {"NORMAL", nrm}}}})},
            {"scale", {2, 1, 1}}});
    const Scene s = g.load();
    // A (1, 1, 0) normal under x-scale 2 becomes (1/2, 1, 0), normalised.
    const Vec3f v = s.vertex_normal[s.triangle_vertices[0][1]];
    EXPECT_NEAR(v.x, 1 / std::sqrt(5.0f), 1e-6f);
    EXPECT_NEAR(v.y, 2 / std::sqrt(5.0f), 1e-6f);
}

TEST(LoadGltf, SparsePositions) {
    TestGltf g;
    const int pos = g.positions(kSquare);
    const std::vector<std::uint8_t> idx = {2};
    const std::vector<float> val = {5, 5, 5};
    g.doc["accessors"][pos]["sparse"] = {
        {"count", 1},
        {"indices", {{"bufferView", g.view(idx.data(), 1)}, {"componentType", 5121}}},
        {"values", {{"bufferView", g.view(val.data(), 12)}}}};
    g.root({{"mesh", g.mesh(pos, g.indices({0, 1, 2}))}});
    EXPECT_EQ(g.load().triangles[0].v2, (Vec3f{5, 5, 5}));
}

TEST(LoadGltf, MaterialFactorsAndExtensions) {
    TestGltf g;
    g.doc["materials"] = {
        {{"pbrMetallicRoughness",
          {{"baseColorFactor", {0.5, 0.25, 1, 0.75}}, {"metallicFactor", 0}, {"roughnessFactor", 0.3}}},
         {"emissiveFactor", {1, 0.5, 0}},
         {"doubleSided", true},
         {"alphaMode", "MASK"},
         {"alphaCutoff", 0.25},
         {"extensions",
          {{"KHR_materials_emissive_strength", {{"emissiveStrength", 4}}},
           {"KHR_materials_specular",
            {{"specularFactor", 0}, {"specularColorFactor", {1, 0.5, 2}}}}}}}};
    g.doc["extensionsUsed"] = {"KHR_materials_emissive_strength", "KHR_materials_specular"};
    g.doc["extensionsRequired"] = {"KHR_materials_specular"};
    g.root({{"mesh", g.mesh(json{{"attributes", {{"POSITION", g.positions(kSquare)}}},
                                 {"indices", g.indices({0, 1, 2})},
                                 {"material", 0}})}});
    const Scene s = g.load();
    ASSERT_EQ(s.materials.size(), 1u);  // the default material is not needed
    const Material& m = s.materials[0];
    EXPECT_EQ(m.base_color, (Vec3f{0.5f, 0.25f, 1}));
    EXPECT_EQ(m.alpha, 0.75f);
    EXPECT_EQ(m.metallic, 0.0f);
    EXPECT_EQ(m.roughness, 0.3f);
    EXPECT_EQ(m.emissive, (Vec3f{4, 2, 0}));
    EXPECT_EQ(m.specular, 0.0f);
    EXPECT_EQ(m.specular_color, (Vec3f{1, 0.5f, 2}));
    EXPECT_TRUE(m.double_sided);
    EXPECT_EQ(m.alpha_mode, AlphaMode::mask);
    EXPECT_EQ(m.alpha_cutoff, 0.25f);
    EXPECT_EQ(s.emissive_triangles, (std::vector<std::uint32_t>{0}));
    EXPECT_TRUE(s.warnings.empty());
}

TEST(LoadGltf, UnknownUsedExtensionWarns) {
    TestGltf g;
    g.doc["extensionsUsed"] = {"EXT_made_up"};
    g.root({{"mesh", g.mesh_of(kSquare, {0, 1, 2})}});
    const Scene s = g.load();
    ASSERT_EQ(s.warnings.size(), 1u);
    EXPECT_NE(s.warnings[0].find("EXT_made_up"), std::string::npos);
}

TEST(LoadGltf, MissingTextureWarnsAndUsesTheFactor) {
    TestGltf g;
    g.doc["images"] = {{{"uri", "no_such_image.png"}}};
    g.doc["textures"] = {{{"source", 0}}};
    g.doc["materials"] = {{{"pbrMetallicRoughness",
                            {{"baseColorTexture", {{"index", 0}}}, {"baseColorFactor", {1, 0, 0, 1}}}}}};
    g.root({{"mesh", g.mesh(json{{"attributes", {{"POSITION", g.positions(kSquare)}}},
                                 {"indices", g.indices({0, 1, 2})},
                                 {"material", 0}})}});
    const Scene s = g.load();
    EXPECT_EQ(s.materials[0].base_color_texture, -1);
    EXPECT_EQ(s.materials[0].base_color, (Vec3f{1, 0, 0}));
    EXPECT_TRUE(std::any_of(s.warnings.begin(), s.warnings.end(), [](const std::string& w) {
        return w.find("image 0 ('no_such_image.png') is missing") != std::string::npos;
    }));
}

TEST(LoadGltf, CamerasInWalkOrderAndLights) {
    TestGltf g;
    g.doc["cameras"] = {
        {{"type", "orthographic"},
         {"orthographic", {{"xmag", 2}, {"ymag", 1}, {"znear", 0}, {"zfar", 10}}}},
        {{"type", "perspective"}, {"name", "main"}, {"perspective", {{"yfov", 0.5}, {"znear", 0.1}}}}};
    g.doc["extensions"] = {{"KHR_lights_punctual",
                            {{"lights", {{{"type", "spot"}, {"intensity", 3},
                                          {"spot", {{"innerConeAngle", 0.1}, {"outerConeAngle", 0.2}}}}}}}}};
    g.root({{"camera", 1}, {"translation", {0, 0, 5}}});
    g.root({{"camera", 0}});
    g.root({{"mesh", g.mesh_of(kSquare, {0, 1, 2})}});
    g.root({{"translation", {1, 2, 3}}, {"extensions", {{"KHR_lights_punctual", {{"light", 0}}}}}});
    const Scene s = g.load();
    ASSERT_EQ(s.cameras.size(), 2u);
    EXPECT_EQ(s.cameras[0].type, Camera::Type::perspective);
    EXPECT_EQ(s.cameras[0].yfov, 0.5);
    EXPECT_EQ(s.cameras[0].aspect_ratio, 0.0);
    EXPECT_EQ(camera_eye(s.cameras[0]), (Vec3d{0, 0, 5}));
    EXPECT_EQ(s.cameras[1].type, Camera::Type::orthographic);
    EXPECT_EQ(select_camera(s.cameras, "main"), 0u);
    EXPECT_EQ(select_camera(s.cameras, "1"), 1u);
    EXPECT_THROW(select_camera(s.cameras, "2"), SceneError);
    EXPECT_THROW(select_camera(s.cameras, "nope"), SceneError);
    ASSERT_EQ(s.lights.size(), 1u);
    EXPECT_EQ(s.lights[0].type, PunctualLight::Type::spot);
    EXPECT_EQ(s.lights[0].position, (Vec3d{1, 2, 3}));
    EXPECT_EQ(s.lights[0].direction, (Vec3d{0, 0, -1}));
    EXPECT_EQ(s.lights[0].file_intensity, 3.0);
    EXPECT_EQ(s.lights[0].intensity, static_cast<float>(3.0 / 683.0));  // cd -> W/sr
}

TEST(FrameBounds, SeesTheWholeBoundingSphere) {
    const Bounds3f b({-1, -2, -3}, {3, 2, 1});
    const Camera c = frame_bounds(b);
    const Vec3d centre{1, 0, -1};
    const Vec3d eye = camera_eye(c);
    const double r = 0.5 * length(diagonal(static_cast<Bounds3d>(b)));
    // The sphere's angular radius from the eye equals yfov/2 (to rounding).
    EXPECT_NEAR(std::asin(r / length(eye - centre)), c.yfov / 2, 1e-12);
    EXPECT_EQ(eye.x, centre.x);
    EXPECT_GT(eye.z, centre.z);  // looking along -z
}

// ---- malformed input: one clear message naming the file -------------------------------

TEST(LoadGltfErrors, InvalidJson) {
    const std::string t = "{\"asset\": {\"version\": \"2.0\"";
    try {
        load_gltf_from_memory({reinterpret_cast<const unsigned char*>(t.data()), t.size()},
                              "bad.gltf", ".");
        FAIL();
    } catch (const SceneError& e) {
        EXPECT_EQ(std::string(e.what()).rfind("bad.gltf: invalid JSON", 0), 0u) << e.what();
    }
}

TEST(LoadGltfErrors, WrongTypes) {
    TestGltf g;
    g.root({{"mesh", g.mesh_of(kSquare, {0, 1, 2})}, {"name", 42}});
    expect_error(g, "wrong type: nodes[0].name must be a string");
    TestGltf h;
    h.root({{"mesh", h.mesh_of(kSquare, {0, 1, 2})}});
    h.doc["materials"] = {{{"normalTexture", {{"index", 0}, {"scale", "big"}}}}};
    expect_error(h, "materials[0].normalTexture.scale must be a number");
    TestGltf k;
    k.root({{"mesh", k.mesh_of(kSquare, {0, 1, 2})}});
    k.doc["meshes"][0]["primitives"] = {{"not", "an array"}};
    expect_error(k, "meshes[0].primitives must be an array of objects");
}

TEST(LoadGltfErrors, MissingAndShortBuffers) {
    TestGltf g;
    g.root({{"mesh", g.mesh_of(kSquare, {0, 1, 2})}});
    TestGltf missing = g;
    missing.doc["buffers"] = {{{"byteLength", 60}, {"uri", "no_such_file.bin"}}};
    missing.bin.clear();
    expect_error(missing, "no_such_file.bin");

    TestGltf short_view = g;
    short_view.doc["bufferViews"][0]["byteLength"] = 4096;
    expect_error(short_view, "bufferView 0: bytes [0, 0 + 4096) are outside buffer 0");

    TestGltf past = g;
    past.doc["accessors"][0]["count"] = 5;
    expect_error(past, "accessor 0: reads past the end of its bufferView");
}

TEST(LoadGltfErrors, IndexOutOfRange) {
    TestGltf g;
    g.root({{"mesh", g.mesh_of(kSquare, {0, 1, 7})}});
    expect_error(g, "accessor 1: index 7 out of range for 4 vertices");
}

TEST(LoadGltfErrors, NonFinitePositions) {
    for (const float bad : {std::numeric_limits<float>::quiet_NaN(),
                            std::numeric_limits<float>::infinity()}) {
        TestGltf g;
        std::vector<float> p = kSquare;
        p[4] = bad;
        g.root({{"mesh", g.mesh_of(p, {0, 1, 2})}});
        expect_error(g, "accessor 0: POSITION of vertex 1 is not finite");
    }
    // Finite in the file, infinite after a huge scale.
    TestGltf g;
    g.root({{"mesh", g.mesh_of(kSquare, {0, 1, 2})}, {"scale", {1e300, 1, 1}}});
    expect_error(g, "is not finite after the node transform");
}

TEST(LoadGltfErrors, EmptyScenes) {
    TestGltf none;
    none.doc.erase("scenes");
    none.doc.erase("scene");
    expect_error(none, "the file has no scene");
    TestGltf empty;
    expect_error(empty, "scene 0 contains no triangles");
    TestGltf bad_default;
    bad_default.doc["scene"] = 3;
    expect_error(bad_default, "default scene 3 does not exist");
}

TEST(LoadGltfErrors, UnsupportedRequiredExtension) {
    TestGltf g;
    g.root({{"mesh", g.mesh_of(kSquare, {0, 1, 2})}});
    g.doc["extensionsUsed"] = {"EXT_lights_image_based"};
    g.doc["extensionsRequired"] = {"EXT_lights_image_based"};
    expect_error(g, "extensionsRequired names 'EXT_lights_image_based'");
}

TEST(LoadGltfErrors, BadReferencesAndGraphs) {
    TestGltf g;
    const int m = g.mesh_of(kSquare, {0, 1, 2});
    TestGltf cycle = g;
    cycle.root({{"mesh", m}, {"children", {1}}});
    cycle.doc["nodes"].push_back({{"children", {0}}});
    expect_error(cycle, "node 0 is reached twice");
    TestGltf child = g;
    child.root({{"children", {9}}});
    expect_error(child, "node 0 refers to node 9, but the file has 1 nodes");
    TestGltf mesh = g;
    mesh.root({{"mesh", 4}});
    expect_error(mesh, "node 0 refers to mesh 4");
    TestGltf mat = g;
    mat.doc["meshes"][0]["primitives"][0]["material"] = 2;
    mat.root({{"mesh", m}});
    expect_error(mat, "mesh 0 primitive 0 refers to material 2");
    TestGltf acc = g;
    acc.doc["meshes"][0]["primitives"][0]["indices"] = 99;
    acc.root({{"mesh", m}});
    expect_error(acc, "accessor");  // tinygltf: "primitive indices accessor out of bounds"
    TestGltf type = g;
    type.doc["accessors"][0]["type"] = "VEC2";
    type.doc["accessors"][0]["count"] = 6;
    type.root({{"mesh", m}});
    expect_error(type, "accessor 0 (POSITION): must be VEC3");
    TestGltf mode = g;
    mode.doc["meshes"][0]["primitives"][0]["mode"] = 9;
    mode.root({{"mesh", m}});
    expect_error(mode, "mesh 0 primitive 0: mode 9 is not a glTF mode");
    TestGltf cam = g;
    cam.root({{"mesh", m}, {"camera", 0}});
    expect_error(cam, "node 0 refers to camera 0, but the file has 0 cameras");
}

// Found by tests/unit/scene/fuzz_gltf.cpp (ASan heap-buffer-overflow): tinygltf 2.7 hands an
// image's bufferView bytes to the image callback without checking them against the buffer.
TEST(LoadGltfErrors, ImageBufferViewPastTheBuffer) {
    TestGltf g;
    const int m = g.mesh_of(kSquare, {0, 1, 2});
    const unsigned char png_magic[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
    const int v = g.view(png_magic, 8);
    g.doc["bufferViews"][v]["byteLength"] = 2438;  // the fuzzer's length
    g.doc["images"] = {{{"bufferView", v}, {"mimeType", "image/png"}}};
    g.doc["textures"] = {{{"source", 0}}};
    g.doc["materials"] = {{{"pbrMetallicRoughness", {{"baseColorTexture", {{"index", 0}}}}}}};
    g.doc["meshes"][m]["primitives"][0]["material"] = 0;
    g.root({{"mesh", m}});
    expect_error(g, "bufferView 2: bytes [");
}

TEST(LoadGltfErrors, FileThatDoesNotExist) {
    try {
        load_gltf("/nonexistent/dir/x.gltf");
        FAIL();
    } catch (const SceneError& e) {
        EXPECT_STREQ(e.what(), "/nonexistent/dir/x.gltf: cannot open the file: No such file or directory");
    }
}

TEST(LoadGltfErrors, EveryTruncationOfAGlbFailsCleanly) {
    // The materials scene as GLB is not committed; build a GLB from a .gltf test document.
    TestGltf g;
    g.root({{"mesh", g.mesh_of(kSquare, {0, 1, 2})}});
    json d = g.doc;
    d["buffers"] = {{{"byteLength", g.bin.size()}}};
    std::string js = d.dump();
    while (js.size() % 4) js += ' ';
    std::vector<unsigned char> bin = g.bin;
    while (bin.size() % 4) bin.push_back(0);
    std::vector<unsigned char> glb;
    const auto u32 = [&](std::uint32_t v) {
        for (int i = 0; i < 4; ++i) glb.push_back(static_cast<unsigned char>(v >> (8 * i)));
    };
    u32(0x46546C67);  // "glTF"
    u32(2);
    u32(static_cast<std::uint32_t>(12 + 8 + js.size() + 8 + bin.size()));
    u32(static_cast<std::uint32_t>(js.size()));
    u32(0x4E4F534A);  // "JSON"
    glb.insert(glb.end(), js.begin(), js.end());
    u32(static_cast<std::uint32_t>(bin.size()));
    u32(0x004E4942);  // "BIN\0"
    glb.insert(glb.end(), bin.begin(), bin.end());
    EXPECT_EQ(load_gltf_from_memory(glb, "t.glb", ".").triangles.size(), 1u);
    int failures = 0;
    for (std::size_t n = 0; n < glb.size(); ++n) {
        try {
            load_gltf_from_memory({glb.data(), n}, "t.glb", ".");
        } catch (const SceneError& e) {
            ++failures;
            EXPECT_EQ(std::string(e.what()).rfind("t.glb: ", 0), 0u);
        }
    }
    EXPECT_EQ(failures, static_cast<int>(glb.size()));
}

// ---- the project's own scenes -----------------------------------------------------------

TEST(OwnScenes, CornellBox) {
    const Scene s = load_gltf(kScenes / "cornell-box.gltf");
    EXPECT_EQ(s.triangles.size(), 32u);  // 5 walls + light = 6 quads, 2 blocks of 5 quads
    EXPECT_EQ(s.degenerate_triangles, 0u);
    EXPECT_EQ(s.emissive_triangles.size(), 2u);
    ASSERT_EQ(s.cameras.size(), 1u);
    EXPECT_NEAR(s.cameras[0].yfov, 2 * std::atan(12.5 / 35), 1e-12);
    EXPECT_EQ(s.materials.size(), 4u);
    for (const Material& m : s.materials) EXPECT_EQ(m.specular, 0.0f);  // Lambertian
    const Material& light = s.materials[s.triangle_material[s.emissive_triangles[0]]];
    EXPECT_FLOAT_EQ(light.emissive.x, 17.0f);
    EXPECT_FLOAT_EQ(light.emissive.y, 12.0f);
    EXPECT_TRUE(s.warnings.empty());
    // The light faces down into the box.
    const std::uint32_t lt = s.emissive_triangles[0];
    EXPECT_EQ(s.vertex_normal[s.triangle_vertices[lt][0]], (Vec3f{0, -1, 0}));
}

TEST(OwnScenes, Furnace) {
    const Scene s = load_gltf(kScenes / "furnace.gltf");
    ASSERT_EQ(s.materials.size(), 2u);
    EXPECT_EQ(s.materials[0].emissive, (Vec3f{1, 1, 1}));
    EXPECT_EQ(s.materials[0].base_color, (Vec3f{0, 0, 0}));
    EXPECT_EQ(s.materials[1].base_color, (Vec3f{0.5f, 0.5f, 0.5f}));
    EXPECT_EQ(s.materials[1].specular, 0.0f);
    // The camera is inside the emitter and outside the diffuse sphere.
    ASSERT_EQ(s.cameras.size(), 1u);
    const double r = length(camera_eye(s.cameras[0]));
    EXPECT_GT(r, 1.0);
    EXPECT_LT(r, 9.0);
    // Every emitter triangle faces the centre (inward), every inner one faces out.
    for (std::size_t t = 0; t < s.triangles.size(); ++t) {
        const Triangle& tri = s.triangles[t];
        const Vec3d c = static_cast<Vec3d>(tri.v0 + tri.v1 + tri.v2) / 3.0;
        const Vec3d n = static_cast<Vec3d>(s.vertex_normal[s.triangle_vertices[t][0]]);
        const bool emitter = s.triangle_material[t] == 0;
        EXPECT_EQ(dot(n, c) < 0, emitter) << "triangle " << t;
    }
}

TEST(OwnScenes, Materials) {
    const Scene s = load_gltf(kScenes / "materials.gltf");
    EXPECT_TRUE(s.warnings.empty());
    EXPECT_EQ(s.strip_fan_triangles, 4u);
    EXPECT_EQ(s.textures.size(), 3u);
    EXPECT_EQ(s.lights.size(), 3u);
    ASSERT_EQ(s.cameras.size(), 2u);
    EXPECT_EQ(s.cameras[1].type, Camera::Type::orthographic);
    EXPECT_FALSE(s.vertex_uv.empty());
    // The checker is sRGB: (40, 90, 200) / 255 decoded to linear.
    const Material& box = s.materials[10 + 1];  // 10 spheres, the ground, then the box
    ASSERT_EQ(box.name, "textured");
    const Texture& checker = s.textures[static_cast<std::size_t>(box.base_color_texture)];
    EXPECT_EQ(checker.filter, Filter::nearest);
    EXPECT_TRUE(checker.srgb);
    EXPECT_NEAR(checker.texels[0].r, srgb_to_linear(40 / 255.0f), 1e-6f);
    EXPECT_NEAR(checker.texels[0].b, srgb_to_linear(200 / 255.0f), 1e-6f);
    // The metallic-roughness texture is linear: G = 64x + 32.
    const Texture& mr = s.textures[static_cast<std::size_t>(box.metallic_roughness_texture)];
    EXPECT_FALSE(mr.srgb);
    EXPECT_EQ(mr.wrap_s, Wrap::mirrored_repeat);
    EXPECT_EQ(mr.wrap_t, Wrap::clamp_to_edge);
    EXPECT_NEAR(mr.texels[1].g, 96 / 255.0f, 1e-6f);
    // The strip and fan triangles have no RAYS.md primID; the others are numbered densely.
    std::uint32_t next = 0;
    for (const std::uint32_t id : s.raysmd_prim_id)
        if (id != kNoRaysPrimId) {
            EXPECT_EQ(id, next++);
        }
    EXPECT_EQ(next, s.triangles.size() - 4);
}

}  // namespace
}  // namespace tripla
