#pragma once
/// Per-vertex shading data of the flattened scene, read once per hit after traversal, never
/// by the intersector. Vertices are in world space and belong to one mesh instance (a mesh
/// used by two nodes has two copies, already transformed).
#include <array>
#include <cstdint>

#include "math/vec.h"

namespace tripla {

struct TexCoord {
    float u = 0, v = 0;
};

/// Indices of a triangle's three corners into Scene::vertex_normal / Scene::vertex_uv, in
/// the order of Triangle::v0, v1, v2.
using TriangleVertices = std::array<std::uint32_t, 3>;

}  // namespace tripla
