#pragma once
// Pearson's chi-square goodness-of-fit test for the sampling and shading tests. Cells whose
// expected count is below 5 are pooled into one cell (the usual validity rule for the
// chi-square approximation), and the p-value is the regularised upper incomplete gamma
// function Q(dof/2, x/2), computed by its series or continued fraction (Abramowitz and
// Stegun 1964, 6.5.29 and 6.5.31).
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <span>

namespace tripla::test {

/// Significance level of every chi-square test. The tests use fixed seeds, so a test that
/// passes once passes always; 1e-3 keeps the chance that a correct sampler fails on a new
/// seed at 0.1 %, and the paired "detects a wrong pdf" tests show the power is ample.
inline constexpr double kChiSquareSignificance = 1e-3;

struct ChiSquareResult {
    double statistic = 0;
    int dof = 0;
    double p_value = 1;
};

inline double regularized_gamma_q(double a, double x) {
    if (x <= 0) return 1.0;
    const double log_prefix = -x + a * std::log(x) - std::lgamma(a);
    if (x < a + 1.0) {
        // Series for P(a, x) = x^a e^-x / Gamma(a+1) * sum x^n / ((a+1)...(a+n)).
        double term = 1.0 / a, sum = term;
        for (int n = 1; n < 10000; ++n) {
            term *= x / (a + n);
            sum += term;
            if (std::abs(term) < std::abs(sum) * 1e-15) break;
        }
        return 1.0 - sum * std::exp(log_prefix);
    }
    // Continued fraction for Q(a, x), evaluated by the modified Lentz method.
    const double tiny = 1e-300;
    double b = x + 1.0 - a, c = 1.0 / tiny, d = 1.0 / b, h = d;
    for (int i = 1; i < 10000; ++i) {
        const double an = -i * (i - a);
        b += 2.0;
        d = an * d + b;
        if (std::abs(d) < tiny) d = tiny;
        c = b + an / c;
        if (std::abs(c) < tiny) c = tiny;
        d = 1.0 / d;
        const double delta = d * c;
        h *= delta;
        if (std::abs(delta - 1.0) < 1e-15) break;
    }
    return std::exp(log_prefix) * h;
}

/// observed[i] and expected[i] are counts of the same cells; sum(expected) should equal
/// sum(observed). Cells with expected 0 are pooled like any small cell rather than
/// rejected outright: expected counts come from midpoint rules, which give 0 for a cell
/// that the pdf's support only clips. Samples where the pdf has no mass still inflate the
/// pooled cell, so a sampler that puts many there fails.
inline ChiSquareResult chi_square(std::span<const double> observed,
                                  std::span<const double> expected) {
    ChiSquareResult r;
    double pooled_obs = 0, pooled_exp = 0;
    int cells = 0;
    for (std::size_t i = 0; i < observed.size(); ++i) {
        if (expected[i] < 5.0) {
            pooled_obs += observed[i];
            pooled_exp += expected[i];
            continue;
        }
        const double diff = observed[i] - expected[i];
        r.statistic += diff * diff / expected[i];
        ++cells;
    }
    if (pooled_exp > 0.0 || pooled_obs > 0.0) {
        // An empty-expectation pool with observations: expected floored at 0.5 (half a
        // sample), so a few stray samples cost a few units and many cost many.
        const double e = std::max(pooled_exp, 0.5);
        const double diff = pooled_obs - e;
        r.statistic += diff * diff / e;
        ++cells;
    }
    r.dof = cells - 1;
    r.p_value = r.dof > 0 ? regularized_gamma_q(0.5 * r.dof, 0.5 * r.statistic) : 1.0;
    return r;
}

}  // namespace tripla::test
