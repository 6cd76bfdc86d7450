#pragma once
/// Interleaved one-ray traversal of the 8-wide BVH: K rays of a stream walk the tree at the
/// same time, each exactly as trace_wide (traverse_wide.h) walks it — the same box test, the
/// same child order, the same stack, the same leaf tests and tie rule — but one visit (a
/// node's box test or a leaf's pack tests) at a time, in round robin. When a ray has chosen
/// what it visits next, that node or leaf is prefetched and the next ray takes its turn, so
/// the cache misses of K incoherent rays overlap instead of following one another: the
/// software form of the latency hiding a GPU gets from its warps, for pointer-chasing loops
/// (Kocberber, Falsafi & Grot 2015, "Asynchronous Memory Access Chaining", PVLDB 9(4),
/// sec. 3: each lookup a state machine that issues a prefetch and yields). A ray that
/// finishes hands its slot to the stream's next ray.
///
/// Contract: ray by ray that of trace_wide: the same hit/miss and, for closest hit,
/// bit-identical t, beta, gamma and triangle id, ties at exactly equal t included (the
/// visits of each ray are trace_wide's, in its order); any hit: the same hit/miss. A miss
/// writes TraceHit{}. A non-finite origin or direction misses without taking a slot.
/// tests/unit/bvh/stream_traversal_test.cpp (through trace_stream's interleave kernels).
/// Thread safety: reads only.
#include <immintrin.h>

#include <bit>
#include <cstddef>
#include <cstdint>

#include "bvh/collapse_wide.h"
#include "bvh/trace_query.h"
#include "bvh/traverse_wide.h"
#include "geom/ray.h"
#include "math/assert.h"

