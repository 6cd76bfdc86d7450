// The one place that chooses the record type from IsectKind (an index into the registry,
// geom/records.h) and the BSDF type: everything below render() is a template on the
// record and BSDF types, chosen here once per render.
#include <stdexcept>

#include "render/camera_rays.h"
#include "geom/records.h"
#include "render/render.h"
#include "render/render_with.h"
#include "scene/scene_error.h"

namespace tripla {

namespace {

struct ChosenCamera {
    Camera camera;
    std::string name;
};

ChosenCamera choose_camera(const Scene& scene, const RenderOptions& options) {
    if (!options.camera.empty()) {
        const Camera& c = scene.cameras[select_camera(scene.cameras, options.camera)];
        return {c, c.name};
    }
    if (!scene.cameras.empty()) return {scene.cameras.front(), scene.cameras.front().name};
    return {frame_bounds(scene.bounds), "auto-framed"};
}

ImageSize size_for(const Camera& camera, const RenderOptions& options) {
    const std::uint32_t width = options.width ? options.width : 640;
    return {width, options.height ? options.height : default_height(camera, width)};
}

}  // namespace

ImageSize image_size(const Scene& scene, const RenderOptions& options) {
    return size_for(choose_camera(scene, options).camera, options);
}

std::string split_error(const RenderOptions& o, ImageSize size) {
    if (o.crop) {
        const PixelRegion& c = *o.crop;
        const std::string crop = "--crop " + std::to_string(c.x0) + "," + std::to_string(c.y0) + "," +
                                 std::to_string(c.x1) + "," + std::to_string(c.y1);
        if (c.empty()) return crop + ": an empty region (want x0 < x1 and y0 < y1)";
        if (c.x1 > size.width || c.y1 > size.height)
            return crop + " reaches outside the " + std::to_string(size.width) + " x " +
                   std::to_string(size.height) + " image";
    }
    // In 64 bits: first + count may not fit in 32.
    if (static_cast<std::uint64_t>(o.sample_first) + o.sample_count > o.spp ||
        (o.sample_count == 0 && o.sample_first >= o.spp))
        return "--sample-range " + std::to_string(o.sample_first) + "," + std::to_string(o.sample_count) +
               " reaches outside the samples [0, " + std::to_string(o.spp) + ") of --spp " +
               std::to_string(o.spp);
    return {};
}

RenderResult render(const Scene& scene, const RenderOptions& options, const ProgressFn& progress) {
    if (options.spp == 0) throw std::invalid_argument("spp must be at least 1");
    const auto [camera, camera_name] = choose_camera(scene, options);
    const auto [width, height] = size_for(camera, options);
    if (const std::string why = split_error(options, {width, height}); !why.empty())
        throw std::invalid_argument(why);
    const bool transmission = any_transmission(scene.materials);
    const bool lambert = !transmission && all_lambertian(scene.materials);
    const auto run = [&]<PackedRecord R>() {
        if (transmission)
            return detail::render_with<R, GltfTransmissionBsdf>(scene, options, camera, width, height, progress);
        return lambert ? detail::render_with<R, LambertBsdf>(scene, options, camera, width, height, progress)
                       : detail::render_with<R, GltfBsdf>(scene, options, camera, width, height, progress);
    };
    RenderResult r = ShippedRecords::visit(options.isect.index, run);
    r.stats.bsdf = transmission ? "gltf-transmission" : lambert ? "lambert" : "gltf";
    r.stats.camera = camera_name.empty() ? "camera" : camera_name;
    r.stats.lights = scene.emissive_triangles.size() + scene.lights.size();
    return r;
}

}  // namespace tripla
