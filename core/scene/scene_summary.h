#pragma once
/// The human-readable summary `tripla --info` prints: counts, bounds, cameras, lights,
/// warnings, load time and memory. Formatting only; thread safe.
#include <cstddef>
#include <string>

#include "scene/scene.h"

namespace tripla {

/// Bytes held by the scene's arrays (capacity, not size, since that is what is resident).
std::size_t scene_bytes(const Scene& scene) noexcept;

/// What the scene keeps per triangle for intersection set-up and shading, in bytes
/// (array sizes, not capacities, over the triangle count): the per-triangle arrays
/// (Triangle, material, RAYS.md primID, vertex indices) and the per-vertex ones. A scene
/// without textures has no uvs and one without normal maps no tangents.
struct PerTriangleBytes {
    double triangle_arrays = 0, normals = 0, uvs = 0, tangents = 0;
    double total() const noexcept { return triangle_arrays + normals + uvs + tangents; }
};
PerTriangleBytes per_triangle_bytes(const Scene& scene) noexcept;

/// Peak resident set size of this process in bytes (getrusage), 0 where unavailable.
std::size_t peak_rss_bytes() noexcept;

/// Multi-line summary ending in a newline. `load_ms` is the wall time of the load.
std::string scene_summary(const Scene& scene, double load_ms);

}  // namespace tripla
