// tripla_bench_rays: traces the RAYS.md ray sets through tripla's binary BVH and its 4- and
// 8-wide collapses, with each chosen triangle record (and through Embree when built with
// it), validates every tracer ray by ray before timing it, and reports Mrays/s (median of
// >= 5 timed runs after one untimed warm-up) single- and multi-threaded, the ratio to
// Embree, build and collapse times, SAH costs, bytes per triangle, node visits and triangle
// tests per ray, as a markdown table and JSON. With --instances, the scene's shared meshes
// are instanced instead (issue 18) and the render's two-level BVH is timed against Embree's
// instances on the same rays (two_level_bench.h, run_instances). See tools/bench_rays/README.md.
#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <deque>
#include <functional>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <thread>
#include <tuple>
#include <vector>

#include "bvh/build_sah.h"
#include "bvh/bvh_stats.h"
#include "bvh/collapse_wide.h"
#include "bvh/leaf_records.h"
#include "bvh/traverse.h"
#include "geom/records.h"
#include "render/machine_info.h"
#include "ray_gen.h"
#include "ray_io.h"
#include "record_bench.h"
#include "two_level_bench.h"
#include "scene/gltf_load.h"
#ifdef TRIPLA_HAVE_EMBREE
#include "embree_tracer.h"
#endif

