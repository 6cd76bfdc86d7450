#pragma once
/// The acceleration structure a render traces: the SAH BVH collapsed to 8 wide, whose
/// leaves hold the record type R in AVX2 SoA packs (core/bvh/collapse_wide.h), built
/// straight from the triangles (no binary leaf records in between). Built once
/// per render; `closest` and `occluded` are the only two queries the integrator makes.
///
/// Two levels when the scene has instances (scene/instances.h): the flattened triangles
/// keep their one wide BVH, each prototype gets its own wide BVH over its object-space
/// triangles (the same records, the same trace_wide<R>), and a binary top-level BVH over
/// the instances' world boxes (bvh/traverse_instances.h) sends the ray into each instance
/// it meets, transformed once per instance entered by the float object_from_world
/// (pbrt-v4 and Embree's scheme). A scene without instances builds exactly the one BVH it
/// built before and pays one predictable branch per query (`top_.empty()`).
/// Thread safety: immutable after construction; any number of threads may trace.
#include <span>
#include <vector>

#include "bvh/build_sah.h"
#include "bvh/bvh_stats.h"
#include "bvh/collapse_wide.h"
#include "bvh/traverse_stream.h"
#include "bvh/traverse_wide.h"
#include "geom/records.h"
#include "geom/triangle.h"
#include "render/bounce_trace.h"
#include "scene/scene.h"

namespace tripla {

struct AccelReport {
    double build_ms = 0;     ///< binary SAH build, leaf records, collapse and packs
    std::size_t spatial_splits = 0;  ///< nodes split spatially (SahBuildOptions::spatial_splits)
    double sah_cost = 0;     ///< of the binary BVH, normalised by the root area
    double bytes_per_tri = 0;
    std::size_t degenerate = 0;  ///< triangles left out of the BVH
    std::size_t instances = 0;   ///< instances in the top-level BVH (0: one flattened BVH)
    std::size_t prototypes = 0;  ///< bottom-level BVHs besides the flattened one
    std::size_t bytes = 0;       ///< nodes, packs, lane ids and the top level
};

/// One closest-hit query's answer: the hit (valid when `found`), the scene triangle and the
/// instance it was hit through (kNoInstance for a flattened triangle).
struct BatchHit {
    TraceHit hit;
    std::uint32_t triangle = 0;
    std::uint32_t instance = kNoInstance;
    bool found = false;
};

template <PackedRecord R>
class Accel {
public:
    static constexpr int width = 8;

    /// One BVH over the scene's flattened triangles (all of them for a scene without
    /// instances), plus one bottom-level BVH per prototype and the top level over its
    /// instances when it has any.
    /// `bounce` chooses how trace_batch traces bounce rays (render/bounce_trace.h).
    explicit Accel(const Scene& scene, const SahBuildOptions& build_options = {},
                   BounceTrace bounce = BounceTrace::automatic);

    /// The closest hit with t in [ray.t_min, ray.t_max]; `triangle` is the scene index and
    /// `instance` the scene instance it was hit through, or kNoInstance for a flattened one.
    /// Inline, the walk of the flattened triangles' BVH alone: the per-path loop's rays, which
    /// an out-of-line call cost 2 % more instructions on the Cornell box (callgrind).
    bool closest(const Ray& ray, TraceHit& hit, std::uint32_t& triangle, std::uint32_t& instance) const noexcept {
        TraversalCounters unused;
        instance = kNoInstance;
        const bool found = trace_wide<R, width, Query::Closest, Stats::Off>(world_.wide, world_.leaves, ray, hit, unused);
        if (found) triangle = hit.id;
        if (top_.empty()) return found;
        return closest_in_instances(ray, found, hit, triangle, instance);
    }

    /// The same for a scene without instances (asserted).
    bool closest(const Ray& ray, TraceHit& hit, std::uint32_t& triangle) const noexcept {
        TRIPLA_ASSERT(top_.empty());
        std::uint32_t instance = kNoInstance;
        return closest(ray, hit, triangle, instance);
    }

    /// Whether any triangle blocks the ray within [ray.t_min, ray.t_max].
    bool occluded(const Ray& ray) const noexcept {
        TraceHit hit;
        TraversalCounters unused;
        if (trace_wide<R, width, Query::Any, Stats::Off>(world_.wide, world_.leaves, ray, hit, unused)) return true;
        return !top_.empty() && occluded_in_instances(ray);
    }

    /// blocked[i] = occluded(rays[i]) for a batch of rays (render/trace_batch.h): a scene
    /// without instances traces the batch with the stream kernel of 8-ray packets
    /// (bvh/traverse_stream.h, the same hit/miss as the one-ray query ray by ray), one with
    /// instances ray by ray.
    void occluded_batch(std::span<const Ray> rays, std::span<std::uint8_t> blocked) const;

