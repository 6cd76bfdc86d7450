#pragma once
/// tripla_bench_rays' command-line options (parsed in main.cpp).
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "bvh/build_sah.h"
#include "bvh/collapse_wide.h"
#include "geom/records.h"
#include "ray_gen.h"

namespace tripla::bench {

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
    /// Where the wide8 topology comes from: "tripla" (collapse_wide), or Embree's builder,
    /// "embree" / "embree-high" (embree_topology.h, a diagnostic).
    std::string wide8_tree = "tripla";
    /// "dfs" (the collapse's pack order) or "shuffled" (leaf_order.h, a diagnostic).
    std::string wide8_leaf_order = "dfs";
    int threads = 0;
    int runs = 5;
    std::string json;
    bool embree = true;
    std::string embree_quality = "medium";  ///< low, medium (Embree's default) or high
    std::uint64_t seed = default_seed;
    std::string camera;
    SahBuildOptions build;
    std::size_t validate = 4096;
    /// 99.99 %: the target agreement on closed meshes (2CylinderEngine.glb, which is not closed,
    /// reaches 99.98 % on diffuse rays: run it with --min-agreement 0.999).
    double min_agreement = 0.9999;
    double t_tolerance = 1e-4;
    /// Load with Instancing::automatic and time tripla's two-level path against Embree's
    /// instances (two_level_bench.h) instead of the flattened BVHs.
    bool instances = false;
    /// --stream N: also trace every set through the stream kernels (bvh/traverse_stream.h)
    /// in chunks of N rays on the wide8 BVH, beside Embree's rtcIntersect1M (coherent and
    /// incoherent, chunks of N) and rtcIntersect8; 0 = off.
    std::size_t stream = 0;
    /// The stream kernels timed ("KERNEL[-ORDER]", stream_kernel_names in record_bench.h).
    std::vector<std::string> stream_kernels{"packet", "packet-bcast", "group8", "group32", "group64",
                                            "group32-octant", "single-octant"};
    /// The primary set's order: "rows" (as the file: row-major) or "tiles" (8 x 8 pixel tiles,
    /// each as eight 4 x 2 blocks, so that 8 consecutive rays are a 4 x 2 block), for every tracer.
    std::string primary_order = "rows";
};

}  // namespace tripla::bench
