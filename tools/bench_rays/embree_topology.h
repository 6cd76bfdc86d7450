#pragma once
// A diagnostic of the gap to Embree: the 8-wide topology built by Embree's own SAH builder
// (rtcBuildBVH, the builder behind its scenes, with a branching factor of 8), laid out as
// tripla's WideBvh<8>, so that tripla's traversal and leaf packs run on Embree's tree
// (`--wide8-tree embree`). Timed beside Embree on the same rays, it splits the gap to
// Embree into what comes from the tree and what from the traversal. Not part of the product.
//
// Each build primitive is one binary leaf slot (primID = slot, the triangle
// bvh.tri_ids[slot]), so the lanes name binary leaf slots as collapse_wide's do and the
// leaves, the validation against the binary BVH and brute force, and the hit records work
// unchanged. With `spatial_splits` (Embree's high quality), a triangle may sit in several
// leaves, clipped by splitPrimitive to its part of the split.
#include <cstdint>
#include <vector>

#include "bvh/bvh.h"
#include "bvh/collapse_wide.h"
#include "geom/triangle.h"

namespace tripla::bench {

struct EmbreeTopologyOptions {
    bool spatial_splits = false;  ///< RTC_BUILD_QUALITY_HIGH with splitPrimitive
    /// SAH costs handed to Embree: a node visit and a block of `block` triangles (one pack).
    float traversal_cost = 1.0f;
    float intersection_cost = 2.0f;
    unsigned block = 8;  ///< sahBlockSize; leaves hold at most 8 primitives (one pack)
};

struct EmbreeTopology {
    WideBvh<8> wide;
    double build_ms = 0.0;  ///< rtcBuildBVH wall time (its own threads)
    std::size_t references = 0;  ///< lanes filled (more than the triangles with spatial splits)
};

EmbreeTopology embree_wide8(const Bvh& bvh, const std::vector<Triangle>& triangles,
                            const EmbreeTopologyOptions& options);

}  // namespace tripla::bench
