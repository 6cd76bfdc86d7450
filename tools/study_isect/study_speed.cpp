// Timing of the intersectors: million ray-triangle tests per second, single thread, on the
// same rays and triangles for every method, in a small working set (fits L2) and a large one
// (records far beyond the last-level cache), median of repeated runs after a warm-up.
// Scalar records and SoA packs go through the same code: an element of a timed array is one
// record or one pack of `lanes<T>` records.
#include <algorithm>
#include <bit>
#include <chrono>
#include <span>
#include <tuple>
#include <type_traits>

#include "methods.h"
#include "study.h"

namespace tripla::study {
namespace {

template <class T>
concept SoaPack = requires { T::width; typename T::Record; };

template <class T>
constexpr std::size_t lanes() {
    if constexpr (SoaPack<T>) return static_cast<std::size_t>(T::width);
    else return 1;
}

struct TimingSet {
    std::vector<Ray> rays;  ///< one per block of tris_per_ray triangles
    int tris_per_ray = 0;
};

TimingSet make_set(const hard::PairCase& pairs, int tris_per_ray) {
    TimingSet set;
    set.tris_per_ray = tris_per_ray;
    for (std::size_t i = 0; i < pairs.rays.size(); i += static_cast<std::size_t>(tris_per_ray))
        set.rays.push_back(pairs.rays[i]);
    return set;
}

template <TriangleRecord R>
std::vector<R> make_records(const hard::PairCase& pairs) {
    std::vector<R> records;
    records.reserve(pairs.tris.size());
    DegenerateCount degenerate;
    for (const Triangle& t : pairs.tris) records.push_back(R::from_vertices(t.v0, t.v1, t.v2, degenerate));
    return records;
}

/// The records (or packs of records) of every triangle, in block order.
template <class T>
std::vector<T> make_timed(const hard::PairCase& pairs) {
    if constexpr (SoaPack<T>) {
        const auto records = make_records<typename T::Record>(pairs);
        std::vector<T> packs;
        for (std::size_t i = 0; i < records.size(); i += lanes<T>())
            packs.push_back(T::from_records(std::span(records).subspan(i, lanes<T>())));
        return packs;
    } else {
        return make_records<T>(pairs);
    }
}

/// One pass over the set; returns the number of hits and adds their t to t_sum, so the work
/// cannot be optimised away. Every test is made (t_max stays the ray's), as in Havel 2008.
template <class T>
std::size_t one_pass(const std::vector<T>& elements, const TimingSet& set, double& t_sum) {
    std::size_t hits = 0;
    float local_sum = 0.0f;
    const std::size_t per = static_cast<std::size_t>(set.tris_per_ray) / lanes<T>();
    for (std::size_t r = 0; r < set.rays.size(); ++r) {
        const auto prep = T::prepare(set.rays[r]);
        const T* block = elements.data() + r * per;
        for (std::size_t j = 0; j < per; ++j) {
            if constexpr (SoaPack<T>) {
                PackHits<T::width> lane_hits;
                unsigned mask = block[j].intersect_lanes(prep, set.rays[r].t_max, lane_hits);
                hits += static_cast<std::size_t>(std::popcount(mask));
                for (; mask != 0; mask &= mask - 1) local_sum += lane_hits.t[std::countr_zero(mask)];
            } else {
                TriHit hit;
                if (block[j].intersect(prep, set.rays[r].t_max, hit)) {
                    ++hits;
                    local_sum += hit.t;
                }
            }
        }
    }
    t_sum += static_cast<double>(local_sum);
    return hits;
}

/// One timed run: repeats the pass until it lasts min_seconds; returns Mtests/s.
template <class T>
double timed_run(const std::vector<T>& elements, const TimingSet& set, const SpeedOptions& options,
                 double& t_sum, std::size_t& hits) {
    const auto start = std::chrono::steady_clock::now();
    double elapsed = 0.0;
    std::size_t passes = 0;
    do {
        hits = one_pass(elements, set, t_sum);
        ++passes;
        elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    } while (elapsed < options.min_seconds);
    const double tests = static_cast<double>(elements.size() * lanes<T>());
    return tests * static_cast<double>(passes) / elapsed * 1e-6;
}

template <class T>
struct Timings {
    std::vector<T> small, large;
    std::vector<double> small_rates, large_rates;
    std::size_t small_hits = 0;
};

struct RunStats {
    double median = 0, min = 0, max = 0;
};

RunStats summarise(std::vector<double> rates) {
    std::sort(rates.begin(), rates.end());
    return {rates[rates.size() / 2], rates.front(), rates.back()};
}

template <class T>
void report(const Timings<T>& t, nlohmann::ordered_json& out) {
    const RunStats s = summarise(t.small_rates);
    const RunStats l = summarise(t.large_rates);
    const std::size_t small_tests = t.small.size() * lanes<T>();
    nlohmann::ordered_json j = {
        {"small_mtests_per_s", s.median}, {"small_min", s.min}, {"small_max", s.max},
        {"large_mtests_per_s", l.median}, {"large_min", l.min}, {"large_max", l.max},
        {"bytes_per_record", sizeof(T) / lanes<T>()},
        {"hit_fraction", static_cast<double>(t.small_hits) / static_cast<double>(small_tests)},
        {"small_records", small_tests}, {"large_records", t.large.size() * lanes<T>()},
        {"small_bytes", t.small.size() * sizeof(T)}, {"large_bytes", t.large.size() * sizeof(T)}};
    if constexpr (SoaPack<T>) {
        j["same_answers_as"] = pack_scalar_name<T>();
        out[pack_name<T>()] = j;
    } else {
        out[std::string(T::name())] = j;
    }
}

}  // namespace

nlohmann::ordered_json run_speed(const SpeedOptions& options, std::uint64_t seed) {
    const hard::PairCase small = hard::random_blocks(options.small_rays, options.tris_per_ray, seed);
    const hard::PairCase large = hard::random_blocks(options.large_rays, options.tris_per_ray, seed + 1);
    const TimingSet small_set = make_set(small, options.tris_per_ray);
    const TimingSet large_set = make_set(large, options.tris_per_ray);
    auto timings = std::tuple_cat(
        Methods::apply([&]<class... Ts>() { return std::tuple<Timings<Ts>...>{Timings<Ts>{make_timed<Ts>(small), make_timed<Ts>(large), {}, {}, 0}...}; }),
        Packs::apply([&]<class... Ts>() { return std::tuple<Timings<Ts>...>{Timings<Ts>{make_timed<Ts>(small), make_timed<Ts>(large), {}, {}, 0}...}; }));
    // Methods are timed round-robin, one run each per round, so a drift of the machine's
    // speed during the study affects all of them alike; round 0 is the warm-up.
    double t_sum = 0.0;
    for (int round = 0; round <= options.runs; ++round) {
        std::apply([&](auto&... t) {
            const auto one = [&](auto& m) {
                std::size_t hits = 0;
                const double s = timed_run(m.small, small_set, options, t_sum, hits);
                m.small_hits = hits;
                const double l = timed_run(m.large, large_set, options, t_sum, hits);
                if (round > 0) m.small_rates.push_back(s), m.large_rates.push_back(l);
            };
            (one(t), ...);
        }, timings);
    }
    volatile double sink = t_sum;
    (void)sink;
    nlohmann::ordered_json out = nlohmann::ordered_json::object();
    std::apply([&](const auto&... t) { (report(t, out), ...); }, timings);
    return out;
}

}  // namespace tripla::study