namespace tripla::bench {
namespace {

namespace fs = std::filesystem;

struct Options {
    std::string scene;
    std::string rays;
    std::string gen_rays;
    bool gen_only = false;
    std::string hits;
    std::string compare;
    bool occluded = false;
    std::string dump_tris;
    /// Default: the default record and the projection record, the design's comparison.
    std::vector<std::string> isects{std::string(ShippedRecords::names[0]), std::string(ProjectionTri::name())};
    std::vector<std::string> layouts{"binary", "wide4", "wide8"};
    std::string command;  ///< the command line, for the report
    WideCollapseOptions collapse;
    int threads = 0;
    int runs = 5;
    std::string json;
    bool embree = true;
    std::string embree_quality = "medium";  ///< low, medium (Embree's default) or high
    std::uint64_t seed = default_seed;
    std::string camera;
    SahBuildOptions build;
    std::size_t validate = 4096;
    /// 99.99 %: issue 4's target on closed meshes (2CylinderEngine.glb, which is not closed,
    /// reaches 99.98 % on diffuse rays: run it with --min-agreement 0.999).
    double min_agreement = 0.9999;
    double t_tolerance = 1e-4;
    /// Load with Instancing::automatic and time tripla's two-level path against Embree's
    /// instances (two_level_bench.h) instead of the flattened BVHs.
    bool instances = false;
};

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

/// Per-ray agreement of two hit arrays (RAYS.md --compare semantics: an occluded record
/// counts as a hit, and its primID and t are not compared).
struct Agreement {
    std::size_t rays = 0, same_status = 0, both_hit = 0, same_prim = 0, t_within = 0, agree = 0;
    std::size_t t_within_relative = 0;  ///< of both_hit: |dt| <= tol max(t_a, t_b) alone
    double max_scaled_dt = 0.0;         ///< max |dt| / max(t_a, t_b, |O|_inf), same prim
    double max_rel_t = 0.0;             ///< max |dt| / max(t_a, t_b), same prim
    /// Of both_hit beyond the t tolerance: the first (tripla) or the second (Embree) array's
    /// hit is the closer one, i.e. the other tracer passed through that surface (a hole).
    std::size_t first_closer = 0, second_closer = 0;
    double fraction() const { return rays ? static_cast<double>(agree) / static_cast<double>(rays) : 1.0; }
    Json json() const {
        return {{"rays", rays},
                {"same_hit_miss", same_status},
                {"both_hit", both_hit},
                {"same_prim", same_prim},
                {"t_within_tolerance", t_within},
                {"t_within_relative_tolerance", t_within_relative},
                {"agree", agree},
                {"agreement", fraction()},
                {"max_scaled_dt_same_prim", max_scaled_dt},
                {"max_rel_t_same_prim", max_rel_t},
                {"t_beyond_tolerance_first_closer", first_closer},
                {"t_beyond_tolerance_second_closer", second_closer}};
    }
};

/// agree = same hit/miss, and for two real hits |t_a - t_b| <= tol max(t_a, t_b, |O|_inf).
/// The origin's magnitude is in the scale because t is computed from O: a float intersector's
/// t carries an absolute error of a few ulps of |O| (pbrt-v4 sec. 6.8: the error bounds of t
/// grow with the coordinates' magnitudes), which dominates for the short hits of diffuse rays
/// leaving a concave crease (t ~ 1e-4 of the scene: a relative |dt|/t of 1e-3 on armadillo,
/// both tracers on the same triangle). A different triangle at the same distance (a shared
/// edge) agrees. The purely relative count is reported beside it (t_within_relative).
Agreement compare_hits(const std::vector<HitRecord>& a, const std::vector<HitRecord>& b,
                       const std::vector<Ray>& rays, double tol) {
    Agreement g;
    g.rays = std::min({a.size(), b.size(), rays.size()});
    for (std::size_t i = 0; i < g.rays; ++i) {
        if (a[i].hit() != b[i].hit()) continue;
        ++g.same_status;
        const bool real = a[i].hit() && a[i].prim != HitRecord::occluded_id &&
                          b[i].prim != HitRecord::occluded_id;
        if (!real) {
            ++g.agree;
            continue;
        }
        ++g.both_hit;
        const double ta = a[i].t, tb = b[i].t;
        const Vec3f& o = rays[i].o;
        const double o_inf = std::max({std::abs(double{o.x}), std::abs(double{o.y}), std::abs(double{o.z})});
        const double dt = std::abs(ta - tb);
        const double rel = dt / std::max({ta, tb, 1e-30});
        const double scaled = dt / std::max({ta, tb, o_inf, 1e-30});
        if (a[i].prim == b[i].prim) {
            ++g.same_prim;
            g.max_rel_t = std::max(g.max_rel_t, rel);
            g.max_scaled_dt = std::max(g.max_scaled_dt, scaled);
        }
        g.t_within_relative += rel <= tol;
        if (scaled <= tol) {
            ++g.t_within;
            ++g.agree;
        } else {
            ++(ta < tb ? g.first_closer : g.second_closer);
        }
    }
    return g;
}

Json machine_json(int threads) {
    const Provenance p = provenance();
    return {{"cpu", p.cpu},
            {"hardware_threads", p.hardware_threads},
            {"threads", threads},
            {"compiler", p.compiler},
            {"flags", p.flags},
            {"git", p.git()}};
}

/// Calls f(R{}) for the record of the registry (shipped or yardstick) named `isect`.
template <class F>
void with_record(const std::string& isect, F&& f) {
    const auto index = AllRecords::index_of(isect);
    if (!index) throw std::invalid_argument("unknown --isect " + isect);
    AllRecords::visit(*index, [&]<class R>() { f(R{}); });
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

/// FNV-1a over the node bytes and the leaf order: equal across runs, thread counts and
/// builder rewrites that are meant to leave the tree unchanged.
std::uint64_t bvh_hash(const Bvh& bvh) {
    std::uint64_t h = 0xcbf29ce484222325ull;
    const auto mix = [&h](const void* p, std::size_t n) {
        const auto* b = static_cast<const unsigned char*>(p);
        for (std::size_t i = 0; i < n; ++i) h = (h ^ b[i]) * 0x100000001b3ull;
    };
    mix(bvh.nodes.data(), bvh.nodes.size() * sizeof(BvhNode));
    mix(bvh.tri_ids.data(), bvh.tri_ids.size() * sizeof(std::uint32_t));
    return h;
}

Layout parse_layout(const std::string& name) {
    for (const Layout l : {Layout::Binary, Layout::Wide4, Layout::Wide8})
        if (name == layout_name(l)) return l;
    throw std::invalid_argument("unknown --bvh " + name + " (binary, wide4, wide8)");
}

/// Rays where a wide layout and the binary BVH (same record) differ: hit/miss, or for
/// closest hits t bit for bit (traverse_wide.h: each lane computes the scalar record's t, and
/// both box tests accept the same boxes; ties between triangles may pick another primID).
/// Local-origin records (`exact` false: frames per pack vs per triangle) are compared up to
/// rounding (record_bench.h, same_up_to_rounding; an occluded record has no barycentrics, so
/// an any-hit hit/miss difference always counts).
std::size_t layout_mismatches(const std::vector<HitRecord>& wide,
                              const std::vector<HitRecord>& binary, const std::vector<Ray>& rays,
                              bool exact, const std::string& what) {
    std::size_t bad = 0;
    for (std::size_t i = 0; i < wide.size(); ++i) {
        if (wide[i].hit() == binary[i].hit() && std::memcmp(&wide[i].t, &binary[i].t, 4) == 0)
            continue;
        const HitRecord& existing = wide[i].hit() ? wide[i] : binary[i];
        if (!exact && existing.prim != HitRecord::occluded_id &&
            same_up_to_rounding(wide[i].hit(), wide[i].t, binary[i].hit(), binary[i].t, existing.u,
                                existing.v, rays[i]))
            continue;
        if (++bad <= 5)
            std::fprintf(stderr, "%s: ray %zu: wide t=%a prim %u, binary t=%a prim %u\n",
                         what.c_str(), i, double{wide[i].t}, wide[i].prim, double{binary[i].t},
                         binary[i].prim);
    }
    return bad;
}

/// One row of the markdown table.
struct Row {
    std::string set, bvh, isect;
    std::size_t rays = 0;
    double st = 0, mt = 0, st_ratio = 0, mt_ratio = 0, visits = 0, tris = 0;
    std::string agree, same_prim;
};

std::string percent(double f) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.4f %%", 100.0 * f);
    return buf;
}

/// One tracer of a ray set, as the timing rounds call it.
struct Timed {
    std::string bvh, isect;
    std::function<void(tbb::task_arena*)> fn;
    std::size_t entry = 0;  ///< index into report["tripla"] (unused for Embree)
    Row row;
};

/// Every tracer of every set (Embree first when built), with what their closures refer to.
struct Tracers {
    explicit Tracers(std::size_t sets) : per_set(sets), embree_hits(sets, nullptr) {}
    std::vector<std::vector<Timed>> per_set;
    std::deque<std::vector<HitRecord>> hit_store;  // stable addresses for the closures
    std::vector<std::vector<HitRecord>*> embree_hits;
    std::vector<std::shared_ptr<const void>> keep_alive;  // the benches and Embree, to the end of the run
};

#ifdef TRIPLA_HAVE_EMBREE
EmbreeQuality embree_quality(const Options& opt) {
    return opt.embree_quality == "high"  ? EmbreeQuality::high
           : opt.embree_quality == "low" ? EmbreeQuality::low
                                         : EmbreeQuality::medium;
}

/// Adds Embree (built by the caller) as the first tracer of every set and traces each set
/// once into the hits the others are compared with.
void add_embree(std::shared_ptr<const EmbreeTracer> tracer, const std::vector<RaySet>& sets, int threads,
                tbb::task_arena& arena, Tracers& tracers, Json& report, const Options& opt) {
    const EmbreeTracer& embree = *tracer;
    tracers.keep_alive.push_back(std::move(tracer));
    report["embree"] = {{"version", EmbreeTracer::version()},
                        {"build_quality", opt.embree_quality},
                        {"instances", opt.instances},
                        {"build_ms", embree.build_ms()},
                        {"bytes", embree.bytes()}};
    std::printf("embree %s build (quality %s%s): %.1f ms on %d threads, %zu bytes\n", EmbreeTracer::version(),
                opt.embree_quality.c_str(), opt.instances ? ", instances" : "", embree.build_ms(), threads,
                embree.bytes());
    for (std::size_t s = 0; s < sets.size(); ++s) {
        const RaySet& set = sets[s];
        auto& hits = tracers.hit_store.emplace_back(set.rays.size(), HitRecord{});
        tracers.embree_hits[s] = &hits;
        auto fn = [&embree, &set, &hits](tbb::task_arena* a) {
            for_blocks(a, set.rays.size(), [&](std::size_t b, std::size_t e) {
                if (set.query == Query::Closest) embree.intersect(set.rays, b, e, hits);
                else embree.occluded(set.rays, b, e, hits);
            });
        };
        fn(&arena);
        Row row{set.name, "embree", "", set.rays.size(), 0, 0, 0, 0, 0, 0, "", ""};
        tracers.per_set[s].push_back(Timed{"embree", "", fn, 0, row});
    }
}
#endif

/// Compares `hits` of set s with Embree's ray by ray into the row and the set's JSON.
void agree_with_embree(const Tracers& tracers, std::size_t s, const RaySet& set,
                       const std::vector<HitRecord>& hits, const Options& opt, Row& row, Json& sj, bool& ok) {
    if (!tracers.embree_hits[s]) return;
    const Agreement g = compare_hits(hits, *tracers.embree_hits[s], set.rays, opt.t_tolerance);
    sj["embree_agreement"] = g.json();
    row.agree = percent(g.fraction());
    row.same_prim = g.both_hit ? percent(static_cast<double>(g.same_prim) / static_cast<double>(g.both_hit)) : "";
    if (g.fraction() < opt.min_agreement) ok = false;
}

/// Times every tracer of each set in interleaved rounds, then prints the table and writes
/// the JSON. Mrays/s is the median over rounds; the ratio to Embree is the median of the
/// per-round ratios (same rays, same round). Returns the exit code.
int time_and_report(const Options& opt, const std::vector<RaySet>& sets, Tracers& tracers, int threads,
                    tbb::task_arena& arena, Json& report, bool ok) {
    const bool have_embree = !sets.empty() && tracers.embree_hits[0];
    const auto median = [](std::vector<double> v) {
        std::sort(v.begin(), v.end());
        return v[v.size() / 2];
    };
    for (std::size_t s = 0; s < sets.size(); ++s) {
        auto& ts = tracers.per_set[s];
        const double n = static_cast<double>(sets[s].rays.size());
        for (const bool multi : {false, true}) {
            std::vector<std::vector<double>> ms(ts.size()), wall(ts.size());
            for (int round = 0; round <= opt.runs; ++round)
                for (std::size_t k = 0; k < ts.size(); ++k) {
                    const auto t0 = std::chrono::steady_clock::now();
                    const double c0 = thread_cpu_ms();
                    ts[k].fn(multi ? &arena : nullptr);
                    // 1 thread: thread CPU time (see thread_cpu_ms); wall time kept beside it.
                    if (round > 0) ms[k].push_back(multi ? ms_since(t0) : thread_cpu_ms() - c0);
                    if (round > 0 && !multi) wall[k].push_back(ms_since(t0));
                }
            for (std::size_t k = 0; k < ts.size(); ++k) {
                const double mrays = n / median(ms[k]) / 1e3;
                double ratio = 0.0;
                if (have_embree) {
                    std::vector<double> r;
                    for (int i = 0; i < opt.runs; ++i) r.push_back(ms[0][static_cast<std::size_t>(i)] / ms[k][static_cast<std::size_t>(i)]);
                    ratio = median(r);
                }
                (multi ? ts[k].row.mt : ts[k].row.st) = mrays;
                (multi ? ts[k].row.mt_ratio : ts[k].row.st_ratio) = ratio;
                if (ts[k].bvh == "embree") {
                    report["embree"]["sets"][s]["set"] = sets[s].name;
                    report["embree"]["sets"][s][multi ? "mt_mrays_per_s" : "st_mrays_per_s"] = mrays;
                    continue;
                }
                Json& sj = report["tripla"][ts[k].entry]["sets"][s];
                sj[multi ? "mt_mrays_per_s" : "st_mrays_per_s"] = mrays;
                sj[multi ? "mt_ms" : "st_cpu_ms"] = median(ms[k]);
                if (!multi) sj["st_wall_mrays_per_s"] = n / median(wall[k]) / 1e3;
                if (have_embree) sj[multi ? "mt_ratio_vs_embree" : "st_ratio_vs_embree"] = ratio;
            }
        }
    }

    std::printf("\n1 thread: rays per second of thread CPU time; %d threads: wall time. Medians of %d "
                "interleaved rounds.\n", threads, opt.runs);
    std::printf("\n| set | rays | bvh | isect | 1-thread Mrays/s | %d-thread Mrays/s | 1t / Embree | "
                "%dt / Embree | visits/ray | tris/ray | agree with Embree | same prim |\n"
                "|---|---:|---|---|---:|---:|---:|---:|---:|---:|---:|---:|\n",
                threads, threads);
    for (const auto& ts : tracers.per_set)
        for (const Timed& t : ts) {
            const Row& r = t.row;
            if (t.bvh == "embree") {
                std::printf("| %s | %zu | embree | | %.2f | %.2f | 1.00 | 1.00 | | | | |\n",
                            r.set.c_str(), r.rays, r.st, r.mt);
                continue;
            }
            char st_ratio[16] = "", mt_ratio[16] = "";
            if (have_embree) {
                std::snprintf(st_ratio, sizeof st_ratio, "%.2f", r.st_ratio);
                std::snprintf(mt_ratio, sizeof mt_ratio, "%.2f", r.mt_ratio);
            }
            // The two-level path runs the render's Accel, which keeps no counters.
            char visits[16] = "", tris[16] = "";
            if (t.bvh != "two-level") {
                std::snprintf(visits, sizeof visits, "%.1f", r.visits);
                std::snprintf(tris, sizeof tris, "%.1f", r.tris);
            }
            std::printf("| %s | %zu | %s | %s | %.2f | %.2f | %s | %s | %s | %s | %s | %s |\n",
                        r.set.c_str(), r.rays, r.bvh.c_str(), r.isect.c_str(), r.st, r.mt, st_ratio,
                        mt_ratio, visits, tris, r.agree.c_str(), r.same_prim.c_str());
        }
    if (opt.instances)
        report["validation"] = {{"embree_instances", "every ray: agreement with Embree's instances"}};
    else
        report["validation"] = {{"brute_force_rays_per_set", opt.validate},
                                {"brute_force_tolerance", "exact: same hit/miss, bit-identical t"},
                                {"wide_vs_binary_tolerance", "every ray: same hit/miss, bit-identical t"}};
    report["validation"]["min_agreement"] = opt.min_agreement;
    report["validation"]["t_tolerance"] = opt.t_tolerance;
    report["validation"]["passed"] = ok;
    if (!opt.json.empty()) std::ofstream(opt.json) << report.dump(2) << "\n";
    if (!ok) std::fprintf(stderr, "VALIDATION FAILED (see the table and JSON)\n");
    return ok ? 0 : 2;
}

int run(const Options& opt) {
    const int threads = opt.threads > 0 ? opt.threads : static_cast<int>(std::thread::hardware_concurrency());
    tbb::task_arena arena(threads);
    const BenchScene scene = load_scene(opt);
    if (!opt.dump_tris.empty()) {
        std::vector<Triangle> by_prim;
        for (std::size_t i = 0; i < scene.triangles.size(); ++i)
            if (scene.prim_id[i] != kNoRaysPrimId) by_prim.push_back(scene.triangles[i]);
        write_triangles(opt.dump_tris, by_prim);
    }
    std::vector<Layout> layouts;
    for (const auto& name : opt.layouts) layouts.push_back(parse_layout(name));
    const bool want_wide = std::any_of(layouts.begin(), layouts.end(),
                                       [](Layout l) { return l != Layout::Binary; });
    Json report{{"machine", machine_json(threads)},
                {"scene", {{"file", opt.scene}, {"triangles", scene.triangles.size()}}},
                {"command", opt.command}};

    // Build once on one thread (the per-core rate) and once on all, and check determinism.
    SahBuildReport st_report, mt_report;
    tbb::task_arena single(1);
    // Builds are timed like traces: one warm-up, then the median of opt.runs.
    Bvh bvh_st, bvh;
    // `cpu_ms` gets the median thread CPU time, meaningful for the 1-slot arena only.
    const auto timed_build = [&](tbb::task_arena& a, Bvh& out, SahBuildReport& rep, double& cpu_ms) {
        std::vector<SahBuildReport> reps;
        std::vector<double> cpu;
        for (int i = 0; i <= opt.runs; ++i) {
            const double c0 = thread_cpu_ms();
            out = a.execute([&] { return build_sah(scene.triangles, opt.build, &rep); });
            if (i == 0) continue;  // warm-up
            cpu.push_back(thread_cpu_ms() - c0);
            reps.push_back(rep);
        }
        std::sort(reps.begin(), reps.end(),
                  [](const auto& x, const auto& y) { return x.build_ms < y.build_ms; });
        std::sort(cpu.begin(), cpu.end());
        rep = reps[reps.size() / 2];
        cpu_ms = cpu[cpu.size() / 2];
    };
    double st_cpu_ms = 0.0, mt_cpu_unused = 0.0;
    timed_build(single, bvh_st, st_report, st_cpu_ms);
    timed_build(arena, bvh, mt_report, mt_cpu_unused);
    const bool same = bvh.tri_ids == bvh_st.tri_ids && bvh.nodes.size() == bvh_st.nodes.size() &&
                      std::memcmp(bvh.nodes.data(), bvh_st.nodes.data(), bvh.nodes.size() * sizeof(BvhNode)) == 0;
    const BvhSummary summary = summarize(bvh, opt.build.traversal_cost, opt.build.triangle_cost);
    const double nt = static_cast<double>(scene.triangles.size());
    report["build"] = {{"bins", opt.build.bins},
                       {"sweep_below", opt.build.sweep_below},
                       {"traversal_cost", opt.build.traversal_cost},
                       {"triangle_cost", opt.build.triangle_cost},
                       {"max_leaf_size", opt.build.max_leaf_size},
                       {"build_ms_1_thread", st_report.build_ms},
                       {"build_cpu_ms_1_thread", st_cpu_ms},
                       {"mtris_per_cpu_s_1_thread", nt / st_cpu_ms / 1e3},
                       {"build_ms", mt_report.build_ms},
                       {"filter_ms_1_thread", st_report.filter_ms},
                       {"mtris_per_s_1_thread", nt / st_report.build_ms / 1e3},
                       {"degenerate", mt_report.degenerate},
                       {"median_splits", mt_report.median_splits},
                       {"identical_for_1_and_n_threads", same},
                       {"bvh_hash", bvh_hash(bvh)},
                       {"sah_cost", summary.sah_cost},
                       {"nodes", summary.nodes},
                       {"leaves", summary.leaves},
                       {"depth", summary.depth},
                       {"mean_leaf_size", summary.mean_leaf_size},
                       {"node_bytes_per_tri", static_cast<double>(bvh.nodes.size() * sizeof(BvhNode)) / nt}};
    std::printf("scene %s: %zu triangles (%zu degenerate left out)\n", opt.scene.c_str(),
                scene.triangles.size(), mt_report.degenerate);
    std::printf("binary build: %.1f ms CPU on 1 thread = %.2f Mtri/s per core (wall %.1f ms; %.1f ms "
                "degeneracy filter), %.1f ms on "
                "%d; SAH cost %.2f, %zu leaves, depth %u, %.2f tris/leaf, %.1f node bytes/tri, hash %016llx%s\n",
                st_cpu_ms, nt / st_cpu_ms / 1e3, st_report.build_ms, st_report.filter_ms,
                mt_report.build_ms, threads,
                summary.sah_cost, summary.leaves, summary.depth, summary.mean_leaf_size,
                static_cast<double>(bvh.nodes.size() * sizeof(BvhNode)) / nt,
                static_cast<unsigned long long>(bvh_hash(bvh)), same ? "" : "  NOT DETERMINISTIC");
    bool ok = same;

    // The wide topologies: collapsed once (sequential, so 1 thread), shared by the records.
    WideTopology wide;
    if (want_wide) {
        const double c4 = median_cpu_ms(opt.runs, [&] { wide.wide4 = collapse_wide<4>(bvh, opt.collapse); });
        const double c8 = median_cpu_ms(opt.runs, [&] { wide.wide8 = collapse_wide<8>(bvh, opt.collapse); });
        const WideSummary s4 = summarize_wide(wide.wide4, opt.collapse);
        const WideSummary s8 = summarize_wide(wide.wide8, opt.collapse);
        const auto wj = [&](double ms, const WideSummary& s, std::size_t node_bytes) {
            return Json{{"collapse_ms", ms},          {"sah_cost", s.sah_cost},
                        {"nodes", s.nodes},           {"leaves", s.leaves},
                        {"packs", s.packs},           {"mean_children", s.mean_children},
                        {"mean_lanes_filled", s.mean_lanes_filled},
                        {"node_bytes_per_tri", static_cast<double>(s.nodes * node_bytes) / nt}};
        };
        report["collapse"] = {{"node_cost", opt.collapse.node_cost},
                              {"pack_cost", opt.collapse.pack_cost},
                              {"max_leaf_packs", opt.collapse.max_leaf_packs},
                              {"wide4", wj(c4, s4, sizeof(WideNode<4>))},
                              {"wide8", wj(c8, s8, sizeof(WideNode<8>))}};
        for (const auto& [name, ms, s, bytes] :
             {std::tuple{"wide4", c4, s4, sizeof(WideNode<4>)}, std::tuple{"wide8", c8, s8, sizeof(WideNode<8>)}})
            std::printf("%s collapse: %.1f ms CPU (1 thread); SAH cost %.2f (C_node %.1f, C_pack %.1f), "
                        "%zu nodes, %.2f children/node, %zu packs, %.2f tris/pack, %.1f node bytes/tri\n",
                        name, ms, s.sah_cost, opt.collapse.node_cost, opt.collapse.pack_cost,
                        s.nodes, s.mean_children, s.packs, s.mean_lanes_filled,
                        static_cast<double>(s.nodes * bytes) / nt);
    }

    std::vector<RaySet> sets;
    if (!opt.gen_rays.empty()) {
        const RecordBench<PlanesTri> planes(scene.triangles, scene.prim_id, bvh, nullptr, 1);
        sets = generate_ray_sets(opt, scene, planes, &arena);
        if (opt.gen_only) return ok ? 0 : 2;
    }
    if (!opt.rays.empty()) {
        auto more = load_ray_sets(opt);
        for (auto& s : more) sets.push_back(std::move(s));
    }
    if (sets.empty()) {
        std::printf("no rays (--rays or --gen-rays): build only\n");
        if (!opt.json.empty()) std::ofstream(opt.json) << report.dump(2) << "\n";
        return ok ? 0 : 2;
    }

    // Every tracer of a set (Embree first, then each record on each layout) is validated and
    // traced once with counters, then timed in interleaved rounds (time_and_report): round r
    // runs every tracer once, so a change of machine load hits all of them alike.
    Tracers tracers(sets.size());
#ifdef TRIPLA_HAVE_EMBREE
    if (opt.embree)
        add_embree(arena.execute([&] { return std::make_shared<const EmbreeTracer>(scene.triangles, embree_quality(opt)); }),
                   sets, threads, arena, tracers, report, opt);
#endif

    bool wrote_hits = false;
    for (const auto& isect : opt.isects) {
        with_record(isect, [&](auto tag) {
            using R = decltype(tag);
            auto bench = std::make_shared<RecordBench<R>>(scene.triangles, scene.prim_id, bvh,
                                                          want_wide ? &wide : nullptr, opt.runs);
            tracers.keep_alive.push_back(bench);
            std::vector<std::vector<HitRecord>*> binary_hits(sets.size(), nullptr);
            for (const Layout l : layouts) {
                const std::string bvh_name(layout_name(l));
                if (!bench->supports(l)) {
                    std::printf("(%s has no SIMD pack form: no %s run)\n", isect.c_str(), bvh_name.c_str());
                    continue;
                }
                const std::size_t entry = report["tripla"].size();
                report["tripla"].push_back(bench->describe(l));
                for (std::size_t s = 0; s < sets.size(); ++s) {
                    const RaySet& set = sets[s];
                    auto& hits = tracers.hit_store.emplace_back();
                    Json sj = bench->validate(l, set, hits, opt.validate, &arena, ok);
                    Row row{set.name, bvh_name, isect, set.rays.size(), 0, 0, 0, 0,
                            sj["node_visits_per_ray"].get<double>(),
                            sj["tri_tests_per_ray"].get<double>(), "n/a", "n/a"};
                    agree_with_embree(tracers, s, set, hits, opt, row, sj, ok);
                    if (l == Layout::Binary) {
                        binary_hits[s] = &hits;
                    } else if (binary_hits[s]) {
                        const std::size_t bad = layout_mismatches(
                            hits, *binary_hits[s], set.rays, exact_across_layouts<R>,
                            bvh_name + " " + isect + " " + set.name);
                        sj["binary_mismatches"] = bad;
                        if (bad) {
                            ok = false;
                            row.agree += " (" + std::to_string(bad) + " differ from binary)";
                        }
                    }
                    const std::size_t bf = sj["brute_force"]["mismatches"].get<std::size_t>();
                    if (bf) row.agree += " (" + std::to_string(bf) + " brute-force mismatches)";
                    report["tripla"][entry]["sets"].push_back(std::move(sj));
                    if (!wrote_hits && s + 1 == sets.size()) {
                        wrote_hits = true;
                        if (!opt.hits.empty()) write_hits(opt.hits, hits);
                        if (!opt.compare.empty()) {
                            const Agreement g = compare_hits(hits, read_hits(opt.compare), set.rays, opt.t_tolerance);
                            report["compare"] = g.json();
                            report["compare"]["file"] = opt.compare;
                            std::printf("compare with %s: %.4f %% agree (%zu of %zu rays; same prim "
                                        "%zu of %zu both-hit)\n", opt.compare.c_str(),
                                        100.0 * g.fraction(), g.agree, g.rays, g.same_prim, g.both_hit);
                            if (g.fraction() < opt.min_agreement) ok = false;
                        }
                    }
                    // The timed runs write into a buffer of their own, so that the validated
                    // hits stay what the comparisons above saw.
                    auto& timed_hits = tracers.hit_store.emplace_back(set.rays.size(), HitRecord{});
                    tracers.per_set[s].push_back(Timed{bvh_name, isect, bench->timer(l, set, timed_hits), entry, row});
                }
            }
            return Json{};
        });
    }

    return time_and_report(opt, sets, tracers, threads, arena, report, ok);
}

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

}  // namespace
}  // namespace tripla::bench

