#pragma once
/// Ray-group traversal of the 8-wide BVH: up to G rays (G = 8 ... 64) walk the tree together
/// as one set of ray ids, filtered at every node: each ray still in the set tests the node's
/// eight boxes with the one-ray 8-wide box test, and each hit child receives the ids of the
/// rays that hit it (the per-node stream filtering of Barringer & Akenine-Moller 2014,
/// "Dynamic Ray Stream Traversal", ACM TOG 33(4), sec. 3, with the stream a bit set of at
/// most 64 rays and the order shared by the group). A leaf pack is fetched once and tested
/// by each of its rays with the one-ray pack test (8 triangles per instruction). What the
/// rays share is the memory traffic: a node or pack is read once for all rays that reach it,
/// so one ray's cache miss serves the others, and the box and triangle tests stay the
/// one-ray SIMD forms (8 boxes or 8 triangles per op), which a packet's per-child loop
/// (traverse_packet.h: 8 rays per op but one box per op) is not.
///
/// Order: the hit children are sorted by the smallest entry distance over their rays
/// (nearest taken at once, the others pushed farthest first); any hit pushes unsorted. On a
/// pop, a ray leaves the child's set when that smallest entry is beyond its own t_max (with
/// the box test's widening): conservative, since its own entry is no smaller.
///
/// Result contract: ray by ray that of trace_wide (traverse_wide.h): the box test is
/// wide_box_mask itself, with the ray's own t_min and current t_max, and the pack test the
/// same call, so for closest hit the same hit/miss and bit-identical t, beta, gamma and
/// triangle id, ties at exactly the same t included (the lowest leaf slot, trace_query.h,
/// whatever the group's visiting order). Any hit: the same hit/miss. A ray with a non-finite
/// origin or direction component never joins the group (it misses, as in trace_wide).
/// Thread safety: reads only.
#include <immintrin.h>

#include <algorithm>
#include <bit>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <new>
#include <type_traits>

#include "bvh/collapse_wide.h"
#include "bvh/ray_set_stack.h"
#include "bvh/slab_test.h"
#include "bvh/trace_query.h"
#include "bvh/traverse_packet.h"
#include "bvh/traverse_wide.h"
#include "geom/ray.h"
#include "geom/record_concept.h"
#include "geom/simd_lanes.h"
#include "math/assert.h"

