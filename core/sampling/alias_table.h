#pragma once
/// AliasTable: a discrete distribution over {0, ..., n-1} proportional to given weights,
/// sampled in O(1) with Walker's alias method, built in O(n) by Vose's algorithm (Vose
/// 1991, "A Linear Algorithm for Generating Random Numbers with a Given Distribution",
/// IEEE TSE 17(9)). The integrator uses it to pick emissive triangles by power x area.
///
/// Contract: weights finite and >= 0 with a positive sum, else the constructor throws
/// std::invalid_argument; n < 2^32. The build runs in double so that the probabilities
/// it stores carry one float rounding each; `pmf(i)` is w_i / sum(w) rounded once to
/// float. An entry of weight 0 is never returned (tests/unit/sampling/alias_table_test.cpp,
/// AliasTable.ZeroWeightsAreNeverSampled). Immutable after construction: concurrent
/// sampling is thread safe.
#include <cstdint>
#include <span>
#include <vector>

#include "math/vec2.h"

namespace tripla {

class AliasTable {
public:
    struct Sample {
        std::uint32_t index;
        float pmf;  // == pmf(index)
    };

    AliasTable() = default;
    explicit AliasTable(std::span<const double> weights);
    explicit AliasTable(std::span<const float> weights);

    /// Picks an index from two independent uniforms in [0, 1): u.x chooses the bin, u.y
    /// decides between the bin and its alias. Two numbers rather than one split number
    /// keep the full 24 bits of u.y for the decision whatever n is (a single u leaves
    /// 24 - log2(n) bits). Requires a non-empty table.
    Sample sample(Vec2f u) const noexcept;

    float pmf(std::uint32_t i) const noexcept { return bins_[i].pmf; }
    std::uint32_t size() const noexcept { return static_cast<std::uint32_t>(bins_.size()); }
    bool empty() const noexcept { return bins_.empty(); }

private:
    void build(const std::vector<double>& w);

    struct Bin {
        float threshold;  // keep the bin when u.y < threshold, else take the alias
        std::uint32_t alias;
        float pmf;
    };
    std::vector<Bin> bins_;
};

}  // namespace tripla
