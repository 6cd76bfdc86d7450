#include "render/light_bvh.h"

#include <algorithm>
#include <array>
#include <limits>

#include <immintrin.h>

namespace tripla {
namespace {

constexpr int kBuckets = 12;

/// Halves first: lo + hi overflows for boxes near the float range.
Vec3f light_centre(const LightBounds& b) noexcept { return b.box.lo * 0.5f + b.box.hi * 0.5f; }

std::uint32_t ceil_log2(std::uint32_t n) noexcept {
    std::uint32_t k = 0;
    while ((std::uint64_t{1} << k) < n) ++k;
    return k;
}

/// Conty Estevez and Kulla's cost of a set of lights (their eq. 2 without the constant):
/// power x orientation measure x surface area. A box without area (points on a line) uses
/// its squared diagonal, so that sets of point lights still compare by extent.
double split_cost(const LightBounds& b) noexcept {
    double area = static_cast<double>(surface_area(b.box));
    if (!(area > 0.0)) {
        const Vec3f d = diagonal(b.box);
        area = static_cast<double>(dot(d, d));
    }
    return static_cast<double>(b.power) * light_orientation_measure(b) * area;
}

}  // namespace

struct LightBvh::BinaryNode {
    LightBounds bounds;
    std::uint32_t first = 0, second = 0;  ///< children (inner nodes)
    std::uint32_t light = ~0u;            ///< leaves: the light
};

LightBvh::LightBvh(std::span<const LightBounds> lights) {
    trail_.assign(lights.size(), 0);
    in_tree_.assign(lights.size(), false);
    std::vector<std::uint32_t> order;
    for (std::uint32_t i = 0; i < lights.size(); ++i)
        if (lights[i].power > 0.0f && std::isfinite(lights[i].power)) order.push_back(i);
    if (order.empty()) return;
    for (std::uint32_t l : order) in_tree_[l] = true;
    std::vector<BinaryNode> binary;
    binary.reserve(2 * order.size() - 1);
    build_binary(binary, order, 0, static_cast<std::uint32_t>(order.size()), lights, 0);
    if (binary[0].light != ~0u) {
        root_is_leaf_ = true;
        root_light_ = binary[0].light;
        root_leaf_ = LightBoundsQuery::of(binary[0].bounds);
        return;
    }
    collapse(binary, 0, 0, 0);
}

std::uint32_t LightBvh::build_binary(std::vector<BinaryNode>& nodes, std::vector<std::uint32_t>& lights,
                                     std::uint32_t begin, std::uint32_t end, std::span<const LightBounds> bounds,
                                     std::uint32_t depth) {
    const auto node = static_cast<std::uint32_t>(nodes.size());
    nodes.emplace_back();
    if (end - begin == 1) {
        nodes[node].bounds = bounds[lights[begin]];
        nodes[node].light = lights[begin];
        return node;
    }
    LightBounds all;
    Bounds3f centres;
    for (std::uint32_t i = begin; i < end; ++i) {
        all = light_bounds_union(all, bounds[lights[i]]);
        centres = expand(centres, light_centre(bounds[lights[i]]));
    }
    const Vec3f extent = diagonal(centres);
    const auto bucket_of = [&](std::uint32_t l, int axis) {
        const float t = kBuckets * ((light_centre(bounds[l])[axis] - centres.lo[axis]) / extent[axis]);
        return t > 0.0f ? std::min(kBuckets - 1, static_cast<int>(std::min(t, 1e6f))) : 0;  // NaN: bucket 0
    };

    // The cheapest bucket boundary over the three axes (Conty Estevez and Kulla sec. 4.4).
    int best_axis = -1, best_split = 0;
    double best_cost = std::numeric_limits<double>::infinity();
    const bool near_the_depth_limit = depth + ceil_log2(end - begin) >= 63;
    const Vec3f node_extent = diagonal(all.box);
    for (int axis = 0; axis < 3 && !near_the_depth_limit; ++axis) {
        if (!(extent[axis] > 0.0f)) continue;
        std::array<LightBounds, kBuckets> bucket{};
        for (std::uint32_t i = begin; i < end; ++i) {
            const auto k = static_cast<std::size_t>(bucket_of(lights[i], axis));
            bucket[k] = light_bounds_union(bucket[k], bounds[lights[i]]);
        }
        // Kr: a thin box split across its thin side costs more (their eq. 2's regularisation).
        const double kr = static_cast<double>(max_component(node_extent)) /
                          static_cast<double>(std::max(node_extent[axis], 1e-30f));
        // The costs of the buckets at or above each boundary, swept from the top once.
        std::array<double, kBuckets> above_cost{};
        LightBounds above;
        for (int k = kBuckets - 1; k > 0; --k) {
            above = light_bounds_union(above, bucket[static_cast<std::size_t>(k)]);
            above_cost[static_cast<std::size_t>(k)] = above.power > 0.0f ? split_cost(above) : -1.0;
        }
        LightBounds below;
        for (int split = 0; split < kBuckets - 1; ++split) {
            below = light_bounds_union(below, bucket[static_cast<std::size_t>(split)]);
            const double above_split = above_cost[static_cast<std::size_t>(split + 1)];
            if (!(below.power > 0.0f) || above_split < 0.0) continue;
            const double cost = kr * (split_cost(below) + above_split);
            if (cost < best_cost) {
                best_cost = cost;
                best_axis = axis;
                best_split = split;
            }
        }
    }
    std::uint32_t mid = 0;
    if (best_axis >= 0) {
        const auto first_above = std::stable_partition(lights.begin() + begin, lights.begin() + end,
                                                       [&](std::uint32_t l) { return bucket_of(l, best_axis) <= best_split; });
        mid = static_cast<std::uint32_t>(first_above - lights.begin());
    }
    if (best_axis < 0 || mid == begin || mid == end) {
        // No boundary separates the lights (or the depth limit is near): halve by count
        // along the centres' longest axis, ties broken by index, so the tree stays shallow.
        const int axis = max_dimension(extent);
        mid = begin + (end - begin) / 2;
        std::nth_element(lights.begin() + begin, lights.begin() + mid, lights.begin() + end,
                         [&](std::uint32_t a, std::uint32_t b) {
                             const float ca = light_centre(bounds[a])[axis], cb = light_centre(bounds[b])[axis];
                             return ca < cb || (ca == cb && a < b);
                         });
    }
    const std::uint32_t first = build_binary(nodes, lights, begin, mid, bounds, depth + 1);
    const std::uint32_t second = build_binary(nodes, lights, mid, end, bounds, depth + 1);
    nodes[node].bounds = all;
    nodes[node].first = first;
    nodes[node].second = second;
    return node;
}

std::uint32_t LightBvh::collapse(const std::vector<BinaryNode>& binary, std::uint32_t b, std::uint32_t depth,
                                 std::uint64_t trail) {
    // The slots: b's children, each inner one replaced by its own two children, so that
    // every inner slot is b's grandchild.
    std::array<std::uint32_t, kWidth> slots{};
    int count = 0;
    for (std::uint32_t c : {binary[b].first, binary[b].second}) {
        if (binary[c].light != ~0u) {
            slots[static_cast<std::size_t>(count++)] = c;
        } else {
            slots[static_cast<std::size_t>(count++)] = binary[c].first;
            slots[static_cast<std::size_t>(count++)] = binary[c].second;
        }
    }
    const auto node = static_cast<std::uint32_t>(nodes_.size());
    nodes_.emplace_back();
    depth_ = std::max(depth_, depth + 1);
    for (int k = 0; k < kWidth; ++k) {
        Node& n = nodes_[node];
        LightBoundsQuery q;  // an empty slot: power 0, radius 0
        if (k < count) q = LightBoundsQuery::of(binary[slots[static_cast<std::size_t>(k)]].bounds);
        n.centre_x[k] = q.centre.x;
        n.centre_y[k] = q.centre.y;
        n.centre_z[k] = q.centre.z;
        n.radius2[k] = q.radius2;
        n.radius[k] = q.radius;
        n.axis_x[k] = q.axis.x;
        n.axis_y[k] = q.axis.y;
        n.axis_z[k] = q.axis.z;
        n.cos_theta_o[k] = q.cos_theta_o;
        n.sin_theta_o[k] = q.sin_theta_o;
        n.cos_theta_e[k] = q.cos_theta_e;
        n.power[k] = k < count ? q.power : 0.0f;
        n.two_sided[k] = q.two_sided ? 1.0f : 0.0f;
        n.child[k] = 0;
    }
    for (int k = 0; k < count; ++k) {
        const std::uint32_t c = slots[static_cast<std::size_t>(k)];
        const std::uint64_t child_trail = trail | (static_cast<std::uint64_t>(k) << (2 * depth));
        if (binary[c].light != ~0u) {
            nodes_[node].child[k] = binary[c].light | kLeaf;
            trail_[binary[c].light] = child_trail;
        } else {
            const std::uint32_t inner = collapse(binary, c, depth + 1, child_trail);
            nodes_[node].child[k] = inner;
        }
    }
    return node;
}

// LightBoundsQuery::importance's bound for the four slots at once in SSE, every branch a
// select (each operation one correctly rounded instruction: sample() and pmf() get the
// same bits). Lanes whose values a select drops may hold NaN or inf; none reaches the output.
void LightBvh::importances(const Node& node, Vec3f p, Vec3f n, float out[kWidth]) noexcept {
    const __m128 zero = _mm_setzero_ps(), one = _mm_set1_ps(1.0f);
    const __m128 sign = _mm_set1_ps(-0.0f);
    const auto abs_ps = [&](__m128 x) { return _mm_andnot_ps(sign, x); };
    const auto select = [](__m128 mask, __m128 if_true, __m128 if_false) { return _mm_blendv_ps(if_false, if_true, mask); };
    const __m128 tx = _mm_sub_ps(_mm_set1_ps(p.x), _mm_load_ps(node.centre_x));
    const __m128 ty = _mm_sub_ps(_mm_set1_ps(p.y), _mm_load_ps(node.centre_y));
    const __m128 tz = _mm_sub_ps(_mm_set1_ps(p.z), _mm_load_ps(node.centre_z));
    const __m128 d2 = _mm_add_ps(_mm_add_ps(_mm_mul_ps(tx, tx), _mm_mul_ps(ty, ty)), _mm_mul_ps(tz, tz));
    const __m128 radius2 = _mm_load_ps(node.radius2);
    const __m128 inside = _mm_cmp_ps(d2, radius2, _CMP_NGT_UQ);
    const __m128 inv_d = _mm_div_ps(one, _mm_sqrt_ps(d2));
    const __m128 wx = _mm_mul_ps(tx, inv_d), wy = _mm_mul_ps(ty, inv_d), wz = _mm_mul_ps(tz, inv_d);
    const __m128 sin_b = _mm_min_ps(_mm_mul_ps(_mm_load_ps(node.radius), inv_d), one);
    const __m128 cos_b = _mm_sqrt_ps(_mm_max_ps(_mm_sub_ps(one, _mm_mul_ps(sin_b, sin_b)), zero));
    const __m128 cos_w_signed =
        _mm_add_ps(_mm_add_ps(_mm_mul_ps(_mm_load_ps(node.axis_x), wx), _mm_mul_ps(_mm_load_ps(node.axis_y), wy)),
                   _mm_mul_ps(_mm_load_ps(node.axis_z), wz));
    const __m128 two_sided = _mm_cmp_ps(_mm_load_ps(node.two_sided), zero, _CMP_NEQ_OQ);
    const __m128 cos_w = select(two_sided, abs_ps(cos_w_signed), cos_w_signed);
    const __m128 sin_w = _mm_sqrt_ps(_mm_max_ps(_mm_sub_ps(one, _mm_mul_ps(cos_w, cos_w)), zero));
    const __m128 cos_o = _mm_load_ps(node.cos_theta_o), sin_o = _mm_load_ps(node.sin_theta_o);
    const __m128 in_cone = _mm_cmp_ps(cos_w, cos_o, _CMP_GT_OQ);
    const __m128 cos_x = select(in_cone, one, _mm_add_ps(_mm_mul_ps(cos_w, cos_o), _mm_mul_ps(sin_w, sin_o)));
    const __m128 sin_x = select(in_cone, zero, _mm_sub_ps(_mm_mul_ps(sin_w, cos_o), _mm_mul_ps(cos_w, sin_o)));
    const __m128 cos_emit = select(_mm_cmp_ps(cos_x, cos_b, _CMP_GT_OQ), one,
                                   _mm_add_ps(_mm_mul_ps(cos_x, cos_b), _mm_mul_ps(sin_x, sin_b)));
    const __m128 power = _mm_load_ps(node.power);
    __m128 value = _mm_div_ps(_mm_mul_ps(power, cos_emit), d2);
    if (n.x != 0.0f || n.y != 0.0f || n.z != 0.0f) {
        // |cos|: a transmitting surface takes light from both sides.
        const __m128 cos_i = abs_ps(_mm_add_ps(
            _mm_add_ps(_mm_mul_ps(wx, _mm_set1_ps(n.x)), _mm_mul_ps(wy, _mm_set1_ps(n.y))), _mm_mul_ps(wz, _mm_set1_ps(n.z))));
        const __m128 sin_i = _mm_sqrt_ps(_mm_max_ps(_mm_sub_ps(one, _mm_mul_ps(cos_i, cos_i)), zero));
        const __m128 receiver = select(_mm_cmp_ps(cos_i, cos_b, _CMP_GT_OQ), one,
                                       _mm_add_ps(_mm_mul_ps(cos_i, cos_b), _mm_mul_ps(sin_i, sin_b)));
        value = _mm_mul_ps(value, receiver);
    }
    const __m128 lit = _mm_and_ps(_mm_cmp_ps(cos_emit, _mm_load_ps(node.cos_theta_e), _CMP_GT_OQ),
                                  _mm_cmp_ps(d2, _mm_set1_ps(INFINITY), _CMP_LT_OQ));
    value = _mm_and_ps(value, lit);
    const __m128 inside_value = _mm_and_ps(_mm_div_ps(power, radius2), _mm_cmp_ps(radius2, zero, _CMP_GT_OQ));
    value = select(inside, inside_value, value);
    // NaN and negative rounding become 0; MINPS returns its second operand for a NaN.
    const __m128 positive = _mm_cmp_ps(value, zero, _CMP_GT_OQ);
    _mm_storeu_ps(out, _mm_and_ps(_mm_min_ps(value, _mm_set1_ps(LightBoundsQuery::kMaxImportance)), positive));
}

LightBvh::Pick LightBvh::sample(Vec3f p, Vec3f n, double u) const noexcept {
    if (root_is_leaf_) return root_leaf_.importance(p, n) > 0.0f ? Pick{root_light_, 1.0f} : Pick{};
    if (nodes_.empty()) return {};
    std::uint32_t node = 0;
    float pmf = 1.0f;
    for (;;) {
        float imp[kWidth];
        importances(nodes_[node], p, n, imp);
        double cdf[kWidth];
        double sum = 0.0;
        for (int k = 0; k < kWidth; ++k) cdf[k] = sum += static_cast<double>(imp[k]);
        if (!(sum > 0.0)) return {};
        // The slot whose share of [0, sum) holds u sum; empty slots have no share.
        const double target = u * sum;
        int k = 0;
        while (k + 1 < kWidth && !(target < cdf[k])) ++k;
        while (!(imp[k] > 0.0f)) --k;  // rounding past the last slot with a share
        const double below = k > 0 ? cdf[k - 1] : 0.0;
        pmf *= static_cast<float>(static_cast<double>(imp[k]) / sum);
        u = std::clamp((target - below) / static_cast<double>(imp[k]), 0.0, 0x1.fffffffffffffp-1);
        const std::uint32_t c = nodes_[node].child[k];
        if (c & kLeaf) return {c & ~kLeaf, pmf};
        node = c;
    }
}

float LightBvh::pmf(Vec3f p, Vec3f n, std::uint32_t light) const noexcept {
    if (light >= in_tree_.size() || !in_tree_[light]) return 0.0f;
    if (root_is_leaf_) return root_leaf_.importance(p, n) > 0.0f ? 1.0f : 0.0f;
    const std::uint64_t trail = trail_[light];
    std::uint32_t node = 0;
    float pmf = 1.0f;
    for (int level = 0;; ++level) {
        float imp[kWidth];
        importances(nodes_[node], p, n, imp);
        double sum = 0.0;
        for (int k = 0; k < kWidth; ++k) sum += static_cast<double>(imp[k]);
        if (!(sum > 0.0)) return 0.0f;
        const auto k = static_cast<int>((trail >> (2 * level)) & 3u);
        pmf *= static_cast<float>(static_cast<double>(imp[k]) / sum);
        const std::uint32_t c = nodes_[node].child[k];
        if (c & kLeaf) return pmf;
        node = c;
    }
}

}  // namespace tripla
