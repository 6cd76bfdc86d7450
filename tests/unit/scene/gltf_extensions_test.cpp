// The loader's texture extensions and vertex attributes: KHR_texture_transform, textures on
// any TEXCOORD_n, COLOR_0, and their bad-input rules (one SceneError naming the field, or a
// warning).
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <numbers>

#include "gltf_test_util.h"
#include "image/exr_io.h"
#include "shading/bsdf_gltf.h"

namespace tripla {
namespace {

using test::kSquare;
using test::TestGltf;

// A 2 x 1 PNG: left texel red, right texel green (sRGB 1 and 0 decode exactly to 1 and 0).
std::vector<unsigned char> red_green_png() {
    Image img(2, 1, {"R", "G", "B"});
    img.pixels = {1, 0, 0, 0, 1, 0};
    return encode_png_preview("rg.png", img);
}

// The unit square with TEXCOORD_0 = (x, y) and TEXCOORD_1 = (1 - x, y), material 0 with a
// base colour texture of `texture_info` on the red/green image (nearest filter).
TestGltf textured_square(const nlohmann::json& texture_info) {
    TestGltf g;
    const int pos = g.positions(kSquare);
    const int idx = g.indices({0, 1, 2, 0, 2, 3});
    const std::vector<float> uv0 = {0, 0, 1, 0, 1, 1, 0, 1};
    const std::vector<float> uv1 = {1, 0, 0, 0, 0, 1, 1, 1};
    const int t0 = g.accessor(g.view(uv0.data(), uv0.size() * 4), 5126, 4, "VEC2");
    const int t1 = g.accessor(g.view(uv1.data(), uv1.size() * 4), 5126, 4, "VEC2");
    const std::vector<unsigned char> png = red_green_png();
    g.doc["images"] = {{{"bufferView", g.view(png.data(), png.size())}, {"mimeType", "image/png"}}};
    g.doc["samplers"] = {{{"magFilter", 9728}}};
    g.doc["textures"] = {{{"source", 0}, {"sampler", 0}}};
    g.doc["materials"] = {{{"pbrMetallicRoughness", {{"baseColorTexture", texture_info}}}}};
    g.mesh({{"attributes", {{"POSITION", pos}, {"TEXCOORD_0", t0}, {"TEXCOORD_1", t1}}},
            {"indices", idx},
            {"material", 0}});
    g.root({{"mesh", 0}});
    return g;
}

std::string error_of(const TestGltf& g) { return g.error(); }

bool has_warning(const Scene& s, const std::string& text) {
    for (const std::string& w : s.warnings)
        if (w.find(text) != std::string::npos) return true;
    return false;
}

TEST(TextureTransform, MatchesTheSpecExample) {
    // KHR_texture_transform's README: offset [0, 1], rotation pi/2, scale 0.5 uses "only the
    // lower left quadrant of the source image, rotated clockwise 90°".
    const TextureMapping m = texture_transform(0, 0, 1, std::numbers::pi / 2, 0.5, 0.5);
    EXPECT_FALSE(m.identity);
    const auto near = [](TexCoord a, float u, float v) {
        return std::abs(a.u - u) < 1e-6f && std::abs(a.v - v) < 1e-6f;
    };
    EXPECT_TRUE(near(m.apply({0, 0}), 0, 1));
    EXPECT_TRUE(near(m.apply({1, 0}), 0, 0.5f));
    EXPECT_TRUE(near(m.apply({1, 1}), 0.5f, 0.5f));
    EXPECT_TRUE(near(m.apply({0, 1}), 0.5f, 1));
    EXPECT_TRUE(texture_transform(3, 0, 0, 0, 1, 1).identity);
}

// Blender's Mapping node (location, rotation, scale in Blender's v-up uv space) becomes the
// extension through io_scene_gltf2's texture_transform_blender_to_gltf; the transform
// applied to glTF uvs must equal the Mapping node applied to Blender uvs (v' = 1 - v).
TEST(TextureTransform, EqualsBlendersMappingNode) {
    const double ox = 0.25, oy = -0.4, rot = 0.7, sx = 2.0, sy = 3.0;
    const double c = std::cos(rot), s = std::sin(rot);
    const TextureMapping m = texture_transform(0, ox - sy * s, 1 - oy - sy * c, rot, sx, sy);
    for (const TexCoord uv : {TexCoord{0.1f, 0.2f}, TexCoord{0.9f, 0.35f}, TexCoord{-1.5f, 2.0f}}) {
        // Blender uv
        const double x = static_cast<double>(uv.u), y = 1.0 - static_cast<double>(uv.v);
        const double bx = c * sx * x - s * sy * y + ox, by = s * sx * x + c * sy * y + oy;
        const TexCoord g = m.apply(uv);
        EXPECT_NEAR(g.u, bx, 1e-5);
        EXPECT_NEAR(g.v, 1.0 - by, 1e-5);
    }
}

TEST(GltfLoad, TextureTransformAndTexCoordOverrideAreRead) {
    const nlohmann::json transform = {{"offset", {0.5, 0}}, {"rotation", 0}, {"scale", {0.5, 1}}, {"texCoord", 1}};
    TestGltf g = textured_square(
        {{"index", 0}, {"texCoord", 0}, {"extensions", {{"KHR_texture_transform", transform}}}});
    g.doc["extensionsUsed"] = {"KHR_texture_transform"};
    g.doc["extensionsRequired"] = {"KHR_texture_transform"};
    const Scene s = g.load();
    const Material& m = s.materials[0];
    ASSERT_EQ(m.base_color_texture, 0);
    EXPECT_EQ(m.base_color_mapping.uv_set, 1u);
    EXPECT_EQ(m.base_color_mapping.m, (std::array<float, 6>{0.5f, 0, 0.5f, 0, 1, 0}));
    // Only the set a texture reads is stored: TEXCOORD_1, not TEXCOORD_0.
    EXPECT_TRUE(s.vertex_uv.empty());
    ASSERT_EQ(s.extra_uv_sets.size(), 1u);
    ASSERT_EQ(s.extra_uv_sets[0].size(), s.vertex_normal.size());
    EXPECT_TRUE(s.vertex_color.empty());
    // Set 1 at u = 0.8 -> 0.5 + 0.5 x 0.8 = 0.9: the right (green) texel; set 0's 0.8 with
    // the same transform would also be green, so probe where they differ: set-1 u = 0.2 ->
    // 0.6 (green), while an ignored transform would read u = 0.2 (red).
    SurfaceUvs uvs;
    uvs.set[0] = {0.9f, 0.5f};
    uvs.set[1] = {0.2f, 0.5f};
    const GltfMaterialParams p = resolve_material(m, s.textures, uvs);
    EXPECT_EQ(p.base_color.r, 0.0f);
    EXPECT_EQ(p.base_color.g, 1.0f);
}

TEST(GltfLoad, TexCoordOneIsReadWithoutTheExtension) {
    const Scene s = textured_square({{"index", 0}, {"texCoord", 1}}).load();
    EXPECT_EQ(s.materials[0].base_color_texture, 0);
    EXPECT_EQ(s.materials[0].base_color_mapping.uv_set, 1u);
    EXPECT_TRUE(s.materials[0].base_color_mapping.identity);
    ASSERT_EQ(s.extra_uv_sets.size(), 1u);
    // The square's vertex 1 is (1, 0, 0): TEXCOORD_1 (1 - x, y) = (0, 0) there.
    EXPECT_EQ(s.extra_uv_sets[0][s.triangle_vertices[0][1]].u, 0.0f);
    EXPECT_EQ(s.extra_uv_sets[0][s.triangle_vertices[0][0]].u, 1.0f);
    EXPECT_FALSE(has_warning(s, "TEXCOORD")) << s.warnings.size();
}

TEST(GltfLoad, TexCoordBeyondTheLastSetIsAWarning) {
    const Scene s = textured_square({{"index", 0}, {"texCoord", 9}}).load();
    EXPECT_EQ(s.materials[0].base_color_texture, -1);
    EXPECT_TRUE(has_warning(s, "uses TEXCOORD_9; tripla reads TEXCOORD_0 to 7"));
    EXPECT_TRUE(s.extra_uv_sets.empty());
}

TEST(GltfLoad, MissingTexCoordSetIsAWarning) {
    TestGltf g = textured_square({{"index", 0}, {"texCoord", 2}});
    const Scene s = g.load();
    EXPECT_TRUE(has_warning(s, "has no TEXCOORD_2; uv (0, 0) used"));
    ASSERT_EQ(s.extra_uv_sets.size(), 2u);
    EXPECT_TRUE(s.extra_uv_sets[0].empty());  // set 1: no texture reads it
    EXPECT_EQ(s.extra_uv_sets[1].size(), s.vertex_normal.size());
}

TEST(GltfLoad, BadTextureTransformsAreErrors) {
    const auto with = [](nlohmann::json ext) {
        return textured_square({{"index", 0}, {"extensions", {{"KHR_texture_transform", ext}}}});
    };
    EXPECT_NE(error_of(with({{"offset", {1}}})).find(
                  "wrong type: materials[0].pbrMetallicRoughness.baseColorTexture.extensions."
                  "KHR_texture_transform.offset must be an array of 2 numbers"),
              std::string::npos)
        << error_of(with({{"offset", {1}}}));
    EXPECT_NE(error_of(with({{"rotation", "90"}})).find("KHR_texture_transform.rotation must be a number"),
              std::string::npos);
    EXPECT_NE(error_of(with({{"scale", {1, "2"}}})).find("KHR_texture_transform.scale must be an array of 2 numbers"),
              std::string::npos);
    EXPECT_NE(error_of(with({{"texCoord", -1}})).find("KHR_texture_transform.texCoord must be a non-negative integer"),
              std::string::npos);
    EXPECT_NE(error_of(with({{"scale", {1e300, 1}}})).find("KHR_texture_transform scale 1e+300 does not fit in a float"),
              std::string::npos)
        << error_of(with({{"scale", {1e300, 1}}}));
    EXPECT_NE(error_of(with({{"rotation", 1e300}})).find("KHR_texture_transform rotation 1e+300 does not fit"),
              std::string::npos);
    EXPECT_NE(error_of(with(42)).find("KHR_texture_transform must be an object"), std::string::npos)
        << error_of(with(42));
}

// A triangle with COLOR_0 of `type` and `component_type` (normalized unless float), the
// values `rgba` (4 per vertex; the alpha column dropped for VEC3), plus a second triangle
// mesh without colours.
TestGltf coloured(const char* type, int component_type, const std::vector<double>& rgba) {
    TestGltf g;
    const int pos = g.positions({0, 0, 0, 1, 0, 0, 0, 1, 0});
    const int n = std::strcmp(type, "VEC3") == 0 ? 3 : 4;
    std::vector<unsigned char> bytes;
    for (std::size_t v = 0; v < 3; ++v)
        for (int k = 0; k < n; ++k) {
            const double x = rgba[4 * v + static_cast<std::size_t>(k)];
            if (component_type == 5126) {
                const auto f = static_cast<float>(x);
                const auto* p = reinterpret_cast<const unsigned char*>(&f);
                bytes.insert(bytes.end(), p, p + 4);
            } else if (component_type == 5121) {
                bytes.push_back(static_cast<unsigned char>(std::lround(x * 255)));
            } else {
                const auto u = static_cast<std::uint16_t>(std::lround(x * 65535));
                const auto* p = reinterpret_cast<const unsigned char*>(&u);
                bytes.insert(bytes.end(), p, p + 2);
            }
        }
    const int stride = component_type == 5126 ? 4 * n : component_type == 5121 ? 4 : 2 * n;
    // u8 VEC3 needs 4-byte aligned elements (glTF 3.6.2.4): pad each to 4 bytes.
    if (component_type == 5121 && n == 3) {
        std::vector<unsigned char> padded;
        for (std::size_t v = 0; v < 3; ++v) {
            padded.insert(padded.end(), bytes.begin() + static_cast<long>(3 * v), bytes.begin() + static_cast<long>(3 * v + 3));
            padded.push_back(0);
        }
        bytes = padded;
    }
    const int view = g.view(bytes.data(), bytes.size(), component_type == 5121 && n == 3 ? stride : 0);
    const int color = g.accessor(view, component_type, 3, type);
    if (component_type != 5126) g.doc["accessors"][static_cast<std::size_t>(color)]["normalized"] = true;
    g.mesh({{"attributes", {{"POSITION", pos}, {"COLOR_0", color}}}});
    g.root({{"mesh", 0}});
    g.root({{"mesh", g.mesh(g.positions({0, 0, 1, 1, 0, 1, 0, 1, 1}))}});
    return g;
}

const std::vector<double> kColours = {1, 0, 0, 0.5, 0, 1, 0, 1, 0.2, 0.4, 0.6, 0.8};

TEST(GltfLoad, VertexColoursOfEveryAllowedType) {
    for (const char* type : {"VEC3", "VEC4"})
        for (const int ct : {5126, 5121, 5123}) {
            SCOPED_TRACE(std::string(type) + " component type " + std::to_string(ct));
            const Scene s = coloured(type, ct, kColours).load();
            ASSERT_EQ(s.vertex_color.size(), s.vertex_normal.size());
            const double tolerance = ct == 5126 ? 1e-7 : ct == 5121 ? 0.51 / 255 : 0.51 / 65535;  // float: input rounding
            for (std::size_t v = 0; v < 3; ++v) {
                const Rgba c = s.vertex_color[s.triangle_vertices[0][v]];
                EXPECT_NEAR(c.r, kColours[4 * v], tolerance);
                EXPECT_NEAR(c.g, kColours[4 * v + 1], tolerance);
                EXPECT_NEAR(c.b, kColours[4 * v + 2], tolerance);
                EXPECT_NEAR(c.a, std::strcmp(type, "VEC3") == 0 ? 1.0 : kColours[4 * v + 3], tolerance);
            }
            // The second mesh has no COLOR_0: white.
            const Rgba w = s.vertex_color[s.triangle_vertices[1][0]];
            EXPECT_EQ(w.r + w.g + w.b + w.a, 4.0f);
        }
}

TEST(GltfLoad, VertexColourMultipliesBaseColour) {
    const Scene s = coloured("VEC4", 5126, kColours).load();
    Material m;
    m.base_color = {0.5f, 0.5f, 0.5f};
    const GltfMaterialParams p = resolve_material(m, s.textures, SurfaceUvs{}, Rgba{0.2f, 0.4f, 0.6f, 0.8f});
    EXPECT_EQ(p.base_color.r, 0.5f * 0.2f);
    EXPECT_EQ(p.base_color.b, 0.5f * 0.6f);
    EXPECT_EQ(p.alpha, 0.8f);
}

TEST(GltfLoad, SceneWithoutColoursStoresNone) {
    TestGltf g;
    g.root({{"mesh", g.mesh_of(kSquare, {0, 1, 2})}});
    const Scene s = g.load();
    EXPECT_TRUE(s.vertex_color.empty());
    EXPECT_TRUE(s.extra_uv_sets.empty());
    EXPECT_TRUE(s.vertex_uv.empty());
}

TEST(GltfLoad, BadVertexColoursAreErrors) {
    {
        TestGltf g = coloured("VEC4", 5126, kColours);
        g.doc["accessors"][1]["type"] = "VEC2";
        EXPECT_NE(g.error().find("accessor 1 (COLOR_0): must be VEC3 or VEC4"), std::string::npos) << g.error();
    }
    {
        TestGltf g = coloured("VEC4", 5121, kColours);
        g.doc["accessors"][1]["normalized"] = false;
        EXPECT_NE(g.error().find("accessor 1 (COLOR_0): must be FLOAT or normalized UNSIGNED_BYTE/UNSIGNED_SHORT"),
                  std::string::npos)
            << g.error();
    }
    {
        TestGltf g = coloured("VEC4", 5126, kColours);
        g.doc["accessors"][1]["count"] = 2;
        EXPECT_NE(g.error().find("COLOR_0 has 2 vertices, POSITION 3"), std::string::npos) << g.error();
    }
    {
        std::vector<double> nan = kColours;
        nan[5] = std::nan("");
        EXPECT_NE(coloured("VEC4", 5126, nan).error().find("accessor 1 (COLOR_0): vertex 1 is not finite"),
                  std::string::npos);
    }
    {
        std::vector<double> big = kColours;
        big[0] = 2;
        const Scene s = coloured("VEC4", 5126, big).load();
        EXPECT_TRUE(has_warning(s, "accessor 1 (COLOR_0): values outside [0, 1] clamped"));
        EXPECT_EQ(s.vertex_color[s.triangle_vertices[0][0]].r, 1.0f);
    }
}

}  // namespace
}  // namespace tripla
