// tripla_bench_rays: traces the RAYS.md ray sets through tripla's binary BVH with each
// chosen triangle record (and through Embree when built with it), validates every tracer
// ray by ray before timing it, and reports Mrays/s (median of >= 5 timed runs after one
// untimed warm-up), build time, SAH cost, bytes per triangle, node visits and triangle
// tests per ray, as a markdown table and JSON. See tools/bench_rays/README.md.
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
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "bvh/build_sah.h"
#include "bvh/bvh_stats.h"
#include "bvh/leaf_records.h"
#include "bvh/traverse.h"
#include "geom/all_records.h"
#include "ray_gen.h"
#include "ray_io.h"
#include "scene/gltf_load.h"
#ifdef TRIPLA_HAVE_EMBREE
#include "embree_tracer.h"
#endif

namespace tripla::bench {
namespace {

using Json = nlohmann::ordered_json;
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
    std::vector<std::string> isects{"planes", "projection"};
    int threads = 0;
    int runs = 5;
    std::string json;
    bool embree = true;
    std::uint64_t seed = default_seed;
    std::string camera;
    SahBuildOptions build;
    std::size_t validate = 4096;
    double min_agreement = 0.999;
    double t_tolerance = 1e-4;
};

struct RaySet {
    std::string name;
    std::vector<Ray> rays;
    Query query;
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

double ms_since(std::chrono::steady_clock::time_point t0) {
    return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
}

/// One untimed warm-up, then the median of `runs` timed calls (ms).
template <class F>
double median_ms(int runs, F&& f) {
    f();
    std::vector<double> ms;
    for (int i = 0; i < runs; ++i) {
        const auto t0 = std::chrono::steady_clock::now();
        f();
        ms.push_back(ms_since(t0));
    }
    std::sort(ms.begin(), ms.end());
    return ms[ms.size() / 2];
}

/// Block size for multi-threaded tracing: 1024 camera-coherent rays amortise the task cost.
constexpr std::size_t trace_grain = 1024;

template <class F>
void for_blocks(tbb::task_arena* arena, std::size_t n, F&& f) {
    if (!arena) return f(std::size_t{0}, n);
    arena->execute([&] {
        tbb::parallel_for(tbb::blocked_range<std::size_t>(0, n, trace_grain),
                          [&](const tbb::blocked_range<std::size_t>& r) { f(r.begin(), r.end()); });
    });
}

BenchScene load_scene(const Options& opt) {
    BenchScene s;
    const fs::path path(opt.scene);
    std::optional<Camera> camera;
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
        if (!opt.camera.empty()) {
            camera = scene.cameras[select_camera(scene.cameras, opt.camera)];
        } else {
            for (const auto& c : scene.cameras)
                if (c.type == Camera::Type::perspective) {
                    camera = c;
                    break;
                }
        }
    }
    if (!camera) camera = frame_bounds(s.bounds);
    const Mat4d& m = camera->world_from_camera;
    const auto column = [&](int c) { return normalize(Vec3d{m(0, c), m(1, c), m(2, c)}); };
    s.camera = CameraFrame{camera_eye(*camera), column(0), column(1), column(2), camera->yfov};
    return s;
}

/// Per-ray agreement of two hit arrays (RAYS.md --compare semantics: an occluded record
/// counts as a hit, and its primID and t are not compared).
struct Agreement {
    std::size_t rays = 0, same_status = 0, both_hit = 0, same_prim = 0, t_within = 0, agree = 0;
    double max_rel_t = 0.0;
    double fraction() const { return rays ? static_cast<double>(agree) / static_cast<double>(rays) : 1.0; }
    Json json() const {
        return {{"rays", rays},           {"same_hit_miss", same_status}, {"both_hit", both_hit},
                {"same_prim", same_prim}, {"t_within_tolerance", t_within},
                {"agree", agree},         {"agreement", fraction()},      {"max_rel_t_same_prim", max_rel_t}};
    }
};

/// agree = same hit/miss, and for two real hits |t_a - t_b| <= tol max(t_a, t_b) (a
/// different triangle at the same distance, i.e. a shared edge, agrees).
Agreement compare_hits(const std::vector<HitRecord>& a, const std::vector<HitRecord>& b,
                       double tol) {
    Agreement g;
    g.rays = std::min(a.size(), b.size());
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
        const double rel = std::abs(ta - tb) / std::max({ta, tb, 1e-30});
        if (a[i].prim == b[i].prim) {
            ++g.same_prim;
            g.max_rel_t = std::max(g.max_rel_t, rel);
        }
        if (rel <= tol) {
            ++g.t_within;
            ++g.agree;
        }
    }
    return g;
}

