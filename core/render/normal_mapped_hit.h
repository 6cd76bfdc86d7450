#pragma once
/// Applies a material's normal map to a SurfaceHit (render/surface.h): interpolates the
/// triangle's vertex tangents at (beta, gamma), reads the normal texture at its uv set and transform
/// and replaces sh.ns by shading/normal_mapping.h's normal. The integrator calls it only
/// for scenes that store tangents and only at hits whose material has a normal texture,
/// so scenes without normal maps run none of this. Pure function of an immutable scene.
#include "render/surface.h"
#include "shading/normal_mapping.h"

namespace tripla {

inline void apply_normal_map(const Scene& scene, SurfaceHit& sh, float beta, float gamma) noexcept {
    const Material& m = *sh.material;
    const TriangleVertices& iv = scene.triangle_vertices[sh.triangle];
    const float alpha = 1.0f - beta - gamma;
    const VertexTangent& t0 = scene.vertex_tangent[iv[0]];
    const VertexTangent& t1 = scene.vertex_tangent[iv[1]];
    const VertexTangent& t2 = scene.vertex_tangent[iv[2]];
    Vec3f tangent = alpha * t0.xyz + beta * t1.xyz + gamma * t2.xyz;
    // A face's corners share their handedness (MikkTSpace groups by it); for a TANGENT
    // attribute that mixes them, the interpolated sign decides.
    float w = alpha * t0.w + beta * t1.w + gamma * t2.w;
    if (sh.instance) {
        // Object-space tangents of a prototype (scene/instances.h): a tangent is a direction
        // in the surface, so it maps by M itself; a mirroring M flips the handedness, as the
        // loader does for a flattened copy (gltf_tangents.cpp).
        tangent = transform_vector(sh.instance->world_from_object, tangent);
        if (determinant3(sh.instance->world_from_object) < 0) w = -w;
    }
    const TexCoord uv = sh.uvs.at(m.normal_mapping);
    const Rgba texel = sample_texture(scene.textures[static_cast<std::size_t>(m.normal_texture)], uv.u, uv.v);
    sh.ns = normal_mapped(sh.ns, tangent, w, texel, m.normal_scale);
}

}  // namespace tripla
