#include "sampling/distribution_2d.h"

#include <oneapi/tbb/blocked_range.h>
#include <oneapi/tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace tripla {
namespace {

/// The largest float below 1: a u or an offset that rounds up to 1 is put here, so it
/// stays inside its step.
constexpr float kOneMinusEpsilon = 0x1.fffffep-1f;

float clamp_unit(float u) noexcept {
    if (!(u >= 0.0f)) return 0.0f;  // also NaN
    return std::min(u, kOneMinusEpsilon);
}

/// Turns the weights w[0..n) into the CDF at the end of each cell, in place; returns the
/// sum, or -1 when a weight is negative or not finite (then w is left as it was). Prefix
/// sums in double, each times 1 / sum and rounded to float: the stored values are
/// non-decreasing (a product by a positive constant and rounding are both monotone) and the
/// last one is set to exactly 1. A row of zero weights gets the uniform CDF, so its table is
/// valid although it is never chosen.
double weights_to_cdf(float* w, std::uint32_t n) {
    double sum = 0.0;
    for (std::uint32_t i = 0; i < n; ++i) {
        if (!(w[i] >= 0.0f) || !std::isfinite(w[i])) return -1.0;
        sum += static_cast<double>(w[i]);
    }
    if (!(sum > 0.0)) {
        for (std::uint32_t i = 0; i < n; ++i)
            w[i] = static_cast<float>(static_cast<double>(i + 1) / static_cast<double>(n));
        w[n - 1] = 1.0f;
        return 0.0;
    }
    // The reciprocal once: a division per cell would be most of the build (measured:
    // docs/rendering.md, environment lighting).
    const double inverse = 1.0 / sum;
    double prefix = 0.0;
    for (std::uint32_t i = 0; i < n; ++i) {
        prefix += static_cast<double>(w[i]);
        w[i] = static_cast<float>(prefix * inverse);
    }
    w[n - 1] = 1.0f;
    return sum;
}

/// Inverts a stored CDF: the first cell whose end is above u (a zero-width cell never is),
/// and u's place within that cell's step.
std::uint32_t invert(const float* cdf, std::uint32_t n, float u, float& offset,
                     float& step) noexcept {
    const std::uint32_t i = static_cast<std::uint32_t>(std::upper_bound(cdf, cdf + n, u) - cdf);
    const float start = i > 0 ? cdf[i - 1] : 0.0f;
    step = cdf[i] - start;
    offset = std::min((u - start) / step, kOneMinusEpsilon);
    return i;
}

}  // namespace

Distribution2D::Distribution2D(std::uint32_t width, std::uint32_t height,
                               std::vector<float> weights)
    : width_(width), height_(height), conditional_cdf_(std::move(weights)) {
    if (width == 0 || height == 0 || conditional_cdf_.size() != std::size_t{width} * height)
        throw std::invalid_argument("Distribution2D: want " + std::to_string(width) + " x " +
                                    std::to_string(height) + " weights, got " +
                                    std::to_string(conditional_cdf_.size()));
    std::vector<double> row_sum(height);
    tbb::parallel_for(tbb::blocked_range<std::uint32_t>(0, height),
                      [&](const tbb::blocked_range<std::uint32_t>& rows) {
                          for (std::uint32_t y = rows.begin(); y < rows.end(); ++y)
                              row_sum[y] = weights_to_cdf(
                                  conditional_cdf_.data() + std::size_t{y} * width, width);
                      });
    for (std::uint32_t y = 0; y < height; ++y)
        if (row_sum[y] < 0.0)
            throw std::invalid_argument("Distribution2D: row " + std::to_string(y) +
                                        " has a negative or non-finite weight");
    // The marginal in one sequential pass, so its sums do not depend on the partition.
    marginal_cdf_.resize(height);
    total_ = 0.0;
    for (std::uint32_t y = 0; y < height; ++y) total_ += row_sum[y];
    if (!(total_ > 0.0)) return;
    const double inverse = 1.0 / total_;
    double prefix = 0.0;
    for (std::uint32_t y = 0; y < height; ++y) {
        prefix += row_sum[y];
        marginal_cdf_[y] = static_cast<float>(prefix * inverse);
    }
    marginal_cdf_[height - 1] = 1.0f;
}

Distribution2D::Sample Distribution2D::sample(Vec2f u) const noexcept {
    Sample s;
    float row_step = 0, cell_step = 0;
    s.y = invert(marginal_cdf_.data(), height_, clamp_unit(u.y), s.offset.y, row_step);
    s.x = invert(conditional_cdf_.data() + std::size_t{s.y} * width_, width_, clamp_unit(u.x),
                 s.offset.x, cell_step);
    s.pmf = row_step * cell_step;
    return s;
}

float Distribution2D::pmf(std::uint32_t x, std::uint32_t y) const noexcept {
    const float row_step = marginal_cdf_[y] - (y > 0 ? marginal_cdf_[y - 1] : 0.0f);
    const float* row = conditional_cdf_.data() + std::size_t{y} * width_;
    const float cell_step = row[x] - (x > 0 ? row[x - 1] : 0.0f);
    return row_step * cell_step;
}

}  // namespace tripla
