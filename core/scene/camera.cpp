#include "scene/camera.h"

#include <charconv>
#include <cmath>
#include <numbers>

#include "io/scene_error.h"

namespace tripla {

std::size_t select_camera(const std::vector<Camera>& cameras, std::string_view index_or_name) {
    std::size_t index = 0;
    const char* first = index_or_name.data();
    const char* last = first + index_or_name.size();
    const auto [ptr, ec] = std::from_chars(first, last, index);
    if (ec == std::errc() && ptr == last && !index_or_name.empty()) {
        if (index < cameras.size()) return index;
        throw SceneError("camera " + std::string(index_or_name) + " out of range (the scene has " +
                         std::to_string(cameras.size()) + " cameras)");
    }
    for (std::size_t i = 0; i < cameras.size(); ++i)
        if (cameras[i].name == index_or_name) return i;
    throw SceneError("no camera named '" + std::string(index_or_name) + "'");
}

Camera frame_bounds(const Bounds3f& bounds) {
    Camera c;
    c.type = Camera::Type::perspective;
    c.yfov = std::numbers::pi / 4;  // 45°: a common default (Blender's glTF export uses ~40°)
    c.name = "auto";
    if (is_empty(bounds)) {
        c.znear = 0.01;
        return c;
    }
    const Bounds3d b = static_cast<Bounds3d>(bounds);
    const Vec3d centre = centroid(b);
    const double radius = std::max(0.5 * length(diagonal(b)), 1e-6);
    // The bounding sphere subtends yfov/2 at distance r / sin(yfov/2).
    const double distance = radius / std::sin(c.yfov / 2);
    c.world_from_camera = translation(centre + Vec3d{0, 0, distance});
    c.znear = distance * 1e-3;  // 1/1000 of the distance: far below anything visible
    return c;
}

}  // namespace tripla
