#pragma once
// A UV sphere built in memory (no file), for whole renders of normal maps and transmission
// in a constant environment: positions, unit normals, glTF uvs (u around, v from the top)
// and, on request, MikkTSpace tangents (scene/tangents.h). Camera: the auto-framed one.
#include <cmath>
#include <vector>

#include "scene/scene.h"
#include "scene/tangents.h"

namespace tripla::test {

inline Scene sphere_scene(const Material& material, bool with_tangents, int rings = 24, int segments = 48) {
    Scene s;
    std::vector<Vec3d> p, n;
    std::vector<double> uv;
    for (int i = 0; i <= rings; ++i) {
        const double theta = M_PI * i / rings;
        for (int j = 0; j <= segments; ++j) {
            const double phi = 2 * M_PI * j / segments;
            const Vec3d d{std::sin(theta) * std::cos(phi), std::cos(theta), -std::sin(theta) * std::sin(phi)};
            p.push_back(d);
            n.push_back(d);
            uv.push_back(static_cast<double>(j) / segments);
            uv.push_back(static_cast<double>(i) / rings);
        }
    }
    std::vector<std::uint32_t> corners;
    const auto at = [&](int i, int j) { return static_cast<std::uint32_t>(i * (segments + 1) + j); };
    for (int i = 0; i < rings; ++i)
        for (int j = 0; j < segments; ++j) {
            // Counter-clockwise seen from outside: the winding's normal points out.
            if (i > 0) corners.insert(corners.end(), {at(i, j), at(i + 1, j), at(i, j + 1)});
            if (i < rings - 1) corners.insert(corners.end(), {at(i, j + 1), at(i + 1, j), at(i + 1, j + 1)});
        }
    std::vector<VertexTangent> corner_tangents;
    if (with_tangents) corner_tangents = mikktspace_tangents({p, n, uv, corners});
    // One scene vertex per corner keeps the tangents of seams exact.
    for (std::size_t c = 0; c < corners.size(); ++c) {
        const std::uint32_t v = corners[c];
        s.vertex_normal.push_back(static_cast<Vec3f>(n[v]));
        s.vertex_uv.push_back({static_cast<float>(uv[2 * v]), static_cast<float>(uv[2 * v + 1])});
        if (with_tangents) s.vertex_tangent.push_back(corner_tangents[c]);
    }
    for (std::size_t t = 0; t < corners.size() / 3; ++t) {
        const Triangle tri{static_cast<Vec3f>(p[corners[3 * t]]), static_cast<Vec3f>(p[corners[3 * t + 1]]),
                           static_cast<Vec3f>(p[corners[3 * t + 2]])};
        s.triangles.push_back(tri);
        s.triangle_material.push_back(0);
        s.raysmd_prim_id.push_back(static_cast<std::uint32_t>(t));
        const auto base = static_cast<std::uint32_t>(3 * t);
        s.triangle_vertices.push_back({base, base + 1, base + 2});
        s.bounds = expand(expand(expand(s.bounds, tri.v0), tri.v1), tri.v2);
    }
    s.materials.push_back(material);
    s.mesh_count = s.instance_count = 1;
    return s;
}

}  // namespace tripla::test
