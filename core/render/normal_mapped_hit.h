#pragma once
/// Applies a material's normal map to a SurfaceHit (render/surface.h): interpolates the
/// triangle's vertex tangents at (beta, gamma), reads the normal texture at its uv set and transform
/// and replaces sh.ns by shading/normal_mapping.h's normal. The integrator calls it only
/// for scenes that store tangents and only at hits whose material has a normal texture,
/// so scenes without normal maps run none of this. Pure function of an immutable scene.
#include "math/frame.h"
#include "render/surface.h"
#include "shading/normal_mapping.h"

namespace tripla {

/// The normal `ns` perturbed by normal texture `texture` (read at `mapping`, with `scale`)
/// in the hit's tangent frame; apply_normal_map's body, shared with the clearcoat normal.
inline Vec3f mapped_normal(const Scene& scene, const SurfaceHit& sh, float beta, float gamma, Vec3f ns,
                           std::int32_t texture, const TextureMapping& mapping, float scale) noexcept {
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
    const TexCoord uv = sh.uvs.at(mapping);
    const Rgba texel = sample_texture(scene.textures[static_cast<std::size_t>(texture)], uv.u, uv.v);
    return normal_mapped(ns, tangent, w, texel, scale);
}

inline void apply_normal_map(const Scene& scene, SurfaceHit& sh, float beta, float gamma) noexcept {
    const Material& m = *sh.material;
    sh.ns = mapped_normal(scene, sh, beta, gamma, sh.ns, m.normal_texture, m.normal_mapping, m.normal_scale);
}

/// The clearcoat's normal (KHR_materials_clearcoat) in the shading frame `frame` at a hit
/// whose interpolated, unmapped normal is `ns_unmapped`: its own normal map applied to that
/// normal, or that normal itself (never the base's map, as the extension says), turned to
/// the frame's side. {0, 0, 1} exactly when the coat shares the shading normal (no map on
/// either, or the frame fell back to the geometric normal and the coat has no map).
inline Vec3f clearcoat_normal_in_frame(const Scene& scene, const SurfaceHit& sh, float beta, float gamma,
                                       Vec3f ns_unmapped, const ShadingFrame& sf, bool base_mapped) noexcept {
    const Material& m = *sh.material;
    const bool coat_mapped = m.clearcoat_normal_texture >= 0 && !scene.vertex_tangent.empty();
    if (!coat_mapped && (!base_mapped || sf.used_geometric_fallback)) return {0, 0, 1};
    Vec3f n = ns_unmapped;
    if (coat_mapped)
        n = mapped_normal(scene, sh, beta, gamma, n, m.clearcoat_normal_texture, m.clearcoat_normal_mapping,
                          m.clearcoat_normal_scale);
    Vec3f local = sf.frame.to_local(n);
    if (local.z < 0.0f) local = -local;
    const float len2 = dot(local, local);
    if (!(local.z > 0.0f) || !(len2 > 0.0f) || !std::isfinite(len2)) return {0, 0, 1};
    return local / std::sqrt(len2);
}

}  // namespace tripla
