#pragma once
/// Russian roulette (Arvo and Kirk 1990, "Particle Transport and Image Synthesis"; pbrt-v4
/// sec. 13.1.5): from the fourth path vertex on, a path continues with probability q and
/// its throughput is divided by q, which keeps the estimate unbiased. One rule for both
/// integrators (render/integrator.h, render/batched_integrator.h), so their images stay the
/// same bits.
///
/// Why q = sqrt(max component of the throughput) and not the throughput itself: a path that
/// survives is weighted 1 / q, and the variance the roulette adds grows with that weight.
/// With q = throughput, a path of albedo 0.5 has q = 0.125 at the fourth vertex (87 % of
/// the paths end there and the survivors carry 8x their weight); the square root gives
/// q = 0.35 there. Measured (docs/rendering.md, "Russian roulette"; relMSE per sample
/// against a high-spp reference at 64 spp, against the rule before): the Cornell box 0.78x
/// the noise for 1.08x the instructions, engine-lit 0.87x for 1.01x; starting the square
/// root one or two vertices later cut the noise further but cost about as much time as it
/// saved. Blender Cycles 3.4 uses the same square root (its kernel's
/// path_state_continuation_probability), from the second vertex on.
#include <algorithm>
#include <cmath>
#include <cstdint>

#include "color/spectrum.h"

namespace tripla {

/// The number of vertices a path has before the roulette first draws: it draws after the
/// BSDF sample of vertex 3 (depth counts vertices from 1, the camera ray's hit).
inline constexpr std::uint32_t kRussianRouletteFirstDepth = 3;

/// The lowest survival probability: a surviving path is weighted at most 1 / 0.05 = 20, so
/// one very dark path cannot turn into a firefly (pbrt-v4's floor).
inline constexpr float kRussianRouletteMinSurvival = 0.05f;

/// Whether the roulette draws after the vertex at `depth` (1 = the camera ray's hit).
constexpr bool russian_roulette_applies(std::uint32_t depth) noexcept { return depth >= kRussianRouletteFirstDepth; }

/// Survival probability of a path whose throughput (already divided by earlier survival
/// probabilities) is `throughput`: sqrt of its largest component, in [0.05, 1].
inline float russian_roulette_survival(Spectrum throughput) noexcept {
    return std::min(1.0f, std::max(kRussianRouletteMinSurvival, std::sqrt(max_component(throughput))));
}

}  // namespace tripla
