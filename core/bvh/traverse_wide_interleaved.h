#pragma once
/// Interleaved traversal of the wide BVH: K rays in flight on one thread, each advanced by
/// one node or one leaf at a time in turn, with the next node or pack of each ray prefetched
/// when its step ends. A ray's next load then arrives while the other K - 1 rays compute,
/// so the misses of incoherent rays on a tree larger than the cache overlap instead of
/// stalling one by one (the idea of "asynchronous memory access chaining", Kocberber et
/// al. 2015, PVLDB 9(4), applied to BVH traversal). Per ray it is trace_wide's algorithm
/// (traverse_wide.h): the same box test, the same nearest-first order, the same pack tests
/// and the same stack culling, so it returns the same hits; only the order in which the
/// rays' steps run differs.
///
/// Contract: for each i < n, found[i] and hits[i] as trace_wide<R, W, Q> gives for rays[i].
/// Thread safety: reads only; any number of threads may run it on disjoint outputs.
#include <immintrin.h>

#include <bit>
#include <cstddef>
#include <cstdint>

#include "bvh/collapse_wide.h"
#include "bvh/slab_test.h"
#include "bvh/trace_query.h"
#include "bvh/traverse_wide.h"
#include "geom/ray.h"
#include "geom/record_concept.h"

namespace tripla {

template <PackedRecord R, int W, Query Q, int K = 8>
void trace_wide_interleaved(const WideBvh<W>& bvh, const WideLeaves<R, W>& leaves, const Ray* rays,
                            std::size_t n, TraceHit* hits, bool* found) noexcept {
    using L = detail::Lanes<W>;
    using F = typename L::F;
    using Pack = PackOf<R, W>;
    struct Entry {
        std::uint32_t child;  ///< node index, or first pack of a leaf
        std::uint32_t packs;  ///< 0 for a node
        float t_entry;
    };
    constexpr std::uint32_t stack_capacity = (W - 1) * bvh_max_depth + 1;
    struct Slot {
        detail::WideBoxRay<W> box_ray;
        typename Pack::RayPrep prep;
        F t_min;
        float t_max;
        bool found;
        bool active;
        std::size_t ray;
        TraceHit hit;
        Entry next;  ///< what the slot's next step visits
        std::uint32_t stack_size;
        Entry stack[stack_capacity];
    };
    for (std::size_t i = 0; i < n; ++i) found[i] = false;
    if (bvh.empty() || n == 0) return;
    const WideNode<W>* nodes = bvh.nodes.data();
    const Pack* packs = leaves.packs.data();
    const std::uint32_t* lane_slots = bvh.lane_slots.data();
    const auto frames = leaves.frame_view();

    const auto prefetch = [&](const Entry& e) {
        const char* p = e.packs == 0 ? reinterpret_cast<const char*>(nodes + e.child)
                                     : reinterpret_cast<const char*>(packs + e.child);
        const std::size_t bytes = e.packs == 0 ? sizeof(WideNode<W>) : e.packs * sizeof(Pack);
        for (std::size_t b = 0; b < bytes; b += 64) _mm_prefetch(p + b, _MM_HINT_T0);
    };

    Slot slots[K];
    std::size_t next_ray = 0;
    int active = 0;
    // Loads the next ray whose traversal can start into slot s, or leaves s inactive.
    const auto start = [&](Slot& s) {
        s.active = false;
        while (next_ray < n) {
            const std::size_t i = next_ray++;
            const Ray& ray = rays[i];
            if (!(is_finite(ray.o) && is_finite(ray.d))) continue;
            s.box_ray = detail::WideBoxRay<W>(detail::prepare_box_ray(ray));
            s.prep = Pack::prepare(ray);
            s.t_min = L::set1(ray.t_min);
            s.t_max = ray.t_max;
            s.found = false;
            s.active = true;
            s.ray = i;
            s.next = Entry{0, 0, 0.0f};
            s.stack_size = 0;
            ++active;
            return;
        }
    };
    for (Slot& s : slots) start(s);

    alignas(32) float entry[W];
    while (active > 0) {
        for (Slot& s : slots) {
            if (!s.active) continue;
            bool have_next = false;
            bool done = false;
            const Entry visit = s.next;
            if (visit.packs == 0) {
                const WideNode<W>& node = nodes[visit.child];
                const unsigned mask = detail::wide_box_mask<W>(node, s.box_ray, s.t_min, s.t_max, entry);
                if (mask != 0) {
                    have_next = true;
                    int i = std::countr_zero(mask);
                    Entry next{node.child[i], node.packs[i], entry[i]};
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
                    s.next = next;
                }
            } else {
                for (std::uint32_t p = visit.child; p < visit.child + visit.packs; ++p) {
                    TriHit h;
                    const int lane = packs[p].intersect(frames.enter(s.prep, p), s.t_max, h);
                    if (lane < 0) continue;
                    s.hit = TraceHit{h.t, h.beta, h.gamma,
                                     lane_slots[static_cast<std::size_t>(p) * W + static_cast<std::size_t>(lane)]};
                    s.t_max = h.t;
                    s.found = true;
                    if constexpr (Q == Query::Any) {
                        done = true;
                        break;
                    }
                }
            }
            if (!done && !have_next) {
                while (s.stack_size > 0) {
                    const Entry e = s.stack[--s.stack_size];
                    if (e.t_entry <= s.t_max * detail::slab_far_scale) {
                        s.next = e;
                        have_next = true;
                        break;
                    }
                }
                done = !have_next;
            }
            if (done) {
                found[s.ray] = s.found;
                if (s.found) hits[s.ray] = s.hit;
                --active;
                start(s);
                if (s.active) prefetch(s.next);
            } else {
                prefetch(s.next);
            }
        }
    }
}

}  // namespace tripla
