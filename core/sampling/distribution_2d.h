#pragma once
/// Distribution2D: a piecewise-constant distribution over the cells of a width x height
/// grid, proportional to given weights, sampled by inverting a marginal CDF over rows and
/// then the conditional CDF of the chosen row (Pharr, Jakob, Humphreys, "Physically Based
/// Rendering", 4th ed., sec. A.5.6, PiecewiseConstant2D). The environment light samples
/// its texels with it (render/env_map_light.h).
///
/// Storage: one float per cell (the row's CDF at the end of the cell, written in place over
/// the weights the constructor takes) plus one per row (the marginal CDF), so the caller's
/// weight buffer becomes the table and nothing else per cell is allocated.
///
/// Consistency: `pmf(x, y)` is computed from the same stored CDF values that `sample`
/// inverts, as (marginal step of row y) x (conditional step of cell x), so it is the exact
/// probability with which `sample` lands in the cell for u uniform on the float grid of
/// [0, 1)^2 (up to the one rounding of each difference). A cell whose weight rounds to a
/// zero-width step is never sampled and has pmf 0; a caller that combines this strategy
/// with another by multiple importance sampling stays unbiased (the other strategy covers
/// it), which a pmf taken from the weights would not guarantee.
///
/// Contract: weights finite and >= 0, width * height of them, row-major; otherwise the
/// constructor throws std::invalid_argument. All-zero weights give an empty() distribution,
/// which must not be sampled. The build runs rows in parallel (TBB); each row's sums run in
/// one order in double, so the table is the same bits for any thread count. Immutable after
/// construction: concurrent sampling is thread safe.
#include <cstdint>
#include <vector>

#include "math/vec2.h"

namespace tripla {

class Distribution2D {
  public:
    struct Sample {
        std::uint32_t x = 0, y = 0;  ///< the cell
        Vec2f offset;                ///< where in the cell, each coordinate in [0, 1)
        float pmf = 0;               ///< == pmf(x, y)
    };

    Distribution2D() = default;
    Distribution2D(std::uint32_t width, std::uint32_t height, std::vector<float> weights);

    bool empty() const noexcept { return !(total_ > 0.0); }
    std::uint32_t width() const noexcept { return width_; }
    std::uint32_t height() const noexcept { return height_; }
    /// The sum of the weights (in double).
    double total() const noexcept { return total_; }

    /// u.y picks the row, u.x the cell in it; each offset is the remainder of its u within
    /// the chosen step, rescaled to [0, 1). u outside [0, 1) is clamped into it (NaN to 0).
    Sample sample(Vec2f u) const noexcept;

    /// Probability of cell (x, y); both must be in range.
    float pmf(std::uint32_t x, std::uint32_t y) const noexcept;

    /// Bytes held: (width + 1) x height floats.
    std::uint64_t bytes() const noexcept { return bytes_for(width_, height_); }
    static std::uint64_t bytes_for(std::uint64_t width, std::uint64_t height) noexcept {
        return (width + 1) * height * sizeof(float);
    }

  private:
    std::uint32_t width_ = 0, height_ = 0;
    std::vector<float> conditional_cdf_;  ///< per row, the CDF at the end of each cell
    std::vector<float> marginal_cdf_;     ///< the CDF at the end of each row
    double total_ = 0;
};

}  // namespace tripla
