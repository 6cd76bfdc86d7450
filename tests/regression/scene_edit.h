#pragma once
/// Modified copies of a loaded scene for the regression and statistics tests: the scene
/// moved far from the origin, and lights made brighter or removed (the injected biases
/// that the image comparison must catch). Pure functions of their arguments.
#include "math/vec.h"
#include "scene/scene.h"

namespace tripla::regression {

/// Every triangle vertex, punctual light position and camera eye moved by `offset` and
/// rounded to float, as a file placed there would be (and as the renderer's float rays
/// see the eye); bounds recomputed. Normals, directions and materials are unchanged.
Scene translated(const Scene& scene, Vec3d offset);

/// The scene at its own place with the positions `translated(scene, offset)` has, i.e.
/// translated there and back: fl(p + o) - o is exact in double and representable in float
/// when o is (it is a multiple of ulp(o) no larger than |p| + ulp(o)). Comparing a render of
/// translated(scene, o) with one of this separates what the renderer does at large
/// coordinates from the rounding of the input. `offset` must be float-representable.
Scene snapped_like_translated(const Scene& scene, Vec3d offset);

/// Emissive materials' `emissive` and punctual lights' `intensity` times `factor`: since
/// these scenes have no other light, the expected image is `factor` times the original.
Scene scaled_lights(const Scene& scene, float factor);

/// The scene without punctual light `index`.
Scene without_light(const Scene& scene, std::size_t index);

/// The scene with every emissive material's emission set to zero (the emissive triangles
/// stay as geometry but no longer light anything).
Scene without_emission(const Scene& scene);

}  // namespace tripla::regression
