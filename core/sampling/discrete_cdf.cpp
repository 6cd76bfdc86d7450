#include "sampling/discrete_cdf.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "math/assert.h"
#include "math/float_bits.h"

namespace tripla {

DiscreteCdf::DiscreteCdf(std::span<const double> weights) {
    if (weights.empty()) throw std::invalid_argument("DiscreteCdf: no weights");
    if (weights.size() >= 0xFFFFFFFFu) throw std::invalid_argument("DiscreteCdf: too many weights");
    const std::size_t n = weights.size();
    double sum = 0.0;
    for (std::size_t i = 0; i < n; ++i) {
        const double w = weights[i];
        if (!std::isfinite(w) || w < 0.0) {
            throw std::invalid_argument("DiscreteCdf: weight " + std::to_string(i) + " is negative or not finite");
        }
        sum += w;
    }
    if (!(sum > 0.0) || !std::isfinite(sum)) {
        throw std::invalid_argument("DiscreteCdf: the weights sum to zero or overflow");
    }
    cdf_.resize(n + 1);
    pmf_.resize(n);
    double running = 0.0;
    cdf_[0] = 0.0;
    for (std::size_t i = 0; i < n; ++i) {
        running += weights[i];
        // A zero weight repeats the previous value exactly: its step has width 0.
        cdf_[i + 1] = running / sum;
        pmf_[i] = round_to_float(weights[i] / sum);
    }
    // The running sum ends at sum, so the division gives 1 exactly; forced anyway so that
    // u < 1 can never pass the last step. Trailing zero weights share that value 1.
    for (std::size_t i = n; i > 0 && cdf_[i] >= 1.0; --i) cdf_[i] = 1.0;
    guide_.resize(n + 1);
    const double nd = static_cast<double>(n);
    std::size_t i = 0;
    for (std::size_t j = 0; j <= n; ++j) {
        const double bound = static_cast<double>(j) / nd;
        while (i + 1 < n && !(cdf_[i + 1] > bound)) ++i;
        guide_[j] = static_cast<std::uint32_t>(i);
    }
}

DiscreteCdf::Sample DiscreteCdf::sample(double u) const noexcept {
    TRIPLA_ASSERT(!pmf_.empty());
    const std::size_t n = pmf_.size();
    // Below 1, so that the last step of positive weight (whose cdf(i + 1) is 1) ends above u.
    u = std::clamp(u, 0.0, 0x1.fffffffffffffp-1);
    const auto bucket = std::min(static_cast<std::size_t>(u * static_cast<double>(n)), n - 1);
    // The answer, the first i with cdf(i + 1) > u, lies in [guide_[bucket], guide_[bucket + 1]]:
    // its step ends above u >= bucket / n, and the step that passes (bucket + 1) / n > u
    // ends above u too.
    const auto ends = cdf_.begin() + 1;  // ends[i] = cdf(i + 1)
    const auto it = std::upper_bound(ends + guide_[bucket], ends + guide_[bucket + 1] + 1, u);
    const auto index = static_cast<std::uint32_t>(it - ends);
    TRIPLA_ASSERT(index < n);
    return {index, pmf_[index]};
}

}  // namespace tripla
