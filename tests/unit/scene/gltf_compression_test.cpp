// KHR_mesh_quantization, EXT_meshopt_compression and KHR_draco_mesh_compression: the
// committed optimiser outputs in scenes/packed (tools/gen_scenes/packed.sh) load as their
// uncompressed originals, within the quantisation's error, with the same stored form; corrupt
// streams and disagreeing counts are refused in one line naming the bufferView or primitive.
// The Khronos validator's results for these files are in scenes/README.md: it runs on npm,
// which CI does not have, so it is not run here.
#include <gtest/gtest.h>
#include <meshoptimizer.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <limits>
#include <nlohmann/json.hpp>
#include <ostream>
#include <string>
#include <utility>
#include <vector>

#include "gltf_test_util.h"
#include "io/memory_budget.h"
#include "scene/draco_stream_claims.h"
#include "scene/gltf_load.h"
#include "scene/scene_summary.h"

namespace tripla {
namespace {

const std::filesystem::path kScenes = std::filesystem::path(TRIPLA_SOURCE_DIR) / "scenes";
const std::filesystem::path kPacked = kScenes / "packed";

std::vector<unsigned char> read_bytes(const std::filesystem::path& p) {
    std::ifstream in(p, std::ios::binary);
    return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

// A GLB split into its JSON and its BIN chunk, and joined again.
struct Glb {
    nlohmann::json doc;
    std::vector<unsigned char> bin;

    explicit Glb(const std::filesystem::path& p) {
        const std::vector<unsigned char> b = read_bytes(p);
        std::uint32_t json_length = 0, bin_length = 0;
        std::memcpy(&json_length, b.data() + 12, 4);
        doc = nlohmann::json::parse(b.begin() + 20, b.begin() + 20 + json_length);
        const std::size_t bin_at = 20 + json_length;
        if (bin_at + 8 <= b.size()) {
            std::memcpy(&bin_length, b.data() + bin_at, 4);
            bin.assign(b.begin() + static_cast<std::ptrdiff_t>(bin_at + 8),
                       b.begin() + static_cast<std::ptrdiff_t>(bin_at + 8 + bin_length));
        }
    }

    std::vector<unsigned char> bytes() const {
        std::string text = doc.dump();
        text.resize((text.size() + 3) / 4 * 4, ' ');
        std::vector<unsigned char> out(12);
        const auto put = [&](std::uint32_t v) {
            const auto* p = reinterpret_cast<const unsigned char*>(&v);
            out.insert(out.end(), p, p + 4);
        };
        std::memcpy(out.data(), "glTF", 4);
        const std::uint32_t version = 2;
        std::memcpy(out.data() + 4, &version, 4);
        put(static_cast<std::uint32_t>(text.size()));
        put(0x4E4F534Au);  // "JSON"
        out.insert(out.end(), text.begin(), text.end());
        if (!bin.empty()) {
            std::vector<unsigned char> padded = bin;
            padded.resize((padded.size() + 3) / 4 * 4, 0);
            put(static_cast<std::uint32_t>(padded.size()));
            put(0x004E4942u);  // "BIN\0"
            out.insert(out.end(), padded.begin(), padded.end());
        }
        const auto total = static_cast<std::uint32_t>(out.size());
        std::memcpy(out.data() + 8, &total, 4);
        return out;
    }

    Scene load(const LoadOptions& options = {}) const {
        const std::vector<unsigned char> b = bytes();
        return load_gltf_from_memory(b, "edited.glb", kPacked, options);
    }

    // The loader's message, or "" when the file loads.
    std::string error(const LoadOptions& options = {}) const {
        try {
            load(options);
        } catch (const SceneError& e) {
            return e.what();
        }
        return "";
    }
};

// A triangle corner as stored: world position, normal and TEXCOORD_0 (zero when none).
struct Corner {
    Vec3d p, n;
    double u = 0, v = 0;
};

std::vector<Corner> corners(const Scene& s) {
    std::vector<Corner> out;
    for (std::size_t t = 0; t < s.triangles.size(); ++t) {
        const Triangle& tri = s.triangles[t];
        const Vec3f p[3] = {tri.v0, tri.v1, tri.v2};
        for (int k = 0; k < 3; ++k) {
            const std::uint32_t i = s.triangle_vertices[t][static_cast<std::size_t>(k)];
            Corner c{static_cast<Vec3d>(p[k]), static_cast<Vec3d>(s.vertex_normal[i])};
            // The uv as the material's textures read it: gltfpack's dequantisation of uvs is
            // the material's KHR_texture_transform.
            if (!s.vertex_uv.empty()) {
                const Material& m = s.materials[s.triangle_material[t]];
                const TextureMapping& mapping =
                    m.base_color_texture >= 0 ? m.base_color_mapping : m.normal_mapping;
                const TexCoord uv = mapping.apply(s.vertex_uv[i]);
                c.u = static_cast<double>(uv.u);
                c.v = static_cast<double>(uv.v);
            }
            out.push_back(c);
        }
    }
    return out;
}

double distance(Vec3d a, Vec3d b) { return length(a - b); }

struct CornerErrors {
    double position = 0, normal = 0, uv = 0;
};

// For every corner of `a`, the corner of `b` nearest to it (position, normal and uv each
// measured against its own tolerance), both ways: the largest position, normal and uv
// differences of the matched pairs. Corners at one position with different normals or uvs
// (a cube's edges, uv seams) find their own partners this way.
CornerErrors corner_errors(const Scene& a, const Scene& b, const CornerErrors& tolerance) {
    const std::vector<Corner> ca = corners(a), cb = corners(b);
    CornerErrors worst;
    const auto one_way = [&](const std::vector<Corner>& from, const std::vector<Corner>& to) {
        for (const Corner& p : from) {
            double best = std::numeric_limits<double>::infinity();
            CornerErrors at;
            for (const Corner& q : to) {
                const CornerErrors e{distance(p.p, q.p), distance(p.n, q.n), std::hypot(p.u - q.u, p.v - q.v)};
                const double score = std::max({e.position / tolerance.position, e.normal / tolerance.normal,
                                               e.uv / tolerance.uv});
                if (score < best) {
                    best = score;
                    at = e;
                }
            }
            worst.position = std::max(worst.position, at.position);
            worst.normal = std::max(worst.normal, at.normal);
            worst.uv = std::max(worst.uv, at.uv);
        }
    };
    one_way(ca, cb);
    one_way(cb, ca);
    return worst;
}

struct Variant {
    const char* original;  // in scenes/
    const char* file;      // in scenes/packed/
    // The largest position error the encoding allows, in object-space (here world) metres
    // (normals and uvs: kNormalError, kUvError):
    // 14-bit positions over the scene's largest extent E (gltfpack quantises the whole scene on
    // one grid carried by the node transform; glTF-Transform's Draco quantises each mesh's box,
    // never larger) round each coordinate by at most E / (2^14 - 1) / 2, so a corner moves by
    // at most sqrt(3)/2 of the step E / 16383. Cornell box: E = 0.5592 m, step 0.034 mm;
    // normal-map: E = 6 m, step 0.37 mm.
    double max_error;
};

void PrintTo(const Variant& v, std::ostream* os) { *os << v.file; }

constexpr double kCornellStep = 0.5592 / 16383;
constexpr double kNormalMapStep = 6.0 / 16383;
const double kHalfDiagonal = std::sqrt(3.0) / 2;
// Normals: gltfpack stores 8-bit normalized bytes (-cc octahedral 8-bit), glTF-Transform's
// Draco 10-bit octahedral normals; half a step of 1/127 per component moves a unit normal by
// at most sqrt(3) x 0.0039 = 0.0068 before renormalisation, octahedral a little more: 0.01.
// Measured up to 0.0071 (-cc).
constexpr double kNormalError = 0.01;
// Uvs as the textures read them (after KHR_texture_transform, which carries gltfpack's uv
// scale): 12 bits over normal-map's 16-unit uv range is a step of 16 / 4095 = 0.0039; measured
// up to 0.00017.
constexpr double kUvError = 16.0 / 4095;

class PackedScenes : public testing::TestWithParam<Variant> {};

TEST_P(PackedScenes, LoadAsTheirOriginalWithinTheQuantisationError) {
    const Variant& v = GetParam();
    const Scene original = load_gltf(kScenes / v.original);
    const Scene packed = load_gltf(kPacked / v.file);
    EXPECT_TRUE(packed.warnings.empty()) << packed.warnings.front();
    ASSERT_EQ(packed.triangles.size(), original.triangles.size());
    const CornerErrors tolerance{v.max_error, kNormalError, kUvError};
    const CornerErrors error = corner_errors(packed, original, tolerance);
    std::printf("%s: largest corner error: position %.3g m (bound %.3g m), normal %.3g, uv %.3g\n", v.file,
                error.position, v.max_error, error.normal, error.uv);
    EXPECT_LE(error.position, v.max_error);
    EXPECT_LE(error.normal, kNormalError);
    EXPECT_LE(error.uv, kUvError);
    for (int axis = 0; axis < 3; ++axis) {
        const Bounds3d a = static_cast<Bounds3d>(packed.bounds), b = static_cast<Bounds3d>(original.bounds);
        EXPECT_NEAR(a.lo[axis], b.lo[axis], v.max_error) << axis;
        EXPECT_NEAR(a.hi[axis], b.hi[axis], v.max_error) << axis;
    }
    // After decoding, the stored form is the uncompressed scene's: the same arrays, the same
    // bytes per triangle as --info reports them.
    EXPECT_EQ(packed.vertex_normal.size(), original.vertex_normal.size());
    EXPECT_EQ(packed.vertex_uv.size(), original.vertex_uv.size());
    EXPECT_EQ(packed.vertex_tangent.size(), original.vertex_tangent.size());
    EXPECT_EQ(packed.emissive_triangles.size(), original.emissive_triangles.size());
    EXPECT_DOUBLE_EQ(mesh_bytes_per_triangle(packed).total(), mesh_bytes_per_triangle(original).total());
}

INSTANTIATE_TEST_SUITE_P(
    Gltfpack, PackedScenes,
    testing::Values(Variant{"cornell-box.gltf", "cornell-box.glb", kHalfDiagonal * kCornellStep},
                    Variant{"cornell-box.gltf", "cornell-box-c.glb", kHalfDiagonal * kCornellStep},
                    Variant{"cornell-box.gltf", "cornell-box-cc.glb", kHalfDiagonal * kCornellStep},
                    Variant{"cornell-box.gltf", "cornell-box-cf.glb", kHalfDiagonal * kCornellStep},
                    Variant{"cornell-box.gltf", "cornell-box-draco.glb", kHalfDiagonal * kCornellStep},
                    Variant{"blender/normal-map.glb", "normal-map.glb", kHalfDiagonal * kNormalMapStep},
                    Variant{"blender/normal-map.glb", "normal-map-c.glb", kHalfDiagonal * kNormalMapStep},
                    Variant{"blender/normal-map.glb", "normal-map-cc.glb", kHalfDiagonal * kNormalMapStep},
                    Variant{"blender/normal-map.glb", "normal-map-cf.glb", kHalfDiagonal * kNormalMapStep},
                    Variant{"blender/normal-map.glb", "normal-map-draco.glb", kHalfDiagonal * kNormalMapStep},
                    Variant{"blender/normal-map.glb", "normal-map-q-draco.glb", kHalfDiagonal * kNormalMapStep}),
    [](const testing::TestParamInfo<Variant>& param) {
        std::string name = param.param.file;
        name = name.substr(0, name.find('.'));
        std::replace(name.begin(), name.end(), '-', '_');
        return name;
    });

bool one_line(const std::string& s) { return s.find('\n') == std::string::npos && !s.empty(); }

// ---- KHR_mesh_quantization ---------------------------------------------------------------

TEST(MeshQuantization, IntegerPositionsWithoutTheExtensionAreRefused) {
    Glb glb(kPacked / "cornell-box.glb");
    glb.doc.erase("extensionsRequired");
    glb.doc["extensionsUsed"].erase(std::find(glb.doc["extensionsUsed"].begin(), glb.doc["extensionsUsed"].end(),
                                              "KHR_mesh_quantization"));
    const std::string e = glb.error();
    EXPECT_NE(e.find("(POSITION): must be FLOAT (integer types need KHR_mesh_quantization, which the file does "
                     "not use)"),
              std::string::npos)
        << e;
    EXPECT_TRUE(one_line(e)) << e;
}

TEST(MeshQuantization, NormalsMustBeNormalizedSignedTypes) {
    Glb glb(kPacked / "cornell-box.glb");
    // Accessor 1 is the first primitive's NORMAL, normalized BYTE: unsigned is not in the table.
    ASSERT_EQ(glb.doc["accessors"][1]["componentType"], 5120);
    glb.doc["accessors"][1]["componentType"] = 5121;
    const std::string e = glb.error();
    EXPECT_NE(e.find("accessor 1 (NORMAL): must be FLOAT or one of KHR_mesh_quantization's types for NORMAL"),
              std::string::npos)
        << e;
}

// ---- EXT_meshopt_compression -------------------------------------------------------------

TEST(MeshoptCompression, CorruptStreamNamesTheBufferView) {
    Glb glb(kPacked / "cornell-box-c.glb");
    const std::size_t at = glb.doc["bufferViews"][0]["extensions"]["EXT_meshopt_compression"].value("byteOffset", 0u);
    glb.bin[at] = 0x00;  // the vertex stream's header byte (0xa0, version 0)
    std::string e = glb.error();
    EXPECT_NE(e.find("edited.glb: bufferView 0 (EXT_meshopt_compression): cannot decode: its header names an "
                     "encoding version meshoptimizer 0.18 does not decode"),
              std::string::npos)
        << e;
    EXPECT_TRUE(one_line(e)) << e;

    Glb truncated(kPacked / "cornell-box-c.glb");
    truncated.doc["bufferViews"][2]["extensions"]["EXT_meshopt_compression"]["byteLength"] = 8;
    e = truncated.error();
    EXPECT_NE(e.find("bufferView 2 (EXT_meshopt_compression): cannot decode: the stream is truncated or malformed"),
              std::string::npos)
        << e;
    EXPECT_TRUE(one_line(e)) << e;
}

// gltfpack -cf: the extension is used, not required, and every compressed view's own bytes
// are in cornell-box-cf.fallback.bin. A stream that cannot be decoded is read from there with
// one warning; the scene is the uncorrupted file's, value for value (the fallback holds what
// the stream decodes to). Required, the same corruption stays an error.
TEST(MeshoptCompression, CorruptStreamWithARealFallbackReadsTheFallbackAndWarns) {
    const Glb original(kPacked / "cornell-box-cf.glb");
    const Scene expected = original.load();
    for (const int view : {0, 2}) {
        Glb glb(kPacked / "cornell-box-cf.glb");
        const std::size_t at =
            glb.doc["bufferViews"][view]["extensions"]["EXT_meshopt_compression"].value("byteOffset", 0u);
        glb.bin[at] = 0x00;  // the stream's header byte (0xa0 vertex, 0xe1 index, version 0 / 1)
        const Scene s = glb.load();
        const std::string warning = "bufferView " + std::to_string(view) +
                                    " (EXT_meshopt_compression): cannot decode: its header names an encoding "
                                    "version meshoptimizer 0.18 does not decode; read from its fallback in buffer 1 "
                                    "instead";
        EXPECT_EQ(std::count(s.warnings.begin(), s.warnings.end(), warning), 1) << testing::PrintToString(s.warnings);
        ASSERT_EQ(s.triangles.size(), expected.triangles.size());
        const std::vector<Corner> a = corners(s), b = corners(expected);
        ASSERT_EQ(a.size(), b.size());
        for (std::size_t i = 0; i < a.size(); ++i) {
            EXPECT_EQ(a[i].p, b[i].p) << i;
            EXPECT_EQ(a[i].n, b[i].n) << i;
        }
        EXPECT_EQ(s.triangle_material, expected.triangle_material);

        glb.doc["extensionsRequired"].push_back("EXT_meshopt_compression");
        const std::string e = glb.error();
        EXPECT_NE(e.find("bufferView " + std::to_string(view) + " (EXT_meshopt_compression): cannot decode: its header"),
                  std::string::npos)
            << e;
        EXPECT_TRUE(one_line(e)) << e;
    }
    // Nothing of it warns on the file as written.
    for (const std::string& w : expected.warnings) EXPECT_EQ(w.find("EXT_meshopt_compression"), std::string::npos) << w;
}

TEST(MeshoptCompression, InvalidModesAndStridesAreRefusedBeforeDecoding) {
    const auto error_with = [](int view, const char* key, const nlohmann::json& value) {
        Glb glb(kPacked / "cornell-box-c.glb");
        glb.doc["bufferViews"][view]["extensions"]["EXT_meshopt_compression"][key] = value;
        return glb.error();
    };
    EXPECT_NE(error_with(0, "mode", "POINTS").find("bufferView 0 (EXT_meshopt_compression): mode 'POINTS' is not"),
              std::string::npos);
    EXPECT_NE(error_with(0, "byteStride", 6).find("byteStride 6 must be a multiple of 4 from 4 to 256"),
              std::string::npos);
    EXPECT_NE(error_with(2, "byteStride", 1).find("bufferView 2 (EXT_meshopt_compression): byteStride 1 must be 2 "
                                                  "or 4 for TRIANGLES"),
              std::string::npos);
    EXPECT_NE(error_with(2, "count", 4).find("count 4 is not a multiple of 3 for TRIANGLES"), std::string::npos);
    EXPECT_NE(error_with(2, "filter", "OCTAHEDRAL").find("filter OCTAHEDRAL is only allowed with mode ATTRIBUTES"),
              std::string::npos);
    EXPECT_NE(error_with(1, "filter", "QUATERNION").find("byteStride 4 must be 8 for QUATERNION"), std::string::npos);
    EXPECT_NE(error_with(0, "filter", "LOG").find("filter 'LOG' is not NONE, OCTAHEDRAL, QUATERNION or EXPONENTIAL"),
              std::string::npos);
    EXPECT_NE(error_with(0, "count", 5000000000.0).find("more than the 2^31 - 1 tripla reads"), std::string::npos);
    EXPECT_NE(error_with(0, "count", 1e300).find("more than the 2^31 - 1 tripla reads"), std::string::npos);
    EXPECT_NE(error_with(0, "count", -1).find("wrong type: bufferViews[0].extensions.EXT_meshopt_compression.count "
                                              "must be a non-negative integer"),
              std::string::npos);
    EXPECT_NE(error_with(0, "buffer", 1).find("an EXT_meshopt_compression fallback buffer, which has no bytes"),
              std::string::npos);
    EXPECT_NE(error_with(0, "buffer", 7).find("refers to buffer 7, but the file has"), std::string::npos);
}

TEST(MeshoptCompression, DecodedSizeIsReservedBeforeDecoding) {
    Glb glb(kPacked / "cornell-box-c.glb");
    auto& ext = glb.doc["bufferViews"][0]["extensions"]["EXT_meshopt_compression"];
    ext["count"] = 2000000000;
    ext["byteStride"] = 252;
    glb.doc["bufferViews"][0]["byteStride"] = 252;
    LoadOptions options;
    options.max_memory_bytes = 64ull << 20;
    try {
        glb.load(options);
        FAIL() << "loaded";
    } catch (const MemoryBudgetError& e) {
        EXPECT_NE(std::string(e.what()).find("bufferView 0 (EXT_meshopt_compression) decoded (2000000000 elements"),
                  std::string::npos)
            << e.what();
    }
}

TEST(MeshoptCompression, PlainViewIntoAFallbackBufferIsRefused) {
    Glb glb(kPacked / "cornell-box-c.glb");
    glb.doc["bufferViews"][1].erase("extensions");
    const std::string e = glb.error();
    EXPECT_NE(e.find("bufferView 1 refers to buffer 1, an EXT_meshopt_compression fallback buffer without bytes "
                     "in the file, but is not compressed itself"),
              std::string::npos)
        << e;
}

// A square whose positions are meshopt-encoded through the EXPONENTIAL filter and whose
// indices are an INDICES sequence, in a .gltf whose fallback buffer has no uri (gltfpack
// writes these for float data and for index lists that are not triangle lists).
TEST(MeshoptCompression, ExponentialFilterAndIndexSequenceDecode) {
    const std::vector<float> xyz = {0.f, 0.f, 0.f, 1.5f, 0.f, 0.f, 1.5f, 0.25f, 0.f, 0.f, 0.25f, -3.f};
    std::vector<std::uint32_t> filtered(12);
    meshopt_encodeFilterExp(filtered.data(), 4, 12, 15, xyz.data());
    std::vector<unsigned char> vertex_stream(meshopt_encodeVertexBufferBound(4, 12));
    vertex_stream.resize(
        meshopt_encodeVertexBuffer(vertex_stream.data(), vertex_stream.size(), filtered.data(), 4, 12));
    const std::vector<std::uint32_t> idx = {0, 1, 2, 0, 2, 3};
    std::vector<unsigned char> index_stream(meshopt_encodeIndexSequenceBound(6, 4));
    index_stream.resize(meshopt_encodeIndexSequence(index_stream.data(), index_stream.size(), idx.data(), 6));
    std::vector<unsigned char> bin = vertex_stream;
    while (bin.size() % 4) bin.push_back(0);
    const std::size_t index_at = bin.size();
    bin.insert(bin.end(), index_stream.begin(), index_stream.end());

    nlohmann::json doc = {
        {"asset", {{"version", "2.0"}}},
        {"extensionsUsed", {"EXT_meshopt_compression"}},
        {"extensionsRequired", {"EXT_meshopt_compression"}},
        {"buffers",
         {{{"byteLength", bin.size()}, {"uri", "data:application/octet-stream;base64," + test::base64(bin)}},
          {{"byteLength", 72}, {"extensions", {{"EXT_meshopt_compression", {{"fallback", true}}}}}}}},
        {"bufferViews",
         {{{"buffer", 1},
           {"byteLength", 48},
           {"byteStride", 12},
           {"extensions",
            {{"EXT_meshopt_compression",
              {{"buffer", 0},
               {"byteLength", vertex_stream.size()},
               {"byteStride", 12},
               {"count", 4},
               {"mode", "ATTRIBUTES"},
               {"filter", "EXPONENTIAL"}}}}}},
          {{"buffer", 1},
           {"byteOffset", 48},
           {"byteLength", 24},
           {"extensions",
            {{"EXT_meshopt_compression",
              {{"buffer", 0},
               {"byteOffset", index_at},
               {"byteLength", index_stream.size()},
               {"byteStride", 4},
               {"count", 6},
               {"mode", "INDICES"}}}}}}}},
        {"accessors",
         {{{"bufferView", 0}, {"componentType", 5126}, {"count", 4}, {"type", "VEC3"}},
          {{"bufferView", 1}, {"componentType", 5125}, {"count", 6}, {"type", "SCALAR"}}}},
        {"meshes", {{{"primitives", {{{"attributes", {{"POSITION", 0}}}, {"indices", 1}}}}}}},
        {"nodes", {{{"mesh", 0}}}},
        {"scenes", {{{"nodes", {0}}}}},
        {"scene", 0}};
    const std::string text = doc.dump();
    const Scene s =
        load_gltf_from_memory({reinterpret_cast<const unsigned char*>(text.data()), text.size()}, "exp.gltf", ".");
    ASSERT_EQ(s.triangles.size(), 2u);
    // 15-bit mantissas: these values are exact.
    EXPECT_EQ(s.triangles[0].v1.x, 1.5f);
    EXPECT_EQ(s.triangles[0].v2.y, 0.25f);
    EXPECT_EQ(s.triangles[1].v2.z, -3.f);
    EXPECT_EQ(s.bounds.hi.x, 1.5f);
}

// gltfpack -mi -cc writes EXT_mesh_gpu_instancing's ROTATION through the QUATERNION filter
// (and TRANSLATION, SCALE through EXPONENTIAL): every instance's transform is the one
// instanced-mi.glb (ROTATION as plain normalized shorts) gives, within the filter's
// quantisation. QUATERNION keeps the three smallest components in K bits (gltfpack's rotation
// bits, -ar, 12 by default; the measured 5.5e-4 fits 12),
// each rounded by at most 1/sqrt(2) / (2^(K-1) - 1) / 2 = 1.7e-4, and rebuilds the fourth
// from the unit norm; a rotation matrix entry, quadratic in the components, moves by at most
// about 8 x that: 1.5e-3 a unit of scale. Translations, EXPONENTIAL with a shared exponent,
// and the mesh's quantisation grid carried by the node transform are as exact. A decode
// that skips the filter or reads its components in another order moves entries by > 0.1.
TEST(MeshoptCompression, QuaternionFilteredInstanceRotationsDecode) {
    const Glb cc(kPacked / "instanced-mi-cc.glb");
    int quaternion_views = 0;
    for (const auto& v : cc.doc["bufferViews"])
        if (v.contains("extensions") && v["extensions"]["EXT_meshopt_compression"].value("filter", "") == "QUATERNION")
            ++quaternion_views;
    ASSERT_GE(quaternion_views, 1) << "instanced-mi-cc.glb has no QUATERNION-filtered view";
    LoadOptions options;
    options.instancing = Instancing::automatic;
    const Scene a = cc.load(options);
    const Scene b = Glb(kPacked / "instanced-mi.glb").load(options);
    ASSERT_EQ(a.instances.size(), b.instances.size());
    ASSERT_GT(a.instances.size(), 0u);
    double worst = 0;
    for (std::size_t i = 0; i < a.instances.size(); ++i)
        for (int r = 0; r < 3; ++r)
            for (int c = 0; c < 4; ++c) {
                const double x = static_cast<double>(a.instances[i].world_from_object.m[r][c]);
                const double y = static_cast<double>(b.instances[i].world_from_object.m[r][c]);
                // Entries carry the node's scale (gltfpack's dequantisation): relative to the
                // row's largest entry.
                double row = 0;
                for (int k = 0; k < 3; ++k)
                    row = std::max(row, std::abs(static_cast<double>(b.instances[i].world_from_object.m[r][k])));
                worst = std::max(worst, std::abs(x - y) / std::max(row, 1e-30) * (c < 3 ? 1.0 : 0.0));
                if (c == 3) {
                    EXPECT_NEAR(x, y, 1e-3 * (1 + std::abs(y))) << "instance " << i << " translation " << r;
                }
            }
    EXPECT_LT(worst, 1.5e-3);
    EXPECT_EQ(a.triangles.size(), b.triangles.size());
    std::printf("QUATERNION: largest rotation-scale entry difference %.3g of its row\n", worst);
}

// ---- KHR_draco_mesh_compression ----------------------------------------------------------

TEST(DracoCompression, CorruptStreamNamesThePrimitive) {
    Glb glb(kPacked / "cornell-box-draco.glb");
    const nlohmann::json& ext = glb.doc["meshes"][0]["primitives"][0]["extensions"]["KHR_draco_mesh_compression"];
    const nlohmann::json& view = glb.doc["bufferViews"][ext["bufferView"].get<int>()];
    const std::size_t at = view.value("byteOffset", 0u);
    std::memcpy(glb.bin.data() + at, "OCARD", 5);  // the stream's magic is "DRACO"
    std::string e = glb.error();
    EXPECT_NE(e.find("mesh 0 primitive 0 (KHR_draco_mesh_compression): cannot decode the Draco stream in bufferView "),
              std::string::npos)
        << e;
    EXPECT_TRUE(one_line(e)) << e;

    Glb truncated(kPacked / "cornell-box-draco.glb");
    const int v = ext["bufferView"].get<int>();
    truncated.doc["bufferViews"][v]["byteLength"] = truncated.doc["bufferViews"][v]["byteLength"].get<int>() / 2;
    e = truncated.error();
    EXPECT_NE(e.find("mesh 0 primitive 0 (KHR_draco_mesh_compression): cannot decode the Draco stream in bufferView "),
              std::string::npos)
        << e;
    EXPECT_TRUE(one_line(e)) << e;
}

TEST(DracoCompression, CountsAndComponentsMustAgreeWithTheAccessors) {
    Glb glb(kPacked / "cornell-box-draco.glb");
    nlohmann::json& prim = glb.doc["meshes"][0]["primitives"][0];
    for (const auto& [name, accessor] : prim["attributes"].items()) {
        nlohmann::json& a = glb.doc["accessors"][accessor.get<int>()];
        a["count"] = a["count"].get<int>() + 1;
    }
    std::string e = glb.error();
    EXPECT_NE(e.find("mesh 0 primitive 0 (KHR_draco_mesh_compression): the Draco stream has "), std::string::npos)
        << e;
    EXPECT_NE(e.find(" points, but accessor "), std::string::npos) << e;

    Glb indices(kPacked / "cornell-box-draco.glb");
    nlohmann::json& i = indices.doc["accessors"][indices.doc["meshes"][0]["primitives"][0]["indices"].get<int>()];
    i["count"] = i["count"].get<int>() + 3;
    e = indices.error();
    EXPECT_NE(e.find(" triangles, but indices accessor "), std::string::npos) << e;

    Glb components(kPacked / "cornell-box-draco.glb");
    nlohmann::json& normal =
        components.doc["accessors"][components.doc["meshes"][0]["primitives"][0]["attributes"]["NORMAL"].get<int>()];
    normal["type"] = "VEC4";
    e = components.error();
    EXPECT_NE(e.find("(NORMAL) has 3 components, but accessor "), std::string::npos) << e;

    Glb missing(kPacked / "cornell-box-draco.glb");
    missing.doc["meshes"][0]["primitives"][0]["extensions"]["KHR_draco_mesh_compression"]["attributes"]["NORMAL"] = 9;
    e = missing.error();
    EXPECT_NE(e.find("NORMAL names Draco attribute 9, which the stream does not have"), std::string::npos) << e;
}

// The claims read by hand from a Draco stream's header (scene/draco_stream_claims.h), in each
// layout libdraco 1.5.5 reads: sequential and edgebreaker, uint32 counts before 2.0 / 2.2 and
// varUI32 after, edgebreaker's num_new_vertices before 2.2, metadata skipped.
TEST(DracoCompression, StreamClaimsAreReadInEveryBitstreamLayout) {
    using Bytes = std::vector<unsigned char>;
    const auto header = [](unsigned major, unsigned minor, unsigned method, unsigned flags = 0) {
        return Bytes{'D', 'R', 'A', 'C', 'O', static_cast<unsigned char>(major), static_cast<unsigned char>(minor), 1,
                     static_cast<unsigned char>(method), static_cast<unsigned char>(flags & 0xff),
                     static_cast<unsigned char>(flags >> 8)};
    };
    const auto cat = [](Bytes a, const Bytes& b) {
        a.insert(a.end(), b.begin(), b.end());
        return a;
    };
    const Bytes u32_300{0x2c, 0x01, 0, 0}, u32_1000{0xe8, 0x03, 0, 0};
    const Bytes var_300{0xac, 0x02}, var_1000{0xe8, 0x07};
    const auto read = [](const Bytes& b) {
        detail::DracoStreamClaims c;
        const std::string why = detail::read_draco_stream_claims(b, c);
        return std::make_pair(why, c);
    };
    const auto expect = [&](const Bytes& b, bool edgebreaker, const char* what) {
        const auto [why, c] = read(b);
        EXPECT_EQ(why, "") << what;
        EXPECT_EQ(c.edgebreaker, edgebreaker) << what;
        EXPECT_EQ(c.faces, 1000u) << what;
        EXPECT_EQ(c.vertices, 300u) << what;
    };
    expect(cat(cat(header(2, 2, 0), var_1000), var_300), false, "sequential 2.2");
    expect(cat(cat(header(2, 1, 0), u32_1000), u32_300), false, "sequential 2.1");
    expect(cat(cat(cat(header(2, 2, 1), {0}), var_300), var_1000), true, "edgebreaker 2.2");
    expect(cat(cat(cat(cat(header(2, 1, 1), {0}), {5}), var_300), var_1000), true, "edgebreaker 2.1");
    expect(cat(cat(cat(cat(header(1, 3, 1), {2}), u32_300), u32_300), u32_1000), true, "edgebreaker 1.3");
    // Metadata: one attribute's element (an entry "a" of 2 bytes, one sub-element "b"), then
    // the file's element (empty).
    const Bytes metadata{1, 0, 1, 1, 'a', 2, 7, 7, 1, 1, 'b', 0, 0, 0, 0};
    expect(cat(cat(cat(cat(header(2, 2, 1, 0x8000), metadata), {0}), var_300), var_1000), true, "with metadata");

    EXPECT_EQ(read(Bytes{'D', 'R', 'A', 'K', 'O', 2, 2, 1, 1, 0, 0}).first,
              "is not a Draco stream (its first bytes are not DRACO)");
    Bytes cloud = header(2, 2, 0);
    cloud[7] = 0;
    EXPECT_EQ(read(cloud).first, "holds a point cloud, not a triangle mesh");
    EXPECT_NE(read(header(3, 0, 1)).first.find("bitstream version 3.0, which libdraco 1.5.5 does not decode"),
              std::string::npos);
    EXPECT_EQ(read(header(2, 2, 1)).first, "is truncated in its connectivity header");
    EXPECT_EQ(read(cat(header(2, 2, 0), {0x80, 0x80, 0x80, 0x80, 0x80, 0x01, 0})).first,
              "is truncated in its connectivity header");  // a 6-byte varUI32, as libdraco refuses it
    EXPECT_EQ(read(cat(header(2, 2, 1, 0x8000), {1, 0, 1, 1, 'a', 0})).first,
              "is truncated or malformed in its metadata");  // an entry of 0 bytes

    // In a file: the committed stream's claims are its accessors'; the loader names a
    // disagreeing claim before decoding (indices claim 3 more, the stream 1 fewer triangle).
    Glb glb(kPacked / "cornell-box-draco.glb");
    nlohmann::json& i = glb.doc["accessors"][glb.doc["meshes"][0]["primitives"][0]["indices"].get<int>()];
    const int count = i["count"].get<int>();
    i["count"] = count + 3;
    const std::string e = glb.error();
    EXPECT_NE(e.find("mesh 0 primitive 0 (KHR_draco_mesh_compression): the Draco stream in bufferView "),
              std::string::npos)
        << e;
    EXPECT_NE(e.find(" claims " + std::to_string(count / 3) + " triangles, but indices accessor "), std::string::npos)
        << e;
}

TEST(DracoCompression, DecodedSizeIsReservedBeforeDecoding) {
    Glb glb(kPacked / "cornell-box-draco.glb");
    nlohmann::json& prim = glb.doc["meshes"][0]["primitives"][0];
    for (const auto& [name, accessor] : prim["attributes"].items())
        glb.doc["accessors"][accessor.get<int>()]["count"] = 400000000;
    LoadOptions options;
    options.max_memory_bytes = 64ull << 20;
    try {
        glb.load(options);
        FAIL() << "loaded";
    } catch (const MemoryBudgetError& e) {
        EXPECT_NE(std::string(e.what()).find("mesh 0 primitive 0 (KHR_draco_mesh_compression) decoded (400000000 "
                                             "vertices"),
                  std::string::npos)
            << e.what();
    }
}

}  // namespace
}  // namespace tripla