namespace tripla {

/// The ray-id set of a group of G rays.
template <int G>
using GroupMask = std::conditional_t<(G <= 32), std::uint32_t, std::uint64_t>;

/// Traces rays[0..count) (count <= G) as one group. Returns the set of rays that hit (bit j
/// for rays[j]); hits[j] is written for those (closest: t, beta, gamma, id; any hit: some
/// accepted hit's t and id, beta and gamma unspecified).
template <PackedRecord R, Query Q, Stats S, int G>
GroupMask<G> trace_group(const WideBvh<8>& bvh, const WideLeaves<R, 8>& leaves, const Ray* rays, unsigned count,
                         TraceHit* hits, [[maybe_unused]] TraversalCounters& counters) noexcept {
    static_assert(G >= 1 && G <= 64);
    using Mask = GroupMask<G>;
    using L = detail::Lanes<8>;
    using F = L::F;
    using Pack = PackOf<R, 8>;
    TRIPLA_ASSERT(count <= static_cast<unsigned>(G));
    if (bvh.empty()) return 0;
    const auto bit = [](int j) { return Mask{1} << j; };

    // Per ray: the box ray (broadcasts and near/far offsets, made once as in trace_wide),
    // t_min, and the current t_max (the closest hit so far).
    // (Raw slots, constructed only for the rays that join: WideBoxRay has no default.)
    using BoxRay8 = detail::WideBoxRay<8>;
    struct alignas(BoxRay8) BoxSlot {
        unsigned char bytes[sizeof(BoxRay8)];
    };
    BoxSlot box_slots[G];
    const auto box = [&](int j) -> const BoxRay8& {
        return *std::launder(reinterpret_cast<const BoxRay8*>(box_slots[j].bytes));
    };
    float t_min[G], t_max[G];
    std::uint32_t hit_lane[G];
    Mask live = 0;
    for (unsigned j = 0; j < count; ++j) {
        const Ray& r = rays[j];
        if (!(is_finite(r.o) && is_finite(r.d))) continue;
        new (box_slots[j].bytes) BoxRay8(detail::prepare_box_ray(r));
        t_min[j] = r.t_min;
        t_max[j] = r.t_max;
        hit_lane[j] = no_tie_slot;
        live |= bit(static_cast<int>(j));
    }
    if (live == 0) return 0;
    Mask found = 0;

    const WideNode<8>* nodes = bvh.nodes.data();
    const Pack* packs = leaves.packs.data();
    const auto frames = leaves.frame_view();

    // Tests the packs of one leaf for the rays of `active`, pack outside so that each pack
    // is read once for all of them.
    const auto leaf = [&](std::uint32_t first, std::uint32_t pack_count, Mask active) {
        if constexpr (S == Stats::On) ++counters.node_visits;
        for (std::uint32_t p = first; p < first + pack_count; ++p) {
            if constexpr (S == Stats::On) counters.tri_tests += 8u * static_cast<unsigned>(std::popcount(active));
            for (Mask m = active; m != 0; m &= m - 1) {
                const int j = std::countr_zero(m);
                TriHit h;
                const int lane = packs[p].intersect(frames.enter(Pack::prepare(rays[j]), p), t_max[j], h);
                if (lane < 0) continue;
                const std::uint32_t slot = p * 8u + static_cast<std::uint32_t>(lane);
                // At exactly t_max the lower slot keeps the hit (as trace_wide).
                if (Q == Query::Closest && !(h.t < t_max[j]) && slot >= hit_lane[j]) continue;
                hits[j].t = h.t;
                hits[j].beta = h.beta;
                hits[j].gamma = h.gamma;
                hit_lane[j] = slot;
                found |= bit(j);
                if constexpr (Q == Query::Any) {
                    active &= ~bit(j);
                    live &= ~bit(j);
                } else {
                    t_max[j] = h.t;
                }
            }
            if (Q == Query::Any && active == 0) return;
        }
    };

    struct Entry {
        std::uint32_t child;  ///< node index, or first pack of a leaf
        std::uint32_t packs;  ///< 0 for a node
        float t_entry;        ///< the smallest entry distance over `rays`
        Mask rays;
    };
    detail::RaySetStack<Entry> stack;
    // A popped entry keeps its rays still live whose hit is not nearer than its smallest entry
    // (the box test's widening).
    const auto keep = [&](const Entry& e) {
        Mask kept = e.rays & live;
        if constexpr (Q == Query::Closest) {
            for (Mask m = kept; m != 0; m &= m - 1) {
                const int j = std::countr_zero(m);
                if (!(e.t_entry <= t_max[j] * detail::slab_far_scale)) kept &= ~bit(j);
            }
        }
        return kept;
    };
    const float inf = std::numeric_limits<float>::infinity();

    std::uint32_t current = 0;
    Mask current_rays = live;
    for (;;) {
        const WideNode<8>& node = nodes[current];
        if constexpr (S == Stats::On) {
            ++counters.node_visits;
            counters.box_tests += 8u * static_cast<unsigned>(std::popcount(current_rays));
        }
        // Each ray's one-ray box test; the children's ray sets and smallest entries.
        Mask child_rays[8] = {};
        F nearest = L::set1(inf);
        unsigned any_child = 0;
        for (Mask m = current_rays; m != 0; m &= m - 1) {
            const int j = std::countr_zero(m);
            alignas(32) float entry[8];
            const unsigned mask = detail::wide_box_mask<8>(node, box(j), L::set1(t_min[j]), t_max[j], entry);
            if (mask == 0) continue;
            any_child |= mask;
            nearest = _mm256_min_ps(nearest, _mm256_blendv_ps(L::set1(inf), L::load(entry),
                                                              detail::lanes_of_bits(mask)));
            for (unsigned c = mask; c != 0; c &= c - 1) child_rays[std::countr_zero(c)] |= bit(j);
        }
        alignas(32) float near_entry[8];
        L::store(near_entry, nearest);
        Entry hit[8];
        int n = 0;
        for (unsigned c = any_child; c != 0; c &= c - 1) {
            const int i = std::countr_zero(c);
            hit[n++] = Entry{node.child[i], node.packs[i], near_entry[i], child_rays[i]};
        }
        Entry next{};
        const bool have_next = stack.template take_nearest<Q>(hit, n, [&](int k) { return hit[k].t_entry; }, next);
        if (!stack.template next_node<Q>(next, have_next, keep, leaf, live)) break;
        current = next.child;
        current_rays = next.rays;
    }
    for (Mask m = found; m != 0; m &= m - 1) {
        const int j = std::countr_zero(m);
        hits[j].id = leaves.lane_ids[hit_lane[j]];
    }
    return found;
}

}  // namespace tripla
