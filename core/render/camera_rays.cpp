#include "render/camera_rays.h"

#include <algorithm>
#include <cmath>

#include "math/float_bits.h"

namespace tripla {

CameraRays::CameraRays(const Camera& camera, std::uint32_t width, std::uint32_t height)
    : type_(camera.type),
      inv_w_(1.0 / width),
      inv_h_(1.0 / height),
      t_min_(static_cast<float>(camera.znear)) {
    const Mat4d& m = camera.world_from_camera;
    eye_ = {m(0, 3), m(1, 3), m(2, 3)};
    right_ = normalize(Vec3d{m(0, 0), m(1, 0), m(2, 0)});
    up_ = normalize(Vec3d{m(0, 1), m(1, 1), m(2, 1)});
    back_ = normalize(Vec3d{m(0, 2), m(1, 2), m(2, 2)});
    const double aspect = static_cast<double>(width) / height;
    if (type_ == Camera::Type::perspective) {
        tan_half_y_ = std::tan(0.5 * camera.yfov);
        tan_half_x_ = tan_half_y_ * aspect;
        // znear is a clipping distance along -Z, which is t times cos(angle) for a unit
        // direction; using it as t_min for every ray clips a sphere, close enough and never
        // more than the plane would.
    } else {
        half_y_ = camera.ymag;
        half_x_ = camera.ymag * aspect;
        t_min_ = 0.0f;  // orthographic rays start on the image plane
    }
}

Ray CameraRays::generate(std::uint32_t x, std::uint32_t y, float jx, float jy) const noexcept {
    const double sx = 2.0 * (x + static_cast<double>(jx)) * inv_w_ - 1.0;
    const double sy = 1.0 - 2.0 * (y + static_cast<double>(jy)) * inv_h_;
    Ray ray;
    ray.t_min = t_min_;
    ray.t_max = INFINITY;
    if (type_ == Camera::Type::perspective) {
        const Vec3d d = normalize((sx * tan_half_x_) * right_ + (sy * tan_half_y_) * up_ - back_);
        ray.o = {round_to_float(eye_.x), round_to_float(eye_.y), round_to_float(eye_.z)};
        ray.d = {round_to_float(d.x), round_to_float(d.y), round_to_float(d.z)};
    } else {
        const Vec3d o = eye_ + (sx * half_x_) * right_ + (sy * half_y_) * up_;
        ray.o = {round_to_float(o.x), round_to_float(o.y), round_to_float(o.z)};
        ray.d = {round_to_float(-back_.x), round_to_float(-back_.y), round_to_float(-back_.z)};
    }
    return ray;
}

std::uint32_t default_height(const Camera& camera, std::uint32_t width) noexcept {
    const double aspect = camera.aspect_ratio > 0 ? camera.aspect_ratio : 4.0 / 3.0;
    // Saturated rather than wrapped (aspect 1e-300 gives inf), and 0 when it rounds to no
    // row at all (aspect 1e300): the caller rejects both against the size cap.
    const double height = std::round(width / aspect);
    if (!(height < 4294967295.0)) return 0xFFFFFFFFu;
    return static_cast<std::uint32_t>(height);
}

}  // namespace tripla
