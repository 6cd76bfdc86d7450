#pragma once
/// A float 2-vector for unit-square samples, disk points and barycentric pairs. A plain
/// aggregate (trivially copyable); IEEE semantics, nothing hides NaN. Thread safe (values).
namespace tripla {

struct Vec2f {
    float x{}, y{};
    friend constexpr bool operator==(const Vec2f&, const Vec2f&) = default;
};

}  // namespace tripla
