#include "render/surface_attributes.h"

namespace tripla {

namespace {

TexCoord lerp3(const std::vector<TexCoord>& uv, const TriangleVertices& iv, float alpha, float beta,
               float gamma) noexcept {
    const TexCoord& a = uv[iv[0]];
    const TexCoord& b = uv[iv[1]];
    const TexCoord& c = uv[iv[2]];
    return {alpha * a.u + beta * b.u + gamma * c.u, alpha * a.v + beta * b.v + gamma * c.v};
}

}  // namespace

SurfaceUvs interpolate_uvs(const Scene& scene, const TriangleVertices& iv, float beta, float gamma) noexcept {
    SurfaceUvs uvs;
    const float alpha = 1.0f - beta - gamma;
    if (!scene.vertex_uv.empty()) uvs.set[0] = lerp3(scene.vertex_uv, iv, alpha, beta, gamma);
    for (std::size_t k = 0; k < scene.extra_uv_sets.size() && k + 1 < kMaxUvSets; ++k)
        if (!scene.extra_uv_sets[k].empty()) uvs.set[k + 1] = lerp3(scene.extra_uv_sets[k], iv, alpha, beta, gamma);
    return uvs;
}

Rgba interpolate_color(const Scene& scene, const TriangleVertices& iv, float beta, float gamma) noexcept {
    if (scene.vertex_color.empty()) return {1, 1, 1, 1};
    const float alpha = 1.0f - beta - gamma;
    const Rgba& a = scene.vertex_color[iv[0]];
    const Rgba& b = scene.vertex_color[iv[1]];
    const Rgba& c = scene.vertex_color[iv[2]];
    return {alpha * a.r + beta * b.r + gamma * c.r, alpha * a.g + beta * b.g + gamma * c.g,
            alpha * a.b + beta * b.b + gamma * c.b, alpha * a.a + beta * b.a + gamma * c.a};
}

}  // namespace tripla