namespace tripla {

namespace detail {

/// Prefetches `bytes` from `p` into L1, one hint per 64-byte line.
[[gnu::always_inline]] inline void prefetch_lines(const void* p, std::size_t bytes) noexcept {
    const char* c = static_cast<const char*>(p);
    for (std::size_t o = 0; o < bytes; o += 64) _mm_prefetch(c + o, _MM_HINT_T0);
}

}  // namespace detail

/// Traces rays[0..n) with K rays interleaved: found_flags[i] = 1 and hits[i] the hit, or 0
/// and TraceHit{}.
template <PackedRecord R, Query Q, int K>
void trace_interleaved(const WideBvh<8>& bvh, const WideLeaves<R, 8>& leaves, const Ray* rays, std::size_t n,
                       TraceHit* hits, std::uint8_t* found_flags) noexcept {
    constexpr int W = 8;
    using L = detail::Lanes<W>;
    using F = typename L::F;
    using Pack = PackOf<R, W>;
    static_assert(K >= 1);
    if (bvh.empty()) {
        for (std::size_t i = 0; i < n; ++i) {
            hits[i] = TraceHit{};
            found_flags[i] = 0;
        }
        return;
    }
    const auto frames = leaves.frame_view();
    const WideNode<W>* nodes = bvh.nodes.data();
    const Pack* packs = leaves.packs.data();

    using Entry = detail::WideStackEntry;
    constexpr std::uint32_t stack_capacity = detail::wide_stack_capacity<W>;
    // One ray's traversal state: what trace_wide keeps in its locals.
    struct Slot {
        detail::WideBoxRay<W> box_ray;
        F t_min;
        typename Pack::RayPrep prep;
        float t_max;
        bool found;
        std::size_t hit_lane;
        std::size_t ray;
        Entry next;  ///< the node or leaf this ray visits on its next turn (prefetched)
        TraceHit hit;
        std::uint32_t stack_size;
        Entry stack[stack_capacity];
    };
    Slot slots[K];

    // Forced inline: GCC's pure-function analysis counts a prefetch as no side effect, so an
    // out-of-line helper that only prefetches is a call it deletes as dead.
    const auto prefetch = [&](const Entry& e) __attribute__((always_inline)) {
        if (e.packs == 0) {
            detail::prefetch_lines(nodes + e.child, sizeof(WideNode<W>));
        } else {
            // The first two packs of a leaf (most leaves have one or two).
            const std::size_t count = e.packs < 2 ? e.packs : 2;
            detail::prefetch_lines(packs + e.child, count * sizeof(Pack));
        }
    };

    // Gives slot s the stream's next ray that needs a traversal; false when none is left.
    std::size_t next_ray = 0;
    const auto start = [&](Slot& s) {
        while (next_ray < n) {
            const std::size_t i = next_ray++;
            const Ray& ray = rays[i];
            if (!(is_finite(ray.o) && is_finite(ray.d))) {
                hits[i] = TraceHit{};
                found_flags[i] = 0;
                continue;
            }
            s.box_ray = detail::WideBoxRay<W>(detail::prepare_box_ray(ray));
            s.t_min = L::set1(ray.t_min);
            s.prep = Pack::prepare(ray);
            s.t_max = ray.t_max;
            s.found = false;
            s.hit_lane = no_tie_slot;
            s.ray = i;
            s.next = Entry{0, 0, 0.0f};  // the root, visited without the pop test
            s.stack_size = 0;
            return true;
        }
        return false;
    };
    const auto finish = [&](Slot& s) {
        if (s.found) {
            s.hit.id = leaves.lane_ids[s.hit_lane];
            hits[s.ray] = s.hit;
        } else {
            hits[s.ray] = TraceHit{};
        }
        found_flags[s.ray] = s.found ? 1 : 0;
    };

    // trace_wide's leaf test; true when an any-hit query is answered.
    const auto leaf = [&](Slot& s, std::uint32_t first, std::uint32_t count) {
        for (std::uint32_t p = first; p < first + count; ++p) {
            TriHit h;
            const int lane = packs[p].intersect(frames.enter(s.prep, p), s.t_max, h);
            if (lane < 0) continue;
            const std::size_t slot = static_cast<std::size_t>(p) * W + static_cast<std::size_t>(lane);
            if (Q == Query::Closest && !(h.t < s.t_max) && slot >= s.hit_lane) continue;
            s.hit.t = h.t;
            s.hit.beta = h.beta;
            s.hit.gamma = h.gamma;
            s.hit_lane = slot;
            s.found = true;
            if constexpr (Q == Query::Any) return true;
            s.t_max = h.t;
        }
        return false;
    };

    // One visit of slot s: its `next` node or leaf; then picks what it visits after, as
    // trace_wide does. False when the ray is done.
    alignas(32) float entry[W];
    const auto visit = [&](Slot& s) __attribute__((always_inline)) {
        Entry next{0, 0, 0.0f};
        bool have_next = false;
        if (s.next.packs == 0) {
            const WideNode<W>& node = nodes[s.next.child];
            const unsigned mask = detail::wide_box_mask<W>(node, s.box_ray, s.t_min, s.t_max, entry);
            have_next = mask != 0;
            if (mask != 0) {
                int i = std::countr_zero(mask);
                next = Entry{node.child[i], node.packs[i], entry[i]};
                if ((mask & (mask - 1)) != 0 && Q == Query::Any) {
                    for (unsigned m = mask & (mask - 1); m != 0; m &= m - 1) {
                        i = std::countr_zero(m);
                        s.stack[s.stack_size++] = Entry{node.child[i], node.packs[i], entry[i]};
                    }
                } else if (std::popcount(mask) == 2) {
                    const int j = std::countr_zero(mask & (mask - 1)) & (W - 1);
                    const Entry other{node.child[j], node.packs[j], entry[j]};
                    if (next.t_entry < other.t_entry) {
                        s.stack[s.stack_size++] = other;
                    } else {
                        s.stack[s.stack_size++] = next;
                        next = other;
                    }
                } else if ((mask & (mask - 1)) != 0) {
                    Entry sorted[W];
                    int count = 0;
                    for (unsigned m = mask; m != 0; m &= m - 1) {
                        i = std::countr_zero(m);
                        const Entry item{node.child[i], node.packs[i], entry[i]};
                        int j = count++;
                        for (; j > 0 && sorted[j - 1].t_entry < item.t_entry; --j) sorted[j] = sorted[j - 1];
                        sorted[j] = item;
                    }
                    for (int k = 0; k < count - 1; ++k) s.stack[s.stack_size++] = sorted[k];
                    next = sorted[count - 1];
                }
                TRIPLA_ASSERT(s.stack_size <= stack_capacity);
            }
        } else if (leaf(s, s.next.child, s.next.packs)) {
            return false;
        }
        while (!have_next) {
            if (s.stack_size == 0) return false;
            next = s.stack[--s.stack_size];
            have_next = next.t_entry <= s.t_max * detail::slab_far_scale;
        }
        s.next = next;
        prefetch(next);
        return true;
    };

    int live = 0;
    while (live < K && start(slots[live])) ++live;
    while (live > 0) {
        for (int k = 0; k < live;) {
            Slot& s = slots[k];
            if (visit(s)) {
                ++k;
                continue;
            }
            finish(s);
            if (start(s)) {
                prefetch(s.next);
                ++k;
                continue;
            }
            // The stream is exhausted: the last live slot takes this one's place (its ray
            // keeps its state; only the order of turns changes, not a ray's visits).
            --live;
            if (k != live) slots[k] = slots[live];
        }
    }
}

}  // namespace tripla
