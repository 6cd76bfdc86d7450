#pragma once
/// Bit-level float helpers: next float up/down, ulp distance, and a float rounding that the
/// GCC 12 SLP vectorizer cannot undo. All functions are pure and thread safe.
#include <bit>
#include <cmath>
#include <cstdint>

namespace tripla {

/// Rounds a double to float and returns it as a value the optimiser must treat as opaque.
/// GCC 12.2 at -O3 may reuse the unrounded double after `f = (float)x; y = (double)f;`
/// (docs/numerics.md, fact 2), so every deliberate float rounding whose result is
/// used again in double arithmetic goes through this barrier —
/// tests/unit/math/float_bits_test.cpp, RoundToFloat.SurvivesReuseAsDouble.
inline float round_to_float(double x) noexcept {
    float f = static_cast<float>(x);
    asm volatile("" : "+x"(f));
    return f;
}

// next_float_up/down work inline on the bits (pbrt-v4's NextFloatUp/Down) rather than
// calling std::nextafter, an out-of-line libm call that costs 1.6 % of a Cornell render's
// cycles (docs/performance.md); the same values for every input —
// tests/unit/math/float_bits_test.cpp.

/// Smallest float greater than v (+inf stays +inf, NaN stays NaN, -0 and +0 give the
/// smallest positive subnormal).
inline float next_float_up(float v) noexcept {
    if (v != v || v == INFINITY) return v;  // NaN, +inf
    if (v == 0.0f) v = 0.0f;                // -0 -> +0, then the smallest subnormal
    std::uint32_t bits = std::bit_cast<std::uint32_t>(v);
    bits = (bits >> 31) == 0 ? bits + 1 : bits - 1;  // away from 0 if positive, else towards
    return std::bit_cast<float>(bits);
}
/// Largest float smaller than v.
inline float next_float_down(float v) noexcept {
    if (v != v || v == -INFINITY) return v;  // NaN, -inf
    if (v == 0.0f) v = -0.0f;                // +0 -> -0, then the smallest negative subnormal
    std::uint32_t bits = std::bit_cast<std::uint32_t>(v);
    bits = (bits >> 31) != 0 ? bits + 1 : bits - 1;
    return std::bit_cast<float>(bits);
}

/// Number of representable floats between a and b (0 when equal; +0 and -0 are equal).
/// Saturates at UINT32_MAX for a NaN argument.
std::uint32_t ulp_distance(float a, float b) noexcept;

}  // namespace tripla
