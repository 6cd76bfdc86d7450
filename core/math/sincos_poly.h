#pragma once
/// sin and cos of one float angle in [-pi/4, pi/4] by polynomials, written once for a
/// scalar float and for an 8-lane vector of floats (__m256, which GCC and clang treat as a
/// vector of 8 floats with element-wise + and *): every lane of the vector form gives the
/// scalar form's bits, because both are the same sequence of IEEE multiplies and adds (the
/// build contracts no a * b + c into a fused multiply-add, CMakeLists.txt). That is what
/// lets the batched integrator sample the Lambertian BSDF on 8 lanes and still make the
/// per-path loop's image bit for bit; libm's sincosf has no 8-lane twin with its bits.
/// Thread safe (pure).
///
/// The polynomials are the Taylor series of sin to x^9 and of cos to x^10, in Horner form.
/// Truncation (the Lagrange remainder, the next term of the alternating series): at most
/// (pi/4)^11 / 11! < 1.8e-9 for sin and (pi/4)^12 / 12! < 1.2e-10 for cos, far below float
/// rounding, so the error is the float evaluation's: measured at most 1 ulp of the result,
/// and below 6e-8 absolute, against double std::sin / std::cos over the whole domain
/// (tests/unit/math/sincos_poly_test.cpp). Outside [-pi/4, pi/4] the error grows; callers
/// reduce their angle into it first (sampling/warp.h).

namespace tripla {

/// s = sin(x), c = cos(x) for |x| <= pi/4; T is float or an 8-lane float vector.
template <class T>
[[gnu::always_inline]] inline void sincos_quarter(T x, T& s, T& c) noexcept {
    // 1/3!, 1/5!, ..., 1/10!, rounded to float.
    constexpr float s3 = 1.0f / 6.0f, s5 = 1.0f / 120.0f, s7 = 1.0f / 5040.0f, s9 = 1.0f / 362880.0f;
    constexpr float c2 = 0.5f, c4 = 1.0f / 24.0f, c6 = 1.0f / 720.0f, c8 = 1.0f / 40320.0f,
                    c10 = 1.0f / 3628800.0f;
    const T x2 = x * x;
    // sin x = x - x^3/3! + x^5/5! - ... = x - x x2 (s3 - x2 (s5 - x2 (s7 - x2 s9))). The sum
    // makes sin(-0) = +0 (the only zero of the wrong sign; callers multiply it by a radius).
    const T ps = s7 - x2 * s9;
    const T ps2 = s5 - x2 * ps;
    const T ps3 = s3 - x2 * ps2;
    s = x - (x * x2) * ps3;
    // cos x = 1 - x^2/2! + x^4/4! - ... = 1 - x2 (c2 - x2 (c4 - x2 (c6 - x2 (c8 - x2 c10))))
    const T pc = c8 - x2 * c10;
    const T pc2 = c6 - x2 * pc;
    const T pc3 = c4 - x2 * pc2;
    const T pc4 = c2 - x2 * pc3;
    c = 1.0f - x2 * pc4;
}

}  // namespace tripla
