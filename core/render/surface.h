#pragma once
/// What shading needs at a hit, computed once after traversal from the original vertices
/// (never during it): the hit point with its error bound (for spawning), the geometric and
/// shading normals, TEXCOORD_0 and the material's textured parameters.
/// Thread safety: pure functions of an immutable scene.
#include <cstdint>

#include "color/spectrum.h"
#include "geom/spawn.h"
#include "scene/scene.h"
#include "scene/texture_mapping.h"

namespace tripla {

struct SurfaceHit {
    SurfacePoint point;
    Vec3f ng;  ///< unit geometric normal, by winding (v1 - v0) x (v2 - v0)
    /// normalize(ng) once more, as offset_ray_origin would make it on every call (rounding
    /// can make it differ from ng in the last bit): for offset_ray_origin_normalized.
    Vec3f spawn_normal;
    Vec3f ns;  ///< unit interpolated shading normal, or zero when unusable
    TexCoord uv;      ///< TEXCOORD_0 (= uvs.set[0])
    SurfaceUvs uvs;   ///< every uv set the scene stores (render/surface_attributes.h)
    Rgba vertex_color{1, 1, 1, 1};  ///< COLOR_0, white without vertex colours
    std::uint32_t triangle = 0;
    const Material* material = nullptr;
    /// The instance the triangle was hit through (scene/instances.h), or null for a
    /// flattened triangle. Everything above is in world space either way.
    const MeshInstance* instance = nullptr;
};

/// A triangle's unit geometric normal (SurfaceHit::ng) and its normalize once more
/// (SurfaceHit::spawn_normal), as make_surface_hit makes them: two dependent square roots
/// and divisions, the longest chain of a hit, so the integrator makes them once
/// per triangle and render (hit_normals) and passes them in.
struct TriangleNormals {
    Vec3f ng;
    Vec3f spawn_normal;
};
inline TriangleNormals triangle_normals(const Triangle& t) noexcept {
    const Vec3f ng = normalize(cross(t.v1 - t.v0, t.v2 - t.v0));
    return {ng, normalize(ng)};
}

SurfaceHit make_surface_hit(const Scene& scene, std::uint32_t triangle, float beta, float gamma);
/// The same with the triangle's normals made already (triangle_normals): the same bits.
SurfaceHit make_surface_hit(const Scene& scene, std::uint32_t triangle, float beta, float gamma,
                            const TriangleNormals& normals);

/// The same for a hit through `instance` (kNoInstance: a flattened triangle, the function
/// above): computed from the prototype's object-space vertices, then taken to world space.
/// The point and its error bound by geom/instance_point.h; normals by the inverse
/// transpose, ng negated for a mirroring transform so that it follows the world-space
/// winding like a flattened copy's (v1 - v0) x (v2 - v0) does.
SurfaceHit make_surface_hit(const Scene& scene, std::uint32_t triangle, std::uint32_t instance, float beta,
                            float gamma);
/// The same with the (object-space) triangle's normals made already.
SurfaceHit make_surface_hit(const Scene& scene, std::uint32_t triangle, std::uint32_t instance, float beta,
                            float gamma, const TriangleNormals& normals);

/// The share of the emission of material m that its clearcoat lets out towards `wo` from a
/// point with normal n: 1 - clearcoat x F_coat(|wo.n|) (KHR_materials_clearcoat, "Emission":
/// the coat lies over the emission and dims it by its Fresnel, Schlick's with f0 0.04, as
/// the coat's BSDF weight, shading/bsdf_gltf.cpp). 1 without a coat, and under
/// LayerModel::cycles, whose Principled v1 adds its emission undimmed (Cycles 3.4,
/// scene/shader_nodes.cpp, PrincipledBsdfNode::expand: an Emission node added to the BSDF). n is the geometric normal both callers give (the emitter's n of a BSDF
/// hit, of a light sample), not the coat's normal map: one factor for both strategies, so MIS
/// weighs estimates of the same radiance.
float coat_emission_share(const Scene& scene, const Material& m, const SurfaceUvs& uvs, Vec3f n,
                          Vec3f wo) noexcept;

/// The emitted radiance of material m at uv towards `wo` from a point with geometric normal
/// ng: emissiveFactor (x strength) times the emissive texture, from the front side only (the
/// winding's side) unless the material is double sided, times coat_emission_share.
/// Inline for the common case, a surface that emits nothing (every path vertex asks); by
/// force, as Frame's functions (math/frame.h): GCC called it out of line from `radiance`.
Spectrum emitted_radiance_of_emitter(const Scene& scene, const Material& m, TexCoord uv, Vec3f ng,
                                     Vec3f wo) noexcept;
[[gnu::always_inline]] inline Spectrum emitted_radiance(
    const Scene& scene, const Material& m, TexCoord uv, Vec3f ng, Vec3f wo) noexcept {
    if (!m.is_emissive()) return {};
    return emitted_radiance_of_emitter(scene, m, uv, ng, wo);
}
/// The same with every uv set, so the emissive texture reads its own set and transform.
Spectrum emitted_radiance_of_emitter(const Scene& scene, const Material& m, const SurfaceUvs& uvs, Vec3f ng,
                                     Vec3f wo) noexcept;
[[gnu::always_inline]] inline Spectrum emitted_radiance(
    const Scene& scene, const Material& m, const SurfaceUvs& uvs, Vec3f ng, Vec3f wo) noexcept {
    if (!m.is_emissive()) return {};
    return emitted_radiance_of_emitter(scene, m, uvs, ng, wo);
}

/// Alpha MASK (glTF 2.0 sec. 3.9.4): true when the surface is cut away at this point
/// (alpha < alphaCutoff), so rays pass through it. `alpha` is the resolved base colour alpha.
inline bool masked_out(const Material& m, float alpha) noexcept {
    return m.alpha_mode == AlphaMode::mask && alpha < m.alpha_cutoff;
}

}  // namespace tripla
