#pragma once
/// A light BVH (Conty Estevez and Kulla 2018, "Importance Sampling of Many Lights with
/// Adaptive Tree Splitting"; pbrt-v4 sec. 12.6.3 describes the binary form): a tree over
/// lights with bounds (render/light_bounds.h), one light per leaf. A light is picked for a
/// reference point by walking down from the root, taking each child with probability
/// proportional to its importance there; the pick's probability is the product of the
/// choices. `pmf` walks the same path again, from the root to the light's leaf by the
/// light's trail (two bits per level: the child slot taken), and computes the same
/// importances, so it returns the bits `sample` reported.
///
/// The binary tree is split where Conty Estevez and Kulla's cost (power x orientation
/// measure x surface area, and x the box's longest extent over its extent along the split
/// axis) is least, among 12 buckets on each axis; near binary depth 64 it splits at the
/// median instead. It is then collapsed into a 4-wide tree (each node's children are its
/// binary grandchildren, or a child that is a leaf), whose nodes hold their children's
/// bounds side by side: one walk step evaluates four importances in one SSE pass without
/// branches, and the walk is half as deep. Every inner slot is two binary levels
/// down, so a trail fits in 64 bits.
/// Deterministic: the tree is a function of the input order and values; `sample` and `pmf`
/// are pure. Thread safety: immutable after construction.
#include <cstdint>
#include <span>
#include <vector>

#include "render/light_bounds.h"

namespace tripla {

class LightBvh {
public:
    LightBvh() = default;
    /// Lights with power <= 0 are left out (they are never picked; pmf() gives 0).
    explicit LightBvh(std::span<const LightBounds> lights);

    bool empty() const noexcept { return nodes_.empty() && !root_is_leaf_; }

    struct Pick {
        std::uint32_t light = 0;  ///< index into the constructor's span
        float pmf = 0;            ///< 0: nothing picked (no light can reach the point)
    };
    /// Picks a light for point p (unit normal n, or zero) with u in [0, 1). u is a double so
    /// that the walk, which rescales it at every level, keeps enough digits to the leaf.
    Pick sample(Vec3f p, Vec3f n, double u) const noexcept;
    /// The probability that sample(p, n, .) picks `light`.
    float pmf(Vec3f p, Vec3f n, std::uint32_t light) const noexcept;

    /// Depth of the deepest leaf in the 4-wide tree (a root leaf's is 0), for tests.
    std::uint32_t depth() const noexcept { return depth_; }

    static constexpr int kWidth = 4;

private:
    /// Four children's bounds, structure of arrays (LightBoundsQuery's fields); an empty
    /// slot has power 0 and radius 0, which give importance 0.
    struct alignas(16) Node {
        float centre_x[kWidth], centre_y[kWidth], centre_z[kWidth];
        float radius2[kWidth], radius[kWidth];
        float axis_x[kWidth], axis_y[kWidth], axis_z[kWidth];
        float cos_theta_o[kWidth], sin_theta_o[kWidth], cos_theta_e[kWidth];
        float power[kWidth];
        float two_sided[kWidth];  ///< 1 or 0
        /// Inner child: node index; leaf: light index | kLeaf.
        std::uint32_t child[kWidth];
    };
    static constexpr std::uint32_t kLeaf = 0x80000000u;
    /// The importances of node's four children at (p, n): LightBoundsQuery::importance for
    /// each slot, the same bits, with selects instead of branches.
    static void importances(const Node& node, Vec3f p, Vec3f n, float out[kWidth]) noexcept;

    struct BinaryNode;
    /// The binary tree, depth first; returns the node's index.
    static std::uint32_t build_binary(std::vector<BinaryNode>& nodes, std::vector<std::uint32_t>& lights,
                                      std::uint32_t begin, std::uint32_t end, std::span<const LightBounds> bounds,
                                      std::uint32_t depth);
    std::uint32_t collapse(const std::vector<BinaryNode>& binary, std::uint32_t b, std::uint32_t depth,
                           std::uint64_t trail);

    std::vector<Node> nodes_;
    LightBoundsQuery root_leaf_;        ///< a tree of one light: its bounds
    bool root_is_leaf_ = false;
    std::uint32_t root_light_ = 0;
    std::vector<std::uint64_t> trail_;  ///< per light: 2 bits per level, the slot taken
    std::vector<bool> in_tree_;         ///< per light: false for lights left out
    std::uint32_t depth_ = 0;
};

}  // namespace tripla
