#pragma once
/// Runs a triangle record over a hard case and compares every answer with the exact
/// reference: misclassifications (with how close each was to a classification boundary),
/// NaN results, errors of t, beta, gamma, and for mesh cases holes and double hits. Shared
/// by the hard-case tests and tools/study_isect, so both report the same numbers.
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <limits>
#include <vector>

#include "geom/record_concept.h"
#include "geom/tri_exact.h"
#include "hard_cases.h"

namespace tripla::hard {

/// The exact answer for every ray of a pair case (computed once, shared by all methods).
inline std::vector<ExactResult> exact_truth(const PairCase& c) {
    std::vector<ExactResult> truth;
    truth.reserve(c.rays.size());
    for (std::size_t i = 0; i < c.rays.size(); ++i) truth.push_back(exact_intersect(c.tris[i], c.rays[i]));
    return truth;
}

/// For a mesh case: truth[k] for fan entry k (ray i's entries are fan_begin[i] ..).
inline std::vector<ExactResult> exact_truth(const MeshCase& c) {
    std::vector<ExactResult> truth;
    for (std::size_t i = 0; i < c.rays.size(); ++i)
        for (std::uint32_t k = c.fan_begin[i]; k < c.fan_begin[i + 1]; ++k)
            truth.push_back(exact_intersect(c.tris[c.fan_tris[k]], c.rays[i]));
    return truth;
}

struct Quantiles {
    double median = 0, p99 = 0, max = 0;
};

inline Quantiles quantiles(std::vector<double> v) {
    Quantiles q;
    if (v.empty()) return q;
    std::sort(v.begin(), v.end());
    const auto at = [&](double f) {
        return v[std::min(v.size() - 1, static_cast<std::size_t>(f * static_cast<double>(v.size() - 1) + 0.5))];
    };
    q.median = at(0.5);
    q.p99 = at(0.99);
    q.max = v.back();
    return q;
}

struct PairStats {
    std::size_t rays = 0;
    std::size_t exact_hits = 0;
    std::size_t hits = 0;
    std::size_t false_misses = 0;  ///< exact hit, method miss
    std::size_t false_hits = 0;    ///< exact miss, method hit
    std::size_t nan_results = 0;   ///< a reported hit with a non-finite t, beta or gamma
    /// Largest boundary_margin() among misclassified rays, and among false misses only (a
    /// record that widens its edges, R::widens_edges, accepts exact misses up to its own
    /// error bound, which tests/hard/planes_robust_test.cpp checks).
    double max_misclassified_margin = 0;
    double max_false_miss_margin = 0;
    std::vector<double> t_rel_err;  ///< |t - t*| / |t*| where both hit
    std::vector<double> beta_err;   ///< |beta - beta*| (barycentric units = relative to size)
    std::vector<double> gamma_err;

