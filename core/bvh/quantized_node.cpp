#include "bvh/quantized_node.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace tripla {

namespace {

/// The decode the traversal runs (traverse_wide.h, quantized box rows): one correctly
/// rounded fma, the same value as _mm256_fmadd_ps lane for lane.
float decode(std::uint8_t q, float scale, float origin) noexcept {
    return std::fma(static_cast<float>(q), scale, origin);
}

/// The smallest power of two s with 255 s >= extent (extent >= 0, finite), so that the grid
/// 0 .. 255 spans the node's box on that axis. A zero extent gets the smallest normal float.
float grid_scale(double extent) noexcept {
    if (!(extent > 0.0)) return std::numeric_limits<float>::min();
    int e = 0;
    (void)std::frexp(extent / 255.0, &e);  // extent / 255 = m 2^e, m in [0.5, 1)
    double s = std::ldexp(1.0, e);        // s >= extent / 255
    if (s / 2.0 * 255.0 >= extent) s /= 2.0;
    return static_cast<float>(std::max(s, static_cast<double>(std::numeric_limits<float>::min())));
}

/// The largest byte whose decoded plane is <= lo.
std::uint8_t quantize_down(float lo, float scale, float origin) noexcept {
    const double q = std::floor((static_cast<double>(lo) - static_cast<double>(origin)) / static_cast<double>(scale));
    int k = static_cast<int>(std::clamp(q, 0.0, 255.0));
    while (k > 0 && decode(static_cast<std::uint8_t>(k), scale, origin) > lo) --k;
    return static_cast<std::uint8_t>(k);
}

/// The smallest byte whose decoded plane is >= hi (255 decodes to >= the node's hi: rounding
/// is monotone and origin + 255 scale >= hi exactly).
std::uint8_t quantize_up(float hi, float scale, float origin) noexcept {
    const double q = std::ceil((static_cast<double>(hi) - static_cast<double>(origin)) / static_cast<double>(scale));
    int k = static_cast<int>(std::clamp(q, 0.0, 255.0));
    while (k < 255 && decode(static_cast<std::uint8_t>(k), scale, origin) < hi) ++k;
    return static_cast<std::uint8_t>(k);
}

QuantizedNode8 quantize(const WideNode<8>& n) {
    QuantizedNode8 q{};
    float lo[3] = {INFINITY, INFINITY, INFINITY}, hi[3] = {-INFINITY, -INFINITY, -INFINITY};
    const float* lo_rows[3] = {n.lo_x, n.lo_y, n.lo_z};
    const float* hi_rows[3] = {n.hi_x, n.hi_y, n.hi_z};
    for (int i = 0; i < 8; ++i) {
        if (n.packs[i] == WideNode<8>::empty_slot) continue;
        q.valid = static_cast<std::uint8_t>(q.valid | (1u << i));
        for (int a = 0; a < 3; ++a) {
            lo[a] = std::min(lo[a], lo_rows[a][i]);
            hi[a] = std::max(hi[a], hi_rows[a][i]);
        }
    }
    std::uint8_t* q_lo[3] = {q.q_lo_x, q.q_lo_y, q.q_lo_z};
    std::uint8_t* q_hi[3] = {q.q_hi_x, q.q_hi_y, q.q_hi_z};
    for (int a = 0; a < 3; ++a) {
        if (q.valid == 0) {
            q.origin[a] = 0.0f;
            q.scale[a] = 1.0f;
            continue;
        }
        q.origin[a] = lo[a];
        q.scale[a] = grid_scale(static_cast<double>(hi[a]) - static_cast<double>(lo[a]));
    }
    for (int i = 0; i < 8; ++i) {
        q.child[i] = n.child[i];
        if (n.packs[i] == WideNode<8>::empty_slot) {
            q.packs[i] = static_cast<std::uint8_t>(QuantizedNode8::empty_slot);
            continue;  // its bytes stay 0; `valid` excludes it
        }
        if (n.packs[i] >= QuantizedNode8::empty_slot)
            throw std::length_error("quantize_nodes: a leaf of 255 packs or more");
        q.packs[i] = static_cast<std::uint8_t>(n.packs[i]);
        for (int a = 0; a < 3; ++a) {
            q_lo[a][i] = quantize_down(lo_rows[a][i], q.scale[a], q.origin[a]);
            q_hi[a][i] = quantize_up(hi_rows[a][i], q.scale[a], q.origin[a]);
        }
    }
    return q;
}

}  // namespace

CacheAlignedVector<QuantizedNode8> quantize_nodes(const WideBvh<8>& wide) {
    CacheAlignedVector<QuantizedNode8> out(wide.nodes.size());
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, out.size(), 1024),
                      [&](const tbb::blocked_range<std::size_t>& r) {
                          for (std::size_t k = r.begin(); k < r.end(); ++k) out[k] = quantize(wide.nodes[k]);
                      });
    return out;
}

void decoded_box(const QuantizedNode8& node, int i, float lo[3], float hi[3]) noexcept {
    const std::uint8_t* q_lo[3] = {node.q_lo_x, node.q_lo_y, node.q_lo_z};
    const std::uint8_t* q_hi[3] = {node.q_hi_x, node.q_hi_y, node.q_hi_z};
    for (int a = 0; a < 3; ++a) {
        lo[a] = decode(q_lo[a][i], node.scale[a], node.origin[a]);
        hi[a] = decode(q_hi[a][i], node.scale[a], node.origin[a]);
    }
}

}  // namespace tripla
