#include "bench_scene.h"

#include <filesystem>
#include <fstream>
#include <optional>
#include <string>
#include <utility>

#include "scene/gltf_load.h"

namespace tripla::bench {

namespace fs = std::filesystem;

/// The camera RAYS.md's primary rays come from: --camera, else the first perspective camera,
/// else one framing the bounds.
CameraFrame camera_frame(const Options& opt, const std::vector<Camera>& cameras, const Bounds3f& bounds) {
    std::optional<Camera> camera;
    if (!opt.camera.empty()) {
        camera = cameras[select_camera(cameras, opt.camera)];
    } else {
        for (const auto& c : cameras)
            if (c.type == Camera::Type::perspective) {
                camera = c;
                break;
            }
    }
    if (!camera) camera = frame_bounds(bounds);
    const Mat4d& m = camera->world_from_camera;
    const auto column = [&](int c) { return normalize(Vec3d{m(0, c), m(1, c), m(2, c)}); };
    return CameraFrame{camera_eye(*camera), column(0), column(1), column(2), camera->yfov};
}

BenchScene load_scene(const Options& opt) {
    BenchScene s;
    const fs::path path(opt.scene);
    std::vector<Camera> cameras;
    if (path.extension() == ".tri") {
        s.triangles = read_triangles(path);
        s.prim_id.resize(s.triangles.size());
        for (std::size_t i = 0; i < s.prim_id.size(); ++i) s.prim_id[i] = static_cast<std::uint32_t>(i);
        for (const auto& t : s.triangles)
            for (const Vec3f v : {t.v0, t.v1, t.v2}) s.bounds = expand(s.bounds, v);
    } else {
        LoadOptions lo;
        lo.load_textures = false;
        Scene scene = load_gltf(path, lo);
        s.triangles = std::move(scene.triangles);
        s.prim_id = std::move(scene.raysmd_prim_id);
        s.bounds = scene.bounds;
        cameras = std::move(scene.cameras);
    }
    s.camera = camera_frame(opt, cameras, s.bounds);
    return s;
}

std::vector<RaySet> load_ray_sets(const Options& opt) {
    std::vector<RaySet> sets;
    const fs::path p(opt.rays);
    if (fs::is_directory(p)) {
        sets.push_back({"primary", read_rays(p / "primary.bin"), Query::Closest});
        sets.push_back({"diffuse", read_rays(p / "diffuse.bin"), Query::Closest});
        sets.push_back({"shadow", read_rays(p / "shadow.bin"), Query::Any});
    } else {
        sets.push_back({p.stem().string(), read_rays(p), opt.occluded ? Query::Any : Query::Closest});
    }
    return sets;
}

namespace {

/// Writes the ray sets of `gen` (primary rays and the secondary rays made from their hits)
/// into --gen-rays with rays.json, and `primary_hits` as primary_hits.bin when given.
std::vector<RaySet> write_ray_sets(const Options& opt, const CameraFrame& camera, const Bounds3f& bounds,
                                   RaySets gen, const std::vector<HitRecord>* primary_hits,
                                   const char* primary_hits_by) {
    const fs::path dir(opt.gen_rays);
    fs::create_directories(dir);
    write_rays(dir / "primary.bin", gen.primary);
    write_rays(dir / "diffuse.bin", gen.diffuse);
    write_rays(dir / "shadow.bin", gen.shadow);
    if (primary_hits) write_hits(dir / "primary_hits.bin", *primary_hits);
    const auto vec = [](Vec3d v) { return Json::array({v.x, v.y, v.z}); };
    const Bounds3d b(bounds);
    Json j{{"scene", opt.scene},
           {"width", image_width},
           {"height", image_height},
           {"seed", opt.seed},
           {"counts", {{"primary", gen.primary.size()}, {"diffuse", gen.diffuse.size()},
                       {"shadow", gen.shadow.size()}}},
           {"camera", {{"eye", vec(camera.eye)}, {"right", vec(camera.right)},
                       {"up", vec(camera.up)}, {"back", vec(camera.back)},
                       {"yfov", camera.yfov}}},
           {"light", vec(gen.light)},
           {"bounds", {{"lo", vec(b.lo)}, {"hi", vec(b.hi)}}},
           {"primary_hits_by", primary_hits_by}};
    std::ofstream(dir / "rays.json") << j.dump(2) << "\n";
    std::printf("wrote %s: %zu primary, %zu diffuse, %zu shadow rays\n", opt.gen_rays.c_str(),
                gen.primary.size(), gen.diffuse.size(), gen.shadow.size());
    return {{"primary", std::move(gen.primary), Query::Closest},
            {"diffuse", std::move(gen.diffuse), Query::Closest},
            {"shadow", std::move(gen.shadow), Query::Any}};
}

}  // namespace

std::vector<RaySet> generate_ray_sets(const Options& opt, const BenchScene& scene,
                                      const RecordBench<PlanesTri>& planes,
                                      tbb::task_arena* arena) {
    RaySets gen;
    gen.primary = primary_rays(scene.camera);
    const std::vector<HitRecord> primary_hits = planes.closest(gen.primary, arena);
    // secondary_rays indexes triangles by the hit's primID: map RAYS.md ids to Scene order.
    std::vector<HitRecord> scene_hits = primary_hits;
    std::vector<std::uint32_t> scene_index(scene.triangles.size(), 0);
    for (std::size_t i = 0; i < scene.prim_id.size(); ++i)
        if (scene.prim_id[i] < scene_index.size()) scene_index[scene.prim_id[i]] = static_cast<std::uint32_t>(i);
    for (auto& h : scene_hits)
        if (h.hit()) h.prim = scene_index[h.prim];
    secondary_rays(scene.triangles, scene.bounds, gen.primary, scene_hits, opt.seed, gen);
    return write_ray_sets(opt, scene.camera, scene.bounds, std::move(gen), &primary_hits,
                          "tripla binary BVH, planes");
}

/// The same ray sets for an instanced scene, from the two-level path's primary hits: each
/// hit triangle is taken to world space by its instance's float world_from_object (as
/// render/surface.cpp shades it), so the secondary rays follow RAYS.md's rules on the world
/// geometry. primary_hits.bin is not written: an instanced hit has no RAYS.md primID here.
std::vector<RaySet> generate_instanced_ray_sets(const Options& opt, const Scene& scene, const CameraFrame& camera,
                                                const TwoLevelBench<PlanesTri>& planes, tbb::task_arena* arena) {
    RaySets gen;
    gen.primary = primary_rays(camera);
    std::vector<HitRecord> hits;
    std::vector<std::uint32_t> instances;
    planes.closest(gen.primary, hits, instances, arena);
    // One world triangle per hit, indexed by the hit (secondary_rays reads hit.prim).
    std::vector<Triangle> world;
    for (std::size_t i = 0; i < hits.size(); ++i) {
        if (!hits[i].hit()) continue;
        Triangle t = scene.triangles[hits[i].prim];
        if (instances[i] != kNoInstance) {
            const Affine3f& m = scene.instances[instances[i]].world_from_object;
            t = Triangle{transform_point(m, t.v0), transform_point(m, t.v1), transform_point(m, t.v2)};
        }
        hits[i].prim = static_cast<std::uint32_t>(world.size());
        world.push_back(t);
    }
    secondary_rays(world, scene.bounds, gen.primary, hits, opt.seed, gen);
    return write_ray_sets(opt, camera, scene.bounds, std::move(gen), nullptr,
                          "tripla two-level (render Accel), planes; primary_hits.bin not written");
}

}  // namespace tripla::bench
