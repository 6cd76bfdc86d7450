#pragma once
/// Traversal of the wide BVH (collapse_wide.h): one ray against the W child boxes of a node
/// per SIMD instruction (AVX for W = 8, SSE for W = 4), and against the W triangles of a
/// leaf pack per instruction. One template for every record with a pack form (PackedRecord:
/// the record's Pack trait; a record stored per pack is tested with the pack ray shifted
/// into the pack's frame, WideLeaves::frame_view), closest hit or any hit, counters compiled
/// in only with Stats::On. Per-pack (local-origin) records: t is the
/// world t (translation invariant), bit-identical to brute force over the same records in
/// the same frames (tests/hard/local_bvh_test.cpp), not to the binary BVH's per-triangle
/// frames.
///
/// Contract (as trace() in traverse.h, whose Query, Stats, TraversalCounters and TraceHit it
/// uses): returns true iff some record accepts the ray with t in [ray.t_min, ray.t_max];
/// Query::Closest writes the smallest such t (bit-identical to trace() and to brute force,
/// since each pack lane computes exactly the scalar record's t) with its barycentrics and
/// its triangle's index (TraceHit::id, from WideLeaves::lane_ids; trace() gives the
/// binary leaf slot instead, which LeafRecords::tri_ids maps to the same index). Ties between
/// triangles at exactly the same t go to the lowest leaf slot (trace_query.h, no_tie_slot;
/// `tie_slot` below it makes a hit at exactly ray.t_max lose to an earlier level), so the
/// packet, group and stream kernels name the same triangle; trace() and brute force may
/// resolve them differently (their own orders). Query::Any writes some accepted hit.
/// `counters.tri_tests` counts pack lanes tested, padding included.
///
/// Box test: the slab test of traverse.h, lane for lane the same operations and the same
/// far-distance widening detail::slab_far_scale = 1 + 2 higham_gamma(3), so it accepts
/// exactly the boxes the binary test accepts (Ize 2013, "Robust BVH Ray Traversal", JCGT 2(2), sec. 3; pbrt-v4
/// sec. 6.8.2): each slab distance carries three roundings (reciprocal, difference,
/// product) — tests/unit/bvh/wide_bvh_simd_test.cpp, GrazingRays*. A NaN slab distance
/// (origin on a slab plane with a zero direction component) keeps the running entry/exit,
/// because MAXPS/MINPS return the accumulator operand for a NaN candidate.
/// Order: the nearest child hit is taken at once (no stack round trip), the others are
/// pushed sorted by entry distance, nearest on top; a popped entry farther than the current
/// t_max is skipped. Near and far box faces come from per-ray byte offsets (WideBoxRay), so
/// the node loop has no branch on the ray's octant.
/// NaN/Inf: a ray with a non-finite origin or direction component misses (checked once);
/// a NaN t_min or t_max rejects every box or every lane through the ordered compares.
/// Thread safety: reads only.
#include <immintrin.h>

#include <bit>
#include <cstddef>
#include <cstdint>
#include <limits>

#include "bvh/collapse_wide.h"
#include "bvh/slab_test.h"
#include "bvh/trace_query.h"
#include "geom/ray.h"
#include "geom/record_concept.h"
#include "geom/simd_lanes.h"
#include "math/assert.h"
#include "math/error_bounds.h"

namespace tripla {

namespace detail {

/// The per-ray part of the wide box test: origin and reciprocal direction broadcast to all
/// lanes, and, per axis, the byte offsets in WideNode of the near and far planes' rows, picked
/// once per ray from the direction's sign bit (a branch-free form of per-octant traversal:
/// the node loop then loads the right rows with no test on the direction).
template <int W>
struct WideBoxRay {
    using F = typename Lanes<W>::F;
    F o[3];
    F inv_d[3];
    std::uint32_t near_offset[3];
    std::uint32_t far_offset[3];