    std::size_t misclassified() const { return false_misses + false_hits; }
};

/// How close the exact answer lies to a classification boundary, relative to the scale of
/// the coordinates. The edge part: the geometric distance of the exact crossing point P to
/// the nearest edge line, times |cos| of the angle between ray and normal (a crossing error
/// along the plane is the perpendicular error divided by that cosine), divided by
/// max(|P|, |O|, longest edge) (rounding errors scale with the coordinates). The t part:
/// |t - t_min| / t and |t - t_max| / t. The smaller of the two is returned.
/// Non-finite input has no boundary: its margin is +inf, so any misclassification of it fails
/// a margin bound.
inline double boundary_margin(const ExactResult& e, const Triangle& tri, const Ray& ray) {
    if (!is_finite(ray.o) || !is_finite(ray.d) || std::isnan(ray.t_min) || std::isnan(ray.t_max) ||
        !is_finite(tri.v0) || !is_finite(tri.v1) || !is_finite(tri.v2))
        return std::numeric_limits<double>::infinity();
    if (e.parallel) return 0.0;
    const Vec3d a(tri.v0), b(tri.v1), c(tri.v2), o(ray.o), d(ray.d);
    const Vec3d n = cross(b - a, c - a);
    const double area2 = length(n);
    const double alpha = 1.0 - e.beta - e.gamma;
    const double len_a = length(c - b), len_b = length(c - a), len_c = length(b - a);
    // Distance to the edge opposite vertex i = |lambda_i| * (twice the area) / |edge i|.
    const double dist = std::min({std::abs(alpha) * area2 / len_a, std::abs(e.beta) * area2 / len_b,
                                  std::abs(e.gamma) * area2 / len_c});
    const Vec3d p = a + e.beta * (b - a) + e.gamma * (c - a);
    const double cos_n = std::abs(dot(d, n)) / (length(d) * area2);
    const double scale = std::max({max_component(abs(p)), max_component(abs(o)), len_a, len_b, len_c});
    double m = dist * cos_n / scale;
    const double t = std::abs(e.t) > 0 ? std::abs(e.t) : 1.0;
    if (std::isfinite(ray.t_min)) m = std::min(m, std::abs(e.t - static_cast<double>(ray.t_min)) / t);
    if (std::isfinite(ray.t_max)) m = std::min(m, std::abs(e.t - static_cast<double>(ray.t_max)) / t);
    return m;
}

template <TriangleRecord R>
PairStats evaluate(const PairCase& c, const std::vector<ExactResult>& truth,
                   DegenerateCount* degenerate_out = nullptr) {
    PairStats s;
    DegenerateCount degenerate;
    for (std::size_t i = 0; i < c.rays.size(); ++i) {
        const Triangle& tri = c.tris[i];
        const R record = R::from_vertices(tri.v0, tri.v1, tri.v2, degenerate);
        const Ray& ray = c.rays[i];
        TriHit hit;
        const bool got = record.intersect(R::prepare(ray), ray.t_max, hit);
        const ExactResult& e = truth[i];
        ++s.rays;
        s.exact_hits += e.hit;
        s.hits += got;
        if (got && !(std::isfinite(hit.t) && std::isfinite(hit.beta) && std::isfinite(hit.gamma)))
            ++s.nan_results;
        if (got != e.hit) {
            (e.hit ? s.false_misses : s.false_hits) += 1;
            const double margin = boundary_margin(e, tri, ray);
            s.max_misclassified_margin = std::max(s.max_misclassified_margin, margin);
            if (e.hit) s.max_false_miss_margin = std::max(s.max_false_miss_margin, margin);
        }
        if (got && e.hit) {
            s.t_rel_err.push_back(std::abs(static_cast<double>(hit.t) - e.t) / std::abs(e.t));
            s.beta_err.push_back(std::abs(static_cast<double>(hit.beta) - e.beta));
            s.gamma_err.push_back(std::abs(static_cast<double>(hit.gamma) - e.gamma));
        }
    }
    if (degenerate_out) *degenerate_out = degenerate;
    return s;
}

struct MeshStats {
    std::size_t rays = 0;
    std::size_t holes = 0;         ///< the exact reference hits the fan, the method does not
    std::size_t double_hits = 0;   ///< the method accepts two or more fan triangles
    std::size_t exact_multi = 0;   ///< the exact reference accepts two or more (ray exactly on an edge)
    std::size_t exact_empty = 0;   ///< the exact reference hits no fan triangle (construction check)
    std::size_t false_hits = 0;    ///< accepted fan triangles the exact reference rejects
};

template <TriangleRecord R>
MeshStats evaluate(const MeshCase& c, const std::vector<ExactResult>& truth) {
    MeshStats s;
    DegenerateCount degenerate;
    std::vector<R> records;
    records.reserve(c.tris.size());
    for (const Triangle& t : c.tris) records.push_back(R::from_vertices(t.v0, t.v1, t.v2, degenerate));
    for (std::size_t i = 0; i < c.rays.size(); ++i) {
        const auto prep = R::prepare(c.rays[i]);
        int method_hits = 0, exact_hits = 0;
        for (std::uint32_t k = c.fan_begin[i]; k < c.fan_begin[i + 1]; ++k) {
            TriHit hit;
            const bool got = records[c.fan_tris[k]].intersect(prep, c.rays[i].t_max, hit);
            method_hits += got;
            exact_hits += truth[k].hit;
            s.false_hits += got && !truth[k].hit;
        }
        ++s.rays;
        s.holes += exact_hits > 0 && method_hits == 0;
        s.double_hits += method_hits >= 2;
        s.exact_multi += exact_hits >= 2;
        s.exact_empty += exact_hits == 0;
    }
    return s;
}

}  // namespace tripla::hard
