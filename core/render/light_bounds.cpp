#include "render/light_bounds.h"

namespace tripla {
namespace {

constexpr double kConePi = 3.141592653589793;
/// Added to a merged cone's half angle: the rotation below rounds, and a cone that missed a
/// light's normal by an ulp would give a lit point importance 0.
constexpr double kConeSlack = 1e-5;

Vec3d to_double(Vec3f v) noexcept { return static_cast<Vec3d>(v); }

double acos_clamped(float c) noexcept { return std::acos(std::clamp(static_cast<double>(c), -1.0, 1.0)); }

/// The smallest cone around the cones (a, theta_a) and (b, theta_b): pbrt-v4 sec. 3.8.4's
/// construction. Its half angle is the mean of the two and the angle between the axes, and
/// its axis is a turned toward b by that minus theta_a.
void cone_union(Vec3d a, double theta_a, Vec3d b, double theta_b, Vec3d& axis, double& theta) noexcept {
    const double theta_d = std::atan2(length(cross(a, b)), dot(a, b));
    if (std::min(theta_d + theta_b, kConePi) <= theta_a) {
        axis = a;
        theta = theta_a;
        return;
    }
    if (std::min(theta_d + theta_a, kConePi) <= theta_b) {
        axis = b;
        theta = theta_b;
        return;
    }
    theta = 0.5 * (theta_a + theta_d + theta_b);
    const Vec3d perp = b - a * dot(a, b);
    const double perp_length = length(perp);
    if (theta >= kConePi || !(perp_length > 0.0)) {
        axis = a;
        theta = kConePi;
        return;
    }
    const double turn = theta - theta_a;
    axis = normalize(a * std::cos(turn) + perp * (std::sin(turn) / perp_length));
    // Nearly opposite axes leave perp all rounding, and the turned axis anywhere: a cone
    // that does not hold both is replaced by the whole sphere.
    const auto angle = [](Vec3d x, Vec3d y) { return std::atan2(length(cross(x, y)), dot(x, y)); };
    if (!(angle(axis, a) + theta_a <= theta + 1e-9) || !(angle(axis, b) + theta_b <= theta + 1e-9)) {
        axis = a;
        theta = kConePi;
    }
}

}  // namespace

LightBounds light_bounds_union(const LightBounds& a, const LightBounds& b) noexcept {
    if (!(a.power > 0.0f)) return b;
    if (!(b.power > 0.0f)) return a;
    LightBounds u;
    u.box = bounds_union(a.box, b.box);
    u.power = a.power + b.power;
    u.two_sided = a.two_sided || b.two_sided;
    u.cos_theta_e = std::min(a.cos_theta_e, b.cos_theta_e);
    Vec3d axis;
    double theta = 0;
    cone_union(to_double(a.axis), acos_clamped(a.cos_theta_o), to_double(b.axis), acos_clamped(b.cos_theta_o),
               axis, theta);
    const bool widened = theta != acos_clamped(a.cos_theta_o) || axis != to_double(a.axis);
    u.axis = static_cast<Vec3f>(axis);
    u.cos_theta_o = theta >= kConePi ? -1.0f
                                  : static_cast<float>(std::cos(std::min(kConePi, theta + (widened ? kConeSlack : 0.0))));
    return u;
}

double light_orientation_measure(const LightBounds& b) noexcept {
    const double theta_o = acos_clamped(b.cos_theta_o);
    const double theta_e = acos_clamped(b.cos_theta_e);
    const double theta_w = std::min(theta_o + theta_e, kConePi);
    const double sin_o = std::sin(theta_o), cos_o = std::cos(theta_o);
    return 2.0 * kConePi * (1.0 - cos_o) +
           0.5 * kConePi * (2.0 * theta_w * sin_o - std::cos(theta_o - 2.0 * theta_w) - 2.0 * theta_o * sin_o + cos_o);
}

}  // namespace tripla
