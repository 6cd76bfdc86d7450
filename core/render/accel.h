#pragma once
/// The acceleration structure a render traces: the SAH BVH collapsed to 8 wide, whose
/// leaves hold the record type R in AVX2 SoA packs (core/bvh/collapse_wide.h), built
/// straight from the triangles (no binary leaf records in between). Built once
/// per render; `closest` and `occluded` are the only two queries the integrator makes.
/// Thread safety: immutable after construction; any number of threads may trace.
#include <chrono>
#include <span>
#include <utility>
#include <vector>

#include "bvh/build_sah.h"
#include "bvh/bvh_stats.h"
#include "bvh/collapse_wide.h"
#include "bvh/traverse_wide.h"
#include "geom/triangle.h"

namespace tripla {

struct AccelReport {
    double build_ms = 0;     ///< binary SAH build, leaf records, collapse and packs
    double sah_cost = 0;     ///< of the binary BVH, normalised by the root area
    double bytes_per_tri = 0;
    std::size_t degenerate = 0;  ///< triangles left out of the BVH
};

template <PackedRecord R>
class Accel {
public:
    static constexpr int width = 8;

    explicit Accel(std::span<const Triangle> triangles) {
        const auto start = std::chrono::steady_clock::now();
        SahBuildReport build;
        Bvh bvh = build_sah(triangles, {}, &build);
        wide_ = collapse_wide<width>(bvh);
        wide_leaves_ = make_wide_leaves<R, width>(wide_, bvh.tri_ids, triangles);
        // The binary nodes are only the source of the wide ones; the slot -> triangle map stays.
        tri_ids_ = std::move(bvh.tri_ids);
        report_.build_ms =
            std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
        report_.sah_cost = summarize(bvh, 1.0, 1.0).sah_cost;  // SahBuildOptions defaults; nodes only
        report_.bytes_per_tri = wide_bytes_per_tri(wide_, wide_leaves_, triangles.size());
        report_.degenerate = build.degenerate;
    }

    /// The closest hit with t in [ray.t_min, ray.t_max]; `triangle` is the scene index.
    bool closest(const Ray& ray, TraceHit& hit, std::uint32_t& triangle) const noexcept {
        TraversalCounters unused;
        if (!trace_wide<R, width, Query::Closest, Stats::Off>(wide_, wide_leaves_, ray, hit, unused))
            return false;
        triangle = tri_ids_[hit.slot];
        return true;
    }

    /// Whether any triangle blocks the ray within [ray.t_min, ray.t_max].
    bool occluded(const Ray& ray) const noexcept {
        TraceHit hit;
        TraversalCounters unused;
        return trace_wide<R, width, Query::Any, Stats::Off>(wide_, wide_leaves_, ray, hit, unused);
    }

    const AccelReport& report() const noexcept { return report_; }

private:
    std::vector<std::uint32_t> tri_ids_;
    WideBvh<width> wide_;
    WideLeaves<R, width> wide_leaves_;
    AccelReport report_;
};

}  // namespace tripla
