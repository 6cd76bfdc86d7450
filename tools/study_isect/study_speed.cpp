// Timing of the intersectors: million ray-triangle tests per second, single thread, on the
// same rays and triangles for every method, in a small working set (fits L2) and a large one
// (records far beyond the last-level cache), median of repeated runs after a warm-up.
#include <algorithm>
#include <bit>
#include <span>
#include <chrono>
#include <limits>
#include <tuple>
#include <type_traits>

#include "methods.h"
#include "study.h"

namespace tripla::study {
namespace {

struct TimingSet {
    std::vector<Ray> rays;  ///< one per block
    const hard::PairCase* pairs = nullptr;
    int tris_per_ray = 0;
};

template <TriangleRecord R>
struct Prepared {
    std::vector<R> records;
};

/// One pass over the set; returns the number of hits, and adds t of every hit to t_sum so
/// the work cannot be optimised away.
template <TriangleRecord R>
std::size_t one_pass(const std::vector<R>& records, const TimingSet& set, double& t_sum) {
    std::size_t hits = 0;
    float local_sum = 0.0f;
    const std::size_t per = static_cast<std::size_t>(set.tris_per_ray);
    for (std::size_t r = 0; r < set.rays.size(); ++r) {
        const auto prep = R::prepare(set.rays[r]);
        const R* block = records.data() + r * per;
        for (std::size_t j = 0; j < per; ++j) {
            TriHit hit;
            if (block[j].intersect(prep, set.rays[r].t_max, hit)) {
                ++hits;
                local_sum += hit.t;
            }
        }
    }
    t_sum += static_cast<double>(local_sum);
    return hits;
}

struct RunStats {
    double median = 0, min = 0, max = 0, hit_fraction = 0;
};

template <TriangleRecord R>
std::vector<R> make_records(const hard::PairCase& pairs) {
    std::vector<R> records;
    records.reserve(pairs.tris.size());
    DegenerateCount degenerate;
    for (const Triangle& t : pairs.tris) records.push_back(R::from_vertices(t.v0, t.v1, t.v2, degenerate));
    return records;
}

/// One timed run: repeats the pass until it lasts min_seconds; returns Mtests/s.
template <TriangleRecord R>
double timed_run(const std::vector<R>& records, const TimingSet& set, const SpeedOptions& options,
                 double& t_sum, std::size_t& hits) {
    const auto start = std::chrono::steady_clock::now();
    double elapsed = 0.0;
    std::size_t passes = 0;
    do {
        hits = one_pass(records, set, t_sum);
        ++passes;
        elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    } while (elapsed < options.min_seconds);
    return static_cast<double>(records.size()) * static_cast<double>(passes) / elapsed * 1e-6;
}

template <TriangleRecord R>
struct MethodTimings {
    std::vector<R> small, large;
    std::vector<double> small_rates, large_rates;
    std::size_t small_hits = 0;
};

/// The records of each ray's block in packs of P::width lanes (tris_per_ray is a multiple).
template <class P>
std::vector<P> make_packs(const hard::PairCase& pairs) {
    const std::vector<typename P::Record> records = make_records<typename P::Record>(pairs);
    std::vector<P> packs;
    for (std::size_t i = 0; i < records.size(); i += P::width)
        packs.push_back(P::from_records(std::span(records).subspan(i, P::width)));
    return packs;
}

template <class P>
std::size_t one_pack_pass(const std::vector<P>& packs, const TimingSet& set, double& t_sum) {
    std::size_t hits = 0;
    float local_sum = 0.0f;
    const std::size_t per = static_cast<std::size_t>(set.tris_per_ray) / P::width;
    for (std::size_t r = 0; r < set.rays.size(); ++r) {
        const auto prep = P::prepare(set.rays[r]);
        for (std::size_t j = 0; j < per; ++j) {
            PackHits<P::width> lanes;
            unsigned mask = packs[r * per + j].intersect_lanes(prep, set.rays[r].t_max, lanes);
            hits += static_cast<std::size_t>(std::popcount(mask));
            for (; mask != 0; mask &= mask - 1) local_sum += lanes.t[std::countr_zero(mask)];
        }
    }
    t_sum += static_cast<double>(local_sum);
    return hits;
}

template <class P>
double timed_pack_run(const std::vector<P>& packs, const TimingSet& set,
                      const SpeedOptions& options, double& t_sum, std::size_t& hits) {
    const auto start = std::chrono::steady_clock::now();
    double elapsed = 0.0;
    std::size_t passes = 0;
    do {
        hits = one_pack_pass(packs, set, t_sum);
        ++passes;
        elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    } while (elapsed < options.min_seconds);
    return static_cast<double>(packs.size() * P::width) * static_cast<double>(passes) / elapsed * 1e-6;
}

template <class P>
struct PackTimings {
    std::vector<P> small, large;
    std::vector<double> small_rates, large_rates;
    std::size_t small_hits = 0;
};

RunStats summarise(std::vector<double> rates) {
    std::sort(rates.begin(), rates.end());
    return {rates[rates.size() / 2], rates.front(), rates.back(), 0.0};
}

TimingSet make_set(const hard::PairCase& pairs, int tris_per_ray) {
    TimingSet set;
    set.pairs = &pairs;
    set.tris_per_ray = tris_per_ray;
    for (std::size_t i = 0; i < pairs.rays.size(); i += static_cast<std::size_t>(tris_per_ray))
        set.rays.push_back(pairs.rays[i]);
    return set;
}

}  // namespace

nlohmann::ordered_json run_speed(const SpeedOptions& options, std::uint64_t seed) {
    const hard::PairCase small = hard::random_blocks(options.small_rays, options.tris_per_ray, seed);
    const hard::PairCase large = hard::random_blocks(options.large_rays, options.tris_per_ray, seed + 1);
    const TimingSet small_set = make_set(small, options.tris_per_ray);
    const TimingSet large_set = make_set(large, options.tris_per_ray);
    // Methods are timed round-robin, one run each per round, so a drift of the machine's
    // speed during the study affects all of them alike; round 0 is the warm-up.
    auto timings = Methods::apply([&]<TriangleRecord... Rs>() {
        return std::tuple<MethodTimings<Rs>...>{
            MethodTimings<Rs>{make_records<Rs>(small), make_records<Rs>(large), {}, {}, 0}...};
    });
    auto pack_timings = Packs::apply([&]<class... Ps>() {
        return std::tuple<PackTimings<Ps>...>{
            PackTimings<Ps>{make_packs<Ps>(small), make_packs<Ps>(large), {}, {}, 0}...};
    });
    double t_sum = 0.0;
    for (int round = 0; round <= options.runs; ++round) {
        std::apply([&](auto&... m) {
            const auto one = [&](auto& t) {
                std::size_t hits = 0;
                const double s = timed_run(t.small, small_set, options, t_sum, hits);
                t.small_hits = hits;
                const double l = timed_run(t.large, large_set, options, t_sum, hits);
                if (round > 0) t.small_rates.push_back(s), t.large_rates.push_back(l);
            };
            (one(m), ...);
        }, timings);
        std::apply([&](auto&... m) {
            const auto one = [&](auto& t) {
                std::size_t hits = 0;
                const double s = timed_pack_run(t.small, small_set, options, t_sum, hits);
                t.small_hits = hits;
                const double l = timed_pack_run(t.large, large_set, options, t_sum, hits);
                if (round > 0) t.small_rates.push_back(s), t.large_rates.push_back(l);
            };
            (one(m), ...);
        }, pack_timings);
    }
    volatile double sink = t_sum;
    (void)sink;
    nlohmann::ordered_json out = nlohmann::ordered_json::object();
    std::apply([&](auto&... m) {
        const auto report = [&](auto& t) {
            using R = typename std::decay_t<decltype(t.small)>::value_type;
            const RunStats s = summarise(t.small_rates);
            const RunStats l = summarise(t.large_rates);
            out[std::string(R::name())] = {
                {"small_mtests_per_s", s.median}, {"small_min", s.min}, {"small_max", s.max},
                {"large_mtests_per_s", l.median}, {"large_min", l.min}, {"large_max", l.max},
                {"bytes_per_record", sizeof(R)},
                {"hit_fraction", static_cast<double>(t.small_hits) / static_cast<double>(t.small.size())},
                {"small_records", t.small.size()}, {"large_records", t.large.size()},
                {"small_bytes", t.small.size() * sizeof(R)}, {"large_bytes", t.large.size() * sizeof(R)}};
        };
        (report(m), ...);
    }, timings);
    std::apply([&](auto&... m) {
        const auto report = [&](auto& t) {
            using P = typename std::decay_t<decltype(t.small)>::value_type;
            const RunStats s = summarise(t.small_rates);
            const RunStats l = summarise(t.large_rates);
            const std::size_t small_tests = t.small.size() * P::width;
            out[pack_name<P>()] = {
                {"small_mtests_per_s", s.median}, {"small_min", s.min}, {"small_max", s.max},
                {"large_mtests_per_s", l.median}, {"large_min", l.min}, {"large_max", l.max},
                {"bytes_per_record", sizeof(P) / P::width},
                {"hit_fraction", static_cast<double>(t.small_hits) / static_cast<double>(small_tests)},
                {"small_records", small_tests}, {"large_records", t.large.size() * P::width},
                {"small_bytes", t.small.size() * sizeof(P)}, {"large_bytes", t.large.size() * sizeof(P)},
                {"same_answers_as", pack_scalar_name<P>()}};
        };
        (report(m), ...);
    }, pack_timings);
    return out;
}

}  // namespace tripla::study
