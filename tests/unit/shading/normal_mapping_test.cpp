// Normal mapping (shading/normal_mapping.h) with MikkTSpace tangents (scene/tangents.h): the
// glTF conventions (+X right = increasing u, +Y up the image = decreasing v), the scale, the
// flat texel's bit-identity and the fallbacks.
#include "shading/normal_mapping.h"

#include <gtest/gtest.h>

#include <bit>
#include <vector>

#include "scene/tangents.h"

namespace tripla {
namespace {

// The tangent of the unit square in z = 0 (normal +z) with the given per-vertex uvs for
// (0,0,0), (1,0,0), (1,1,0), (0,1,0).
VertexTangent square_tangent(std::vector<double> uvs) {
    const std::vector<Vec3d> p = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}};
    const std::vector<Vec3d> n(4, Vec3d{0, 0, 1});
    const std::vector<std::uint32_t> corners = {0, 1, 2, 0, 2, 3};
    return mikktspace_tangents({p, n, uvs, corners})[0];
}

constexpr Vec3f kUp{0, 0, 1};

Rgba texel(float x, float y, float z) { return {0.5f * (x + 1), 0.5f * (y + 1), 0.5f * (z + 1), 1}; }

TEST(NormalMapping, TexelAxesFollowTheGltfConvention) {
    // Upright mapping: u along +x, v down the image along -y (v = 0 at y = 1).
    const VertexTangent t = square_tangent({0, 1, 1, 1, 1, 0, 0, 0});
    const Vec3f right = normal_mapped(kUp, t.xyz, t.w, texel(0.6f, 0, 0.8f), 1);
    EXPECT_NEAR(right.x, 0.6f, 1e-6f);
    EXPECT_NEAR(right.y, 0.0f, 1e-6f);
    const Vec3f up = normal_mapped(kUp, t.xyz, t.w, texel(0, 0.6f, 0.8f), 1);
    EXPECT_NEAR(up.y, 0.6f, 1e-6f);  // up the image is +y here
    EXPECT_NEAR(up.z, 0.8f, 1e-6f);
    // Mirrored u: "right" in the texture is now -x, "up" still +y (w = -1 keeps it).
    const VertexTangent m = square_tangent({1, 1, 0, 1, 0, 0, 1, 0});
    EXPECT_NEAR(normal_mapped(kUp, m.xyz, m.w, texel(0.6f, 0, 0.8f), 1).x, -0.6f, 1e-6f);
    EXPECT_NEAR(normal_mapped(kUp, m.xyz, m.w, texel(0, 0.6f, 0.8f), 1).y, 0.6f, 1e-6f);
}

TEST(NormalMapping, ScaleMultipliesXAndY) {
    const Vec3f a = normal_mapped(kUp, {1, 0, 0}, 1, texel(0.3f, -0.2f, 0.9f), 2);
    const float len = std::sqrt(0.6f * 0.6f + 0.4f * 0.4f + 0.9f * 0.9f);
    EXPECT_NEAR(a.x, 0.6f / len, 1e-5f);
    EXPECT_NEAR(a.y, -0.4f / len, 1e-5f);
    EXPECT_NEAR(a.z, 0.9f / len, 1e-5f);
    // Scale 0 flattens any map.
    EXPECT_EQ(normal_mapped(kUp, {1, 0, 0}, 1, texel(0.3f, -0.2f, 0.9f), 0), kUp);
}

TEST(NormalMapping, FlatTexelLeavesTheNormalBitIdentical) {
    const Vec3f ns = normalize(Vec3f{0.3f, -0.5f, 0.7f});
    const Vec3f out = normal_mapped(ns, {1, 0, 0}, -1, {0.5f, 0.5f, 1.0f, 1}, 5);
    EXPECT_EQ(std::bit_cast<std::uint32_t>(out.x), std::bit_cast<std::uint32_t>(ns.x));
    EXPECT_EQ(std::bit_cast<std::uint32_t>(out.y), std::bit_cast<std::uint32_t>(ns.y));
    EXPECT_EQ(std::bit_cast<std::uint32_t>(out.z), std::bit_cast<std::uint32_t>(ns.z));
}

TEST(NormalMapping, GramSchmidtHandlesANonOrthogonalTangent) {
    // A tangent with a component along the normal (interpolation, non-uniform scale) is
    // made orthogonal first: the result is unit and the same as with the clean tangent.
    const Vec3f a = normal_mapped(kUp, {1, 0, 0}, 1, texel(0.5f, 0.1f, 0.8f), 1);
    const Vec3f b = normal_mapped(kUp, {2, 0, 0.7f}, 1, texel(0.5f, 0.1f, 0.8f), 1);
    EXPECT_NEAR(length(b), 1.0f, 1e-6f);
    EXPECT_NEAR(a.x, b.x, 1e-6f);
    EXPECT_NEAR(a.y, b.y, 1e-6f);
    EXPECT_NEAR(a.z, b.z, 1e-6f);
}

TEST(NormalMapping, UnusableInputsKeepTheShadingNormal) {
    EXPECT_EQ(normal_mapped(kUp, {0, 0, 1}, 1, texel(0.5f, 0, 0.8f), 1), kUp);  // t parallel to n
    EXPECT_EQ(normal_mapped(kUp, {0, 0, 0}, 1, texel(0.5f, 0, 0.8f), 1), kUp);  // no tangent
    EXPECT_EQ(normal_mapped(kUp, {1, 0, 0}, 1, {0.5f, 0.5f, 0.5f, 1}, 1), kUp);  // zero vector
    EXPECT_EQ(normal_mapped(kUp, {NAN, 0, 0}, 1, texel(0.5f, 0, 0.8f), 1), kUp);
}

}  // namespace
}  // namespace tripla
