#include "color/srgb.h"

#include <cmath>

namespace tripla {

float srgb_to_linear(float c) noexcept {
    // IEC 61966-2-1: linear segment below 0.04045, then a 2.4 power with offset 0.055.
    if (c <= 0.04045f) return c / 12.92f;
    return std::pow((c + 0.055f) / 1.055f, 2.4f);
}

float linear_to_srgb(float c) noexcept {
    // IEC 61966-2-1: linear segment below 0.0031308, then a 1/2.4 power with offset 0.055.
    return c <= 0.0031308f ? 12.92f * c : 1.055f * std::pow(c, 1.0f / 2.4f) - 0.055f;
}

}  // namespace tripla
