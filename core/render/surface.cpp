#include "render/surface.h"

#include <cmath>

namespace tripla {

SurfaceHit make_surface_hit(const Scene& scene, std::uint32_t triangle, float beta, float gamma) {
    SurfaceHit h;
    const Triangle& t = scene.triangles[triangle];
    h.triangle = triangle;
    h.point = surface_point(t.v0, t.v1, t.v2, beta, gamma);
    h.ng = normalize(cross(t.v1 - t.v0, t.v2 - t.v0));
    h.spawn_normal = normalize(h.ng);
    const float alpha = 1.0f - beta - gamma;
    const TriangleVertices& iv = scene.triangle_vertices[triangle];
    const Vec3f ns = alpha * scene.vertex_normal[iv[0]] + beta * scene.vertex_normal[iv[1]] +
                     gamma * scene.vertex_normal[iv[2]];
    const float len2 = dot(ns, ns);
    h.ns = (len2 > 0.0f && std::isfinite(len2)) ? ns / std::sqrt(len2) : Vec3f{};
    if (!scene.vertex_uv.empty()) {
        const TexCoord& a = scene.vertex_uv[iv[0]];
        const TexCoord& b = scene.vertex_uv[iv[1]];
        const TexCoord& c = scene.vertex_uv[iv[2]];
        h.uv = {alpha * a.u + beta * b.u + gamma * c.u, alpha * a.v + beta * b.v + gamma * c.v};
    }
    h.material = &scene.materials[scene.triangle_material[triangle]];
    return h;
}

Spectrum emitted_radiance_of_emitter(const Scene& scene, const Material& m, TexCoord uv, Vec3f ng,
                                     Vec3f wo) noexcept {
    if (!m.double_sided && !(dot(ng, wo) > 0.0f)) return {};
    Spectrum e{m.emissive.x, m.emissive.y, m.emissive.z};
    if (m.emissive_texture >= 0) {
        const Rgba c = sample_texture(scene.textures[static_cast<std::size_t>(m.emissive_texture)], uv.u, uv.v);
        e *= Spectrum{c.r, c.g, c.b};
    }
    return e;
}

}  // namespace tripla
