#pragma once
/// Warps from the unit square [0,1)^2 to common domains, each with its pdf, for
/// Monte Carlo estimators. Directions are unit vectors in a local frame with z up (the
/// shading normal, or a cone axis). Every pdf is with respect to the measure of its domain
/// (area for disk and triangle, solid angle for directions), and each pdf integrates to 1:
/// tests/unit/sampling/warp_test.cpp checks that and that samples follow the pdf
/// (chi-square). Inputs outside [0,1) give points outside the domain; NaN gives NaN.
/// Pure functions, thread safe.
#include <algorithm>
#include <cmath>
#include <numbers>

#include "math/poly_trig.h"
#include "math/vec.h"
#include "math/vec2.h"

namespace tripla {

inline constexpr float kPi = std::numbers::pi_v<float>;
inline constexpr float kInvPi = std::numbers::inv_pi_v<float>;

/// sqrt clamped at 0, for arguments that are >= 0 in exact arithmetic (1 - u^2 and the
/// like) but can round to a tiny negative value.
inline float safe_sqrt(float x) noexcept { return std::sqrt(std::max(x, 0.0f)); }

/// Shirley and Chiu 1997, "A Low Distortion Map Between Disk and Square": concentric
/// squares map to concentric circles, so stratification of u survives (a polar map
/// r = sqrt(u) squeezes strata near the centre). The unit disk, pdf 1/pi.
/// The angle is theta = phi in the wedges |ox| > |oy| and theta = pi/2 - phi in the others,
/// phi = (pi/4) q with |q| <= 1; cos(pi/2 - phi) = sin(phi) and sin(pi/2 - phi) = cos(phi),
/// so one sincos of phi in [-pi/4, pi/4] serves both, by math/poly_trig.h's polynomial:
/// sampling/warp_lanes.h makes the same bits on 8 lanes.
inline Vec2f sample_uniform_disk_concentric(Vec2f u) noexcept {
    const float ox = 2.0f * u.x - 1.0f;
    const float oy = 2.0f * u.y - 1.0f;
    if (ox == 0.0f && oy == 0.0f) return {0.0f, 0.0f};
    const bool wide = std::abs(ox) > std::abs(oy);
    const float r = wide ? ox : oy;
    const float phi = (kPi / 4.0f) * (wide ? oy / ox : ox / oy);
    const SinCos<float> sc = poly_sincos_quarter(phi);
    return wide ? Vec2f{r * sc.cos, r * sc.sin} : Vec2f{r * sc.sin, r * sc.cos};
}
inline constexpr float uniform_disk_pdf() noexcept { return kInvPi; }

/// Uniform direction on the upper hemisphere (z >= 0), pdf 1/(2 pi): z = u.x is uniform
/// because the area of a spherical zone is proportional to its height (Archimedes).
inline Vec3f sample_uniform_hemisphere(Vec2f u) noexcept {
    const float z = u.x;
    const float r = safe_sqrt(1.0f - z * z);
    const float phi = 2.0f * kPi * u.y;
    return {r * std::cos(phi), r * std::sin(phi), z};
}
inline constexpr float uniform_hemisphere_pdf() noexcept { return 0.5f * kInvPi; }

/// Uniform direction on the sphere, pdf 1/(4 pi).
inline Vec3f sample_uniform_sphere(Vec2f u) noexcept {
    const float z = 1.0f - 2.0f * u.x;
    const float r = safe_sqrt(1.0f - z * z);
    const float phi = 2.0f * kPi * u.y;
    return {r * std::cos(phi), r * std::sin(phi), z};
}
inline constexpr float uniform_sphere_pdf() noexcept { return 0.25f * kInvPi; }

/// Cosine-weighted hemisphere (Malley's method: a uniform disk point lifted to the
/// hemisphere), pdf cos(theta) / pi. z >= 0; z is 0 only on the disk's rim.
inline Vec3f sample_cosine_hemisphere(Vec2f u) noexcept {
    const Vec2f d = sample_uniform_disk_concentric(u);
    const float z = safe_sqrt(1.0f - d.x * d.x - d.y * d.y);
    return {d.x, d.y, z};
}
inline float cosine_hemisphere_pdf(float cos_theta) noexcept {
    return std::max(cos_theta, 0.0f) * kInvPi;
}

/// Uniform direction in the cone around +z of half-angle acos(cos_theta_max), for
/// cos_theta_max in [-1, 1) (cos_theta_max = -1 is the whole sphere). pdf is
/// 1 / (2 pi (1 - cos_theta_max)); it is +inf for a degenerate cone (cos_theta_max = 1).
inline Vec3f sample_uniform_cone(Vec2f u, float cos_theta_max) noexcept {
    // z uniform in [cos_theta_max, 1]: the same zone-area argument as the hemisphere.
    const float z = (1.0f - u.x) + u.x * cos_theta_max;
    const float r = safe_sqrt(1.0f - z * z);
    const float phi = 2.0f * kPi * u.y;
    return {r * std::cos(phi), r * std::sin(phi), z};
}
inline float uniform_cone_pdf(float cos_theta_max) noexcept {
    return 1.0f / (2.0f * kPi * (1.0f - cos_theta_max));
}

/// Barycentric coordinates (beta, gamma) for vertices 1 and 2 (vertex 0 gets
/// 1 - beta - gamma), uniform over the triangle; the area pdf is 1 / area.
/// Heitz 2019, "A Low-Distortion Map Between Triangle and Square" (Unity tech. report),
/// §2: the square is split along its diagonal and each half is sheared onto the triangle,
/// which keeps neighbouring samples neighbours (the sqrt map stretches strata near a
/// vertex) and needs no square root. beta, gamma >= 0 and beta + gamma <= 1 for u in
/// [0,1)^2 (tests/unit/sampling/warp_test.cpp, Warp.TriangleStaysInside).
inline Vec2f sample_uniform_triangle(Vec2f u) noexcept {
    float b0, b1;
    if (u.y > u.x) {
        b0 = 0.5f * u.x;
        b1 = u.y - b0;
    } else {
        b1 = 0.5f * u.y;
        b0 = u.x - b1;
    }
    // (b0, b1) are the weights of vertices 0 and 1 in Heitz's notation; tripla's (beta,
    // gamma) are those of vertices 1 and 2. Any assignment is uniform; this keeps b0 with
    // vertex 0.
    // The max guards gamma against rounding to -0 ulp-level negatives near the diagonal.
    return {b1, std::max(1.0f - b0 - b1, 0.0f)};
}

}  // namespace tripla
