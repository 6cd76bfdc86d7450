#pragma once
// Shared helpers for the BSDF tests: directions, white-furnace estimators with their
// standard errors, and parameter grids.
#include <cmath>
#include <random>

#include "shading/bsdf_gltf.h"

namespace tripla::test {

inline Vec3f direction_at(float cos_theta, float phi = 0.0f) {
    const float s = std::sqrt(std::max(0.0f, 1.0f - cos_theta * cos_theta));
    return {s * std::cos(phi), s * std::sin(phi), cos_theta};
}

inline GltfMaterialParams white(float metallic, float roughness, float specular = 1.0f) {
    GltfMaterialParams p;
    p.base_color = {1, 1, 1};
    p.metallic = metallic;
    p.roughness = roughness;
    p.specular = specular;
    p.specular_color = {1, 1, 1};
    return p;
}

struct Estimate {
    double mean = 0;
    double std_error = 0;
};

/// Directional albedo of channel r, integral of f(wo, wi) cos(theta_i) dwi, estimated
/// with the BSDF's own sampling: the mean of sample() weights (a failed sample counts 0).
template <class B>
Estimate albedo_by_sampling(const B& bsdf, Vec3f wo, int n, unsigned seed) {
    std::mt19937 rng(seed);
    std::uniform_real_distribution<float> u(0.0f, 1.0f);
    double sum = 0, sum2 = 0;
    for (int k = 0; k < n; ++k) {
        const Vec2f u2{u(rng), u(rng)};
        const BsdfSample s = bsdf.sample(wo, u2, u(rng));
        const double w = s.pdf > 0 ? static_cast<double>(s.weight.r) : 0.0;
        sum += w;
        sum2 += w * w;
    }
    Estimate e;
    e.mean = sum / n;
    e.std_error = std::sqrt(std::max(0.0, sum2 / n - e.mean * e.mean) / n);
    return e;
}

/// The same integral estimated without sample() or pdf(): cosine-weighted hemisphere
/// directions and eval() only, so the two estimators check each other.
template <class B>
Estimate albedo_by_cosine_eval(const B& bsdf, Vec3f wo, int n, unsigned seed) {
    std::mt19937 rng(seed);
    std::uniform_real_distribution<float> u(0.0f, 1.0f);
    double sum = 0, sum2 = 0;
    for (int k = 0; k < n; ++k) {
        const Vec3f wi = sample_cosine_hemisphere({u(rng), u(rng)});
        if (!(wi.z > 0)) continue;
        const double w = static_cast<double>(bsdf.eval(wo, wi).r) /
                         static_cast<double>(cosine_hemisphere_pdf(wi.z));
        sum += w;
        sum2 += w * w;
    }
    Estimate e;
    e.mean = sum / n;
    e.std_error = std::sqrt(std::max(0.0, sum2 / n - e.mean * e.mean) / n);
    return e;
}

/// Float rounding slack for furnace bounds: each weight carries ~20 float roundings
/// (relative ~1e-6), so a mean of weights that are 1 in exact arithmetic can exceed 1 by
/// that much; 1e-4 covers it with margin and is far below any energy-gain bug.
inline constexpr double kRoundingSlack = 1e-4;
/// Number of standard errors allowed: a 4-sigma excursion has probability ~3e-5.
inline constexpr double kSigmas = 4.0;

}  // namespace tripla::test
