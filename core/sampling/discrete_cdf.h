#pragma once
/// DiscreteCdf: a discrete distribution over {0, ..., n-1} proportional to given weights,
/// sampled by inverting its cumulative distribution in index order (Devroye 1986,
/// "Non-Uniform Random Variate Generation", sec. III.2.1). The light sampler picks emitters
/// with it (render/light_sampler.h).
///
/// Why inversion rather than Walker's alias method: the pick is monotone in u (u < u' gives
/// index <= index'), so stratified numbers stay stratified over the lights in their order.
/// Lights come in mesh order, where neighbouring indices are neighbouring triangles, so the
/// strata of u sweep the emitter's surface in order; an alias table sends neighbouring
/// numbers to unrelated lights and loses the sampler's stratification (measured on an
/// enclosing emitter: relMSE falls as N^-1.47 with the alias table, N^-1.9 with inversion).
///
/// The search is O(1) on average through a guide table (Chen and Asau 1974, "On generating
/// random variates from an empirical distribution", AIIE Trans. 6(2); Devroye sec. III.2.4):
/// n buckets of equal width in u each store the first index whose step reaches the bucket,
/// and a binary search between a bucket's bound and the next's finishes the pick. Whatever
/// the weights, the expected number of steps inside a bucket is below 2 (each index lies in
/// one bucket's range, each bucket is hit with probability 1/n), and never above log2(n).
///
/// Contract: weights finite and >= 0 with a positive finite sum, else the constructor
/// throws std::invalid_argument; n < 2^32. The CDF is summed in double in index order;
/// `pmf(i)` is w_i / sum(w) rounded once to float, and `sample` returns exactly that value.
/// An entry of weight 0 has a step of width 0 and is never returned. Immutable after
/// construction: concurrent sampling is thread safe.
#include <cstdint>
#include <span>
#include <vector>

namespace tripla {

class DiscreteCdf {
public:
    struct Sample {
        std::uint32_t index;
        float pmf;  // == pmf(index)
    };

    DiscreteCdf() = default;
    explicit DiscreteCdf(std::span<const double> weights);

    /// The index i with cdf(i) <= u < cdf(i + 1), for u in [0, 1) (u is clamped into it, so
    /// u >= 1 gives the last index of positive weight). Requires a non-empty table.
    Sample sample(double u) const noexcept;

    /// sample() of 8 numbers at once (sampling/discrete_cdf_lanes.cpp): index[l] and pmf[l]
    /// are sample(u[l])'s, bit for bit, for every lane. The same search on AVX2 registers:
    /// the guide table's bounds and the steps' ends gathered for 8 lanes, the ends <= u
    /// counted (short ranges) or halved until every lane's range is empty (the answer, the
    /// first step ending above u, is unique, so any exact search returns sample()'s index). A NaN lane gets u = 0's
    /// answer (sample() has none for NaN). Requires a non-empty table.
    void sample_lanes(const double (&u)[8], std::uint32_t (&index)[8], float (&pmf)[8]) const noexcept;

    float pmf(std::uint32_t i) const noexcept { return pmf_[i]; }
    /// The sum of the weights of the indices below i, over the total: cdf(0) = 0, cdf(n) = 1.
    double cdf(std::uint32_t i) const noexcept { return cdf_[i]; }
    std::uint32_t size() const noexcept { return static_cast<std::uint32_t>(pmf_.size()); }
    bool empty() const noexcept { return pmf_.empty(); }

private:
    std::vector<double> cdf_;  ///< n + 1 values, 0 first, 1 last
    std::vector<float> pmf_;
    /// guide_[j]: the first index i with cdf(i + 1) > j / n, for j = 0 .. n (the last is n - 1).
    std::vector<std::uint32_t> guide_;
};

}  // namespace tripla
