#pragma once
/// Small 3-vectors for float (records, rays, traversal) and double (precompute, oracles).
/// Plain aggregates: trivially copyable, no hidden state. Operations follow IEEE semantics;
/// nothing here hides NaN. Thread safe (values only).
#include <cmath>
#include <cstddef>

namespace tripla {

template <class T>
struct Vec3 {
    T x{}, y{}, z{};

    constexpr T operator[](int i) const noexcept { return i == 0 ? x : (i == 1 ? y : z); }
    constexpr T& operator[](int i) noexcept { return i == 0 ? x : (i == 1 ? y : z); }

    template <class U>
    constexpr explicit operator Vec3<U>() const noexcept {
        return {static_cast<U>(x), static_cast<U>(y), static_cast<U>(z)};
    }
    // Not declared constexpr (a defaulted comparison is constexpr where it can be): for a
    // lane type (math/lanes8.h: F8) == is a mask, and clang rejects a constexpr one there.
    friend bool operator==(const Vec3&, const Vec3&) = default;
};

using Vec3f = Vec3<float>;
using Vec3d = Vec3<double>;

template <class T>
constexpr Vec3<T> operator+(Vec3<T> a, Vec3<T> b) noexcept {
    return {a.x + b.x, a.y + b.y, a.z + b.z};
}
template <class T>
constexpr Vec3<T> operator-(Vec3<T> a, Vec3<T> b) noexcept {
    return {a.x - b.x, a.y - b.y, a.z - b.z};
}
template <class T>
constexpr Vec3<T> operator-(Vec3<T> a) noexcept {
    return {-a.x, -a.y, -a.z};
}
template <class T>
constexpr Vec3<T> operator*(T s, Vec3<T> a) noexcept {
    return {s * a.x, s * a.y, s * a.z};
}
template <class T>
constexpr Vec3<T> operator*(Vec3<T> a, T s) noexcept {
    return {s * a.x, s * a.y, s * a.z};
}
template <class T>
constexpr Vec3<T> operator/(Vec3<T> a, T s) noexcept {
    return {a.x / s, a.y / s, a.z / s};
}
template <class T>
constexpr T dot(Vec3<T> a, Vec3<T> b) noexcept {
    return a.x * b.x + a.y * b.y + a.z * b.z;
}
template <class T>
constexpr Vec3<T> cross(Vec3<T> a, Vec3<T> b) noexcept {
    return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x};
}
template <class T>
T length(Vec3<T> a) noexcept {
    return std::sqrt(dot(a, a));
}
/// Inlined by force: GCC calls it out of line from the integrator's `radiance` otherwise (once
/// per path vertex, 26 instructions plus the call's register spills; docs/performance.md).
template <class T>
[[gnu::always_inline]] inline Vec3<T> normalize(Vec3<T> a) noexcept {
    return a / length(a);
}
template <class T>
constexpr Vec3<T> min(Vec3<T> a, Vec3<T> b) noexcept {
    return {a.x < b.x ? a.x : b.x, a.y < b.y ? a.y : b.y, a.z < b.z ? a.z : b.z};
}
template <class T>
constexpr Vec3<T> max(Vec3<T> a, Vec3<T> b) noexcept {
    return {a.x > b.x ? a.x : b.x, a.y > b.y ? a.y : b.y, a.z > b.z ? a.z : b.z};
}
template <class T>
Vec3<T> abs(Vec3<T> a) noexcept {
    return {std::abs(a.x), std::abs(a.y), std::abs(a.z)};
}
template <class T>
T max_component(Vec3<T> a) noexcept {
    return a.x > a.y ? (a.x > a.z ? a.x : a.z) : (a.y > a.z ? a.y : a.z);
}
/// Index of the largest component (ties resolved towards the lower index).
template <class T>
constexpr int max_dimension(Vec3<T> a) noexcept {
    return (a.x >= a.y) ? (a.x >= a.z ? 0 : 2) : (a.y >= a.z ? 1 : 2);
}
template <class T>
bool is_finite(Vec3<T> a) noexcept {
    return std::isfinite(a.x) && std::isfinite(a.y) && std::isfinite(a.z);
}

}  // namespace tripla
