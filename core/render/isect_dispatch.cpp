// The one place that switches on IsectKind (and on the BSDF kind): everything below
// render() is a template on the record and BSDF types, chosen here once per render.
#include <stdexcept>

#include "render/camera_rays.h"
#include "render/render.h"
#include "render/render_with.h"
#include "scene/scene_error.h"

namespace tripla {

RenderResult render(const Scene& scene, const RenderOptions& options, const ProgressFn& progress) {
    if (options.spp == 0) throw std::invalid_argument("spp must be at least 1");
    Camera camera;
    std::string camera_name;
    if (!options.camera.empty()) {
        camera = scene.cameras[select_camera(scene.cameras, options.camera)];
        camera_name = camera.name;
    } else if (!scene.cameras.empty()) {
        camera = scene.cameras.front();
        camera_name = camera.name;
    } else {
        camera = frame_bounds(scene.bounds);
        camera_name = "auto-framed";
    }
    const std::uint32_t width = options.width ? options.width : 640;
    const std::uint32_t height = options.height ? options.height : default_height(camera, width);
    const bool lambert = all_lambertian(scene.materials);
    RenderResult r;
    switch (options.isect) {
        case IsectKind::planes:
            r = lambert ? detail::render_with<PlanesTri, LambertBsdf>(scene, options, camera, width, height, progress)
                        : detail::render_with<PlanesTri, GltfBsdf>(scene, options, camera, width, height, progress);
            break;
        case IsectKind::projection:
            r = lambert ? detail::render_with<ProjectionTri, LambertBsdf>(scene, options, camera, width, height, progress)
                        : detail::render_with<ProjectionTri, GltfBsdf>(scene, options, camera, width, height, progress);
            break;
    }
    r.stats.bsdf = lambert ? "lambert" : "gltf";
    r.stats.camera = camera_name.empty() ? "camera" : camera_name;
    r.stats.lights = scene.emissive_triangles.size() + scene.lights.size();
    return r;
}

}  // namespace tripla
