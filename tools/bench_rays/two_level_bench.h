#pragma once
// tripla's two-level path (`--instances`) as the benchmark times it: the render's
// own Accel<R> (render/accel.h: one 8-wide BVH per prototype and over the flattened
// triangles, a binary top level over the instances, the ray transformed once per instance
// entered), built from a scene loaded with Instancing::automatic. Hits report the Scene's
// triangle index (EmbreeTracer's instanced form reports the same), not a RAYS.md primID: a
// prototype triangle has one primID per instance (scene/instances.h). Validation is the
// ray-by-ray agreement with Embree's instances in main.cpp; brute force over a billion drawn
// triangles is out of reach, and the two-level traversal is checked against the flattened
// BVH by tests/unit/render/instancing_test.cpp.
#include <tbb/task_arena.h>

#include <functional>
#include <vector>

#include <nlohmann/json.hpp>

#include "geom/records.h"
#include "ray_io.h"
#include "record_bench.h"
#include "render/accel_members.h"  // also the records that are not shipped
#include "scene/scene.h"

namespace tripla::bench {

template <PackedRecord R>
class TwoLevelBench {
public:
    explicit TwoLevelBench(const Scene& scene) : accel_(scene) {}

    void trace_range(const RaySet& set, std::size_t b, std::size_t e, std::vector<HitRecord>& hits) const {
        for (std::size_t i = b; i < e; ++i) {
            if (set.query == Query::Any) {
                hits[i] = accel_.occluded(set.rays[i]) ? HitRecord::occluded() : HitRecord{};
                continue;
            }
            TraceHit h;
            std::uint32_t triangle = 0, instance = kNoInstance;
            hits[i] = accel_.closest(set.rays[i], h, triangle, instance)
                          ? HitRecord{h.t, triangle, h.beta, h.gamma}
                          : HitRecord{};
        }
    }

    /// Closest hits with the instance each was found through (for the secondary rays).
    void closest(const std::vector<Ray>& rays, std::vector<HitRecord>& hits,
                 std::vector<std::uint32_t>& instances, tbb::task_arena* arena) const {
        hits.assign(rays.size(), HitRecord{});
        instances.assign(rays.size(), kNoInstance);
        for_blocks(arena, rays.size(), [&](std::size_t b, std::size_t e) {
            for (std::size_t i = b; i < e; ++i) {
                TraceHit h;
                std::uint32_t triangle = 0;
                if (accel_.closest(rays[i], h, triangle, instances[i]))
                    hits[i] = HitRecord{h.t, triangle, h.beta, h.gamma};
            }
        });
    }

    /// A closure that traces the whole set into `hits`, on `arena` or, when null, on the
    /// calling thread: what the benchmark times.
    std::function<void(tbb::task_arena*)> timer(const RaySet& set, std::vector<HitRecord>& hits) const {
        return [this, &set, &hits](tbb::task_arena* a) {
            for_blocks(a, set.rays.size(), [&](std::size_t b, std::size_t e) { trace_range(set, b, e, hits); });
        };
    }

    Json describe() const {
        const AccelReport& r = accel_.report();
        return {{"isect", R::name()},
                {"bvh", "two-level"},
                {"build_ms", r.build_ms},
                {"bytes", r.bytes},
                {"instances", r.instances},
                {"prototypes", r.prototypes},
                {"degenerate", r.degenerate}};
    }

private:
    Accel<R> accel_;
};

}  // namespace tripla::bench
