// tripla_bench_rays --instances: the scene's shared meshes instanced, the
// render's two-level BVH (two_level_bench.h) timed against Embree's instances.
#include <cstdio>
#include <memory>
#include <stdexcept>
#include <string>
#include <thread>
#include <utility>
#include <vector>

#include "bench_scene.h"
#include "scene/gltf_load.h"
#include "tracers.h"
#include "two_level_bench.h"

namespace tripla::bench {

/// --instances: tripla's two-level path (two_level_bench.h, the render's Accel) against
/// Embree's instances on the scene loaded with Instancing::automatic, validated ray by ray
/// against Embree and timed like the flattened tracers.
int run_instances(const Options& opt) {
    if (!opt.hits.empty() || !opt.compare.empty() || !opt.dump_tris.empty())
        throw std::invalid_argument("--hits, --compare and --dump-tris need RAYS.md primIDs, which an instanced "
                                    "hit does not have: run them without --instances (flattened)");
    const int threads = opt.threads > 0 ? opt.threads : static_cast<int>(std::thread::hardware_concurrency());
    tbb::task_arena arena(threads);
    LoadOptions lo;
    lo.load_textures = false;
    lo.instancing = Instancing::automatic;
    const Scene scene = load_gltf(opt.scene, lo);
    if (scene.instances.empty())
        throw std::invalid_argument(opt.scene + ": no mesh is drawn by two or more nodes, nothing to instance "
                                    "(run without --instances)");
    const CameraFrame camera = camera_frame(opt, scene.cameras, scene.bounds);
    Json report{{"machine", machine_json(threads)},
                {"scene", {{"file", opt.scene},
                           {"stored_triangles", scene.triangles.size()},
                           {"flattened_triangles", world_triangle_count(scene)},
                           {"prototypes", scene.prototypes.size()},
                           {"instances", scene.instances.size()},
                           {"drawn_triangles", scene.drawn_triangle_count}}},
                {"command", opt.command}};
    std::printf("scene %s: %zu triangles stored (%u flattened), %zu prototypes, %zu instances, %llu drawn\n",
                opt.scene.c_str(), scene.triangles.size(), world_triangle_count(scene), scene.prototypes.size(),
                scene.instances.size(), static_cast<unsigned long long>(scene.drawn_triangle_count));

    std::vector<RaySet> sets;
    if (!opt.gen_rays.empty()) {
        const auto planes = arena.execute([&] { return std::make_unique<TwoLevelBench<PlanesTri>>(scene); });
        sets = generate_instanced_ray_sets(opt, scene, camera, *planes, &arena);
        if (opt.gen_only) return 0;
    }
    if (!opt.rays.empty()) {
        auto more = load_ray_sets(opt);
        for (auto& s : more) sets.push_back(std::move(s));
    }
    if (sets.empty()) throw std::invalid_argument("--instances needs --rays or --gen-rays");

    bool ok = true;
    Tracers tracers(sets.size());
#ifdef TRIPLA_HAVE_EMBREE
    if (opt.embree)
        add_embree(arena.execute([&] { return std::make_shared<const EmbreeTracer>(scene, embree_quality(opt)); }),
                   sets, threads, arena, tracers, report, opt);
#endif
    for (const auto& isect : opt.isects) {
        with_record(isect, [&](auto tag) {
            using R = decltype(tag);
            if constexpr (!PackedRecord<R>) {
                std::printf("(%s has no SIMD pack form, which the render's Accel needs: no two-level run)\n",
                            isect.c_str());
            } else {
                // Built once, as a render builds it (its build_ms is the render's build time).
                auto bench = arena.execute([&] { return std::make_shared<const TwoLevelBench<R>>(scene); });
                tracers.keep_alive.push_back(bench);
                const std::size_t entry = report["tripla"].size();
                report["tripla"].push_back(bench->describe());
                std::printf("two-level %s build: %.1f ms on %d threads, %zu bytes\n", isect.c_str(),
                            report["tripla"][entry]["build_ms"].template get<double>(), threads,
                            report["tripla"][entry]["bytes"].template get<std::size_t>());
                for (std::size_t s = 0; s < sets.size(); ++s) {
                    const RaySet& set = sets[s];
                    auto& hits = tracers.hit_store.emplace_back(set.rays.size(), HitRecord{});
                    bench->timer(set, hits)(&arena);
                    std::size_t hit_count = 0;
                    for (const auto& h : hits) hit_count += h.hit();
                    Json sj{{"set", set.name}, {"rays", set.rays.size()},
                            {"query", set.query == Query::Closest ? "closest" : "any"},
                            {"hit_fraction", set.rays.empty() ? 0.0
                                                              : static_cast<double>(hit_count) /
                                                                    static_cast<double>(set.rays.size())}};
                    Row row{set.name, "two-level", isect, set.rays.size(), 0, 0, 0, 0, 0, 0, "n/a", "n/a"};
                    agree_with_embree(tracers, s, set, hits, opt, row, sj, ok);
                    report["tripla"][entry]["sets"].push_back(std::move(sj));
                    auto& timed_hits = tracers.hit_store.emplace_back(set.rays.size(), HitRecord{});
                    tracers.per_set[s].push_back(Timed{"two-level", isect, bench->timer(set, timed_hits), entry, row});
                }
            }
            return Json{};
        });
    }
    return time_and_report(opt, sets, tracers, threads, arena, report, ok);
}

}  // namespace tripla::bench
