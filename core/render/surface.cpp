#include "render/surface.h"

#include "render/surface_attributes.h"

#include "geom/instance_point.h"
#include "shading/fresnel.h"

#include <algorithm>
#include <cmath>

namespace tripla {

SurfaceHit make_surface_hit(const Scene& scene, std::uint32_t triangle, float beta, float gamma) {
    return make_surface_hit(scene, triangle, beta, gamma, triangle_normals(scene.triangles[triangle]));
}

SurfaceHit make_surface_hit(const Scene& scene, std::uint32_t triangle, float beta, float gamma,
                            const TriangleNormals& normals) {
    SurfaceHit h;
    const Triangle& t = scene.triangles[triangle];
    h.triangle = triangle;
    h.point = surface_point(t.v0, t.v1, t.v2, beta, gamma);
    h.ng = normals.ng;
    h.spawn_normal = normals.spawn_normal;
    const float alpha = 1.0f - beta - gamma;
    const TriangleVertices& iv = scene.triangle_vertices[triangle];
    const Vec3f ns = alpha * scene.vertex_normal[iv[0]] + beta * scene.vertex_normal[iv[1]] +
                     gamma * scene.vertex_normal[iv[2]];
    const float len2 = dot(ns, ns);
    h.ns = (len2 > 0.0f && std::isfinite(len2)) ? ns / std::sqrt(len2) : Vec3f{};
    h.uvs = interpolate_uvs(scene, iv, beta, gamma);
    h.uv = h.uvs.set[0];
    h.vertex_color = interpolate_color(scene, iv, beta, gamma);
    h.material = &scene.materials[scene.triangle_material[triangle]];
    return h;
}

SurfaceHit make_surface_hit(const Scene& scene, std::uint32_t triangle, std::uint32_t instance, float beta,
                            float gamma) {
    return make_surface_hit(scene, triangle, instance, beta, gamma, triangle_normals(scene.triangles[triangle]));
}

SurfaceHit make_surface_hit(const Scene& scene, std::uint32_t triangle, std::uint32_t instance, float beta,
                            float gamma, const TriangleNormals& normals) {
    SurfaceHit h = make_surface_hit(scene, triangle, beta, gamma, normals);
    if (instance == kNoInstance) return h;
    const MeshInstance& inst = scene.instances[instance];
    h.instance = &inst;
    h.point = instance_point_to_world(h.point, inst.world_from_object, inst.object_from_world);
    // cross(M a, M b) = det(M) M^-T cross(a, b): the world winding's normal.
    const Vec3f ng = normalize(transform_normal(inst.object_from_world, h.ng));
    h.ng = determinant3(inst.world_from_object) < 0 ? -ng : ng;
    h.spawn_normal = normalize(h.ng);
    if (h.ns.x != 0.0f || h.ns.y != 0.0f || h.ns.z != 0.0f) {
        const Vec3f ns = transform_normal(inst.object_from_world, h.ns);
        const float len2 = dot(ns, ns);
        h.ns = (len2 > 0.0f && std::isfinite(len2)) ? ns / std::sqrt(len2) : Vec3f{};
    }
    return h;
}

Spectrum emitted_radiance_of_emitter(const Scene& scene, const Material& m, TexCoord uv, Vec3f ng,
                                     Vec3f wo) noexcept {
    SurfaceUvs uvs;
    uvs.set.fill(uv);
    return emitted_radiance_of_emitter(scene, m, uvs, ng, wo);
}

Spectrum emitted_radiance_of_emitter(const Scene& scene, const Material& m, const SurfaceUvs& uvs, Vec3f ng,
                                     Vec3f wo) noexcept {
    if (!m.double_sided && !(dot(ng, wo) > 0.0f)) return {};
    Spectrum e{m.emissive.x, m.emissive.y, m.emissive.z};
    if (m.emissive_texture >= 0) {
        const TexCoord uv = uvs.at(m.emissive_mapping);
        const Rgba c = sample_texture(scene.textures[static_cast<std::size_t>(m.emissive_texture)], uv.u, uv.v);
        e *= Spectrum{c.r, c.g, c.b};
    }
    return m.has_clearcoat() ? e * coat_emission_share(scene, m, uvs, ng, wo) : e;
}

float coat_emission_share(const Scene& scene, const Material& m, const SurfaceUvs& uvs, Vec3f n,
                          Vec3f wo) noexcept {
    if (!m.has_clearcoat() || m.layer_model == LayerModel::cycles) return 1.0f;
    float clearcoat = m.clearcoat;
    if (m.clearcoat_texture >= 0) {
        const TexCoord uv = uvs.at(m.clearcoat_mapping);
        clearcoat *= sample_texture(scene.textures[static_cast<std::size_t>(m.clearcoat_texture)], uv.u, uv.v).r;
    }
    const float len2 = dot(n, n) * dot(wo, wo);
    const float cos_theta = len2 > 0.0f ? dot(n, wo) / std::sqrt(len2) : 1.0f;
    return 1.0f - std::min(clearcoat, 1.0f) * fresnel_schlick(0.04f, 1.0f, cos_theta);
}

}  // namespace tripla
