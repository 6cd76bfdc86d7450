#include "sampling/alias_table.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "math/assert.h"
#include "math/float_bits.h"

namespace tripla {

namespace {

template <class T>
std::vector<double> checked_weights(std::span<const T> weights) {
    if (weights.empty()) throw std::invalid_argument("AliasTable: no weights");
    if (weights.size() >= 0xFFFFFFFFu) throw std::invalid_argument("AliasTable: too many weights");
    std::vector<double> w(weights.size());
    for (std::size_t i = 0; i < weights.size(); ++i) {
        const double wi = static_cast<double>(weights[i]);
        if (!std::isfinite(wi) || wi < 0.0) {
            throw std::invalid_argument("AliasTable: weight " + std::to_string(i) +
                                        " is negative or not finite");
        }
        w[i] = wi;
    }
    return w;
}

}  // namespace

AliasTable::AliasTable(std::span<const double> weights) { build(checked_weights(weights)); }
AliasTable::AliasTable(std::span<const float> weights) { build(checked_weights(weights)); }

void AliasTable::build(const std::vector<double>& w) {
    double sum = 0.0;
    for (double wi : w) sum += wi;
    if (!(sum > 0.0) || !std::isfinite(sum)) {
        throw std::invalid_argument("AliasTable: the weights sum to zero or overflow");
    }
    const std::size_t n = w.size();
    const double nd = static_cast<double>(n);

    // Vose's algorithm: scaled probabilities q_i = n p_i; bins with q < 1 ("small") are
    // topped up from one bin with q >= 1 ("large"), which then loses 1 - q_small.
    std::vector<double> q(n);
    std::vector<std::uint32_t> small, large;
    small.reserve(n);
    large.reserve(n);
    for (std::size_t i = 0; i < n; ++i) {
        q[i] = w[i] / sum * nd;
        (q[i] < 1.0 ? small : large).push_back(static_cast<std::uint32_t>(i));
    }
    bins_.resize(n);
    std::vector<double> threshold(n, 1.0);
    while (!small.empty() && !large.empty()) {
        const std::uint32_t s = small.back();
        small.pop_back();
        const std::uint32_t l = large.back();
        threshold[s] = q[s];
        bins_[s].alias = l;
        q[l] = (q[l] + q[s]) - 1.0;  // this order loses less than q[l] - (1 - q[s])
        if (q[l] < 1.0) {
            large.pop_back();
            small.push_back(l);
        }
    }
    // What is left has q == 1 in exact arithmetic (rounding leaves q within a few ulps of
    // 1 on either list); such bins keep themselves. A weight-0 bin cannot be left over:
    // its deficit of 1 is far above rounding, so a large bin always remains to fill it.
    for (std::uint32_t i : small) {
        TRIPLA_ASSERT(w[i] > 0.0);
        threshold[i] = 1.0;
        bins_[i].alias = i;
    }
    for (std::uint32_t i : large) {
        threshold[i] = 1.0;
        bins_[i].alias = i;
    }
    for (std::size_t i = 0; i < n; ++i) {
        // A zero-weight bin gets threshold 0, and u.y < 0 never holds: it always defers to
        // its alias, which has a positive weight.
        bins_[i].threshold = round_to_float(w[i] == 0.0 ? 0.0 : threshold[i]);
        bins_[i].pmf = round_to_float(w[i] / sum);
    }
}

AliasTable::Sample AliasTable::sample(Vec2f u) const noexcept {
    TRIPLA_ASSERT(!bins_.empty());
    const std::uint32_t n = size();
    // Scale in double: u.x * n in float can round up to n for u.x close to 1.
    const auto bin = std::min(
        static_cast<std::uint32_t>(static_cast<double>(u.x) * static_cast<double>(n)), n - 1);
    const Bin& b = bins_[bin];
    const std::uint32_t index = u.y < b.threshold ? bin : b.alias;
    return {index, bins_[index].pmf};
}

}  // namespace tripla
