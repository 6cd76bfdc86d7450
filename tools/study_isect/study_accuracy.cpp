// Accuracy of the intersectors against the exact reference on random triangles and on every
// named hard case: misclassifications, NaN results, errors of t, beta, gamma, and holes and
// double hits on the shared edges and vertices of a closed mesh.
#include "methods.h"
#include "study.h"

namespace tripla::study {
namespace {

nlohmann::ordered_json quantiles_json(const std::vector<double>& v) {
    const hard::Quantiles q = hard::quantiles(v);
    return {{"median", q.median}, {"p99", q.p99}, {"max", q.max}};
}

nlohmann::ordered_json pair_json(const hard::PairCase& c) {
    const std::vector<ExactResult> truth = hard::exact_truth(c);
    nlohmann::ordered_json methods = nlohmann::ordered_json::object();
    Methods::for_each([&]<TriangleRecord R>() {
        DegenerateCount degenerate;
        const hard::PairStats s = hard::evaluate<R>(c, truth, &degenerate);
        methods[std::string(R::name())] = {
            {"hits", s.hits},
            {"false_misses", s.false_misses},
            {"false_hits", s.false_hits},
            {"misclassified_rate", static_cast<double>(s.misclassified()) / static_cast<double>(s.rays)},
            {"max_misclassified_margin", s.max_misclassified_margin},
            {"nan_results", s.nan_results},
            {"degenerate_records", degenerate.count},
            {"t_rel_err", quantiles_json(s.t_rel_err)},
            {"beta_err", quantiles_json(s.beta_err)},
            {"gamma_err", quantiles_json(s.gamma_err)}};
    });
    std::size_t exact_hits = 0;
    for (const auto& e : truth) exact_hits += e.hit;
    return {{"case", c.name}, {"param", c.param}, {"kind", "pairs"}, {"rays", c.rays.size()},
            {"exact_hits", exact_hits}, {"methods", methods}};
}

nlohmann::ordered_json mesh_json(const hard::MeshCase& c) {
    const std::vector<ExactResult> truth = hard::exact_truth(c);
    nlohmann::ordered_json methods = nlohmann::ordered_json::object();
    std::size_t exact_multi = 0, exact_empty = 0;
    Methods::for_each([&]<TriangleRecord R>() {
        const hard::MeshStats s = hard::evaluate<R>(c, truth);
        exact_multi = s.exact_multi;
        exact_empty = s.exact_empty;
        methods[std::string(R::name())] = {
            {"holes", s.holes}, {"double_hits", s.double_hits}, {"false_hits", s.false_hits},
            {"hole_rate", static_cast<double>(s.holes) / static_cast<double>(s.rays)},
            {"double_hit_rate", static_cast<double>(s.double_hits) / static_cast<double>(s.rays)}};
    });
    return {{"case", c.name}, {"param", c.param}, {"kind", "mesh"}, {"rays", c.rays.size()},
            {"exact_multi", exact_multi}, {"exact_empty", exact_empty}, {"methods", methods}};
}

}  // namespace

nlohmann::ordered_json run_accuracy(bool quick, std::uint64_t seed) {
    const int n = quick ? 2000 : 20000;
    const int mesh_n = quick ? 5000 : 50000;
    nlohmann::ordered_json cases = nlohmann::ordered_json::array();
    std::uint64_t s = seed;
    cases.push_back(pair_json(hard::random_pairs(n * 5, s++)));
    for (double aspect : {1e2, 1e3, 1e4, 1e5, 1e6, 1e7}) cases.push_back(pair_json(hard::sliver(aspect, n, s++)));
    for (double offset : {1e3, 1e4, 1e5, 1e6, 1e7}) cases.push_back(pair_json(hard::far_origin(offset, n, s++)));
    cases.push_back(pair_json(hard::tiny(1e-6, false, n, s++)));
    cases.push_back(pair_json(hard::tiny(1e-6, true, n, s++)));
    for (double angle : {1e-2, 1e-3, 1e-4, 1e-5, 1e-6, 1e-7}) cases.push_back(pair_json(hard::grazing(angle, n, s++)));
    cases.push_back(pair_json(hard::zero_dir_component(n, s++)));
    cases.push_back(pair_json(hard::t_range_ends(n, s++)));
    cases.push_back(pair_json(hard::degenerate(n, s++)));
    cases.push_back(pair_json(hard::nan_input(n, s++)));
    for (bool vertices : {false, true}) {
        cases.push_back(mesh_json(hard::shared_mesh(vertices, 1.0, 0.0, mesh_n, s++)));
        cases.push_back(mesh_json(hard::shared_mesh(vertices, 1.0, 1e3, mesh_n, s++)));
        cases.push_back(mesh_json(hard::shared_mesh(vertices, 1e-6, 0.0, mesh_n, s++)));
    }
    return cases;
}

}  // namespace tripla::study
