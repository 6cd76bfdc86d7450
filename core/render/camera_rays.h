#pragma once
/// Primary rays of a glTF camera (perspective or orthographic): the camera looks down its
/// local -Z with +Y up (glTF 2.0 sec. 3.10), and pixel (x, y), row 0 at the top, with a
/// sub-pixel position (jx, jy) in [0, 1)^2 maps to the image plane as in shared/RAYS.md:
///   sx = (2 (x + jx) / W - 1) tan(yfov / 2) W / H,  sy = (1 - 2 (y + jy) / H) tan(yfov / 2).
/// The image aspect W / H decides the horizontal extent (the file's aspectRatio only picks
/// the default height). Directions are normalised in double and rounded once.
#include <cstdint>

#include "geom/ray.h"
#include "math/vec.h"
#include "scene/camera.h"

namespace tripla {

class CameraRays {
public:
    CameraRays(const Camera& camera, std::uint32_t width, std::uint32_t height);
    Ray generate(std::uint32_t x, std::uint32_t y, float jx, float jy) const noexcept;

private:
    Camera::Type type_;
    Vec3d eye_, right_, up_, back_;
    double tan_half_y_ = 0, tan_half_x_ = 0;  // perspective
    double half_x_ = 0, half_y_ = 0;          // orthographic
    double inv_w_, inv_h_;
    float t_min_;
};

/// The height for `width` when the user gave none: width / aspectRatio of the camera if it
/// has one, else 3/4 of the width. Not capped: 0 when it rounds to no row, 2^32 - 1 when it
/// does not fit (the command line checks it against its size cap).
std::uint32_t default_height(const Camera& camera, std::uint32_t width) noexcept;

}  // namespace tripla
