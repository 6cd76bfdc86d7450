#include "tracers.h"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <fstream>

#include "hit_agreement.h"
#include "render/machine_info.h"

namespace tripla::bench {

Json machine_json(int threads) {
    const Provenance p = provenance();
    return {{"cpu", p.cpu},
            {"hardware_threads", p.hardware_threads},
            {"threads", threads},
            {"compiler", p.compiler},
            {"flags", p.flags},
            {"git", p.git()}};
}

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

void add_embree_modes(const std::vector<RaySet>& sets, tbb::task_arena& arena, Tracers& tracers, Json& report,
                      const Options& opt, bool& ok) {
    const auto tracer = std::static_pointer_cast<const EmbreeTracer>(tracers.keep_alive.back());
    const EmbreeTracer& embree = *tracer;
    report["embree"]["ray_streams"] = embree.has_streams();
    report["embree"]["native_ray8"] = embree.has_packets8();
    const std::size_t chunk = opt.stream;
    struct Mode {
        const char* name;
        int kind;  // 0: 1M coherent, 1: 1M incoherent, 2: 8
    };
    for (const Mode mode : {Mode{"embree-1m-coherent", 0}, Mode{"embree-1m-incoherent", 1}, Mode{"embree-8", 2}}) {
        for (std::size_t s = 0; s < sets.size(); ++s) {
            const RaySet& set = sets[s];
            auto& hits = tracers.hit_store.emplace_back(set.rays.size(), HitRecord{});
            const int kind = mode.kind;
            auto fn = [&embree, &set, &hits, kind, chunk](tbb::task_arena* a) {
                for_blocks(a, set.rays.size(), [&](std::size_t b, std::size_t e) {
                    const bool closest = set.query == Query::Closest;
                    if (kind == 2) {
                        if (closest) embree.intersect_8(set.rays, b, e, hits);
                        else embree.occluded_8(set.rays, b, e, hits);
                    } else {
                        if (closest) embree.intersect_1m(set.rays, b, e, hits, kind == 0, chunk);
                        else embree.occluded_1m(set.rays, b, e, hits, kind == 0, chunk);
                    }
                });
            };
            fn(&arena);
            Row row{set.name, mode.name, "", set.rays.size(), 0, 0, 0, 0, 0, 0, "", ""};
            Json sj;
            agree_with_embree(tracers, s, set, hits, opt, row, sj, ok);
            report["embree"]["modes"][mode.name]["sets"][s] = sj;
            report["embree"]["modes"][mode.name]["sets"][s]["set"] = set.name;
            tracers.per_set[s].push_back(Timed{mode.name, "", fn, 0, row});
        }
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
                if (!multi) report["rounds_st_cpu_ms"][sets[s].name][ts[k].bvh + (ts[k].isect.empty() ? "" : " " + ts[k].isect)] = ms[k];
                if (ts[k].bvh == "embree") {
                    report["embree"]["sets"][s]["set"] = sets[s].name;
                    report["embree"]["sets"][s][multi ? "mt_mrays_per_s" : "st_mrays_per_s"] = mrays;
                    continue;
                }
                if (ts[k].bvh.starts_with("embree-")) {
                    Json& mj = report["embree"]["modes"][ts[k].bvh]["sets"][s];
                    mj[multi ? "mt_mrays_per_s" : "st_mrays_per_s"] = mrays;
                    mj[multi ? "mt_ratio_vs_embree" : "st_ratio_vs_embree"] = ratio;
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
            if (t.bvh.starts_with("embree-")) {
                std::printf("| %s | %zu | %s | | %.2f | %.2f | %.2f | %.2f | | | %s | %s |\n", r.set.c_str(),
                            r.rays, t.bvh.c_str(), r.st, r.mt, r.st_ratio, r.mt_ratio, r.agree.c_str(),
                            r.same_prim.c_str());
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

}  // namespace tripla::bench
