#pragma once
/// The per-render tables both integrators shade from (render/integrator.h,
/// render/batched_integrator.h), made once before the first path.
#include <oneapi/tbb/blocked_range.h>
#include <oneapi/tbb/parallel_for.h>

#include <cstddef>
#include <optional>
#include <vector>

#include "render/surface.h"
#include "scene/scene.h"
#include "shading/bsdf_gltf.h"

namespace tripla {

/// Per material: its parameters when they are the same at every point. A material that
/// reads no texture, in a scene without vertex colours, resolves to the same parameters
/// everywhere, so it is resolved once here (resolve_material multiplies by white, exactly),
/// not at every path vertex.
inline std::vector<std::optional<GltfMaterialParams>> constant_material_params(const Scene& scene) {
    std::vector<std::optional<GltfMaterialParams>> params(scene.materials.size());
    for (std::size_t i = 0; i < scene.materials.size(); ++i) {
        const Material& m = scene.materials[i];
        if (scene.vertex_color.empty() && m.base_color_texture < 0 && m.metallic_roughness_texture < 0 &&
            m.transmission_texture < 0 && m.clearcoat_texture < 0 && m.clearcoat_roughness_texture < 0 &&
            m.sheen_color_texture < 0 && m.sheen_roughness_texture < 0)
            params[i] = resolve_material(m, scene.textures, SurfaceUvs{});
    }
    return params;
}

/// Per scene triangle, its normals for hit data (render/surface.h): 24 bytes per triangle
/// for the render (render_plan.cpp's per-triangle allowance covers it: it is sized by the
/// BVH build's peak, whose temporaries are gone by now).
inline std::vector<TriangleNormals> triangle_normal_table(const Scene& scene) {
    std::vector<TriangleNormals> normals(scene.triangles.size());
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, scene.triangles.size(), 4096),
                      [&](const tbb::blocked_range<std::size_t>& r) {
                          for (std::size_t i = r.begin(); i < r.end(); ++i)
                              normals[i] = triangle_normals(scene.triangles[i]);
                      });
    return normals;
}

}  // namespace tripla
