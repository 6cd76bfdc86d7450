// MikkTSpace tangents (scene/tangents.h) on meshes whose tangents are known by hand.
#include "scene/tangents.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <iterator>
#include <nlohmann/json.hpp>
#include <vector>

#include "scene/gltf_load.h"

namespace tripla {
namespace {

struct Mesh {
    std::vector<Vec3d> positions, normals;
    std::vector<double> uvs;
    std::vector<std::uint32_t> corners;
    std::vector<VertexTangent> tangents() const {
        return mikktspace_tangents({positions, normals, uvs, corners});
    }
};

// The unit square in z = 0 (normal +z), two counter-clockwise triangles, with per-vertex
// uvs given in the order (0,0,0), (1,0,0), (1,1,0), (0,1,0).
Mesh square(std::vector<double> uvs) {
    Mesh m;
    m.positions = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}};
    m.normals.assign(4, Vec3d{0, 0, 1});
    m.uvs = std::move(uvs);
    m.corners = {0, 1, 2, 0, 2, 3};
    return m;
}

void expect_tangent(const VertexTangent& t, Vec3f xyz, float w, const char* what) {
    EXPECT_NEAR(t.xyz.x, xyz.x, 1e-6f) << what;
    EXPECT_NEAR(t.xyz.y, xyz.y, 1e-6f) << what;
    EXPECT_NEAR(t.xyz.z, xyz.z, 1e-6f) << what;
    EXPECT_EQ(t.w, w) << what;
}

TEST(MikkTSpace, UprightQuadHasTangentAlongUAndPositiveW) {
    // glTF's v runs down the image: the image's top row (v = 0) is at y = 1.
    const auto t = square({0, 1, 1, 1, 1, 0, 0, 0}).tangents();
    ASSERT_EQ(t.size(), 6u);
    for (const VertexTangent& c : t) expect_tangent(c, {1, 0, 0}, 1.0f, "upright");
}

TEST(MikkTSpace, MirroredUGivesNegativeW) {
    const auto t = square({1, 1, 0, 1, 0, 0, 1, 0}).tangents();
    for (const VertexTangent& c : t) {
        expect_tangent(c, {-1, 0, 0}, -1.0f, "mirrored u");
        // The bitangent cross(n, t) w still points up the image, +y.
        const Vec3f b = cross(Vec3f{0, 0, 1}, c.xyz) * c.w;
        EXPECT_NEAR(b.y, 1.0f, 1e-6f);
    }
}

TEST(MikkTSpace, MirroredVGivesNegativeW) {
    // v running up the image (the OpenGL habit, wrong for glTF) mirrors the bitangent.
    const auto t = square({0, 0, 1, 0, 1, 1, 0, 1}).tangents();
    for (const VertexTangent& c : t) expect_tangent(c, {1, 0, 0}, -1.0f, "mirrored v");
}

TEST(MikkTSpace, RotatedUvsRotateTheTangent) {
    // u increases along +y: (0,0,0) has u 0, (0,1,0) has u 1; v increases along +x.
    const auto t = square({0, 0, 0, 1, 1, 1, 1, 0}).tangents();
    // P = u y + v x: dP/du = +y; dP/dv = +x, so "up" (-v) is -x = cross(z, y): w = +1.
    for (const VertexTangent& c : t) expect_tangent(c, {0, 1, 0}, 1.0f, "rotated");
}

TEST(MikkTSpace, TangentIsOrthogonalToATiltedNormal) {
    Mesh m = square({0, 1, 1, 1, 1, 0, 0, 0});
    m.normals.assign(4, Vec3d{0.6, 0, 0.8});
    for (const VertexTangent& c : m.tangents()) expect_tangent(c, {0.8f, 0, -0.6f}, 1.0f, "tilted");
}

TEST(MikkTSpace, MirrorSeamSplitsTheSharedVertices) {
    // Two squares side by side, x in [-1, 0] and [0, 1], sharing the edge x = 0 (vertices
    // 1 and 2, same uv on both sides): the left square's u is mirrored.
    Mesh m;
    m.positions = {{-1, 0, 0}, {0, 0, 0}, {0, 1, 0}, {-1, 1, 0}, {1, 0, 0}, {1, 1, 0}};
    m.normals.assign(6, Vec3d{0, 0, 1});
    m.uvs = {1, 1, 0, 1, 0, 0, 1, 0, 1, 1, 1, 0};
    m.corners = {0, 1, 2, 0, 2, 3, 1, 4, 5, 1, 5, 2};
    const auto t = m.tangents();
    for (int c = 0; c < 6; ++c) expect_tangent(t[c], {-1, 0, 0}, -1.0f, "left");
    for (int c = 6; c < 12; ++c) expect_tangent(t[c], {1, 0, 0}, 1.0f, "right");
}

TEST(MikkTSpace, CornersAreAngleWeightedAndWeldedByValue) {
    // Two faces meet at the origin, given as two index-distinct vertices with equal
    // values (so only welding by value joins them). Face A (90 degree corner) has
    // dP/du = +x, face B (45 degree corner) dP/du = -y, both orientation +1. MikkTSpace
    // gives the origin normalize(pi/2 x + pi/4 (-y)) = normalize(2, -1, 0); an unweighted
    // average would give normalize(1, -1, 0).
    Mesh m;
    m.positions = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 0}, {-1, 0, 0}, {-1, -1, 0}};
    m.normals.assign(6, Vec3d{0, 0, 1});
    m.uvs = {0, 0, 1, 0, 0, -1, 0, 0, 0, 1, 1, 1};
    m.corners = {0, 1, 2, 3, 4, 5};
    const auto t = m.tangents();
    const float s = 1.0f / std::sqrt(5.0f);
    expect_tangent(t[0], {2 * s, -s, 0}, 1.0f, "origin in A");
    expect_tangent(t[3], {2 * s, -s, 0}, 1.0f, "origin in B");
    expect_tangent(t[1], {1, 0, 0}, 1.0f, "A's own corner");
    expect_tangent(t[4], {0, -1, 0}, 1.0f, "B's own corner");
}

