#pragma once
/// sin, cos, acos and atan2 in float as polynomials of our own, one template body for a
/// float and for 8 lanes (math/lanes8.h), so that the light sampler's per-path and 8-lane
/// forms get the same bits: libm's sinf / acosf / atan2f have no 8-lane twin with equal
/// results. For double (the tests' references) the trig_* functions are std's.
///
/// The polynomials are minimax fits of our own in relative error (Lawson's iteratively
/// reweighted least squares, then rounded to float; tools/poly_fit/fit_trig.py prints them and
/// their float error), evaluated by Horner's rule without fused operations. Each is
/// x + x z P(z) with z = x^2 (cos: 1 - z/2 + z^2 P(z)), so the leading terms are exact; the
/// argument reductions are:
/// - sin, cos: x = q pi/2 + r, |r| <= pi/4, r by Cody and Waite's three-part pi/4 (Cody and
///   Waite 1980, "Software Manual for the Elementary Functions", ch. 8): pi/4 cut after 8
///   and 24 bits, then the rest rounded, so that q times the first two parts is exact for
///   |x| < 2^13 (fit_trig.py derives them).
/// - acos: 2 asin(sqrt((1 - |x|) / 2)) for |x| > 1/2 (1 - |x| exact there, Sterbenz),
///   pi/2 - asin(x) else.
/// - atan2: atan(min / max) of |y|, |x|, with atan(t) = pi/4 + atan((t - 1) / (t + 1))
///   above tan(pi/8), then the octant.
/// Measured against std in double on 2^22 points each (every quadrant for atan2, |r| from
/// 2^-20 to 2^20): sin and cos within 1.5 ulp where |result| > 1e-3 and 7.7e-8 absolute for
/// |x| <= 16; acos within 1.3 ulp, 3e-7 absolute (near pi) on [-1, 1]; atan2 within 3.1 ulp,
/// 2.7e-7 absolute. The tests (tests/unit/math/poly_trig_test.cpp) hold them to 2 ulp or
/// 6e-8 (sin, cos) and 3e-7 relative or 1.2e-7 absolute (acos, atan2).
/// Special values: atan2(+-0, -0) is +-0 where std's is +-pi (the sign of a zero x is not
/// looked at); acos outside [-1, 1] is NaN; sin / cos beyond |x| = 2^13 lose
/// their digits (the callers' angles are below 4 pi). Thread safe (pure).
#include <immintrin.h>

#include <cmath>
#include <cstdint>

#include "math/lanes8.h"

