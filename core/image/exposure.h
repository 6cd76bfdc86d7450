#pragma once
/// `--exposure EV`: the display scale 2^EV applied to the radiance written to the EXR and
/// the PNG preview (a photographer's exposure value: +1 doubles, -1 halves). The render
/// itself is unchanged; AOVs (albedo, normal, depth) are not scaled. EV 0 leaves every
/// value bit-identical. Values only; thread safe.
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <limits>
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

/// The pixels of interleaved RGB that hold a value that is not finite (NaN or +-inf): what
/// an exposure past float's range leaves (render() itself only gives finite radiance).
inline std::size_t count_nonfinite_pixels(std::span<const float> rgb) noexcept {
    std::size_t n = 0;
    for (std::size_t i = 0; i + 2 < rgb.size(); i += 3)
        n += !(std::isfinite(rgb[i]) && std::isfinite(rgb[i + 1]) && std::isfinite(rgb[i + 2]));
    return n;
}

/// The largest finite magnitude in `values` (0 for none).
inline float brightest_value(std::span<const float> values) noexcept {
    float peak = 0;
    for (const float v : values)
        if (std::isfinite(v)) peak = std::max(peak, std::abs(v));
    return peak;
}

/// The largest EV, rounded down to 1/100, at which `peak` times exposure_scale(EV) is still
/// finite as a float; 64 (the command line's limit) when even that fits.
inline double largest_finite_exposure(float peak) noexcept {
    if (!(peak > 0)) return 64;
    const double room = std::log2(static_cast<double>(std::numeric_limits<float>::max()) /
                                  static_cast<double>(peak));
    return std::min(64.0, std::floor(room * 100) / 100);
}

}  // namespace tripla
