#pragma once
/// The sRGB transfer functions (IEC 61966-2-1), one channel at a time: sRGB textures and the
/// false-colour error map's display-space ramp decode through srgb_to_linear, the PNG preview
/// encodes through linear_to_srgb.
/// Pure functions: thread safe.

namespace tripla {

/// The sRGB electro-optical transfer function (IEC 61966-2-1), for one channel in [0, 1].
float srgb_to_linear(float c) noexcept;

/// The sRGB opto-electronic transfer function for linear c in [0, 1], the inverse of
/// srgb_to_linear.
float linear_to_srgb(float c) noexcept;

}  // namespace tripla