TEST(MikkTSpace, UvDegenerateFaceTakesItsVertexTangentSpace) {
    // Vertex 3 has the uv of vertex 2, so the face 0-2-3 has zero uv area: its corners at
    // vertices 0 and 2 take the tangent space of face 0-1-2 there, and vertex 3, in no
    // other face, gets a unit tangent orthogonal to its normal.
    const auto t = square({0, 1, 1, 1, 1, 0, 1, 0}).tangents();
    for (int c : {0, 1, 2, 3, 4}) expect_tangent(t[c], {1, 0, 0}, 1.0f, "from face 0-1-2");
    EXPECT_NEAR(dot(t[5].xyz, t[5].xyz), 1.0f, 1e-6f);
    EXPECT_NEAR(t[5].xyz.z, 0.0f, 1e-6f);
}

// A GLB with every TANGENT attribute removed from its JSON chunk (the binary chunk is kept).
std::vector<unsigned char> without_tangents(const std::vector<unsigned char>& glb) {
    const auto u32 = [&](std::size_t at) {
        std::uint32_t v;
        std::memcpy(&v, glb.data() + at, 4);
        return v;
    };
    const std::uint32_t json_length = u32(12);
    nlohmann::json doc = nlohmann::json::parse(glb.begin() + 20, glb.begin() + 20 + json_length);
    for (auto& mesh : doc["meshes"])
        for (auto& prim : mesh["primitives"]) prim["attributes"].erase("TANGENT");
    std::string text = doc.dump();
    while (text.size() % 4) text += ' ';
    const std::vector<unsigned char> bin(glb.begin() + 20 + json_length, glb.end());
    std::vector<unsigned char> out(12);
    const auto put = [&](std::uint32_t v) {
        const auto* b = reinterpret_cast<const unsigned char*>(&v);
        out.insert(out.end(), b, b + 4);
    };
    std::memcpy(out.data(), glb.data(), 8);  // magic and version
    put(static_cast<std::uint32_t>(text.size()));
    put(0x4E4F534Au);  // "JSON"
    out.insert(out.end(), text.begin(), text.end());
    out.insert(out.end(), bin.begin(), bin.end());
    const auto total = static_cast<std::uint32_t>(out.size());
    std::memcpy(out.data() + 8, &total, 4);
    return out;
}

TEST(MikkTSpace, MatchesBlendersTangents) {
    // tests/unit/scene/data/blender_tangents.glb: Blender 3.4.1's exporter wrote TANGENT from
    // the reference MikkTSpace (tools/gen_scenes/blender_tangents_fixture.py). Loading it as
    // is and with TANGENT removed (so tripla computes its own) must give the same vertex
    // split and handedness everywhere, and the same tangent up to float rounding except
    // where the two groupings differ (tangents.h, "Difference from the reference").
    std::ifstream in(TRIPLA_SOURCE_DIR "/tests/unit/scene/data/blender_tangents.glb", std::ios::binary);
    const std::vector<unsigned char> glb{std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
    ASSERT_GT(glb.size(), 20u);
    const Scene blender = load_gltf_from_memory(glb, "blender_tangents.glb", ".");
    const std::vector<unsigned char> stripped = without_tangents(glb);
    const Scene ours = load_gltf_from_memory(stripped, "stripped.glb", ".");
    ASSERT_EQ(blender.triangles.size(), ours.triangles.size());
    ASSERT_GT(blender.triangles.size(), 900u);
    EXPECT_EQ(blender.vertex_normal.size(), ours.vertex_normal.size());  // same seam splits
    std::vector<double> degrees;
    int w_differs = 0;
    for (std::size_t t = 0; t < ours.triangles.size(); ++t)
        for (int k = 0; k < 3; ++k) {
            const VertexTangent& a = blender.vertex_tangent[blender.triangle_vertices[t][k]];
            const VertexTangent& b = ours.vertex_tangent[ours.triangle_vertices[t][k]];
            w_differs += a.w != b.w;
            const double c =
                static_cast<double>(dot(a.xyz, b.xyz)) /
                (static_cast<double>(length(a.xyz)) * static_cast<double>(length(b.xyz)));
            degrees.push_back(std::acos(std::clamp(c, -1.0, 1.0)) * 180.0 / M_PI);
        }
    std::sort(degrees.begin(), degrees.end());
    const double p99 = degrees[degrees.size() * 99 / 100];
    std::printf("%zu corners: w differs at %d; angle to Blender's tangent: median %.4f, p99 %.4f, "
                "max %.3f degrees\n", degrees.size(), w_differs, degrees[degrees.size() / 2], p99,
                degrees.back());
    EXPECT_EQ(w_differs, 0);
    // Measured: median 0.0000, p99 0.0198, max 4.82 degrees (4 corners above 1 degree).
    EXPECT_LT(p99, 0.1);
    const auto above_one = std::count_if(degrees.begin(), degrees.end(), [](double d) { return d > 1.0; });
    EXPECT_LE(above_one, static_cast<long>(degrees.size() / 200));
}

}  // namespace
}  // namespace tripla
