#pragma once
/// The paths a batched render has in flight on one thread (render/batched_integrator.h):
/// each path's state, its ray and its last hit in three arrays of the same order, so that
/// the trace stage reads the rays and writes the hits as two contiguous batches; and the
/// counters behind the timing report's lane utilisation and stream occupancy.
/// One per thread (reused across its tiles); not thread safe.
#include <cstdint>
#include <vector>

#include "color/spectrum.h"
#include "geom/ray.h"
#include "geom/spawn_lanes.h"
#include "render/integrator.h"
#include "render/light_sampler.h"
#include "render/surface.h"
#include "render/surface_lanes.h"
#include "render/trace_batch.h"
#include "sampling/sampler.h"

namespace tripla {

/// What the per-path loop (render/integrator.h, `radiance`) keeps in its locals between
/// bounces, kept here instead between the stages of one bounce of many paths.
struct PathState {
    Spectrum L{}, throughput{1, 1, 1};
    float prev_bsdf_pdf = 0.0f;
    bool prev_delta = true;  ///< the camera vertex: emission seen directly counts in full
    Vec3f prev_p{}, prev_n{};
    std::uint32_t depth = 0;
    /// Alpha cut-outs its camera and bounce rays have passed (render/alpha_cut_outs.h).
    int cut_outs_passed = 0;
    /// The path's place in its tile's order of (pixel, sample): where its result goes.
    std::uint32_t sequence = 0;
    FirstHit first;
    SobolSampler sampler{0, 0, 0};

    /// A new camera path in this slot: every field as a fresh state has it (without making
    /// a fresh state's sampler, two hashes, only to replace it).
    void restart(std::uint32_t path_sequence, const SobolSampler& path_sampler) noexcept {
        L = {};
        throughput = {1, 1, 1};
        prev_bsdf_pdf = 0.0f;
        prev_delta = true;
        prev_p = prev_n = {};
        depth = 0;
        cut_outs_passed = 0;
        sequence = path_sequence;
        first = {};
        sampler = path_sampler;
    }
};

/// A shadow ray made by next-event estimation: the path it belongs to and what it adds
/// to the path's radiance when nothing blocks it.
struct PendingShadow {
    std::uint32_t slot = 0;  ///< the path's slot in PathStream::slots
    Spectrum contribution{};
};

/// Lane and stream counters, summed over a render's threads for the timing report.
struct StreamCounters {
    std::uint64_t lanes_active = 0;  ///< lanes that did work in the SoA shading stages
    std::uint64_t lanes_total = 0;   ///< lanes of those stages (8 per group and stage)
    std::uint64_t iterations = 0;    ///< bounces of the stream (trace + shade + shadow rounds)
    std::uint64_t paths_in_flight = 0;  ///< summed over iterations
    std::uint64_t capacity = 0;         ///< the stream's size, summed over iterations
    StreamCounters& operator+=(const StreamCounters& o) noexcept {
        lanes_active += o.lanes_active;
        lanes_total += o.lanes_total;
        iterations += o.iterations;
        paths_in_flight += o.paths_in_flight;
        capacity += o.capacity;
        return *this;
    }
};

/// One shading group's values per lane (render/batched_integrator.h, shade_group), kept
/// with the stream so that a group neither constructs eight of each (a SurfaceHit has
/// default members to set, a LightSample too) nor zeroes its rows: every lane a stage reads
/// was written by the stage before, and the rows' idle lanes hold an earlier group's values,
/// which the 8-lane arithmetic runs on and nothing reads.
struct ShadingLanes {
    SurfaceHit sh[8];
    ShadingFrame sf[8];
    Vec3f wo_local[8];
    Spectrum reflectance[8];
    /// The glTF BSDFs' shading body (shade_group_general): each lane's material parameters.
    GltfMaterialParams params[8];
    /// The interpolated shading normals of the lanes in normal_mapped (bit l: lane l's
    /// material has a normal map, applied to sh[l].ns); the other lanes' sh[l].ns is theirs.
    Vec3f ns_unmapped[8];
    unsigned normal_mapped = 0;
    /// Next-event estimation's rows: the light samples, the lanes' throughput and weight
    /// (reflectance) before the BSDF stage, the contributions, and the shadow rays' far
    /// ends' directions, offset points and directions.
    LightSampleLanes light;
    Vec3Lanes throughput, weight, contribution, back, shadow_origin, shadow_target, shadow_d;
    /// The BSDF stage's rows: its sample, the world direction, the origin.
    Vec3Lanes wi_local, wi, origin;
    alignas(32) float bsdf_pdf[8] = {};
    alignas(32) float survive[8] = {};
    /// The surface stage's rows (render/surface_lanes.h): the rays' directions, the hits'
    /// geometry, wo, the shading frames and wo in them; the later stages read them too.
    Vec3Lanes ray_d, wo, wo_local_rows;
    SurfaceGeometryLanes geometry;
    ShadingFrameLanes frame;
};

struct PathStream {
    /// The paths' states, each in its slot while it is in flight (a path never moves: the
    /// stages pass slot numbers, and compaction moves only those and the rays).
    std::vector<PathState> slots;
    std::vector<std::uint32_t> free_slots;
    /// The paths in flight, by slot, and in the same order their next rays, their rays'
    /// closest hits and whether they are done once their shadow rays are settled.
    std::vector<std::uint32_t> live;
    std::vector<Ray> rays;
    std::vector<BatchHit> hits;
    std::vector<std::uint8_t> ended;
    std::vector<std::uint32_t> shaded;  ///< positions in `live` of the paths that hit a surface
    /// At most one shadow ray per path and bounce: sized to the stream, `shadow_count` used.
    std::vector<Ray> shadow_rays;
    std::vector<PendingShadow> shadows;  ///< shadow_rays[k]'s path and contribution
    std::vector<std::uint8_t> blocked;   ///< shadow_rays[k] is occluded
    std::uint32_t shadow_count = 0;
    /// A finished path's radiance and first hit, by sequence modulo the ring's size, until
    /// every earlier sequence of the tile is done and it can go to the film in order.
    std::vector<Spectrum> result_L;
    std::vector<FirstHit> result_first;
    std::vector<std::uint8_t> result_done;
    StreamCounters counters;
    ShadingLanes lanes;
};

}  // namespace tripla
