// The one place that chooses the record type from IsectKind (an index into the registry,
// geom/records.h) and the BSDF type: everything below render() is a template on the
// record and BSDF types, chosen here once per render.
#include "geom/records.h"
#include "render/render.h"
#include "render/render_with.h"

namespace tripla {

RenderResult render(const Scene& scene, const RenderOptions& options, const ProgressFn& progress) {
    return render(scene, plan_render(scene, options), options, progress);
}

RenderResult render(const Scene& scene, const RenderPlan& plan, const RenderOptions& options,
                    const ProgressFn& progress) {
    const bool transmission = any_transmission(scene.materials);
    const bool lambert = !transmission && all_lambertian(scene.materials);
    const auto run = [&]<PackedRecord R>() {
        if (transmission) return detail::render_with<R, GltfTransmissionBsdf>(scene, plan, options, progress);
        return lambert ? detail::render_with<R, LambertBsdf>(scene, plan, options, progress)
                       : detail::render_with<R, GltfBsdf>(scene, plan, options, progress);
    };
    RenderResult r = ShippedRecords::visit(options.isect.index, run);
    r.stats.bsdf = transmission ? "gltf-transmission" : lambert ? "lambert" : "gltf";
    r.stats.camera = plan.camera_name;
    r.stats.lights = scene.emissive_triangles.size() + scene.lights.size();
    if (r.stats.environment.sampled) ++r.stats.lights;
    return r;
}

}  // namespace tripla