    /// Whether the scene has instances (a two-level structure): the batch queries then go
    /// ray by ray.
    bool has_instances() const noexcept { return !top_.empty(); }

    /// hits[i] = closest(rays[i]) for a batch of rays (render/trace_batch.h, which says which
    /// kernel traces which rays): rays[first_camera..) are camera rays, the rays before them
    /// bounce rays.
    void closest_batch(std::span<const Ray> rays, std::span<BatchHit> hits, std::size_t first_camera) const;

    /// Whether the batched integrator's bounce rays go through the interleaved one-ray
    /// kernel (render/bounce_trace.h; never for a scene with instances).
    bool interleaves_bounces() const noexcept { return interleave_bounces_; }

    const AccelReport& report() const noexcept { return report_; }

private:
    /// One wide BVH over triangles [first_triangle, first_triangle + n) of the scene.
    struct Level {
        /// The nodes (lane_slots, the topology's slot map, is dropped once the leaves are
        /// made: the leaves' lane_ids name the triangles within the level).
        WideBvh<width> wide;
        WideLeaves<R, width> leaves;
        std::uint32_t first_triangle = 0;
    };

    /// The ray in the instance's object space: transformed once per instance entered, the
    /// parameter range kept (t is the same in both spaces). The transform's rounding moves
    /// the ray by at most transform_point_error's bound; the spawn offset of a hit on an
    /// instance covers it (render/surface.cpp).
    static Ray to_object(const MeshInstance& inst, const Ray& ray, float t_max) noexcept {
        return Ray{transform_point(inst.object_from_world, ray.o), ray.t_min,
                   transform_vector(inst.object_from_world, ray.d), t_max};
    }

    /// Builds `level` and returns the box of its triangles (empty when all are degenerate).
    Bounds3f build_level(Level& level, std::span<const Triangle> triangles, std::uint32_t first);

    static std::size_t level_bytes(const Level& l) noexcept {
        return l.wide.nodes.size() * sizeof(WideNode<width>) + l.leaves.lane_ids.size() * sizeof(std::uint32_t) +
               l.leaves.packs.size() * sizeof(PackOf<R, width>) + l.leaves.frames.size() * sizeof(LocalFrame);
    }

    /// The prototypes' BVHs and the top level over the instances' world boxes.
    void build_top(const Scene& scene, std::span<const Triangle> all);
    /// closest and occluded through the instances, after the flattened triangles' answer.
    bool closest_in_instances(const Ray& ray, bool found, TraceHit& hit, std::uint32_t& triangle,
                              std::uint32_t& instance) const noexcept;
    bool occluded_in_instances(const Ray& ray) const noexcept;
    template <StreamKernel K, std::size_t chunk = 64>
    void closest_chunks(std::span<const Ray> rays, std::span<BatchHit> hits) const;

    Level world_;
    std::vector<Level> prototypes_;
    Bvh top_;  ///< over instance ids; empty for a scene without instances
    std::span<const MeshInstance> instances_;
    SahBuildOptions build_options_;  ///< of every triangle level (the top level keeps its own)
    AccelReport report_;
    bool interleave_bounces_ = false;
};

// The members that build and trace are defined in render/accel_members.h and compiled once
// per shipped record in render/accel.cpp, with the one-ray walks closest and occluded inline.
#define TRIPLA_ACCEL_OF(prefix, R)                                                                      \
    prefix template class Accel<R>;                                                                     \
    prefix template bool trace_wide<R, 8, Query::Closest, Stats::Off>(                                  \
        const WideBvh<8>&, const WideLeaves<R, 8>&, const Ray&, TraceHit&, TraversalCounters&, std::uint32_t) noexcept; \
    prefix template bool trace_wide<R, 8, Query::Any, Stats::Off>(                                      \
        const WideBvh<8>&, const WideLeaves<R, 8>&, const Ray&, TraceHit&, TraversalCounters&, std::uint32_t) noexcept;
#define TRIPLA_ACCEL_SHIPPED(prefix)           \
    TRIPLA_ACCEL_OF(prefix, PlanesTri)         \
    TRIPLA_ACCEL_OF(prefix, PlanesRobustTri)   \
    TRIPLA_ACCEL_OF(prefix, PlanesLocalTri)    \
    TRIPLA_ACCEL_OF(prefix, PlanesLocalRobustTri) \
    TRIPLA_ACCEL_OF(prefix, ProjectionTri)
static_assert(ShippedRecords::size == 5, "a record added to ShippedRecords belongs in TRIPLA_ACCEL_SHIPPED");
TRIPLA_ACCEL_SHIPPED(extern)

}  // namespace tripla
