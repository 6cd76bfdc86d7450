#pragma once
/// How the light sampler picks a light for next-event estimation (`--light-pick`,
/// render/light_sampler.h): by power alone, inverting one CDF over the lights in their order
/// (`alias`, the name it had when an alias table did it), by power, orientation and distance
/// as seen from the shading point with a light BVH (render/light_bvh.h), or automatically:
/// the light BVH where its pick differs enough from the power pick at probe points on the
/// scene's receivers to pay for its walk (LightSampler::kLightBvhMinDivergence), else by power.
#include <cstdint>

namespace tripla {

enum class LightPick : std::uint8_t { automatic, power, light_bvh };

}  // namespace tripla
