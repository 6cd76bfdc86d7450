#pragma once
/// Quantised 8-wide nodes: the child boxes of a WideNode<8> stored as bytes on a grid of the
/// node's own box (Ylitie, Karras & Laine 2017, "Efficient Incoherent Ray Traversal on GPUs
/// Through Compressed Wide BVHs", sec. 3.1: a per-node origin and power-of-two scale per
/// axis, one byte per child plane), so that a node is 128 bytes, 2 cache lines, instead of
/// 256. Its purpose is the memory traffic of incoherent rays on large trees, where the
/// traversal waits on node and pack loads (tools/bench_rays/README.md, "Locality of the
/// packs"); the bench's `--bvh wide8q` measures it against wide8 in the same run.
///
/// Decoding a plane is one fused multiply-add, fma(q, scale, origin), and the byte q of each
/// plane is chosen at the build so that the decoded box contains the float box it stands
/// for: lo rounded down, hi up, checked with the very fma the traversal executes (one
/// correctly rounded operation, so the scalar check and the SIMD decode agree bit for bit).
/// The traversal then runs the slab test of slab_test.h on the decoded box unchanged, so
/// its robustness argument (Ize 2013) carries over: every box the exact ray meets is
/// accepted. Only the visits and the order of equal-distance children may differ from the
/// float tree; the closest t is the same (tests/unit/bvh/quantized_node_test.cpp).
///
/// Layout (byte offsets):
///   0: origin x, y, z (float)         12: scale x, y, z (float, powers of two)
///   24: q_lo_x, q_lo_y, q_lo_z, q_hi_x, q_hi_y, q_hi_z (8 bytes each)
///   72: child (8 x uint32, as WideNode)  104: packs (8 bytes: 0 inner, k > 0 a leaf of k
///   packs, `empty_slot` none)  112: valid (bit i: slot i holds a child)
#include <cstddef>
#include <cstdint>
#include <vector>

#include "bvh/cache_aligned.h"
#include "bvh/collapse_wide.h"

namespace tripla {

struct alignas(64) QuantizedNode8 {
    static constexpr std::uint32_t empty_slot = 0xFFu;
    float origin[3];
    float scale[3];
    std::uint8_t q_lo_x[8], q_lo_y[8], q_lo_z[8];
    std::uint8_t q_hi_x[8], q_hi_y[8], q_hi_z[8];
    std::uint32_t child[8];
    std::uint8_t packs[8];
    std::uint8_t valid;
};
static_assert(sizeof(QuantizedNode8) == 128);
static_assert(offsetof(QuantizedNode8, q_lo_x) == 24 && offsetof(QuantizedNode8, child) == 72 &&
              offsetof(QuantizedNode8, packs) == 104);

/// The nodes of `wide` quantised, in the same order (child indices unchanged), so that the
/// quantised tree shares WideBvh<8>::lane_slots and the leaves of every record. Throws
/// std::length_error if a leaf has 255 packs or more (a byte holds the count).
CacheAlignedVector<QuantizedNode8> quantize_nodes(const WideBvh<8>& wide);

/// Child i's decoded box, as the traversal computes it.
void decoded_box(const QuantizedNode8& node, int i, float lo[3], float hi[3]) noexcept;

}  // namespace tripla
