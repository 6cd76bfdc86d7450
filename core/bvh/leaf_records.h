#pragma once
/// Triangle records laid out contiguously in BVH leaf order, so traversal reads a leaf's
/// records as one run of memory with no index indirection and no vertex fetch (bvh v2 gets
/// the same by permuting its primitives into BVH order). `tri_ids[i]` is the scene triangle
/// (RAYS.md primID) of `records[i]`, for shading and hit files; it is the Bvh's leaf order.
/// The same Bvh serves every record type: planes and projection differ only in the leaf test.
/// Thread safety: immutable after construction.
#include <tbb/blocked_range.h>
#include <tbb/parallel_reduce.h>

#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

#include "bvh/bvh.h"
#include "bvh/cache_aligned.h"
#include "geom/record_concept.h"
#include "geom/triangle.h"

namespace tripla {

template <TriangleRecord R>
struct LeafRecords {
    CacheAlignedVector<R> records;
    std::vector<std::uint32_t> tri_ids;
    /// Records that from_vertices replaced by the never-hit record. The builder already
    /// leaves out degenerate triangles, so this counts only record-specific failures (a
    /// coefficient that overflows float).
    std::size_t degenerate = 0;
};

/// Builds R for every leaf slot of `bvh`, in leaf order, from the scene triangles the Bvh
/// was built over (indexed by primID). Parallel (TBB); the result does not depend on the
/// thread count.
template <TriangleRecord R>
LeafRecords<R> make_leaf_records(const Bvh& bvh, std::span<const Triangle> triangles) {
    LeafRecords<R> out;
    const std::size_t n = bvh.tri_ids.size();
    out.records.resize(n);
    out.tri_ids = bvh.tri_ids;
    constexpr std::size_t grain = 4096;
    out.degenerate = tbb::parallel_reduce(
        tbb::blocked_range<std::size_t>(0, n, grain), std::size_t{0},
        [&](const tbb::blocked_range<std::size_t>& r, std::size_t count) {
            DegenerateCount degenerate;
            for (std::size_t i = r.begin(); i < r.end(); ++i) {
                const Triangle& t = triangles[out.tri_ids[i]];
                out.records[i] = R::from_vertices(t.v0, t.v1, t.v2, degenerate);
            }
            return count + degenerate.count;
        },
        [](std::size_t a, std::size_t b) { return a + b; });
    return out;
}

/// Bytes the traversal reads per triangle: nodes, records and tri_ids, divided by the
/// number of scene triangles (degenerate ones included, since the scene pays for them too).
template <TriangleRecord R>
double bytes_per_tri(const Bvh& bvh, const LeafRecords<R>& leaves, std::size_t triangles) {
    if (triangles == 0) return 0.0;
    const double bytes = static_cast<double>(bvh.nodes.size() * sizeof(BvhNode) +
                                             leaves.records.size() * sizeof(R) +
                                             leaves.tri_ids.size() * sizeof(std::uint32_t));
    return bytes / static_cast<double>(triangles);
}

}  // namespace tripla
