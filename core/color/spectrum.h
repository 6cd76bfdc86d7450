#pragma once
/// Spectrum: linear RGB radiance or reflectance as three floats (tripla renders RGB in the
/// glTF colour space, linear Rec.709 primaries). Component-wise arithmetic with IEEE
/// semantics: nothing hides NaN. A plain aggregate: trivially copyable, thread safe.
#include <cmath>

namespace tripla {

struct Spectrum {
    float r{}, g{}, b{};

    constexpr Spectrum& operator+=(Spectrum o) noexcept {
        r += o.r;
        g += o.g;
        b += o.b;
        return *this;
    }
    constexpr Spectrum& operator*=(Spectrum o) noexcept {
        r *= o.r;
        g *= o.g;
        b *= o.b;
        return *this;
    }
    constexpr Spectrum& operator*=(float s) noexcept {
        r *= s;
        g *= s;
        b *= s;
        return *this;
    }
    friend constexpr bool operator==(const Spectrum&, const Spectrum&) = default;
};

constexpr Spectrum operator+(Spectrum a, Spectrum b) noexcept {
    return {a.r + b.r, a.g + b.g, a.b + b.b};
}
constexpr Spectrum operator-(Spectrum a, Spectrum b) noexcept {
    return {a.r - b.r, a.g - b.g, a.b - b.b};
}
constexpr Spectrum operator*(Spectrum a, Spectrum b) noexcept {
    return {a.r * b.r, a.g * b.g, a.b * b.b};
}
constexpr Spectrum operator*(float s, Spectrum a) noexcept { return {s * a.r, s * a.g, s * a.b}; }
constexpr Spectrum operator*(Spectrum a, float s) noexcept { return {s * a.r, s * a.g, s * a.b}; }
constexpr Spectrum operator/(Spectrum a, float s) noexcept { return {a.r / s, a.g / s, a.b / s}; }

constexpr float max_component(Spectrum a) noexcept {
    const float m = a.r > a.g ? a.r : a.g;
    return m > a.b ? m : a.b;
}
constexpr bool is_black(Spectrum a) noexcept { return a.r == 0 && a.g == 0 && a.b == 0; }
inline bool is_finite(Spectrum a) noexcept {
    return std::isfinite(a.r) && std::isfinite(a.g) && std::isfinite(a.b);
}
/// Rec.709 / sRGB luminance weights (ITU-R BT.709-6, item 3.3).
constexpr float luminance(Spectrum a) noexcept {
    return 0.2126f * a.r + 0.7152f * a.g + 0.0722f * a.b;
}

}  // namespace tripla