std::string shell_line(const char* cmd) {
    std::string out;
    if (FILE* p = popen(cmd, "r")) {
        char buf[256];
        if (std::fgets(buf, sizeof buf, p)) out = buf;
        pclose(p);
    }
    while (!out.empty() && (out.back() == '\n' || out.back() == '\r')) out.pop_back();
    return out;
}

Json machine_json(int threads) {
    std::string cpu;
    std::ifstream info("/proc/cpuinfo");
    for (std::string line; std::getline(info, line);)
        if (line.rfind("model name", 0) == 0) {
            cpu = line.substr(line.find(':') + 2);
            break;
        }
    const std::string git = shell_line("git -C " TRIPLA_SOURCE_DIR " rev-parse --short HEAD 2>/dev/null");
    const std::string dirty =
        shell_line("git -C " TRIPLA_SOURCE_DIR " status --porcelain --untracked-files=no 2>/dev/null | head -1");
    return {{"cpu", cpu},
            {"hardware_threads", std::thread::hardware_concurrency()},
            {"threads", threads},
            {"compiler", "g++ " __VERSION__},
            {"flags", TRIPLA_BUILD_FLAGS},
            {"git", git + (dirty.empty() ? "" : "-dirty")}};
}

/// Everything the benchmark does with one record type on the shared Bvh.
template <TriangleRecord R>
class RecordBench {
public:
    RecordBench(const BenchScene& scene, const Bvh& bvh, const Options& opt, tbb::task_arena* arena)
        : scene_(scene), bvh_(bvh), opt_(opt), arena_(arena) {
        const auto t0 = std::chrono::steady_clock::now();
        leaves_ = make_leaf_records<R>(bvh, scene.triangles);
        records_ms_ = ms_since(t0);
    }

    template <Query Q, Stats S>
    void trace_range(const std::vector<Ray>& rays, std::size_t b, std::size_t e,
                     std::vector<HitRecord>& hits, TraversalCounters& counters) const {
        for (std::size_t i = b; i < e; ++i) {
            TraceHit h;
            if (trace<R, Q, S>(bvh_, leaves_, rays[i], h, counters)) {
                hits[i] = Q == Query::Any ? HitRecord::occluded()
                                          : HitRecord{h.t, scene_.prim_id[leaves_.tri_ids[h.slot]],
                                                      h.beta, h.gamma};
            } else {
                hits[i] = HitRecord{};
            }
        }
    }

    template <Query Q>
    void trace_all(const std::vector<Ray>& rays, std::vector<HitRecord>& hits,
                   tbb::task_arena* arena) const {
        for_blocks(arena, rays.size(), [&](std::size_t b, std::size_t e) {
            TraversalCounters unused;
            trace_range<Q, Stats::Off>(rays, b, e, hits, unused);
        });
    }

    /// Brute force over all records in primID order for `count` rays spread over the set;
    /// returns the number of rays whose hit/miss or t (bit for bit) differ.
    template <Query Q>
    std::size_t brute_force_mismatches(const std::vector<Ray>& rays, std::size_t count,
                                       std::size_t& checked) const {
        if (direct_.empty()) {
            DegenerateCount degenerate;
            for (const auto& t : scene_.triangles)
                direct_.push_back(R::from_vertices(t.v0, t.v1, t.v2, degenerate));
        }
        const std::size_t n = std::min(count, rays.size());
        checked = n;
        std::vector<std::uint8_t> bad(n, 0);
        for_blocks(arena_, n, [&](std::size_t b, std::size_t e) {
            for (std::size_t k = b; k < e; ++k) {
                const Ray& ray = rays[k * rays.size() / n];
                TraceHit h, ref;
                TraversalCounters unused;
                const bool got = trace<R, Q, Stats::Off>(bvh_, leaves_, ray, h, unused);
                const bool want = trace_brute_force<R, Q>(std::span<const R>(direct_), ray, ref);
                bad[k] = got != want || (Q == Query::Closest && got && h.t != ref.t);
            }
        });
        std::size_t mismatches = 0;
        for (std::size_t k = 0; k < n; ++k)
            if (bad[k]) {
                if (++mismatches <= 5) {
                    const Ray& r = rays[k * rays.size() / n];
                    std::fprintf(stderr, "brute-force mismatch (%s) ray %zu: o=(%a,%a,%a) d=(%a,%a,%a)\n",
                                 std::string(R::name()).c_str(), k * rays.size() / n,
                                 double{r.o.x}, double{r.o.y}, double{r.o.z}, double{r.d.x},
                                 double{r.d.y}, double{r.d.z});
                }
            }
        return mismatches;
    }

