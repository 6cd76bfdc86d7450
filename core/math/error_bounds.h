#pragma once
/// Rounding-error tools for float arithmetic: Higham's gamma bound and Kahan's compensated
/// difference of products. Pure functions, thread safe.
#include <cmath>
#include <limits>

namespace tripla {

/// Unit roundoff of float: u = 2^-24.
inline constexpr float float_unit_roundoff = std::numeric_limits<float>::epsilon() * 0.5f;

/// Higham (2002), "Accuracy and Stability of Numerical Algorithms", eq. (3.8):
/// gamma_n = n u / (1 - n u) bounds the relative error of n successive roundings.
constexpr float higham_gamma(int n) noexcept {
    return (static_cast<float>(n) * float_unit_roundoff) /
           (1.0f - static_cast<float>(n) * float_unit_roundoff);
}

/// a*b - c*d with an error of at most 1.5 ulp (Kahan's algorithm; Jeannerod, Louvet and
/// Muller 2013). The fused multiply-adds are explicit because the build disables contraction.
inline float difference_of_products(float a, float b, float c, float d) noexcept {
    const float cd = c * d;
    const float err = std::fma(-c, d, cd);
    const float dop = std::fma(a, b, -cd);
    return dop + err;
}

}  // namespace tripla
