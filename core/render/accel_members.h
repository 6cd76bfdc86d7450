#pragma once
/// The members of Accel<R> (render/accel.h) that build and trace: render/accel.cpp includes
/// them and instantiates them once for every shipped record, so that the units that render
/// (render/render_bsdfs.h: one per BSDF, each for every record) call them instead of
/// compiling their own copies of the builds and the traversal kernels. Include this only to
/// trace a record that is not shipped (a benchmark of the yardsticks).
#include <algorithm>
#include <chrono>

#include "bvh/traverse_instances.h"
#include "bvh/traverse_stream.h"
#include "io/elapsed.h"
#include "render/accel.h"

namespace tripla {

template <PackedRecord R>
Accel<R>::Accel(const Scene& scene, const SahBuildOptions& build_options, BounceTrace bounce)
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

template <PackedRecord R>
bool Accel<R>::closest_in_instances(const Ray& ray, bool found, TraceHit& hit, std::uint32_t& triangle,
                                    std::uint32_t& instance) const noexcept {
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

template <PackedRecord R>
bool Accel<R>::occluded_in_instances(const Ray& ray) const noexcept {
    float t_max = ray.t_max;
    return trace_instances<Query::Any>(top_, ray, t_max, [&](std::uint32_t id, float& t) {
        const MeshInstance& inst = instances_[id];
        const Level& proto = prototypes_[inst.prototype];
        TraceHit h;
        TraversalCounters c;
        return trace_wide<R, width, Query::Any, Stats::Off>(proto.wide, proto.leaves, to_object(inst, ray, t), h, c);
    });
}

template <PackedRecord R>
void Accel<R>::occluded_batch(std::span<const Ray> rays, std::span<std::uint8_t> blocked) const {
    if (top_.empty()) {
        occluded_stream<R, StreamKernel::packet>(world_.wide, world_.leaves, rays, blocked);
        return;
    }
    for (std::size_t i = 0; i < rays.size(); ++i) blocked[i] = occluded(rays[i]) ? 1 : 0;
}

/// hits[i] = the closest hit of rays[i] through stream kernel K, in chunks of `chunk` rays
/// whose hit buffers stay on the stack (a chunk is a multiple of every kernel's group, so the
/// chunks make the same packets as one call would; the answers do not depend on it anyway).
/// For a scene without instances: the answers are closest(rays[i])'s bit for bit, ties at
/// exactly equal t included, since every kernel breaks them by the leaf slot as trace_wide
/// does (bvh/trace_query.h).
template <PackedRecord R>
template <StreamKernel K, std::size_t chunk>
void Accel<R>::closest_chunks(std::span<const Ray> rays, std::span<BatchHit> hits) const {
    TRIPLA_ASSERT(top_.empty() || rays.empty());
    TraceHit found_hits[chunk];
    std::uint8_t found[chunk];
    for (std::size_t b = 0; b < rays.size(); b += chunk) {
        const std::size_t n = std::min(chunk, rays.size() - b);
        trace_stream<R, K>(world_.wide, world_.leaves, rays.subspan(b, n), std::span<TraceHit>(found_hits, n),
                           std::span<std::uint8_t>(found, n));
        for (std::size_t i = 0; i < n; ++i) {
            BatchHit& h = hits[b + i];
            h.hit = found_hits[i];
            h.triangle = found_hits[i].id;
            h.instance = kNoInstance;
            h.found = found[i] != 0;
        }
    }
}

template <PackedRecord R>
Bounds3f Accel<R>::build_level(Level& level, std::span<const Triangle> triangles, std::uint32_t first) {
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

template <PackedRecord R>
void Accel<R>::build_top(const Scene& scene, std::span<const Triangle> all) {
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

/// hits[i] = the closest hit of rays[i]; the spans have the same size. rays[first_camera..)
/// are camera rays, traced as 8-ray packets whose node test first culls the children for the
/// whole packet (bvh/packet_interval.h: 1.05-1.10x the broadcast packets and
/// 1.16-1.24x the packets with one-ray leaves on the primary rays of three meshes,
/// tools/bench_rays; consecutive camera rays are samples of one pixel or its neighbours);
/// the rays before them are bounce rays, traced
/// one by one (trace_wide), or, for a BVH far larger than the caches, 16 at a time interleaved
/// with prefetches (Accel::interleaves_bounces, render/bounce_trace.h). The packet, group8
/// and group16 kernels were no faster on bounce rays (incoherent rays share few nodes,
/// docs/performance.md "Rendering in streams"), nor was reordering them by octant or Morton
/// code first (docs/performance.md).
template <PackedRecord R>
void Accel<R>::closest_batch(std::span<const Ray> rays, std::span<BatchHit> hits, std::size_t first_camera) const {
    TRIPLA_ASSERT(first_camera <= rays.size());
    const std::size_t bounce = has_instances() ? rays.size() : first_camera;
    if (interleave_bounces_) {
        // One chunk of the whole stream (256 rays in the batched integrator), so that the
        // kernel's 16 slots stay full but for the last rays.
        closest_chunks<StreamKernel::interleave16, 256>(rays.first(bounce), hits.first(bounce));
    } else {
        for (std::size_t i = 0; i < bounce; ++i) {
            BatchHit& h = hits[i];
            h.found = closest(rays[i], h.hit, h.triangle, h.instance);
        }
    }
    // Camera packets cull each node's children for the whole packet first (the interval
    // test, bvh/packet_interval.h; records with the broadcast packet test).
    if constexpr (BroadcastPacketRecord<R>)
        closest_chunks<StreamKernel::packet_interval>(rays.subspan(bounce), hits.subspan(bounce));
    else
        closest_chunks<StreamKernel::packet>(rays.subspan(bounce), hits.subspan(bounce));
}

}  // namespace tripla