    /// Validates, then times one ray set; fills `hits` with the result.
    template <Query Q>
    Json run_set(const RaySet& set, std::vector<HitRecord>& hits, bool& ok) const {
        Json j{{"set", set.name}, {"rays", set.rays.size()},
               {"query", Q == Query::Closest ? "closest" : "any"}};
        std::size_t checked = 0;
        const std::size_t mism = brute_force_mismatches<Q>(set.rays, opt_.validate, checked);
        j["brute_force"] = {{"rays", checked}, {"mismatches", mism}};
        if (mism) ok = false;
        hits.assign(set.rays.size(), HitRecord{});
        const double n = static_cast<double>(set.rays.size());
        const double st_ms = median_ms(opt_.runs, [&] { trace_all<Q>(set.rays, hits, nullptr); });
        const double mt_ms = median_ms(opt_.runs, [&] { trace_all<Q>(set.rays, hits, arena_); });
        TraversalCounters c;
        trace_range<Q, Stats::On>(set.rays, 0, set.rays.size(), hits, c);
        std::size_t hit_count = 0;
        for (const auto& h : hits) hit_count += h.hit();
        j["st_mrays_per_s"] = n / st_ms / 1e3;
        j["mt_mrays_per_s"] = n / mt_ms / 1e3;
        j["st_ms"] = st_ms;
        j["mt_ms"] = mt_ms;
        j["hit_fraction"] = n > 0 ? static_cast<double>(hit_count) / n : 0.0;
        j["node_visits_per_ray"] = static_cast<double>(c.node_visits) / n;
        j["box_tests_per_ray"] = static_cast<double>(c.box_tests) / n;
        j["tri_tests_per_ray"] = static_cast<double>(c.tri_tests) / n;
        return j;
    }

    Json run(const std::vector<RaySet>& sets, std::vector<std::vector<HitRecord>>& hits,
             bool& ok) const {
        Json j{{"isect", R::name()},
               {"records_ms", records_ms_},
               {"record_bytes", sizeof(R)},
               {"record_degenerate", leaves_.degenerate},
               {"bytes_per_tri", bytes_per_tri(bvh_, leaves_, scene_.triangles.size())}};
        hits.resize(sets.size());
        for (std::size_t s = 0; s < sets.size(); ++s)
            j["sets"].push_back(sets[s].query == Query::Closest
                                    ? run_set<Query::Closest>(sets[s], hits[s], ok)
                                    : run_set<Query::Any>(sets[s], hits[s], ok));
        return j;
    }

    /// Closest hits of all rays (multi-threaded), for generating the secondary rays.
    std::vector<HitRecord> closest(const std::vector<Ray>& rays) const {
        std::vector<HitRecord> hits(rays.size());
        trace_all<Query::Closest>(rays, hits, arena_);
        return hits;
    }

private:
    const BenchScene& scene_;
    const Bvh& bvh_;
    const Options& opt_;
    tbb::task_arena* arena_;
    LeafRecords<R> leaves_;
    double records_ms_ = 0.0;
    mutable std::vector<R> direct_;
};

