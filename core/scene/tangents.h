#pragma once
/// Per-vertex tangents for normal mapping: the glTF TANGENT convention, and tripla's own
/// implementation of MikkTSpace (Mikkelsen 2008, "Simulation of Wrinkled Surfaces
/// Revisited", MSc thesis, ch. 4), which glTF 2.0 §3.7.2.1 asks for when a normal-mapped
/// primitive has no TANGENT attribute.
///
/// Convention (glTF 2.0 §3.7.2.1, §3.9.3): xyz is unit length and points along increasing
/// u; the bitangent is cross(normal, xyz) * w with w = +1 or -1, and it points "up" in the
/// normal texture, i.e. along *decreasing* v, because glTF's v axis runs down the image
/// while a normal map's +Y runs up. So a quad mapped upright (u right, v down the image)
/// gets w = +1, and one whose u is mirrored gets w = -1.
///
/// What mikktspace_tangents does, per the thesis (§4.3-4.4):
/// 1. Corners are welded into vertices by value (position, normal, uv all equal), as
///    MikkTSpace does, whatever the index buffer says.
/// 2. Each face gets its tangent from its uv derivatives, dP/du, and an orientation: the
///    sign of its signed uv area in (u, -v) (the bitangent convention above).
/// 3. At each corner the face tangent is projected onto the plane orthogonal to the
///    vertex normal, normalised, and weighted by the corner's angle (measured in that
///    plane). A vertex's corners are grouped by orientation (a mirror seam splits a
///    vertex in two), and each group's weighted sum, normalised, is the tangent of all of
///    its corners; w is the group's orientation.
/// Difference from the reference implementation: MikkTSpace groups a vertex's faces by
/// edge connectivity among faces of equal orientation; here all faces of equal
/// orientation at a welded vertex form one group. The two differ only where faces of
/// one orientation meet at a vertex without sharing an edge among themselves (for
/// example a checkerboard of mirrored faces around one vertex).
/// Faces with zero uv area or zero dP/du contribute nothing; a group left without any
/// contribution takes the tangent of another group at the vertex, else any unit vector
/// orthogonal to the normal (w = +1). Output is finite and unit length wherever the normal
/// is unit length. Pure function, thread safe.
#include <cstdint>
#include <span>
#include <vector>

#include "math/vec.h"

namespace tripla {

struct VertexTangent {
    Vec3f xyz{1, 0, 0};
    float w = 1;  // +1 or -1: the bitangent is cross(normal, xyz) * w
    friend constexpr bool operator==(const VertexTangent&, const VertexTangent&) = default;
};

/// Input of mikktspace_tangents: per-vertex arrays of equal length and three vertex
/// indices per triangle. Normals should be unit length (zero is allowed: such corners get
/// an arbitrary tangent).
struct TangentMeshView {
    std::span<const Vec3d> positions;
    std::span<const Vec3d> normals;
    std::span<const double> uvs;  // u0, v0, u1, v1, ... (glTF texture coordinates)
    std::span<const std::uint32_t> corners;
};

/// The MikkTSpace tangent of every corner (3 per triangle, in corner order). Corners of
/// one vertex can get different tangents (mirror seams); the caller splits such vertices.
std::vector<VertexTangent> mikktspace_tangents(const TangentMeshView& mesh);

}  // namespace tripla
