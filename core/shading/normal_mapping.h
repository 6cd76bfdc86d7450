#pragma once
/// Normal mapping (glTF 2.0 sec. 3.9.3): the shading normal perturbed by a tangent-space
/// normal texture, built as pbrt-v4 builds it (Pharr, Jakob, Humphreys, "Physically Based
/// Rendering", 4th ed., sec. 10.5.3, NormalMap): the tangent is made orthogonal to the
/// interpolated normal by Gram-Schmidt, the bitangent is their cross product (times the
/// tangent's handedness w, scene/tangents.h), and the texel's vector is mapped from that
/// frame to world space.
///
/// Consistency with the geometry is then kept by the rules tripla applies to every
/// shading normal (math/frame.h make_shading_frame and the integrator), which are those of
/// Veach 1997, sec. 5.3 and pbrt-v3 sec. 9.1: the shading normal is flipped to the side of
/// the geometric normal facing wo, the geometric normal replaces it when wo is at or below
/// its horizon (so no pixel turns black), and a direction wi counts as reflection only
/// when it leaves on wo's side of the *geometric* surface (transmission only when it leaves
/// on the other side), so a perturbed normal cannot leak light through the surface. The
/// BSDF is integrated against cos(ns, wi) over wi's geometric hemisphere only, which for a
/// lobe of albedo <= 1 about ns keeps the albedo <= 1: a white furnace cannot gain energy
/// (tests/unit/render/normal_map_render_test.cpp, NormalMapRender.FurnaceDoesNotGainEnergy).
/// Pure functions, thread safe; a NaN input gives back the unperturbed normal.
#include <cmath>

#include "math/vec.h"
#include "scene/texture.h"

namespace tripla {

/// The unit normal for interpolated unit shading normal ns, interpolated tangent `tangent`
/// (any length) with handedness w, and normal-map texel rgb with normalTexture.scale:
/// n_ts = normalize((2 rgb - 1) * (scale, scale, 1)) (glTF 2.0 sec. 5.23, "scale").
/// A texel on the axis (2 rgb - 1 = (0, 0, z > 0)) returns ns unchanged, bit for bit, so a
/// flat map renders exactly as no map; so does an unusable input (zero ns, a tangent
/// parallel to ns, a texel that maps to the zero vector).
inline Vec3f normal_mapped(Vec3f ns, Vec3f tangent, float w, const Rgba& texel, float scale) noexcept {
    const float x = (2.0f * texel.r - 1.0f) * scale;
    const float y = (2.0f * texel.g - 1.0f) * scale;
    const float z = 2.0f * texel.b - 1.0f;
    if (x == 0.0f && y == 0.0f && z > 0.0f) return ns;
    const Vec3f t_orth = tangent - dot(ns, tangent) * ns;  // Gram-Schmidt
    const float t_len2 = dot(t_orth, t_orth);
    if (!(t_len2 > 0.0f) || !std::isfinite(t_len2)) return ns;
    const Vec3f t = t_orth / std::sqrt(t_len2);
    const Vec3f b = cross(ns, t) * (w < 0.0f ? -1.0f : 1.0f);
    const Vec3f n = x * t + y * b + z * ns;
    const float n_len2 = dot(n, n);
    if (!(n_len2 > 0.0f) || !std::isfinite(n_len2)) return ns;
    return n / std::sqrt(n_len2);
}

}  // namespace tripla