namespace tripla {

namespace poly_trig_detail {

inline constexpr float kPolyPi = 3.14159265358979323846f;
inline constexpr float kPolyHalfPi = 1.57079632679489661923f;
inline constexpr float kPolyQuarterPi = 0.78539816339744830962f;

/// The sign bit of s moved onto v (v ^ (s & -0)): copysign for a non-negative v.
inline float xor_sign(float v, float s) noexcept {
    return std::signbit(s) ? -v : v;
}
inline F8 xor_sign(F8 v, F8 s) noexcept {
    return {_mm256_xor_ps(v.v, _mm256_and_ps(s.v, _mm256_set1_ps(-0.0f)))};
}

inline float truncate(float x) noexcept { return std::trunc(x); }
inline F8 truncate(F8 x) noexcept { return {_mm256_round_ps(x.v, _MM_FROUND_TO_ZERO | _MM_FROUND_NO_EXC)}; }

/// Which quadrant q = y / 2 names (y an even integer below 2^24): q odd swaps sin and cos,
/// q mod 4 in {2, 3} negates the sine, in {1, 2} the cosine.
struct Quadrant {
    bool swap, sin_negative, cos_negative;
};
struct Quadrant8 {
    M8 swap, sin_negative, cos_negative;
};
inline Quadrant quadrant_of(float y) noexcept {
    // Converting NaN, infinity or a value past 2^31 to int is undefined in C++; CVTTPS2DQ
    // gives 0x80000000 for them, whose q has the flags of 0: the r of such an x is NaN anyway.
    const float in_range = y < 2147483648.0f ? y : 0.0f;
    const auto q = static_cast<std::uint32_t>(static_cast<std::int32_t>(in_range)) >> 1;
    return {(q & 1u) != 0, (q & 2u) != 0, ((q + 1u) & 2u) != 0};
}
inline Quadrant8 quadrant_of(F8 y) noexcept {
    const __m256i q = _mm256_srli_epi32(_mm256_cvttps_epi32(y.v), 1);
    const __m256i zero = _mm256_setzero_si256();
    const auto set = [&](__m256i bits) { return M8{_mm256_castsi256_ps(_mm256_xor_si256(
                                              _mm256_cmpeq_epi32(bits, zero), _mm256_set1_epi32(-1)))}; };
    return {set(_mm256_and_si256(q, _mm256_set1_epi32(1))), set(_mm256_and_si256(q, _mm256_set1_epi32(2))),
            set(_mm256_and_si256(_mm256_add_epi32(q, _mm256_set1_epi32(1)), _mm256_set1_epi32(2)))};
}

}  // namespace poly_trig_detail

template <class F>
struct SinCos {
    F sin, cos;
};

/// sin r and cos r for |r| <= pi/4 (float or F8), without a reduction: the kernel of
/// poly_sincos, and the concentric disk map's sincos (sampling/warp.h), whose angle is in
/// that range already. Fit error 3.6e-9 (sin, relative) and 9.5e-11 (cos); in float at most
/// 0.65 and 0.96 ulp (fit_trig.py).
template <class F>
inline SinCos<F> poly_sincos_quarter(F r) noexcept {
    const F z = r * r;
    const F ps = ((F(-1.951736194314435e-4f) * z + F(8.332178927958012e-3f)) * z + F(-1.6666655242443085e-1f)) * z * r + r;
    const F pc = ((F(2.4438524633296765e-5f) * z + F(-1.388736767694354e-3f)) * z + F(4.166664555668831e-2f)) * z * z -
                 F(0.5f) * z + F(1.0f);
    return {ps, pc};
}

/// sin x and cos x (float or F8).
template <class F>
inline SinCos<F> poly_sincos(F x) noexcept {
    using namespace poly_trig_detail;
    const F ax = lane_abs(x);
    // y = the even integer nearest above or at x / (pi/4) truncated: the quadrant's centre
    // (j = trunc(4 x / pi), rounded up to even), so that r = x - y pi/4 lies in [-pi/4, pi/4].
    const F j = truncate(ax * F(1.27323954473516268615f));
    const F y = F(2.0f) * truncate((j + F(1.0f)) * F(0.5f));
    const F r = ((ax - y * F(0.78515625f)) - y * F(2.4187564849853515625e-4f)) - y * F(3.774895063202166e-8f);
    const SinCos<F> k = poly_sincos_quarter(r);
    const auto q = quadrant_of(y);
    F s = lane_select(q.swap, k.cos, k.sin), c = lane_select(q.swap, k.sin, k.cos);
    s = lane_select(q.sin_negative, -s, s);
    c = lane_select(q.cos_negative, -c, c);
    return {xor_sign(s, x), c};
}

/// asin x for |x| <= 1/2, and the reduction's branch above (float or F8).
template <class F>
inline F poly_acos(F x) noexcept {
    using namespace poly_trig_detail;
    const F a = lane_abs(x);
    const auto big = a > F(0.5f);
    const F z = lane_select(big, F(0.5f) * (F(1.0f) - a), x * x);
    const F s = lane_select(big, lane_sqrt(z), x);
    const F p = ((((F(4.221199452877045e-2f) * z + F(2.4151232093572617e-2f)) * z + F(4.5476414263248444e-2f)) * z +
                  F(7.495246827602386e-2f)) * z + F(1.6666753590106964e-1f)) * z * s + s;  // asin(s)
    const F twice = F(2.0f) * p;
    return lane_select(big, lane_select(x > F(0.0f), twice, F(kPolyPi) - twice), F(kPolyHalfPi) - p);
}

/// atan2(y, x) (float or F8): the angle of (x, y) in [-pi, pi].
template <class F>
inline F poly_atan2(F y, F x) noexcept {
    using namespace poly_trig_detail;
    const F ax = lane_abs(x), ay = lane_abs(y);
    const F mx = lane_max(ax, ay), mn = lane_min(ax, ay);
    const F t = lane_select(mx > F(0.0f), mn / mx, F(0.0f));
    const auto reduce = t > F(0.41421356237309504880f);  // tan(pi / 8)
    const F u = lane_select(reduce, (t - F(1.0f)) / (t + F(1.0f)), t);
    const F z = u * u;
    F r = (((F(8.060808479785919e-2f) * z + F(-1.3879993557929993e-1f)) * z + F(1.9977937638759613e-1f)) * z +
           F(-3.3332955837249756e-1f)) * z * u + u;
    r = lane_select(reduce, F(kPolyQuarterPi) + r, r);
    r = lane_select(ay > ax, F(kPolyHalfPi) - r, r);
    r = lane_select(x < F(0.0f), F(kPolyPi) - r, r);
    return xor_sign(r, y);
}

/// The light sampler's transcendental functions: the polynomials for float and F8, std's
/// for double (the tests' references).
inline float trig_sin(float x) noexcept { return poly_sincos(x).sin; }
inline float trig_cos(float x) noexcept { return poly_sincos(x).cos; }
inline F8 trig_sin(F8 x) noexcept { return poly_sincos(x).sin; }
inline F8 trig_cos(F8 x) noexcept { return poly_sincos(x).cos; }
inline double trig_sin(double x) noexcept { return std::sin(x); }
inline double trig_cos(double x) noexcept { return std::cos(x); }
inline float trig_acos(float x) noexcept { return poly_acos(x); }
inline F8 trig_acos(F8 x) noexcept { return poly_acos(x); }
inline double trig_acos(double x) noexcept { return std::acos(x); }
inline float trig_atan2(float y, float x) noexcept { return poly_atan2(y, x); }
inline F8 trig_atan2(F8 y, F8 x) noexcept { return poly_atan2(y, x); }
inline double trig_atan2(double y, double x) noexcept { return std::atan2(y, x); }

}  // namespace tripla
