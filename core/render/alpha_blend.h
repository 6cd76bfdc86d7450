#pragma once
/// Alpha BLEND in a path tracer (glTF 2.0 sec. 3.9.4): a surface of coverage alpha is hit
/// with probability alpha and passed through otherwise, which is stochastic transparency
/// with the expected value of blending (as pbrt-v4's alpha test, sec. 7.1.1, and Cycles do).
/// The decision is a hash of the ray (origin, direction) rather than a sampler draw, as in
/// pbrt-v4 (HashFloat(r.o, r.d)): it is a pure function of the ray, so camera and shadow
/// rays decide the same way, every thread gets the same bits, and scenes without BLEND
/// draw no extra sample dimension. Thread safety: pure.
#include <bit>
#include <cstdint>

#include "math/vec.h"
#include "scene/material.h"

namespace tripla {

/// A float in [0, 1) from the bits of a ray: 64-bit mix (splitmix64 finaliser, Steele et
/// al. 2014) of the six coordinates, top 24 bits as the fraction.
inline float ray_hash_float(Vec3f o, Vec3f d) noexcept {
    std::uint64_t h = 0x9E3779B97F4A7C15ull;
    for (const float f : {o.x, o.y, o.z, d.x, d.y, d.z}) {
        h ^= std::bit_cast<std::uint32_t>(f);
        h += 0x9E3779B97F4A7C15ull;
        h = (h ^ (h >> 30)) * 0xBF58476D1CE4E5B9ull;
        h = (h ^ (h >> 27)) * 0x94D049BB133111EBull;
        h ^= h >> 31;
    }
    return static_cast<float>(h >> 40) * 0x1p-24f;
}

/// True when a BLEND surface of resolved coverage `alpha` is passed through by the ray
/// (o, d): with probability 1 - alpha over rays.
inline bool blended_out(const Material& m, float alpha, Vec3f o, Vec3f d) noexcept {
    return m.alpha_mode == AlphaMode::blend && alpha < 1.0f && !(ray_hash_float(o, d) < alpha);
}

}  // namespace tripla
