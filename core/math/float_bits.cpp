#include "math/float_bits.h"

#include <limits>

namespace tripla {

namespace {
// Maps floats to integers monotonically: negative floats below positive ones, +0 == -0.
std::int64_t ordered_bits(float v) noexcept {
    const auto bits = static_cast<std::int64_t>(std::bit_cast<std::uint32_t>(v));
    return (bits & 0x80000000) ? -(bits & 0x7fffffff) : bits;
}
}  // namespace

std::uint32_t ulp_distance(float a, float b) noexcept {
    if (std::isnan(a) || std::isnan(b)) return std::numeric_limits<std::uint32_t>::max();
    const std::int64_t d = ordered_bits(a) - ordered_bits(b);
    return static_cast<std::uint32_t>(d < 0 ? -d : d);
}

}  // namespace tripla
