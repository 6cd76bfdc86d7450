#include "render/render_plan.h"

#include "render/camera_rays.h"
#include "io/scene_error.h"
#include "scene/scene_summary.h"

namespace tripla {

namespace {

// Render-time memory per triangle beyond the scene's own arrays: the leaf records (48 B,
// geom/record_concept.h), tri_id, BVH nodes and the SAH builder's temporaries. Measured
// (docs/reliability.md, memory estimate): peak RSS minus the scene's arrays minus the
// 130 MiB baseline of the process is 233 B per triangle at 2M triangles and 279 B at 500k;
// 300 B covers both.
constexpr std::uint64_t kRenderBytesPerTriangle = 300;

// Per instance (scene/instances.h), beyond the scene's 100 B record: the top-level build's
// box, id and refs (24 + 4 + 2 x 32 B) and about two 32-byte nodes and a slot in the
// finished top level (render/accel.h, one instance per leaf).
constexpr std::uint64_t kRenderBytesPerInstance = 24 + 4 + 2 * 32 + 2 * 32 + 4;

// The film: per pixel three double sums and two counters (image/film.h), eight more
// doubles with AOVs, and the result's floats (3 RGB + 7 AOV) and the EXR's copy of them.
std::uint64_t film_bytes(std::uint64_t pixels, bool aovs) {
    const std::uint64_t film = 3 * sizeof(double) + 2 * sizeof(std::uint32_t) + (aovs ? 8 * sizeof(double) : 0);
    const std::uint64_t result = (3 + (aovs ? 7 : 0)) * sizeof(float) * 2;
    return pixels * (film + result);
}

}  // namespace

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

RenderPlan plan_render(const Scene& scene, const RenderOptions& options) {
    using Kind = PlanError::Kind;
    if (options.spp == 0) throw PlanError(Kind::bad_command_line, "--spp must be at least 1");
    RenderPlan plan;
    if (!options.camera.empty()) {
        std::size_t index = 0;
        try {
            index = select_camera(scene.cameras, options.camera);
        } catch (const SceneError& e) {
            throw PlanError(Kind::bad_scene_choice, "--camera " + options.camera + ": " + e.what());
        }
        plan.camera = scene.cameras[index];
    } else if (!scene.cameras.empty()) {
        plan.camera = scene.cameras.front();
    } else {
        plan.camera = frame_bounds(scene.bounds);
    }
    plan.camera_name = !options.camera.empty() || !scene.cameras.empty()
                           ? (plan.camera.name.empty() ? "camera" : plan.camera.name)
                           : "auto-framed";

    const std::uint32_t width = options.width ? options.width : 640;
    plan.image = {width, options.height ? options.height : default_height(plan.camera, width)};
    // The height may come from the camera's aspectRatio: the same cap as --height.
    if (plan.image.height == 0 || plan.image.height > kMaxImageSide)
        throw PlanError(Kind::bad_command_line,
                        "the camera's aspectRatio gives a " + std::to_string(width) + " x " +
                            std::to_string(plan.image.height) + " image for --width " + std::to_string(width) +
                            "; the height must be 1 to " + std::to_string(kMaxImageSide) +
                            " (set --height, or another --width)");
    if (const std::string why = split_error(options, plan.image); !why.empty())
        throw PlanError(Kind::bad_command_line, why);
    plan.region = options.crop.value_or(PixelRegion{0, 0, plan.image.width, plan.image.height});
    plan.sample_first = options.sample_first;
    plan.samples_per_pixel = samples_taken(options);

    plan.memory.scene = scene_bytes(scene);
    // Unique triangles: a prototype's BVH is built once however many instances draw it.
    // Spatial splits add up to their budget in references, each with its share of the above.
    const double references = 1.0 + static_cast<double>(spatial_split_budget(options.bvh_quality));
    plan.memory.accel = static_cast<std::uint64_t>(static_cast<double>(scene.triangles.size() * kRenderBytesPerTriangle) *
                                                   references) +
                        scene.instances.size() * kRenderBytesPerInstance;
    plan.memory.film = film_bytes(std::uint64_t{plan.region.width()} * plan.region.height(), options.aovs.any());
    return plan;
}

}  // namespace tripla
