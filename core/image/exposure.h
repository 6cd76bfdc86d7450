#pragma once
/// `--exposure EV`: the display scale 2^EV applied to the radiance written to the EXR and
/// the PNG preview (a photographer's exposure value: +1 doubles, -1 halves). The render
/// itself is unchanged; AOVs (albedo, normal, depth) are not scaled. EV 0 leaves every
/// value bit-identical. Values only; thread safe.
#include <cmath>
#include <span>

namespace tripla {

/// 2^ev, exactly for integer ev within float's range.
inline float exposure_scale(double ev) noexcept { return static_cast<float>(std::exp2(ev)); }

/// Multiplies every value by exposure_scale(ev); nothing happens for ev == 0.
inline void apply_exposure(std::span<float> rgb, double ev) noexcept {
    if (ev == 0) return;
    const float s = exposure_scale(ev);
    for (float& v : rgb) v *= s;
}

}  // namespace tripla
