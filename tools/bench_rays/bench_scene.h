#pragma once
/// The scene and ray sets tripla_bench_rays traces: a glTF scene or a RAYS.md .tri file,
/// the RAYS.md camera, and the ray sets read from --rays or made and written by --gen-rays.
#include <cstddef>
#include <cstdint>
#include <vector>

#include <tbb/task_arena.h>

#include "bench_options.h"
#include "ray_gen.h"
#include "record_bench.h"
#include "scene/scene.h"
#include "two_level_bench.h"

namespace tripla::bench {

/// The scene as the benchmark sees it: triangles (Scene order), the RAYS.md primID of each,
/// bounds and the camera frame.
struct BenchScene {
    std::vector<Triangle> triangles;
    std::vector<std::uint32_t> prim_id;
    Bounds3f bounds;
    CameraFrame camera;
    std::size_t degenerate = 0;
};

/// The camera RAYS.md's primary rays come from: --camera, else the first perspective camera,
/// else one framing the bounds.
CameraFrame camera_frame(const Options& opt, const std::vector<Camera>& cameras, const Bounds3f& bounds);

BenchScene load_scene(const Options& opt);

/// --rays: a directory written by --gen-rays (primary, diffuse, shadow) or one ray file.
std::vector<RaySet> load_ray_sets(const Options& opt);

/// --gen-rays: primary rays from the camera, and the secondary rays made from their hits by
/// the binary BVH with the planes record; written with rays.json and primary_hits.bin.
std::vector<RaySet> generate_ray_sets(const Options& opt, const BenchScene& scene,
                                      const RecordBench<PlanesTri>& planes, tbb::task_arena* arena);

/// The same ray sets for an instanced scene, from the two-level path's primary hits.
std::vector<RaySet> generate_instanced_ray_sets(const Options& opt, const Scene& scene, const CameraFrame& camera,
                                                const TwoLevelBench<PlanesTri>& planes, tbb::task_arena* arena);

}  // namespace tripla::bench
