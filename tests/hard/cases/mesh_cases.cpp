#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <limits>
#include <map>
#include <utility>

#include "hard_cases.h"
#include "support/random_geometry.h"

namespace tripla::hard {
namespace {

using Face = std::array<std::uint32_t, 3>;

struct IndexedMesh {
    std::vector<Vec3d> vertices;
    std::vector<Face> faces;
};

/// Icosahedron (12 vertices, 20 faces, outward winding) subdivided `levels` times by edge
/// midpoints and projected to the unit sphere: 20 * 4^levels faces, closed, manifold.
IndexedMesh icosphere(int levels) {
    const double g = (1.0 + std::sqrt(5.0)) / 2.0;
    IndexedMesh m;
    m.vertices = {{-1, g, 0}, {1, g, 0},  {-1, -g, 0}, {1, -g, 0}, {0, -1, g},  {0, 1, g},
                  {0, -1, -g}, {0, 1, -g}, {g, 0, -1},  {g, 0, 1},  {-g, 0, -1}, {-g, 0, 1}};
    m.faces = {{0, 11, 5}, {0, 5, 1},  {0, 1, 7},   {0, 7, 10}, {0, 10, 11}, {1, 5, 9}, {5, 11, 4},
               {11, 10, 2}, {10, 7, 6}, {7, 1, 8},  {3, 9, 4},  {3, 4, 2},   {3, 2, 6}, {3, 6, 8},
               {3, 8, 9},  {4, 9, 5},  {2, 4, 11}, {6, 2, 10}, {8, 6, 7},   {9, 8, 1}};
    for (auto& v : m.vertices) v = normalize(v);
    for (int level = 0; level < levels; ++level) {
        std::map<std::pair<std::uint32_t, std::uint32_t>, std::uint32_t> midpoint;
        auto mid = [&](std::uint32_t a, std::uint32_t b) {
            const std::pair<std::uint32_t, std::uint32_t> key = std::minmax(a, b);
            const auto it = midpoint.find(key);
            if (it != midpoint.end()) return it->second;
            m.vertices.push_back(normalize(0.5 * (m.vertices[a] + m.vertices[b])));
            const auto id = static_cast<std::uint32_t>(m.vertices.size() - 1);
            midpoint.emplace(key, id);
            return id;
        };
        std::vector<Face> next;
        for (const Face& f : m.faces) {
            const std::uint32_t ab = mid(f[0], f[1]), bc = mid(f[1], f[2]), ca = mid(f[2], f[0]);
            next.push_back({f[0], ab, ca});
            next.push_back({f[1], bc, ab});
            next.push_back({f[2], ca, bc});
            next.push_back({ab, bc, ca});
        }
        m.faces = std::move(next);
    }
    return m;
}

}  // namespace

MeshCase shared_mesh(bool vertex_targets, double scale, double offset, int count,
                     std::uint64_t seed) {
    char param[96];
    std::snprintf(param, sizeof param, "scale=%.0e,offset=%.0e", scale, offset);
    MeshCase out{vertex_targets ? "shared_vertex" : "shared_edge", param, {}, {}, {}, {}};
    test::Rng rng(seed);
    IndexedMesh mesh = icosphere(2);
    // Radial jitter keeps the mesh closed and star-shaped but makes every face different.
    for (auto& v : mesh.vertices) v = rng.uniform(0.85, 1.15) * v;
    const Vec3d centre = (offset / std::sqrt(3.0)) * Vec3d{1, 1, 1};
    // Vertices are rounded to float once each, so shared vertices are bit-identical.
    std::vector<Vec3f> vf;
    for (const auto& v : mesh.vertices) vf.push_back(test::to_float(centre + scale * v));
    std::vector<Vec3d> vd;  // the rounded vertices, exactly, in double
    for (const auto& v : vf) vd.push_back(Vec3d(v));
    for (const Face& f : mesh.faces) out.tris.push_back(Triangle{vf[f[0]], vf[f[1]], vf[f[2]]});

    // Adjacency: the faces around each vertex and each edge.
    std::vector<std::vector<std::uint32_t>> vertex_faces(mesh.vertices.size());
    std::map<std::pair<std::uint32_t, std::uint32_t>, std::vector<std::uint32_t>> edge_faces;
    for (std::uint32_t fi = 0; fi < mesh.faces.size(); ++fi) {
        const Face& f = mesh.faces[fi];
        for (int k = 0; k < 3; ++k) {
            vertex_faces[f[static_cast<std::size_t>(k)]].push_back(fi);
            edge_faces[std::minmax(f[static_cast<std::size_t>(k)], f[static_cast<std::size_t>((k + 1) % 3)])]
                .push_back(fi);
        }
    }
    std::vector<std::pair<std::uint32_t, std::uint32_t>> edges;
    for (const auto& [edge, faces] : edge_faces) edges.push_back(edge);

    out.fan_begin.push_back(0);
    for (int i = 0; i < count; ++i) {
        Vec3d target;
        const std::vector<std::uint32_t>* fan = nullptr;
        Vec3d w;
        // From outside, against every fan triangle's outward normal: the fan is then a height
        // field seen along the ray, so the ray crosses it exactly once (with a concave fold a
        // ray could cross two triangles of the fan, or none, legitimately). A target whose fan
        // admits no such direction within 1000 draws is replaced by another.
        for (bool found = false; !found;) {
            if (vertex_targets) {
                const auto v = static_cast<std::uint32_t>(rng.bits() % vd.size());
                target = vd[v];
                fan = &vertex_faces[v];
            } else {
                const auto& e = edges[rng.bits() % edges.size()];
                target = vd[e.first] + rng.uniform(0.05, 0.95) * (vd[e.second] - vd[e.first]);
                fan = &edge_faces[e];
            }
            for (int attempt = 0; attempt < 1000 && !found; ++attempt) {
                w = rng.unit_vector();
                found = true;
                for (std::uint32_t fi : *fan) {
                    const Face& f = mesh.faces[fi];
                    const Vec3d n = normalize(cross(vd[f[1]] - vd[f[0]], vd[f[2]] - vd[f[0]]));
                    found = found && dot(w, n) > 0.1;
                }
            }
        }
        const Vec3f origin = test::to_float(target + (2.0 * scale) * w);
        // The direction is computed from the rounded origin, so the float ray passes within
        // a few ulps of the target.
        const Vec3d d = normalize(target - Vec3d(origin));
        out.rays.push_back(Ray{origin, 0.0f, test::to_float(d), std::numeric_limits<float>::infinity()});
        for (std::uint32_t fi : *fan) out.fan_tris.push_back(fi);
        out.fan_begin.push_back(static_cast<std::uint32_t>(out.fan_tris.size()));
    }
    return out;
}

}  // namespace tripla::hard
