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
#include <chrono>
#include <span>
#include <utility>
#include <vector>

#include "bvh/build_sah.h"
#include "bvh/bvh_stats.h"
#include "bvh/collapse_wide.h"
#include "bvh/traverse_instances.h"
#include "bvh/traverse_stream.h"
#include "bvh/traverse_wide.h"
#include "geom/triangle.h"
#include "io/elapsed.h"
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

template <PackedRecord R>
class Accel {
public:
    static constexpr int width = 8;

    /// One BVH over the scene's flattened triangles (all of them for a scene without
    /// instances), plus one bottom-level BVH per prototype and the top level over its
    /// instances when it has any.
    /// `bounce` chooses how trace_batch traces bounce rays (render/bounce_trace.h).
    explicit Accel(const Scene& scene, const SahBuildOptions& build_options = {},
                   BounceTrace bounce = BounceTrace::automatic)
        : instances_(scene.instances), build_options_(build_options) {
        const auto start = std::chrono::steady_clock::now();
        const std::span<const Triangle> all(scene.triangles);
        build_level(world_, all.first(world_triangle_count(scene)), 0);
        const double world_sah = report_.sah_cost;
        report_.bytes = level_bytes(world_);
        if (!scene.instances.empty()) build_top(scene, all);
        report_.sah_cost = world_sah;
        report_.build_ms = ms_since(start);
        // Without instances, the figure the flattened build always reported.
        report_.bytes_per_tri =
            scene.instances.empty() ? wide_bytes_per_tri(world_.wide, world_.leaves, scene.triangles.size())
            : scene.triangles.empty() ? 0.0
                                      : static_cast<double>(report_.bytes) / static_cast<double>(scene.triangles.size());
        interleave_bounces_ = top_.empty() && interleave_bounces(bounce, report_.bytes);
    }

    /// The closest hit with t in [ray.t_min, ray.t_max]; `triangle` is the scene index and
    /// `instance` the scene instance it was hit through, or kNoInstance for a flattened one.
    bool closest(const Ray& ray, TraceHit& hit, std::uint32_t& triangle, std::uint32_t& instance) const noexcept {
        TraversalCounters unused;
        instance = kNoInstance;
        bool found = trace_wide<R, width, Query::Closest, Stats::Off>(world_.wide, world_.leaves, ray, hit, unused);
        if (found) triangle = hit.id;
        if (top_.empty()) return found;
        float t_max = found ? hit.t : ray.t_max;
        bool have_hit = found;
        return trace_instances<Query::Closest>(top_, ray, t_max, [&](std::uint32_t id, float& t) {
                   const MeshInstance& inst = instances_[id];
                   const Level& proto = prototypes_[inst.prototype];
                   // Ties at exactly equal t across levels go to the flattened triangles, then
                   // to the lower instance id (within a level, the lower slot: trace_query.h),
                   // whatever order the top level enters the instances in. A hit at exactly t
                   // in this instance wins only against a later-ranked current hit.
                   const bool ranked_before = have_hit && (instance == kNoInstance || instance < id);
                   TraceHit h;
                   TraversalCounters c;
                   if (!trace_wide<R, width, Query::Closest, Stats::Off>(proto.wide, proto.leaves,
                                                                         to_object(inst, ray, t), h, c,
                                                                         ranked_before ? 0u : no_tie_slot))
                       return false;
                   hit = h;
                   triangle = proto.first_triangle + h.id;
                   instance = id;
                   t = h.t;
                   have_hit = true;
                   return true;
               }) ||
               found;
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
        if (top_.empty()) return false;
        float t_max = ray.t_max;
        return trace_instances<Query::Any>(top_, ray, t_max, [&](std::uint32_t id, float& t) {
            const MeshInstance& inst = instances_[id];
            const Level& proto = prototypes_[inst.prototype];
            TraceHit h;
            TraversalCounters c;
            return trace_wide<R, width, Query::Any, Stats::Off>(proto.wide, proto.leaves, to_object(inst, ray, t), h, c);
        });
    }

    /// blocked[i] = occluded(rays[i]) for a batch of rays (render/trace_batch.h): a scene
    /// without instances traces the batch with the stream kernel of 8-ray packets
    /// (bvh/traverse_stream.h, the same hit/miss as the one-ray query ray by ray), one with
    /// instances ray by ray.
    void occluded_batch(std::span<const Ray> rays, std::span<std::uint8_t> blocked) const {
        if (top_.empty()) {
            occluded_stream<R, StreamKernel::packet>(world_.wide, world_.leaves, rays, blocked);
            return;
        }
        for (std::size_t i = 0; i < rays.size(); ++i) blocked[i] = occluded(rays[i]) ? 1 : 0;
    }

    /// Whether the scene has instances (a two-level structure): the batch queries then go
    /// ray by ray.
    bool has_instances() const noexcept { return !top_.empty(); }