template <class F>
Json with_record(const std::string& isect, F&& f) {
    if (isect == PlanesTri::name()) return f(PlanesTri{});
    if (isect == ProjectionTri::name()) return f(ProjectionTri{});
    if (isect == PlanesDeferredTri::name()) return f(PlanesDeferredTri{});
    if (isect == MollerTri::name()) return f(MollerTri{});
    if (isect == WatertightTri::name()) return f(WatertightTri{});
    throw std::invalid_argument("unknown --isect " + isect);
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

std::vector<RaySet> generate_ray_sets(const Options& opt, const BenchScene& scene,
                                      const RecordBench<PlanesTri>& planes) {
    const fs::path dir(opt.gen_rays);
    fs::create_directories(dir);
    RaySets gen;
    gen.primary = primary_rays(scene.camera);
    const std::vector<HitRecord> primary_hits = planes.closest(gen.primary);
    // secondary_rays indexes triangles by the hit's primID: map RAYS.md ids to Scene order.
    std::vector<HitRecord> scene_hits = primary_hits;
    std::vector<std::uint32_t> scene_index(scene.triangles.size(), 0);
    for (std::size_t i = 0; i < scene.prim_id.size(); ++i)
        if (scene.prim_id[i] < scene_index.size()) scene_index[scene.prim_id[i]] = static_cast<std::uint32_t>(i);
    for (auto& h : scene_hits)
        if (h.hit()) h.prim = scene_index[h.prim];
    secondary_rays(scene.triangles, scene.bounds, gen.primary, scene_hits, opt.seed, gen);
    write_rays(dir / "primary.bin", gen.primary);
    write_rays(dir / "diffuse.bin", gen.diffuse);
    write_rays(dir / "shadow.bin", gen.shadow);
    write_hits(dir / "primary_hits.bin", primary_hits);
    const auto vec = [](Vec3d v) { return Json::array({v.x, v.y, v.z}); };
    const Bounds3d b(scene.bounds);
    Json j{{"scene", opt.scene},
           {"width", image_width},
           {"height", image_height},
           {"seed", opt.seed},
           {"counts", {{"primary", gen.primary.size()}, {"diffuse", gen.diffuse.size()},
                       {"shadow", gen.shadow.size()}}},
           {"camera", {{"eye", vec(scene.camera.eye)}, {"right", vec(scene.camera.right)},
                       {"up", vec(scene.camera.up)}, {"back", vec(scene.camera.back)},
                       {"yfov", scene.camera.yfov}}},
           {"light", vec(gen.light)},
           {"bounds", {{"lo", vec(b.lo)}, {"hi", vec(b.hi)}}},
           {"primary_hits_by", "tripla binary BVH, planes"}};
    std::ofstream(dir / "rays.json") << j.dump(2) << "\n";
    return {{"primary", std::move(gen.primary), Query::Closest},
            {"diffuse", std::move(gen.diffuse), Query::Closest},
            {"shadow", std::move(gen.shadow), Query::Any}};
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
    Json report{{"machine", machine_json(threads)},
                {"scene", {{"file", opt.scene}, {"triangles", scene.triangles.size()}}}};

    // Build once on one thread (the per-core rate) and once on all, and check determinism.
    SahBuildReport st_report, mt_report;
    tbb::task_arena single(1);
    // Builds are timed like traces: one warm-up, then the median of opt.runs.
    Bvh bvh_st, bvh;
    const auto timed_build = [&](tbb::task_arena& a, Bvh& out, SahBuildReport& rep) {
        std::vector<SahBuildReport> reps;
        median_ms(opt.runs, [&] {
            out = a.execute([&] { return build_sah(scene.triangles, opt.build, &rep); });
            reps.push_back(rep);
        });
        std::sort(reps.begin(), reps.end(),
                  [](const auto& x, const auto& y) { return x.build_ms < y.build_ms; });
        rep = reps[reps.size() / 2];
    };
    timed_build(single, bvh_st, st_report);
    timed_build(arena, bvh, mt_report);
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
                       {"build_ms", mt_report.build_ms},
                       {"filter_ms_1_thread", st_report.filter_ms},
                       {"mtris_per_s_1_thread", nt / st_report.build_ms / 1e3},
                       {"degenerate", mt_report.degenerate},
                       {"median_splits", mt_report.median_splits},
                       {"identical_for_1_and_n_threads", same},
                       {"sah_cost", summary.sah_cost},
                       {"nodes", summary.nodes},
                       {"leaves", summary.leaves},
                       {"depth", summary.depth},
                       {"mean_leaf_size", summary.mean_leaf_size},
                       {"node_bytes_per_tri", static_cast<double>(bvh.nodes.size() * sizeof(BvhNode)) / nt}};
    std::printf("scene %s: %zu triangles (%zu degenerate left out)\n", opt.scene.c_str(),
                scene.triangles.size(), mt_report.degenerate);
    std::printf("build: %.1f ms on 1 thread (%.2f Mtri/s; %.1f ms degeneracy filter), %.1f ms on "
                "%d; SAH cost %.2f, %zu leaves, depth %u, %.2f tris/leaf%s\n",
                st_report.build_ms, nt / st_report.build_ms / 1e3, st_report.filter_ms,
                mt_report.build_ms, threads,
                summary.sah_cost, summary.leaves, summary.depth, summary.mean_leaf_size,
                same ? "" : "  NOT DETERMINISTIC");
    bool ok = same;

    std::vector<RaySet> sets;
    if (!opt.gen_rays.empty()) {
        const RecordBench<PlanesTri> planes(scene, bvh, opt, &arena);
        sets = generate_ray_sets(opt, scene, planes);
        std::printf("wrote %s: %zu primary, %zu diffuse, %zu shadow rays\n", opt.gen_rays.c_str(),
                    sets[0].rays.size(), sets[1].rays.size(), sets[2].rays.size());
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

    // Embree first, so that each tripla record can be compared with it.
    std::vector<std::vector<HitRecord>> embree_hits;
    std::vector<double> embree_st(sets.size(), 0.0), embree_mt(sets.size(), 0.0);
#ifdef TRIPLA_HAVE_EMBREE
    if (opt.embree) {
        const auto embree_ptr =
            arena.execute([&] { return std::make_unique<EmbreeTracer>(scene.triangles); });
        const EmbreeTracer& embree = *embree_ptr;
        Json ej{{"version", EmbreeTracer::version()}, {"build_ms", embree.build_ms()}};
        embree_hits.resize(sets.size());
        for (std::size_t s = 0; s < sets.size(); ++s) {
            const auto& rays = sets[s].rays;
            auto& hits = embree_hits[s];
            hits.assign(rays.size(), HitRecord{});
            const auto go = [&](tbb::task_arena* a) {
                for_blocks(a, rays.size(), [&](std::size_t b, std::size_t e) {
                    if (sets[s].query == Query::Closest) embree.intersect(rays, b, e, hits);
                    else embree.occluded(rays, b, e, hits);
                });
            };
            const double n = static_cast<double>(rays.size());
            embree_st[s] = n / median_ms(opt.runs, [&] { go(nullptr); }) / 1e3;
            embree_mt[s] = n / median_ms(opt.runs, [&] { go(&arena); }) / 1e3;
            std::size_t hit_count = 0;
            for (const auto& h : hits) hit_count += h.hit();
            ej["sets"].push_back({{"set", sets[s].name}, {"st_mrays_per_s", embree_st[s]},
                                  {"mt_mrays_per_s", embree_mt[s]},
                                  {"hit_fraction", static_cast<double>(hit_count) / n}});
        }
        report["embree"] = ej;
    }
#endif

    std::printf("\n| set | rays | isect | 1-thread Mrays/s | %d-thread Mrays/s | vs Embree (1t) | "
                "visits/ray | tris/ray | agreement with Embree |\n|---|---:|---|---:|---:|---:|---:|---:|---:|\n",
                threads);
    for (std::size_t s = 0; s < sets.size() && !embree_hits.empty(); ++s)
        std::printf("| %s | %zu | embree | %.2f | %.2f | 1.00 | | | |\n", sets[s].name.c_str(),
                    sets[s].rays.size(), embree_st[s], embree_mt[s]);
    for (std::size_t k = 0; k < opt.isects.size(); ++k) {
        std::vector<std::vector<HitRecord>> hits;
        Json ij = with_record(opt.isects[k], [&](auto tag) {
            using R = decltype(tag);
            const RecordBench<R> bench(scene, bvh, opt, &arena);
            return bench.run(sets, hits, ok);
        });
        for (std::size_t s = 0; s < sets.size(); ++s) {
            Json& sj = ij["sets"][s];
            std::string agree = "n/a";
            if (!embree_hits.empty()) {
                const Agreement g = compare_hits(hits[s], embree_hits[s], opt.t_tolerance);
                sj["embree_agreement"] = g.json();
                sj["st_ratio_vs_embree"] = sj["st_mrays_per_s"].get<double>() / embree_st[s];
                sj["mt_ratio_vs_embree"] = sj["mt_mrays_per_s"].get<double>() / embree_mt[s];
                char buf[64];
                std::snprintf(buf, sizeof buf, "%.4f %%", 100.0 * g.fraction());
                agree = buf;
                if (g.fraction() < opt.min_agreement) ok = false;
            }
            std::printf("| %s | %zu | %s | %.2f | %.2f | %s | %.1f | %.1f | %s |\n",
                        sets[s].name.c_str(), sets[s].rays.size(), opt.isects[k].c_str(),
                        sj["st_mrays_per_s"].get<double>(), sj["mt_mrays_per_s"].get<double>(),
                        embree_hits.empty() ? "" : std::to_string(sj["st_ratio_vs_embree"].get<double>()).substr(0, 4).c_str(),
                        sj["node_visits_per_ray"].get<double>(), sj["tri_tests_per_ray"].get<double>(),
                        agree.c_str());
            if (sj["brute_force"]["mismatches"].get<std::size_t>() != 0)
                std::printf("  ^ %zu brute-force mismatches\n", sj["brute_force"]["mismatches"].get<std::size_t>());
        }
        if (k == 0) {
            if (!opt.hits.empty()) write_hits(opt.hits, hits.back());
            if (!opt.compare.empty()) {
                const Agreement g = compare_hits(hits.back(), read_hits(opt.compare), opt.t_tolerance);
                report["compare"] = g.json();
                report["compare"]["file"] = opt.compare;
                std::printf("compare with %s: %.4f %% agree (%zu of %zu rays; same prim %zu of %zu "
                            "both-hit)\n", opt.compare.c_str(), 100.0 * g.fraction(), g.agree,
                            g.rays, g.same_prim, g.both_hit);
                if (g.fraction() < opt.min_agreement) ok = false;
            }
        }
        report["isects"].push_back(ij);
    }
    report["validation"] = {{"brute_force_rays_per_set", opt.validate},
                            {"brute_force_tolerance", "exact: same hit/miss, bit-identical t"},
                            {"min_agreement", opt.min_agreement},
                            {"t_tolerance", opt.t_tolerance},
                            {"passed", ok}};
    if (!opt.json.empty()) std::ofstream(opt.json) << report.dump(2) << "\n";
    if (!ok) std::fprintf(stderr, "VALIDATION FAILED (see the table and JSON)\n");
    return ok ? 0 : 2;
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
    app.add_option("--hits", opt.hits, "write the hit file of the (last) ray set, first --isect");
    app.add_option("--compare", opt.compare, "compare the hits of the last ray set with this hit file");
    app.add_flag("--occluded", opt.occluded, "trace the --rays file with occlusion queries");
    app.add_option("--dump-tris", opt.dump_tris, "write the RAYS.md triangle file");
    app.add_option("--isect", opt.isects, "records: planes, projection, planes-deferred, moller, watertight")->delimiter(',');
    app.add_option("--threads", opt.threads, "threads for the multi-threaded runs (0 = all)");
    app.add_option("--runs", opt.runs, "timed runs per measurement (median)")->check(CLI::Range(5, 1000));
    app.add_option("--json", opt.json, "write the report as JSON");
    app.add_flag("!--no-embree", opt.embree, "skip the Embree comparison");
    app.add_option("--seed", opt.seed, "PCG32 seed of the diffuse rays");
    app.add_option("--camera", opt.camera, "camera index or name (default: first perspective)");
    app.add_option("--bins", opt.build.bins, "SAH bins per axis")->check(CLI::Range(2, 64));
    app.add_option("--sweep-below", opt.build.sweep_below, "full-sweep SAH for nodes up to this size");
    app.add_option("--sah-traversal-cost", opt.build.traversal_cost, "SAH inner-node cost");
    app.add_option("--max-leaf", opt.build.max_leaf_size, "largest leaf");
    app.add_option("--validate", opt.validate, "rays per set checked against brute force");
    app.add_option("--min-agreement", opt.min_agreement, "fail below this fraction of agreeing rays");
    app.add_option("--t-tolerance", opt.t_tolerance, "relative t difference that still agrees");
    CLI11_PARSE(app, argc, argv);
    try {
        return tripla::bench::run(opt);
    } catch (const std::exception& e) {
        std::fprintf(stderr, "tripla_bench_rays: %s\n", e.what());
        return 1;
    }
}