    WideBoxRay() = default;  ///< unset (a traversal state made before its ray is known)
    [[gnu::always_inline]] explicit WideBoxRay(const BoxRay& r) noexcept {
        using L = Lanes<W>;
        constexpr std::uint32_t lo[3] = {offsetof(WideNode<W>, lo_x), offsetof(WideNode<W>, lo_y),
                                         offsetof(WideNode<W>, lo_z)};
        constexpr std::uint32_t hi[3] = {offsetof(WideNode<W>, hi_x), offsetof(WideNode<W>, hi_y),
                                         offsetof(WideNode<W>, hi_z)};
        for (int a = 0; a < 3; ++a) {
            o[a] = L::set1(r.o[a]);
            inv_d[a] = L::set1(r.inv_d[a]);
            near_offset[a] = r.negative[a] ? hi[a] : lo[a];
            far_offset[a] = r.negative[a] ? lo[a] : hi[a];
        }
    }
};

/// Slab test of one ray against the W child boxes of `node`: bit i of the result is set iff
/// child i's box meets [t_min, t_max]; `entry[i]` receives its entry distance. Inlined by
/// force: it is the body of the node loop, and GCC otherwise keeps it out of line.
template <int W>
[[gnu::always_inline]] inline unsigned wide_box_mask(const WideNode<W>& node,
                                                     const WideBoxRay<W>& r,
                                                     typename Lanes<W>::F t_min, float t_max,
                                                     float* entry) noexcept {
    using L = Lanes<W>;
    using F = typename L::F;
    const char* base = reinterpret_cast<const char*>(&node);
    F t_entry = t_min;
    F t_exit = L::set1(std::numeric_limits<float>::infinity());
    for (int a = 0; a < 3; ++a) {
        const F near_plane = L::load(reinterpret_cast<const float*>(base + r.near_offset[a]));
        const F far_plane = L::load(reinterpret_cast<const float*>(base + r.far_offset[a]));
        t_entry = L::max_keep(L::mul(L::sub(near_plane, r.o[a]), r.inv_d[a]), t_entry);
        t_exit = L::min_keep(L::mul(L::sub(far_plane, r.o[a]), r.inv_d[a]), t_exit);
    }
    t_exit = L::min_keep(L::set1(t_max), t_exit);
    L::store(entry, t_entry);
    return L::mask(L::le(t_entry, L::mul(t_exit, L::set1(slab_far_scale))));
}

/// wide_box_mask with the broadcasts given separately (the form the tests call).
template <int W>
inline unsigned wide_box_test(const WideNode<W>& node, const BoxRay& r,
                              const typename Lanes<W>::F (&)[3],
                              const typename Lanes<W>::F (&)[3],
                              typename Lanes<W>::F t_min, float t_max, float* entry) noexcept {
    return wide_box_mask<W>(node, WideBoxRay<W>(r), t_min, t_max, entry);
}

/// An entry of a one-ray walk's stack: a node, or a leaf's packs, with its entry distance.
struct WideStackEntry {
    std::uint32_t child;  ///< node index, or first pack of a leaf
    std::uint32_t packs;  ///< 0 for a node
    float t_entry;
};

/// A node pushes at most W - 1 entries (the nearest child is taken at once), and the depth
/// is at most bvh_max_depth.
template <int W>
inline constexpr std::uint32_t wide_stack_capacity = (W - 1) * bvh_max_depth + 1;

}  // namespace detail

template <PackedRecord R, int W, Query Q, Stats S>
bool trace_wide(const WideBvh<W>& bvh, const WideLeaves<R, W>& leaves, const Ray& ray,
                TraceHit& hit, [[maybe_unused]] TraversalCounters& counters,
                std::uint32_t tie_slot = no_tie_slot) noexcept {
    using L = detail::Lanes<W>;
    using F = typename L::F;
    using Pack = PackOf<R, W>;
    if (bvh.empty()) return false;
    if (!(is_finite(ray.o) && is_finite(ray.d))) return false;
    const detail::WideBoxRay<W> box_ray(detail::prepare_box_ray(ray));
    const F t_min = L::set1(ray.t_min);
    // The pack ray is made once per ray; the leaves' frames shift it into a pack's frame
    // where the record is stored per pack (WideLeaves::frame_view; a no-op otherwise).
    const typename Pack::RayPrep prep = Pack::prepare(ray);
    const auto frames = leaves.frame_view();
    const WideNode<W>* nodes = bvh.nodes.data();
    const Pack* packs = leaves.packs.data();

    using Entry = detail::WideStackEntry;
    constexpr std::uint32_t stack_capacity = detail::wide_stack_capacity<W>;
    Entry stack[stack_capacity];
    std::uint32_t stack_size = 0;
    float t_max = ray.t_max;
    bool found = false;
    // The slot of the current hit (p * W + lane); its triangle is looked up once, on return.
    // Before a hit, the tie rule's start (trace_query.h).
    std::size_t hit_lane = tie_slot;
    const auto answer = [&] {
        hit.id = leaves.lane_ids[hit_lane];
        return true;
    };
    alignas(32) float entry[W];

    // Tests the packs of one leaf; true when an any-hit query is answered.
    const auto leaf = [&](std::uint32_t first, std::uint32_t count) {
        if constexpr (S == Stats::On) ++counters.node_visits;
        for (std::uint32_t p = first; p < first + count; ++p) {
            if constexpr (S == Stats::On) counters.tri_tests += W;
            TriHit h;
            const int lane = packs[p].intersect(frames.enter(prep, p), t_max, h);
            if (lane < 0) continue;
            const std::size_t slot = static_cast<std::size_t>(p) * W + static_cast<std::size_t>(lane);
            // The pack test accepts t <= t_max; at exactly t_max the lower slot keeps the hit,
            // so a tie does not depend on which leaf came first (trace_query.h).
            if (Q == Query::Closest && !(h.t < t_max) && slot >= hit_lane) continue;
            hit.t = h.t;
            hit.beta = h.beta;
            hit.gamma = h.gamma;
            hit_lane = slot;
            if constexpr (Q == Query::Any) return true;
            t_max = h.t;
            found = true;
        }
        return false;
    };

    // Nearest child first: the nearest hit child is taken at once (a leaf is tested, a node
    // becomes the current node), the others wait on the stack, sorted so that the nearer is
    // on top, each with its entry distance so that it is skipped once a closer hit is known
    // (compared with the box test's widening, so an entry accepted there is not dropped here).
    std::uint32_t current = 0;
    for (;;) {
        const WideNode<W>& node = nodes[current];
        if constexpr (S == Stats::On) {
            ++counters.node_visits;
            counters.box_tests += W;
        }
        const unsigned mask = detail::wide_box_mask<W>(node, box_ray, t_min, t_max, entry);
        // `next` is the child to visit now: the nearest hit child, else the top of the stack.
        Entry next{0, 0, 0.0f};
        bool have_next = mask != 0;
        if (mask != 0) {
            int i = std::countr_zero(mask);
            next = Entry{node.child[i], node.packs[i], entry[i]};
            TRIPLA_ASSERT(next.packs != WideNode<W>::empty_slot);  // empty boxes never pass
            if ((mask & (mask - 1)) != 0 && Q == Query::Any) {
                // Any hit: the order does not change the answer, only how soon it is found;
                // the lowest child is taken at once and the others are pushed unsorted.
                for (unsigned m = mask & (mask - 1); m != 0; m &= m - 1) {
                    i = std::countr_zero(m);
                    TRIPLA_ASSERT(node.packs[i] != WideNode<W>::empty_slot);
                    stack[stack_size++] = Entry{node.child[i], node.packs[i], entry[i]};
                }
                TRIPLA_ASSERT(stack_size <= stack_capacity);
            } else if (std::popcount(mask) == 2) {
                // Two hit children: the nearer is taken, the farther pushed, in the order the
                // insertion sort below gives (on equal entries the higher lane first).
                // (& (W - 1) changes nothing, W being a power of two; it shows GCC's
                // -Warray-bounds that j < W.)
                const int j = std::countr_zero(mask & (mask - 1)) & (W - 1);
                const Entry other{node.child[j], node.packs[j], entry[j]};
                TRIPLA_ASSERT(other.packs != WideNode<W>::empty_slot);
                if (next.t_entry < other.t_entry) {
                    stack[stack_size++] = other;
                } else {
                    stack[stack_size++] = next;
                    next = other;
                }
            } else if ((mask & (mask - 1)) != 0) {
                // Insertion sort of the hit children by entry distance, farthest first.
                Entry sorted[W];
                int count = 0;
                for (unsigned m = mask; m != 0; m &= m - 1) {
                    i = std::countr_zero(m);
                    const Entry item{node.child[i], node.packs[i], entry[i]};
                    TRIPLA_ASSERT(item.packs != WideNode<W>::empty_slot);
                    int j = count++;
                    for (; j > 0 && sorted[j - 1].t_entry < item.t_entry; --j) sorted[j] = sorted[j - 1];
                    sorted[j] = item;
                }
                TRIPLA_ASSERT(stack_size + static_cast<std::uint32_t>(count) - 1 <= stack_capacity);
                for (int k = 0; k < count - 1; ++k) stack[stack_size++] = sorted[k];
                next = sorted[count - 1];
            }
        }
        // One place tests leaves (so the leaf code is inlined once; with a second call site
        // GCC kept it out of line, a call per leaf that cost local-origin records 8 % on
        // primary rays, tools/bench_rays on elephant.glb): leaves are tested until a node
        // is next.
        for (;;) {
            if (!have_next) {
                if (stack_size == 0) return found && answer();
                next = stack[--stack_size];
                if (!(next.t_entry <= t_max * detail::slab_far_scale)) continue;
            }
            have_next = false;
            if (next.packs == 0) break;
            if (leaf(next.child, next.packs)) return answer();
        }
        current = next.child;
    }
}

}  // namespace tripla
