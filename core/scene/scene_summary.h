#pragma once
/// The human-readable summary `tripla --info` prints: counts, bounds, cameras, lights,
/// warnings, load time and memory. Formatting only; thread safe.
#include <cstddef>
#include <string>

#include "scene/scene.h"

namespace tripla {

/// Bytes held by the scene's arrays (capacity, not size, since that is what is resident).
std::size_t scene_bytes(const Scene& scene) noexcept;

/// Bytes per triangle of the mesh arrays ("model only what a scene needs"): what every
/// triangle stores (vertices, material, RAYS.md primID, corner indices) and what its share
/// of the per-vertex arrays costs, each attribute on its own (0 when the scene stores none).
struct MeshBytesPerTriangle {
    double triangle = 0;  ///< Triangle + material + primID + TriangleVertices
    double normals = 0;
    double uvs = 0;      ///< TEXCOORD_0 and every extra set stored
    double colours = 0;   ///< COLOR_0
    double tangents = 0;  ///< only when a triangle uses a normal map (scene/tangents.h)
    double total() const noexcept { return triangle + normals + uvs + colours + tangents; }
};
MeshBytesPerTriangle mesh_bytes_per_triangle(const Scene& scene) noexcept;

/// Peak resident set size of this process in bytes (getrusage), 0 where unavailable.
std::size_t peak_rss_bytes() noexcept;

/// Multi-line summary ending in a newline. `load_ms` is the wall time of the load.
std::string scene_summary(const Scene& scene, double load_ms);

}  // namespace tripla
