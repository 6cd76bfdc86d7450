#pragma once
/// The per-vertex attributes a hit interpolates besides the normal: every uv set the scene
/// stores (TEXCOORD_0 and Scene::extra_uv_sets) and COLOR_0 (Scene::vertex_color). A scene
/// without them stores none and interpolates none: the loops below run over empty arrays.
/// Barycentrics as everywhere: vertex 0 gets 1 - beta - gamma. Thread safety: pure.
#include "scene/scene.h"
#include "scene/texture_mapping.h"

namespace tripla {

SurfaceUvs interpolate_uvs(const Scene& scene, const TriangleVertices& iv, float beta, float gamma) noexcept;

/// COLOR_0 at the point, (1, 1, 1, 1) when the scene has no vertex colours.
Rgba interpolate_color(const Scene& scene, const TriangleVertices& iv, float beta, float gamma) noexcept;

}  // namespace tripla
