#pragma once
/// Traversal of the wide BVH (collapse_wide.h): one ray against the W child boxes of a node
/// per SIMD instruction (AVX for W = 8, SSE for W = 4), and against the W triangles of a
/// leaf pack per instruction. One template for every record with a pack form (planes,
/// projection), closest hit or any hit, counters compiled in only with Stats::On.
///
/// Contract (as trace() in traverse.h, whose Query, Stats, TraversalCounters and TraceHit it
/// uses): returns true iff some record accepts the ray with t in [ray.t_min, ray.t_max];
/// Query::Closest writes the smallest such t (bit-identical to trace() and to brute force,
/// since each pack lane computes exactly the scalar record's t) with its barycentrics and
/// its binary leaf slot (LeafRecords::tri_ids maps it to the primID); ties between
/// triangles at exactly the same t may resolve differently from trace(). Query::Any writes
/// some accepted hit. `counters.tri_tests` counts pack lanes tested, padding included.
///
/// Box test: the slab test of traverse.h, lane for lane the same operations and the same
/// far-distance widening detail::slab_far_scale = 1 + 2 higham_gamma(3), so it accepts
/// exactly the boxes the binary test accepts (Ize 2013, "Robust BVH Ray Traversal", JCGT 2(2), sec. 3; pbrt-v4
/// sec. 6.8.2): each slab distance carries three roundings (reciprocal, difference,
/// product) — tests/unit/simd/wide_bvh_simd_test.cpp, GrazingRays*. A NaN slab distance
/// (origin on a slab plane with a zero direction component) keeps the running entry/exit,
/// because MAXPS/MINPS return the accumulator operand for a NaN candidate.
/// Order: the children hit are pushed sorted by entry distance, nearest on top; a popped
/// entry farther than the current t_max is skipped.
/// NaN/Inf: a ray with a non-finite origin or direction component misses (checked once);
/// a NaN t_min or t_max rejects every box or every lane through the ordered compares.
/// Thread safety: reads only.
#include <immintrin.h>

#include <bit>
#include <cstdint>
#include <limits>

#include "bvh/collapse_wide.h"
#include "bvh/traverse.h"
#include "geom/ray.h"
#include "geom/tri_planes_simd.h"
#include "math/assert.h"
#include "math/error_bounds.h"

namespace tripla {

namespace detail {

/// Slab test of one ray against the W child boxes of `node`: bit i of the result is set iff
/// child i's box meets [t_min, t_max]; `entry[i]` receives its entry distance.
template <int W>
inline unsigned wide_box_test(const WideNode<W>& node, const BoxRay& r,
                              const typename Lanes<W>::F (&o)[3],
                              const typename Lanes<W>::F (&inv_d)[3],
                              typename Lanes<W>::F t_min, float t_max, float* entry) noexcept {
    using L = Lanes<W>;
    using F = typename L::F;
    const float* lo[3] = {node.lo_x, node.lo_y, node.lo_z};
    const float* hi[3] = {node.hi_x, node.hi_y, node.hi_z};
    F t_entry = t_min;
    F t_exit = L::set1(std::numeric_limits<float>::infinity());
    for (int a = 0; a < 3; ++a) {
        // The sign of the direction (from its sign bit) picks the near face for all lanes.
        const F near_plane = L::load(r.negative[a] ? hi[a] : lo[a]);
        const F far_plane = L::load(r.negative[a] ? lo[a] : hi[a]);
        t_entry = L::max_keep(L::mul(L::sub(near_plane, o[a]), inv_d[a]), t_entry);
        t_exit = L::min_keep(L::mul(L::sub(far_plane, o[a]), inv_d[a]), t_exit);
    }
    t_exit = L::min_keep(L::set1(t_max), t_exit);
    L::store(entry, t_entry);
    return L::mask(L::le(t_entry, L::mul(t_exit, L::set1(slab_far_scale))));
}

}  // namespace detail

template <TriangleRecord R, int W, Query Q, Stats S>
bool trace_wide(const WideBvh<W>& bvh, const WideLeaves<R, W>& leaves, const Ray& ray,
                TraceHit& hit, [[maybe_unused]] TraversalCounters& counters) noexcept {
    using L = detail::Lanes<W>;
    using F = typename L::F;
    using Pack = WidePack<R, W>;
    if (bvh.empty()) return false;
    if (!(is_finite(ray.o) && is_finite(ray.d))) return false;
    const detail::BoxRay box_ray = detail::prepare_box_ray(ray);
    const F o[3] = {L::set1(ray.o.x), L::set1(ray.o.y), L::set1(ray.o.z)};
    const F inv_d[3] = {L::set1(box_ray.inv_d.x), L::set1(box_ray.inv_d.y),
                        L::set1(box_ray.inv_d.z)};
    const F t_min = L::set1(ray.t_min);
    const typename Pack::RayPrep prep = Pack::prepare(ray);
    const WideNode<W>* nodes = bvh.nodes.data();
    const Pack* packs = leaves.packs.data();

    struct Entry {
        std::uint32_t child;  ///< node index, or first pack of a leaf
        std::uint32_t packs;  ///< 0 for a node
        float t_entry;
    };
    // A node pops one entry and pushes at most W, and the depth is at most bvh_max_depth.
    constexpr std::uint32_t stack_capacity = (W - 1) * bvh_max_depth + 1;
    Entry stack[stack_capacity];
    std::uint32_t stack_size = 0;
    stack[stack_size++] = Entry{0, 0, ray.t_min};
    float t_max = ray.t_max;
    bool found = false;
    alignas(32) float entry[W];

    while (stack_size != 0) {
        const Entry e = stack[--stack_size];
        // Same widening as the box test, so an entry accepted there is not dropped here.
        if (!(e.t_entry <= t_max * detail::slab_far_scale)) continue;
        if constexpr (S == Stats::On) ++counters.node_visits;
        if (e.packs != 0) {
            for (std::uint32_t p = e.child; p < e.child + e.packs; ++p) {
                if constexpr (S == Stats::On) counters.tri_tests += W;
                TriHit h;
                const int lane = packs[p].intersect(prep, t_max, h);
                if (lane < 0) continue;
                hit = TraceHit{h.t, h.beta, h.gamma,
                               bvh.lane_slots[static_cast<std::size_t>(p) * W +
                                              static_cast<std::size_t>(lane)]};
                if constexpr (Q == Query::Any) return true;
                t_max = h.t;
                found = true;
            }
            continue;
        }
        const WideNode<W>& node = nodes[e.child];
        if constexpr (S == Stats::On) counters.box_tests += W;
        const unsigned mask = detail::wide_box_test<W>(node, box_ray, o, inv_d, t_min, t_max, entry);
        // Insertion sort of the hit children by entry distance, farthest first, so that the
        // nearest ends on top of the stack.
        Entry sorted[W];
        int count = 0;
        for (unsigned m = mask; m != 0; m &= m - 1) {
            const int i = std::countr_zero(m);
            const Entry item{node.child[i], node.packs[i], entry[i]};
            TRIPLA_ASSERT(item.packs != WideNode<W>::empty_slot);  // empty boxes never pass
            int j = count++;
            for (; j > 0 && sorted[j - 1].t_entry < item.t_entry; --j) sorted[j] = sorted[j - 1];
            sorted[j] = item;
        }
        TRIPLA_ASSERT(stack_size + static_cast<std::uint32_t>(count) <= stack_capacity);
        for (int i = 0; i < count; ++i) stack[stack_size++] = sorted[i];
    }
    return found;
}

}  // namespace tripla
