#pragma once
/// The timing rounds of tripla_bench_rays: every tracer of every ray set (Embree first when
/// built), timed in interleaved rounds, and the table and JSON they report.
#include <cstddef>
#include <deque>
#include <functional>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include <tbb/task_arena.h>

#include "bench_options.h"
#include "geom/records.h"
#include "record_bench.h"
#ifdef TRIPLA_HAVE_EMBREE
#include "embree_tracer.h"
#endif

namespace tripla::bench {

/// One row of the markdown table.
struct Row {
    std::string set, bvh, isect;
    std::size_t rays = 0;
    double st = 0, mt = 0, st_ratio = 0, mt_ratio = 0, visits = 0, tris = 0;
    std::string agree, same_prim;
};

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

/// Calls f(R{}) for the record of the registry (shipped or yardstick) named `isect`.
template <class F>
void with_record(const std::string& isect, F&& f) {
    const auto index = AllRecords::index_of(isect);
    if (!index) throw std::invalid_argument("unknown --isect " + isect);
    AllRecords::visit(*index, [&]<class R>() { f(R{}); });
}

/// The machine and build, for the report.
Json machine_json(int threads);

#ifdef TRIPLA_HAVE_EMBREE
EmbreeQuality embree_quality(const Options& opt);

/// Adds Embree (built by the caller) as the first tracer of every set and traces each set
/// once into the hits the others are compared with.
void add_embree(std::shared_ptr<const EmbreeTracer> tracer, const std::vector<RaySet>& sets, int threads,
                tbb::task_arena& arena, Tracers& tracers, Json& report, const Options& opt);

/// With --stream N: Embree's rtcIntersect1M / rtcOccluded1M (chunks of N, coherent and
/// incoherent context) and rtcIntersect8 / rtcOccluded8 (packets of 8 consecutive rays),
/// after add_embree, each traced once and checked against rtcIntersect1's hits like the
/// tripla tracers (--t-tolerance, --min-agreement; below it `ok` turns false).
void add_embree_modes(const std::vector<RaySet>& sets, tbb::task_arena& arena, Tracers& tracers, Json& report,
                      const Options& opt, bool& ok);
#endif

/// Compares `hits` of set s with Embree's ray by ray into the row and the set's JSON.
void agree_with_embree(const Tracers& tracers, std::size_t s, const RaySet& set,
                       const std::vector<HitRecord>& hits, const Options& opt, Row& row, Json& sj, bool& ok);

/// Times every tracer of each set in interleaved rounds, then prints the table and writes
/// the JSON. Mrays/s is the median over rounds; the ratio to Embree is the median of the
/// per-round ratios (same rays, same round). Returns the exit code.
int time_and_report(const Options& opt, const std::vector<RaySet>& sets, Tracers& tracers, int threads,
                    tbb::task_arena& arena, Json& report, bool ok);

/// --instances (run_instances.cpp).
int run_instances(const Options& opt);

}  // namespace tripla::bench