    /// The closest hits of a batch of rays through the stream kernel K (bvh/traverse_stream.h)
    /// for a scene without instances (asserted): hits[i] and found[i] are closest(rays[i])'s
    /// answer bit for bit (the triangle is hits[i].id), ties at exactly equal t included,
    /// since every kernel breaks them by the leaf slot as trace_wide does (bvh/trace_query.h).
    template <StreamKernel K>
    void closest_stream(std::span<const Ray> rays, std::span<TraceHit> hits, std::span<std::uint8_t> found) const {
        TRIPLA_ASSERT(top_.empty());
        trace_stream<R, K>(world_.wide, world_.leaves, rays, hits, found);
    }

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
    Bounds3f build_level(Level& level, std::span<const Triangle> triangles, std::uint32_t first) {
        level.first_triangle = first;
        if (triangles.empty()) return {};  // every mesh of the scene is instanced
        SahBuildReport build;
        Bvh bvh = build_sah(triangles, build_options_, &build);
        level.wide = collapse_wide<width>(bvh);
        level.leaves = make_wide_leaves<R, width>(level.wide, bvh.tri_ids, triangles);
        // The binary tree and both slot maps were only the source of the wide tree and its
        // leaves; a hit names its triangle through leaves.lane_ids.
        level.wide.lane_slots = {};
        report_.sah_cost = sah_cost(bvh, 1.0, 1.0);  // SahBuildOptions defaults; nodes only
        report_.degenerate += build.degenerate;
        report_.spatial_splits += build.spatial_splits;
        return bvh.empty() ? Bounds3f{} : bvh.nodes[0].bounds();
    }

    static std::size_t level_bytes(const Level& l) noexcept {
        return l.wide.nodes.size() * sizeof(WideNode<width>) + l.leaves.lane_ids.size() * sizeof(std::uint32_t) +
               l.leaves.packs.size() * sizeof(PackOf<R, width>) + l.leaves.frames.size() * sizeof(LocalFrame);
    }

    /// The prototypes' BVHs and the top level over the instances' world boxes.
    void build_top(const Scene& scene, std::span<const Triangle> all) {
        prototypes_.resize(scene.prototypes.size());
        std::vector<Bounds3f> object_box(scene.prototypes.size());
        for (std::size_t p = 0; p < scene.prototypes.size(); ++p) {
            const MeshPrototype& mp = scene.prototypes[p];
            object_box[p] = build_level(prototypes_[p], all.subspan(mp.first_triangle, mp.triangle_count),
                                        mp.first_triangle);
            report_.bytes += level_bytes(prototypes_[p]);
        }
        std::vector<Bounds3f> boxes;
        std::vector<std::uint32_t> ids;
        for (std::size_t i = 0; i < scene.instances.size(); ++i) {
            const MeshInstance& inst = scene.instances[i];
            const Bounds3f& b = object_box[inst.prototype];
            if (is_empty(b)) continue;  // a prototype of degenerate triangles only
            Bounds3f world;
            for (int corner = 0; corner < 8; ++corner) {
                const Vec3f c{(corner & 1) ? b.hi.x : b.lo.x, (corner & 2) ? b.hi.y : b.lo.y,
                              (corner & 4) ? b.hi.z : b.lo.z};
                // The corner's float image, widened by twice its rounding bound (affine3f.h),
                // so the box holds the exact image of the object box.
                const Vec3f w = transform_point(inst.world_from_object, c);
                const Vec3f pad = 2.0f * transform_point_error(inst.world_from_object, c, Vec3f{0, 0, 0});
                world = expand(expand(world, w - pad), w + pad);
            }
            if (!(is_finite(world.lo) && is_finite(world.hi))) continue;
            boxes.push_back(world);
            ids.push_back(static_cast<std::uint32_t>(i));
        }
        // One instance per leaf: entering an instance costs a ray transform and a whole
        // bottom-level traversal, far more than the triangle test the SAH's leaf cost models.
        SahBuildOptions top_options;
        top_options.max_leaf_size = 1;
        if (!boxes.empty()) top_ = build_sah(std::span<const Bounds3f>(boxes), std::span<const std::uint32_t>(ids), top_options);
        report_.instances = ids.size();
        report_.prototypes = scene.prototypes.size();
        report_.bytes += top_.nodes.size() * sizeof(BvhNode) + top_.tri_ids.size() * sizeof(std::uint32_t);
    }

    Level world_;
    std::vector<Level> prototypes_;
    Bvh top_;  ///< over instance ids; empty for a scene without instances
    std::span<const MeshInstance> instances_;
    SahBuildOptions build_options_;  ///< of every triangle level (the top level keeps its own)
    AccelReport report_;
    bool interleave_bounces_ = false;
};

}  // namespace tripla