int main(int argc, char** argv) {
    using tripla::bench::Options;
    Options opt;
    CLI::App app{"tripla_bench_rays: BVH ray benchmark on RAYS.md ray sets"};
    app.add_option("--scene", opt.scene, "glTF/GLB scene, or a RAYS.md .tri triangle file")->required();
    app.add_option("--rays", opt.rays, "RAYS.md ray file, or a directory written by --gen-rays");
    app.add_option("--gen-rays", opt.gen_rays, "write the standard ray sets into this directory");
    app.add_flag("--gen-only", opt.gen_only, "stop after --gen-rays");
    app.add_option("--hits", opt.hits, "write the hit file of the (last) ray set, first --isect and --bvh");
    app.add_option("--compare", opt.compare, "compare the hits of the last ray set with this hit file");
    app.add_flag("--occluded", opt.occluded, "trace the --rays file with occlusion queries");
    app.add_option("--dump-tris", opt.dump_tris, "write the RAYS.md triangle file");
    std::string record_names;
    for (const std::string_view name : tripla::AllRecords::names)
        record_names += (record_names.empty() ? "" : ", ") + std::string(name);
    app.add_option("--isect", opt.isects, "records: " + record_names)->delimiter(',');
    app.add_option("--bvh", opt.layouts, "BVH layouts: binary, wide4, wide8")->delimiter(',');
    app.add_option("--collapse-node-cost", opt.collapse.node_cost, "wide collapse: SAH cost of a node");
    app.add_option("--collapse-pack-cost", opt.collapse.pack_cost, "wide collapse: SAH cost of a pack");
    app.add_option("--collapse-max-packs", opt.collapse.max_leaf_packs, "wide collapse: packs per leaf");
    app.add_option("--threads", opt.threads, "threads for the multi-threaded runs (0 = all)");
    app.add_option("--runs", opt.runs, "timed runs per measurement (median)")->check(CLI::Range(5, 1000));
    app.add_option("--json", opt.json, "write the report as JSON");
    app.add_flag("!--no-embree", opt.embree, "skip the Embree comparison");
    app.add_option("--embree-quality", opt.embree_quality,
                   "Embree's build quality: low, medium (its default) or high (spatial splits)")
        ->check(CLI::IsMember({"low", "medium", "high"}));
    app.add_option("--seed", opt.seed, "PCG32 seed of the diffuse rays");
    app.add_option("--camera", opt.camera, "camera index or name (default: first perspective)");
    app.add_option("--bins", opt.build.bins, "SAH bins per axis")->check(CLI::Range(2, 64));
    app.add_option("--sweep-below", opt.build.sweep_below, "full-sweep SAH for nodes up to this size");
    app.add_option("--sah-traversal-cost", opt.build.traversal_cost, "SAH inner-node cost");
    app.add_option("--max-leaf", opt.build.max_leaf_size, "largest leaf");
    app.add_option("--validate", opt.validate, "rays per set checked against brute force");
    app.add_option("--min-agreement", opt.min_agreement, "fail below this fraction of agreeing rays");
    app.add_option("--t-tolerance", opt.t_tolerance, "|dt| / max(t, |O|_inf) that still agrees");
    app.add_flag("--instances", opt.instances,
                 "load meshes drawn by several nodes as instances and time tripla's two-level BVH "
                 "against Embree's instances (no --hits, --compare, --dump-tris)");
    CLI11_PARSE(app, argc, argv);
    for (int i = 0; i < argc; ++i) opt.command += (i ? " " : "") + std::string(argv[i]);
    try {
        return opt.instances ? tripla::bench::run_instances(opt) : tripla::bench::run(opt);
    } catch (const std::exception& e) {
        std::fprintf(stderr, "tripla_bench_rays: %s\n", e.what());
        return 1;
    }
}
