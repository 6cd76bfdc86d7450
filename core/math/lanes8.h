#pragma once
/// F8: 8 floats in one AVX register, with the arithmetic, comparisons and selects that
/// scalar code uses, so that one template body runs on a float (a path) or on an F8 (8
/// paths) and makes, per lane, the same IEEE operations in the same order: the same bits.
/// (The build contracts no a * b + c, CMakeLists.txt, so neither form fuses.)
///
/// The helpers lane_select / lane_min / lane_max / lane_clamp / lane_abs / lane_sqrt have
/// overloads for float, double and F8; lane_min, lane_max and lane_clamp are std::min,
/// std::max and std::clamp exactly, NaN included (std::max(a, b) is (a < b) ? b : a, which
/// is VMAXPS with its operands swapped). Thread safe (values only).
#include <immintrin.h>

#include <algorithm>
#include <cmath>
#include <cstdint>

namespace tripla {

/// A mask of 8 lanes: all bits set where true.
struct M8 {
    __m256 m;
    friend M8 operator&&(M8 a, M8 b) noexcept { return {_mm256_and_ps(a.m, b.m)}; }
    friend M8 operator||(M8 a, M8 b) noexcept { return {_mm256_or_ps(a.m, b.m)}; }
    friend M8 operator!(M8 a) noexcept {
        return {_mm256_xor_ps(a.m, _mm256_castsi256_ps(_mm256_set1_epi32(-1)))};
    }
    /// Bit l set where lane l is true.
    unsigned bits() const noexcept { return static_cast<unsigned>(_mm256_movemask_ps(m)); }
};

struct F8 {
    __m256 v;
    F8() noexcept : v(_mm256_setzero_ps()) {}
    F8(__m256 x) noexcept : v(x) {}  // NOLINT: a register is an F8
    F8(float x) noexcept : v(_mm256_set1_ps(x)) {}  // NOLINT: constants broadcast, as in scalar code
    /// T(1), T(3.14159...) in code templated on the scalar: the constant rounded to float
    /// once, as float's T(...) rounds it.
    explicit F8(int x) noexcept : v(_mm256_set1_ps(static_cast<float>(x))) {}
    explicit F8(double x) noexcept : v(_mm256_set1_ps(static_cast<float>(x))) {}
    static F8 load(const float* p) noexcept { return {_mm256_loadu_ps(p)}; }
    void store(float* p) const noexcept { _mm256_storeu_ps(p, v); }

    friend F8 operator+(F8 a, F8 b) noexcept { return {_mm256_add_ps(a.v, b.v)}; }
    friend F8 operator-(F8 a, F8 b) noexcept { return {_mm256_sub_ps(a.v, b.v)}; }
    friend F8 operator*(F8 a, F8 b) noexcept { return {_mm256_mul_ps(a.v, b.v)}; }
    friend F8 operator/(F8 a, F8 b) noexcept { return {_mm256_div_ps(a.v, b.v)}; }
    /// Negation flips the sign bit, as the scalar -x does.
    friend F8 operator-(F8 a) noexcept { return {_mm256_xor_ps(a.v, _mm256_set1_ps(-0.0f))}; }
    F8& operator+=(F8 b) noexcept { return *this = *this + b; }
    F8& operator*=(F8 b) noexcept { return *this = *this * b; }
    // Ordered compares (false on NaN) as C++'s <, <=, >, >=, ==; != is unordered (true).
    friend M8 operator<(F8 a, F8 b) noexcept { return {_mm256_cmp_ps(a.v, b.v, _CMP_LT_OQ)}; }
    friend M8 operator<=(F8 a, F8 b) noexcept { return {_mm256_cmp_ps(a.v, b.v, _CMP_LE_OQ)}; }
    friend M8 operator>(F8 a, F8 b) noexcept { return {_mm256_cmp_ps(a.v, b.v, _CMP_GT_OQ)}; }
    friend M8 operator>=(F8 a, F8 b) noexcept { return {_mm256_cmp_ps(a.v, b.v, _CMP_GE_OQ)}; }
    friend M8 operator==(F8 a, F8 b) noexcept { return {_mm256_cmp_ps(a.v, b.v, _CMP_EQ_OQ)}; }
    friend M8 operator!=(F8 a, F8 b) noexcept { return {_mm256_cmp_ps(a.v, b.v, _CMP_NEQ_UQ)}; }
};

/// The mask type of a lane type: bool for scalars.
template <class T>
struct LaneMask {
    using type = bool;
};
template <>
struct LaneMask<F8> {
    using type = M8;
};
template <class T>
using lane_mask_t = typename LaneMask<T>::type;

inline float lane_select(bool c, float a, float b) noexcept { return c ? a : b; }
inline double lane_select(bool c, double a, double b) noexcept { return c ? a : b; }
inline F8 lane_select(M8 c, F8 a, F8 b) noexcept { return {_mm256_blendv_ps(b.v, a.v, c.m)}; }

inline float lane_min(float a, float b) noexcept { return std::min(a, b); }
inline double lane_min(double a, double b) noexcept { return std::min(a, b); }
/// std::min(a, b) = (b < a) ? b : a = VMINPS(b, a) (which returns its second operand
/// unless the first is less).
inline F8 lane_min(F8 a, F8 b) noexcept { return {_mm256_min_ps(b.v, a.v)}; }

inline float lane_max(float a, float b) noexcept { return std::max(a, b); }
inline double lane_max(double a, double b) noexcept { return std::max(a, b); }
/// std::max(a, b) = (a < b) ? b : a = VMAXPS(b, a).
inline F8 lane_max(F8 a, F8 b) noexcept { return {_mm256_max_ps(b.v, a.v)}; }

inline float lane_clamp(float v, float lo, float hi) noexcept { return std::clamp(v, lo, hi); }
inline double lane_clamp(double v, double lo, double hi) noexcept { return std::clamp(v, lo, hi); }
/// std::clamp: v < lo ? lo : (hi < v ? hi : v).
inline F8 lane_clamp(F8 v, F8 lo, F8 hi) noexcept { return lane_select(v < lo, lo, lane_select(hi < v, hi, v)); }

inline float lane_abs(float a) noexcept { return std::abs(a); }
inline double lane_abs(double a) noexcept { return std::abs(a); }
inline F8 lane_abs(F8 a) noexcept { return {_mm256_andnot_ps(_mm256_set1_ps(-0.0f), a.v)}; }

inline float lane_sqrt(float a) noexcept { return std::sqrt(a); }
inline double lane_sqrt(double a) noexcept { return std::sqrt(a); }
inline F8 lane_sqrt(F8 a) noexcept { return {_mm256_sqrt_ps(a.v)}; }

/// Whether any / every lane is true (a scalar's own value).
inline bool lane_any(bool c) noexcept { return c; }
inline bool lane_any(M8 c) noexcept { return c.bits() != 0; }

}  // namespace tripla
