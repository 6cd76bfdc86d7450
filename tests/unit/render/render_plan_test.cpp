// plan_render (render/render_plan.h): the camera, size, pixels, samples and memory a render
// will use, decided once; each impossible plan is refused with the kind of fault that sets
// the app's exit code, and a planned render equals the unplanned one.
#include "render/render_plan.h"

#include <gtest/gtest.h>

#include <string>

#include "render/render.h"
#include "scene/gltf_load.h"
#include "scene/scene_summary.h"

namespace tripla {
namespace {

const Scene& cornell() {
    static const Scene scene = load_gltf(TRIPLA_SOURCE_DIR "/scenes/cornell-box.gltf");
    return scene;
}

RenderOptions small() {
    RenderOptions o;
    o.width = 24;
    o.height = 18;
    o.spp = 3;
    o.threads = 1;
    return o;
}

PlanError::Kind kind_of(const Scene& scene, const RenderOptions& o) {
    try {
        plan_render(scene, o);
    } catch (const PlanError& e) {
        return e.kind;
    }
    ADD_FAILURE() << "plan_render accepted an impossible plan";
    return PlanError::Kind::bad_command_line;
}

TEST(PlanRender, WholeImageAndEverySampleByDefault) {
    const RenderPlan plan = plan_render(cornell(), small());
    EXPECT_EQ(plan.image.width, 24u);
    EXPECT_EQ(plan.image.height, 18u);
    EXPECT_EQ(plan.region, (PixelRegion{0, 0, 24, 18}));
    EXPECT_EQ(plan.sample_first, 0u);
    EXPECT_EQ(plan.samples_per_pixel, 3u);
    EXPECT_EQ(plan.samples(), 24u * 18u * 3u);
    EXPECT_EQ(plan.camera.yfov, cornell().cameras.front().yfov);
}

TEST(PlanRender, CropAndSampleRangeOfAPart) {
    RenderOptions o = small();
    o.crop = PixelRegion{4, 2, 10, 9};
    o.sample_first = 1;
    o.sample_count = 2;
    const RenderPlan plan = plan_render(cornell(), o);
    EXPECT_EQ(plan.image.width, 24u);  // the part's coordinates stay the full image's
    EXPECT_EQ(plan.region, *o.crop);
    EXPECT_EQ(plan.sample_first, 1u);
    EXPECT_EQ(plan.samples(), 6u * 7u * 2u);
}

TEST(PlanRender, HeightFromTheCameraAndAutoFramingWithoutOne) {
    RenderOptions o = small();
    o.height = 0;
    Scene scene = cornell();
    scene.cameras.front().aspect_ratio = 2.0;
    EXPECT_EQ(plan_render(scene, o).image.height, 12u);
    scene.cameras.clear();
    const RenderPlan framed = plan_render(scene, o);
    EXPECT_EQ(framed.camera_name, "auto-framed");
    EXPECT_GT(framed.image.height, 0u);
}

TEST(PlanRender, RefusalsSayWhoseFaultItIs) {
    RenderOptions o = small();
    o.camera = "no such camera";
    EXPECT_EQ(kind_of(cornell(), o), PlanError::Kind::bad_scene_choice);
    o = small();
    o.spp = 0;
    EXPECT_EQ(kind_of(cornell(), o), PlanError::Kind::bad_command_line);
    o = small();
    o.crop = PixelRegion{0, 0, 25, 18};
    EXPECT_EQ(kind_of(cornell(), o), PlanError::Kind::bad_command_line);
    o = small();
    o.sample_first = 3;
    EXPECT_EQ(kind_of(cornell(), o), PlanError::Kind::bad_command_line);
    // An aspect ratio of 1e-3 gives a 24000-pixel height at --width 24: allowed; at 1e-4 a
    // 240000 height is past kMaxImageSide.
    Scene tall = cornell();
    o = small();
    o.height = 0;
    tall.cameras.front().aspect_ratio = 1e-3;
    EXPECT_EQ(plan_render(tall, o).image.height, 24000u);
    tall.cameras.front().aspect_ratio = 1e-4;
    EXPECT_EQ(kind_of(tall, o), PlanError::Kind::bad_command_line);
}

TEST(PlanRender, MemoryEstimateCountsSceneTrianglesAndPixels) {
    RenderOptions o = small();
    const RenderMemory m = plan_render(cornell(), o).memory;
    EXPECT_EQ(m.scene, scene_bytes(cornell()));
    EXPECT_GT(m.accel, cornell().triangles.size() * 48);  // at least the leaf records
    o.crop = PixelRegion{0, 0, 12, 18};
    EXPECT_EQ(plan_render(cornell(), o).memory.film * 2, m.film);  // linear in pixels
    o.aovs.depth = true;
    EXPECT_GT(plan_render(cornell(), o).memory.film * 2, m.film);
    EXPECT_EQ(m.total(), m.scene + m.accel + m.film);
}

TEST(PlanRender, PlannedRenderEqualsTheUnplannedOne) {
    const RenderOptions o = small();
    const RenderResult planned = render(cornell(), plan_render(cornell(), o), o);
    const RenderResult direct = render(cornell(), o);
    ASSERT_EQ(planned.rgb.size(), direct.rgb.size());
    EXPECT_EQ(planned.rgb, direct.rgb);
    EXPECT_EQ(planned.stats.camera, direct.stats.camera);
}

}  // namespace
}  // namespace tripla
