#pragma once
/// How the light sampler picks a light for next-event estimation (`--light-pick`,
/// render/light_sampler.h): by power alone from one alias table, by power, orientation and
/// distance as seen from the shading point with a light BVH (render/light_bvh.h), or
/// automatically: the light BVH when the scene has more than
/// LightSampler::kLightBvhMinLights lights with bounds, else the alias table.
#include <cstdint>

namespace tripla {

enum class LightPick : std::uint8_t { automatic, alias_table, light_bvh };

}  // namespace tripla
