#include "scene_edit.h"

#include <algorithm>

namespace tripla::regression {

namespace {

Vec3f moved(Vec3f p, Vec3d offset) {
    return {static_cast<float>(static_cast<double>(p.x) + offset.x),
            static_cast<float>(static_cast<double>(p.y) + offset.y),
            static_cast<float>(static_cast<double>(p.z) + offset.z)};
}

Vec3d moved(Vec3d p, Vec3d offset) {
    return {static_cast<double>(static_cast<float>(p.x + offset.x)),
            static_cast<double>(static_cast<float>(p.y + offset.y)),
            static_cast<double>(static_cast<float>(p.z + offset.z))};
}

}  // namespace

Scene translated(const Scene& scene, Vec3d offset) {
    Scene s = scene;
    s.bounds = Bounds3f{};
    for (Triangle& t : s.triangles) {
        t.v0 = moved(t.v0, offset);
        t.v1 = moved(t.v1, offset);
        t.v2 = moved(t.v2, offset);
        s.bounds = expand(expand(expand(s.bounds, t.v0), t.v1), t.v2);
    }
    for (PunctualLight& l : s.lights) l.position = moved(l.position, offset);
    for (Camera& c : s.cameras) {
        const Vec3d eye = moved(camera_eye(c), offset);
        c.world_from_camera(0, 3) = eye.x;
        c.world_from_camera(1, 3) = eye.y;
        c.world_from_camera(2, 3) = eye.z;
    }
    return s;
}

Scene snapped_like_translated(const Scene& scene, Vec3d offset) {
    return translated(translated(scene, offset), -offset);
}

Scene scaled_lights(const Scene& scene, float factor) {
    Scene s = scene;
    for (Material& m : s.materials) m.emissive = m.emissive * factor;
    for (PunctualLight& l : s.lights) l.intensity *= factor;
    return s;
}

Scene without_light(const Scene& scene, std::size_t index) {
    Scene s = scene;
    s.lights.erase(s.lights.begin() + static_cast<std::ptrdiff_t>(index));
    return s;
}

Scene without_emission(const Scene& scene) {
    Scene s = scene;
    for (Material& m : s.materials) m.emissive = Vec3f{0, 0, 0};
    s.emissive_triangles.clear();
    return s;
}

}  // namespace tripla::regression
