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

/// The parameters of the hit's material at the hit: the entry of `constant` (made by
/// constant_material_params) when the material has one, else resolved at the hit's uvs and
/// vertex colour. Both integrators' one lookup.
inline GltfMaterialParams material_params_at(const Scene& scene,
                                             const std::vector<std::optional<GltfMaterialParams>>& constant,
                                             const SurfaceHit& sh) {
    const std::optional<GltfMaterialParams>& c = constant[static_cast<std::size_t>(sh.material - scene.materials.data())];
    return c ? *c : resolve_material(*sh.material, scene.textures, sh.uvs, sh.vertex_color);
}

/// One field of material_params_at, without copying the constant entry's others (a copy of
/// the whole set cost the batched Cornell box 0.9 % more instructions, callgrind).
template <class T>
T material_param_at(const Scene& scene, const std::vector<std::optional<GltfMaterialParams>>& constant,
                    const SurfaceHit& sh, T GltfMaterialParams::*field) {
    const std::optional<GltfMaterialParams>& c = constant[static_cast<std::size_t>(sh.material - scene.materials.data())];
    return c ? (*c).*field : resolve_material(*sh.material, scene.textures, sh.uvs, sh.vertex_color).*field;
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
