// The world-space tangent of every corner of one normal-mapped primitive: its TANGENT
// attribute when it has one (and NORMAL, which glTF 2.0 §3.7.2.1 requires for TANGENT to
// count), else MikkTSpace (scene/tangents.h) over the object-space vertices.
#include <cmath>
#include <string>

#include "scene/gltf_context.h"
#include "scene/tangents.h"

namespace tripla::detail {

namespace {

Vec3d at3(const std::vector<double>& v, std::size_t i) { return {v[3 * i], v[3 * i + 1], v[3 * i + 2]}; }

Vec3d unit_or_zero(Vec3d v) {
    const double len = length(v);
    return len > 0 && std::isfinite(len) ? v / len : Vec3d{0, 0, 0};
}

}  // namespace

std::vector<VertexTangent> primitive_tangents(GltfContext& cx, const PrimitiveTangentInput& in) {
    const std::size_t corner_count = in.corners.size();
    // A mirroring transform (negative determinant) flips the handedness: for an
    // orthogonal M, cross(M n, M t) = det(M) M cross(n, t), so w' = w sign(det).
    const float mirror_sign = in.mirrored ? -1.0f : 1.0f;
    const auto to_world = [&](VertexTangent t) {
        const Vec3d w = unit_or_zero(transform_vector(in.world_from_object, static_cast<Vec3d>(t.xyz)));
        return VertexTangent{static_cast<Vec3f>(w), t.w * mirror_sign};
    };
    std::vector<VertexTangent> out(corner_count);

    if (in.tangent_accessor >= 0 && !in.normals.empty()) {
        const std::vector<double> t =
            read_attribute(cx, in.tangent_accessor, 4, "TANGENT", AllowNormalized::no);
        const std::size_t vertex_count = in.positions.size() / 3;
        if (t.size() / 4 != vertex_count)
            fail(in.what + ": TANGENT has " + std::to_string(t.size() / 4) + " vertices, POSITION " +
                 std::to_string(vertex_count));
        std::vector<VertexTangent> per_vertex(vertex_count);
        for (std::size_t i = 0; i < vertex_count; ++i) {
            const double w = t[4 * i + 3];
            if (!std::isfinite(t[4 * i]) || !std::isfinite(t[4 * i + 1]) ||
                !std::isfinite(t[4 * i + 2]) || !std::isfinite(w))
                fail("accessor " + std::to_string(in.tangent_accessor) + ": TANGENT of vertex " +
                     std::to_string(i) + " is not finite");
            if (w != 1 && w != -1)
                cx.warn(in.what + ": TANGENT w is not +1 or -1 (" + number_text(w) +
                        "); its sign is used");
            per_vertex[i] = to_world({static_cast<Vec3f>(Vec3d{t[4 * i], t[4 * i + 1], t[4 * i + 2]}),
                                      w < 0 ? -1.0f : 1.0f});
        }
        for (std::size_t c = 0; c < corner_count; ++c) out[c] = per_vertex[in.corners[c]];
        return out;
    }
    if (in.tangent_accessor >= 0)
        cx.warn(in.what + ": TANGENT without NORMAL is ignored (glTF 2.0 3.7.2.1); tangents "
                          "computed with MikkTSpace");

    // MikkTSpace over the corners' object-space values: one view vertex per corner, so flat
    // normals (no NORMAL) need no special case; welding by value joins what the file shares.
    std::vector<Vec3d> positions(corner_count), normals(corner_count);
    std::vector<double> uvs(2 * corner_count, 0.0);
    std::vector<std::uint32_t> view_corners(corner_count);
    for (std::size_t c = 0; c < corner_count; ++c) {
        const std::uint32_t v = in.corners[c];
        positions[c] = at3(in.positions, v);
        if (!in.normals.empty()) {
            normals[c] = unit_or_zero(at3(in.normals, v));
        } else {
            const std::size_t f = c - c % 3;
            const Vec3d p0 = at3(in.positions, in.corners[f]), p1 = at3(in.positions, in.corners[f + 1]),
                        p2 = at3(in.positions, in.corners[f + 2]);
            normals[c] = unit_or_zero(cross(p1 - p0, p2 - p0));
        }
        if (!in.uvs.empty()) {
            const double u = in.uvs[2 * v], w = in.uvs[2 * v + 1];
            const auto m = [&](std::size_t i) { return static_cast<double>(in.uv_mapping.m[i]); };
            uvs[2 * c] = in.uv_mapping.identity ? u : m(0) * u + m(1) * w + m(2);
            uvs[2 * c + 1] = in.uv_mapping.identity ? w : m(3) * u + m(4) * w + m(5);
        }
        view_corners[c] = static_cast<std::uint32_t>(c);
    }
    const std::vector<VertexTangent> object = mikktspace_tangents({positions, normals, uvs, view_corners});
    for (std::size_t c = 0; c < corner_count; ++c) out[c] = to_world(object[c]);
    return out;
}

}  // namespace tripla::detail
