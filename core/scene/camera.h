#pragma once
/// A glTF camera placed in the world. glTF cameras look down their local -Z with +Y up;
/// `world_from_camera` is the camera node's world matrix, so the eye is its translation
/// column and the viewing direction is -(column 2). Values only: thread safe.
#include <string>
#include <string_view>
#include <vector>

#include "math/bounds.h"
#include "math/transform.h"

namespace tripla {

struct Camera {
    enum class Type { perspective, orthographic };
    Type type = Type::perspective;
    double yfov = 0;          // radians, perspective only
    double aspect_ratio = 0;  // width / height; 0 when the file does not give one
    double znear = 0;
    double zfar = 0;          // 0 = infinite (perspective without zfar)
    double xmag = 0, ymag = 0;  // half extents, orthographic only
    Mat4d world_from_camera;
    std::string name;
};

/// Eye position (translation of world_from_camera).
inline Vec3d camera_eye(const Camera& c) noexcept {
    return {c.world_from_camera(0, 3), c.world_from_camera(1, 3), c.world_from_camera(2, 3)};
}

/// The camera chosen by `--camera`: a decimal index into `cameras`, or a camera name (exact
/// match, first in walk order). Throws SceneError naming the choice when nothing matches.
std::size_t select_camera(const std::vector<Camera>& cameras, std::string_view index_or_name);

/// A perspective camera for a scene without one: yfov 45°, looking along -Z at the centre
/// of `bounds` from far enough that its bounding sphere fits the vertical field of view
/// (the narrower one for any aspect ≥ 1). An empty box gives a camera at the origin.
Camera frame_bounds(const Bounds3f& bounds);

}  // namespace tripla
