// EXT_mesh_gpu_instancing (instances of the node's mesh, node world x T x R x S), the
// textures of EXT_texture_webp and KHR_texture_basisu, and the one line every extension
// tripla does not implement gets.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

#include "gltf_test_util.h"
#include "image/exr_io.h"

namespace tripla {
namespace {

using test::kSquare;
using test::TestGltf;

struct InstanceValues {
    std::vector<float> t, r, s;  // 3, 4 and 3 per instance
};

// Five instances: translated, rotated about tilted axes, scaled non-uniformly, one mirrored.
InstanceValues five_instances() {
    InstanceValues v;
    for (int i = 0; i < 5; ++i) {
        const float a = 0.4f * static_cast<float>(i);
        const float n = std::sqrt(1.0f + 0.25f + 0.04f);
        v.t.insert(v.t.end(), {1.5f * static_cast<float>(i), 0.25f * static_cast<float>(i), -0.5f});
        v.r.insert(v.r.end(), {std::sin(a) / n, 0.5f * std::sin(a) / n, 0.2f * std::sin(a) / n, std::cos(a)});
        v.s.insert(v.s.end(), {1.0f + 0.1f * static_cast<float>(i), i == 3 ? -1.0f : 0.75f, 1.25f});
    }
    return v;
}

// A square drawn by one node (under a rotated, translated parent) with the instances.
TestGltf gpu_instanced(const InstanceValues& v) {
    TestGltf g;
    g.mesh_of(kSquare, {0, 1, 2, 0, 2, 3});
    const int t = g.accessor(g.view(v.t.data(), v.t.size() * 4), 5126, v.t.size() / 3, "VEC3");
    const int r = g.accessor(g.view(v.r.data(), v.r.size() * 4), 5126, v.r.size() / 4, "VEC4");
    const int s = g.accessor(g.view(v.s.data(), v.s.size() * 4), 5126, v.s.size() / 3, "VEC3");
    g.doc["nodes"].push_back(
        {{"mesh", 0},
         {"translation", {0.5, 0, 0}},
         {"extensions", {{"EXT_mesh_gpu_instancing", {{"attributes", {{"TRANSLATION", t}, {"ROTATION", r}, {"SCALE", s}}}}}}}});
    g.root({{"translation", {1, 2, 3}}, {"rotation", {0, 0.6, 0, 0.8}}, {"children", {0}}});
    g.doc["extensionsUsed"] = {"EXT_mesh_gpu_instancing"};
    g.doc["extensionsRequired"] = {"EXT_mesh_gpu_instancing"};
    return g;
}

// The same instances written as one child node each, the values as the floats' doubles.
TestGltf explicit_nodes(const InstanceValues& v) {
    TestGltf g;
    g.mesh_of(kSquare, {0, 1, 2, 0, 2, 3});
    nlohmann::json children = nlohmann::json::array();
    const auto d = [](float x) { return static_cast<double>(x); };
    for (std::size_t i = 0; i < v.t.size() / 3; ++i) {
        g.doc["nodes"].push_back({{"mesh", 0},
                                  {"translation", {d(v.t[3 * i]), d(v.t[3 * i + 1]), d(v.t[3 * i + 2])}},
                                  {"rotation", {d(v.r[4 * i]), d(v.r[4 * i + 1]), d(v.r[4 * i + 2]), d(v.r[4 * i + 3])}},
                                  {"scale", {d(v.s[3 * i]), d(v.s[3 * i + 1]), d(v.s[3 * i + 2])}}});
        children.push_back(g.doc["nodes"].size() - 1);
    }
    g.doc["nodes"].push_back({{"translation", {0.5, 0, 0}}, {"children", children}});
    g.root({{"translation", {1, 2, 3}}, {"rotation", {0, 0.6, 0, 0.8}}, {"children", {g.doc["nodes"].size() - 1}}});
    return g;
}

LoadOptions with_instancing(Instancing i) {
    LoadOptions o;
    o.instancing = i;
    return o;
}

void expect_same_geometry(const Scene& a, const Scene& b) {
    ASSERT_EQ(a.triangles.size(), b.triangles.size());
    for (std::size_t i = 0; i < a.triangles.size(); ++i)
        for (int k = 0; k < 3; ++k) {
            const Vec3f& p = k == 0 ? a.triangles[i].v0 : k == 1 ? a.triangles[i].v1 : a.triangles[i].v2;
            const Vec3f& q = k == 0 ? b.triangles[i].v0 : k == 1 ? b.triangles[i].v1 : b.triangles[i].v2;
            EXPECT_EQ(p.x, q.x) << "triangle " << i;
            EXPECT_EQ(p.y, q.y) << "triangle " << i;
            EXPECT_EQ(p.z, q.z) << "triangle " << i;
        }
    ASSERT_EQ(a.instances.size(), b.instances.size());
    for (std::size_t i = 0; i < a.instances.size(); ++i)
        for (int r = 0; r < 3; ++r)
            for (int c = 0; c < 4; ++c) {
                EXPECT_EQ(a.instances[i].world_from_object.m[r][c], b.instances[i].world_from_object.m[r][c]);
                EXPECT_EQ(a.instances[i].object_from_world.m[r][c], b.instances[i].object_from_world.m[r][c]);
            }
    EXPECT_EQ(a.raysmd_prim_id, b.raysmd_prim_id);
    EXPECT_EQ(a.vertex_normal.size(), b.vertex_normal.size());
    EXPECT_EQ(a.bounds.lo.x, b.bounds.lo.x);
    EXPECT_EQ(a.bounds.hi.y, b.bounds.hi.y);
    EXPECT_EQ(a.instance_count, b.instance_count);
}

TEST(GpuInstancing, InstancesLoadAsTheEquivalentChildNodes) {
    const InstanceValues v = five_instances();
    for (const Instancing mode : {Instancing::flatten, Instancing::automatic}) {
        const Scene gpu = gpu_instanced(v).load(with_instancing(mode));
        const Scene nodes = explicit_nodes(v).load(with_instancing(mode));
        EXPECT_TRUE(gpu.warnings.empty()) << gpu.warnings.front();
        expect_same_geometry(gpu, nodes);
        EXPECT_EQ(gpu.instance_count, 5u);
    }
}

TEST(GpuInstancing, InstancesAreTwoLevelWithAutoAndCopiesWithOff) {
    const TestGltf g = gpu_instanced(five_instances());
    const Scene instanced = g.load(with_instancing(Instancing::automatic));
    EXPECT_EQ(instanced.prototypes.size(), 1u);
    EXPECT_EQ(instanced.instances.size(), 5u);
    EXPECT_EQ(instanced.triangles.size(), 2u);
    EXPECT_EQ(instanced.drawn_triangle_count, 10u);
    const Scene flat = g.load(with_instancing(Instancing::flatten));
    EXPECT_TRUE(flat.instances.empty());
    EXPECT_EQ(flat.triangles.size(), 10u);
}

TEST(GpuInstancing, NormalizedShortAndByteRotationsAreRead) {
    // A quarter turn about z: (0, 0, sin 45, cos 45) as SHORT and BYTE normalized.
    for (const int type : {5122, 5120}) {
        TestGltf g;
        g.mesh_of(kSquare, {0, 1, 2, 0, 2, 3});
        const double max = type == 5122 ? 32767 : 127;
        const auto c = static_cast<int>(std::lround(max * std::sqrt(0.5)));
        std::vector<unsigned char> bytes;
        const auto put = [&](int x) {
            if (type == 5122) {
                const auto v = static_cast<std::int16_t>(x);
                bytes.insert(bytes.end(), {static_cast<unsigned char>(v & 0xFF), static_cast<unsigned char>((v >> 8) & 0xFF)});
            } else {
                bytes.push_back(static_cast<unsigned char>(static_cast<std::int8_t>(x)));
            }
        };
        for (const int x : {0, 0, c, c, 0, 0, -c, c}) put(x);
        const int r = g.accessor(g.view(bytes.data(), bytes.size()), type, 2, "VEC4");
        g.doc["accessors"][static_cast<std::size_t>(r)]["normalized"] = true;
        g.root({{"mesh", 0}, {"extensions", {{"EXT_mesh_gpu_instancing", {{"attributes", {{"ROTATION", r}}}}}}}});
        g.doc["extensionsRequired"] = {"EXT_mesh_gpu_instancing"};
        g.doc["extensionsUsed"] = {"EXT_mesh_gpu_instancing"};
        const Scene s = g.load();
        ASSERT_EQ(s.triangles.size(), 4u) << type;
        // Vertex (1, 0, 0) of the first triangle turns to (0, 1, 0), then to (0, -1, 0).
        EXPECT_NEAR(s.triangles[0].v1.x, 0, 1e-6) << type;
        EXPECT_NEAR(s.triangles[0].v1.y, 1, 1e-6) << type;
        EXPECT_NEAR(s.triangles[2].v1.y, -1, 1e-6) << type;
    }
}

// One node with TRANSLATION of `n` and ROTATION/SCALE as given.
TestGltf attributes_node(nlohmann::json attributes) {
    TestGltf g;
    g.mesh_of(kSquare, {0, 1, 2, 0, 2, 3});
    g.root({{"mesh", 0}, {"extensions", {{"EXT_mesh_gpu_instancing", {{"attributes", attributes}}}}}});
    g.doc["extensionsRequired"] = {"EXT_mesh_gpu_instancing"};
    g.doc["extensionsUsed"] = {"EXT_mesh_gpu_instancing"};
    return g;
}

TEST(GpuInstancing, BadAttributesAreOneErrorNamingTheNodeAndAttribute) {
    const std::vector<float> t5(15, 0.0f), r4 = {0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1}, s4(12, 1.0f);
    {
        TestGltf g = attributes_node({});
        const int t = g.accessor(g.view(t5.data(), t5.size() * 4), 5126, 5, "VEC3");
        const int r = g.accessor(g.view(r4.data(), r4.size() * 4), 5126, 4, "VEC4");
        g.doc["nodes"][0]["extensions"]["EXT_mesh_gpu_instancing"]["attributes"] = {{"TRANSLATION", t}, {"ROTATION", r}};
        EXPECT_EQ(g.error(), "test.gltf: node 0 EXT_mesh_gpu_instancing: ROTATION (accessor 3) has 4 instances, but "
                             "TRANSLATION has 5 (all instance attributes must have the same count)");
    }
    {
        TestGltf g = attributes_node({});
        const int s = g.accessor(g.view(s4.data(), s4.size() * 4), 5126, 3, "VEC4");
        g.doc["nodes"][0]["extensions"]["EXT_mesh_gpu_instancing"]["attributes"] = {{"SCALE", s}};
        EXPECT_EQ(g.error(), "test.gltf: node 0 EXT_mesh_gpu_instancing: SCALE (accessor 2) must be VEC3");
    }
    {
        TestGltf g = attributes_node({});
        const std::vector<std::uint16_t> q(8, 0);
        const int r = g.accessor(g.view(q.data(), q.size() * 2), 5123, 2, "VEC4");
        g.doc["accessors"][static_cast<std::size_t>(r)]["normalized"] = true;
        g.doc["nodes"][0]["extensions"]["EXT_mesh_gpu_instancing"]["attributes"] = {{"ROTATION", r}};
        EXPECT_EQ(g.error(),
                  "test.gltf: node 0 EXT_mesh_gpu_instancing: ROTATION (accessor 2) must be FLOAT or normalized BYTE/SHORT");
    }
    {
        TestGltf g = attributes_node({});
        const std::vector<std::int16_t> q(6, 1);
        const int t = g.accessor(g.view(q.data(), q.size() * 2), 5122, 2, "VEC3");
        g.doc["nodes"][0]["extensions"]["EXT_mesh_gpu_instancing"]["attributes"] = {{"TRANSLATION", t}};
        EXPECT_EQ(g.error(), "test.gltf: node 0 EXT_mesh_gpu_instancing: TRANSLATION (accessor 2) must be FLOAT");
    }
    {
        TestGltf g = attributes_node({});
        const std::vector<float> zero = {0, 0, 0, 1, 0, 0, 0, 0};
        const int r = g.accessor(g.view(zero.data(), zero.size() * 4), 5126, 2, "VEC4");
        g.doc["nodes"][0]["extensions"]["EXT_mesh_gpu_instancing"]["attributes"] = {{"ROTATION", r}};
        EXPECT_EQ(g.error(), "test.gltf: node 0 EXT_mesh_gpu_instancing: ROTATION (accessor 2): instance 1 is "
                             "[0, 0, 0, 0], not a unit quaternion");
    }
    {
        TestGltf g = attributes_node({{"TRANSLATION", 99}});
        EXPECT_NE(g.error().find("accessor 99"), std::string::npos) << g.error();
    }
}

TEST(GpuInstancing, AMillionInstancesAreEstimatedBeforeTheyAreBuilt) {
    // One accessor of a million translations without a bufferView (zeros): a few bytes of
    // JSON, 136 MB of draws and 24 MB of values, refused at 64 MiB before either exists.
    TestGltf g = attributes_node({});
    g.doc["accessors"].push_back({{"componentType", 5126}, {"count", 1000000}, {"type", "VEC3"}});
    g.doc["nodes"][0]["extensions"]["EXT_mesh_gpu_instancing"]["attributes"] = {{"TRANSLATION", 2}};
    LoadOptions o;
    o.max_memory_bytes = 64u << 20;
    o.instancing = Instancing::automatic;
    const std::string t = g.text();
    try {
        load_gltf_from_memory({reinterpret_cast<const unsigned char*>(t.data()), t.size()}, "test.gltf", ".", o);
        ADD_FAILURE() << "loaded";
    } catch (const MemoryBudgetError& e) {
        EXPECT_NE(std::string(e.what()).find(
                      "test.gltf: 1000000 EXT_mesh_gpu_instancing instances (136 B each) needs an estimated 130 MiB"),
                  std::string::npos)
            << e.what();
    }
    // At 512 MiB they load as a million instances of one prototype.
    o.max_memory_bytes = 512u << 20;
    const Scene s = load_gltf_from_memory({reinterpret_cast<const unsigned char*>(t.data()), t.size()}, "test.gltf", ".", o);
    EXPECT_EQ(s.instances.size(), 1000000u);
    EXPECT_EQ(s.prototypes.size(), 1u);
    EXPECT_LE(s.estimated_bytes, std::uint64_t{512} << 20);
}

// The unit square with TEXCOORD_0 and a base colour texture 0 built by `texture`.
TestGltf textured(const nlohmann::json& texture, const std::vector<std::string>& used,
                  const std::vector<std::string>& required) {
    TestGltf g;
    const int pos = g.positions(kSquare);
    const int idx = g.indices({0, 1, 2, 0, 2, 3});
    const std::vector<float> uv = {0, 0, 1, 0, 1, 1, 0, 1};
    const int t0 = g.accessor(g.view(uv.data(), uv.size() * 4), 5126, 4, "VEC2");
    Image red(1, 1, {"R", "G", "B"});
    red.pixels = {1, 0, 0};
    const std::vector<unsigned char> png = encode_png_preview("red.png", red);
    // A 4 x 4 blue WebP (lossy VP8), written by OpenImageIO's oiiotool.
    static constexpr unsigned char kBlueWebp[] = {
        0x52, 0x49, 0x46, 0x46, 0x42, 0x00, 0x00, 0x00, 0x57, 0x45, 0x42, 0x50, 0x56, 0x50, 0x38, 0x20, 0x36,
        0x00, 0x00, 0x00, 0x10, 0x02, 0x00, 0x9d, 0x01, 0x2a, 0x04, 0x00, 0x04, 0x00, 0x00, 0x00, 0x00, 0x25,
        0xa0, 0x02, 0x74, 0xba, 0x01, 0xf8, 0x01, 0xfa, 0x00, 0x03, 0xc8, 0x00, 0xfe, 0xff, 0xda, 0xa5, 0x05,
        0xff, 0xfc, 0x4f, 0x4e, 0x6f, 0x11, 0x53, 0xca, 0xff, 0xf8, 0x9e, 0x9f, 0xff, 0x0e, 0x3e, 0xa3, 0x0a,
        0x0f, 0xfc, 0x2f, 0xe0, 0x00, 0x00};
    // The start of a KTX2 file (its identifier), which nothing here decodes.
    static constexpr unsigned char kKtx2Start[] = {0xAB, 'K', 'T', 'X', ' ', '2', '0', 0xBB, '\r', '\n', 0x1A, '\n'};
    g.doc["images"] = {{{"bufferView", g.view(png.data(), png.size())}, {"mimeType", "image/png"}},
                       {{"bufferView", g.view(kBlueWebp, sizeof kBlueWebp)}, {"mimeType", "image/webp"}},
                       {{"bufferView", g.view(kKtx2Start, sizeof kKtx2Start)}, {"mimeType", "image/ktx2"}}};
    g.doc["textures"] = nlohmann::json::array({texture});
    g.doc["materials"] = {{{"pbrMetallicRoughness", {{"baseColorTexture", {{"index", 0}}}}}}};
    g.mesh({{"attributes", {{"POSITION", pos}, {"TEXCOORD_0", t0}}}, {"indices", idx}, {"material", 0}});
    g.root({{"mesh", 0}});
    if (!used.empty()) g.doc["extensionsUsed"] = used;
    if (!required.empty()) g.doc["extensionsRequired"] = required;
    return g;
}

TEST(TextureExtensions, WebpSourceIsDecodedThroughOpenImageIO) {
    for (const bool required : {false, true}) {
        // With a PNG fallback (red) and, when required, without one.
        nlohmann::json tex = {{"extensions", {{"EXT_texture_webp", {{"source", 1}}}}}};
        if (!required) tex["source"] = 0;
        const std::vector<std::string> ext = {"EXT_texture_webp"};
        const Scene s = textured(tex, ext, required ? ext : std::vector<std::string>{}).load();
        EXPECT_TRUE(s.warnings.empty()) << s.warnings.front();
        ASSERT_EQ(s.textures.size(), 1u);
        const Rgba c = s.textures[0].texels[5];
        EXPECT_LT(c.r, 0.05f);
        EXPECT_GT(c.b, 0.9f);
    }
}

TEST(TextureExtensions, KtxTextureUsesItsFallbackWithOneWarning) {
    const std::vector<std::string> ext = {"KHR_texture_basisu"};
    const std::string warning =
        "extension 'KHR_texture_basisu' (KTX2 (Basis Universal) textures, which no Debian library decodes) is not "
        "supported: textures use their PNG/JPEG fallback source, or their factors alone";
    {
        const Scene s = textured({{"source", 0}, {"extensions", {{"KHR_texture_basisu", {{"source", 2}}}}}}, ext, {}).load();
        ASSERT_EQ(s.warnings.size(), 1u) << s.warnings[0] << " | " << s.warnings.back();
        EXPECT_EQ(s.warnings[0], warning);
        ASSERT_EQ(s.textures.size(), 1u);
        EXPECT_EQ(s.textures[0].texels[0].r, 1.0f);
    }
    {
        const Scene s = textured({{"extensions", {{"KHR_texture_basisu", {{"source", 2}}}}}}, ext, {}).load();
        ASSERT_EQ(s.warnings.size(), 1u) << s.warnings[0] << " | " << s.warnings.back();
        EXPECT_EQ(s.warnings[0], warning);
        EXPECT_TRUE(s.textures.empty());
    }
    EXPECT_EQ(textured({{"extensions", {{"KHR_texture_basisu", {{"source", 2}}}}}}, ext, ext).error(),
              "test.gltf: extensionsRequired names 'KHR_texture_basisu' (KTX2 (Basis Universal) textures, which no "
              "Debian library decodes), which tripla does not support");
}

struct ExtensionLine {
    const char* name;
    const char* line;  // after "extension '<name>' "
};

TEST(UnsupportedExtensions, EachGetsOneLineSayingWhatIsLeftOut) {
    const ExtensionLine lines[] = {
        {"KHR_materials_anisotropy", "(anisotropic specular) is not supported: highlights are isotropic, from the roughness alone"},
        {"KHR_materials_iridescence", "(thin-film iridescence) is not supported: surfaces show no thin-film colours"},
        {"KHR_materials_dispersion", "(dispersion) is not supported: transmission refracts every wavelength alike"},
        {"KHR_materials_diffuse_transmission", "(diffuse transmission) is not supported: surfaces let no diffuse light through"},
        {"KHR_materials_variants", "(material variants) is not supported: each primitive renders with its default material"},
        {"KHR_materials_pbrSpecularGlossiness",
         "(specular-glossiness materials) is not supported: materials render from their metallic-roughness values "
         "(the defaults when the file has none)"},
        {"KHR_materials_unlit", "(unlit materials) is not supported: unlit materials are shaded as lit metallic-roughness surfaces"},
        {"KHR_animation_pointer", "(animation of properties) is not supported: nothing is animated; the scene renders at rest"},
        {"KHR_xmp_json_ld", "(XMP metadata) is not supported: the metadata is not read (the image is unaffected)"},
        {"KHR_node_visibility", "(node visibility) is not supported: hidden nodes are drawn"},
        {"EXT_lights_image_based", "(image-based lights) is not supported: the environment light is left out (use --env)"},
        {"EXT_texture_avif", "(AVIF textures) is not supported: textures use their PNG/JPEG fallback source, or their factors alone"},
        {"MSFT_texture_dds", "(DDS textures) is not supported: textures use their PNG/JPEG fallback source, or their factors alone"},
        {"MSFT_lod", "(levels of detail) is not supported: only each node's own (most detailed) level is drawn"},
        {"MSFT_packing_occlusionRoughnessMetallic",
         "(packed occlusion-roughness-metallic textures) is not supported: materials use their core textures"},
        {"EXT_mesh_features", "(feature ids) is not supported: the ids are not read (the image is unaffected)"},
        {"EXT_structural_metadata", "(structural metadata) is not supported: the metadata is not read (the image is unaffected)"},
        {"KHR_an_extension_tripla_has_never_heard_of", "is used but not supported; ignored"},
    };
    for (const ExtensionLine& e : lines) {
        // The extension where a file puts it: on the root, the node and the material.
        TestGltf g;
        const int pos = g.positions(kSquare);
        const int idx = g.indices({0, 1, 2, 0, 2, 3});
        g.mesh({{"attributes", {{"POSITION", pos}}}, {"indices", idx}, {"material", 0}});
        g.doc["materials"] = {{{"extensions", {{e.name, nlohmann::json::object()}}}}};
        g.root({{"mesh", 0}, {"extensions", {{e.name, nlohmann::json::object()}}}});
        g.doc["extensions"] = {{e.name, nlohmann::json::object()}};
        g.doc["extensionsUsed"] = {e.name};
        const Scene s = g.load();
        ASSERT_EQ(s.warnings.size(), 1u) << e.name;
        EXPECT_EQ(s.warnings[0], std::string("extension '") + e.name + "' " + e.line);
        g.doc["extensionsRequired"] = {e.name};
        const std::string error = g.error();
        EXPECT_EQ(error.find('\n'), std::string::npos) << error;
        const std::string line = e.line;
        const std::string feature = line[0] == '(' ? " " + line.substr(0, line.find(')') + 1) : "";
        EXPECT_EQ(error, std::string("test.gltf: extensionsRequired names '") + e.name + "'" + feature +
                             ", which tripla does not support");
    }
}

}  // namespace
}  // namespace tripla
