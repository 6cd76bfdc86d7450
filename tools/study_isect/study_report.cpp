// Markdown tables of the study, from its JSON (so the tables and the JSON cannot disagree).
#include <cstdio>
#include <string>

#include "geom/tri_projection.h"
#include "study.h"

namespace tripla::study {
namespace {

std::string fmt(const char* f, double v) {
    char buf[64];
    std::snprintf(buf, sizeof buf, f, v);
    return buf;
}

std::string sci(double v) { return v == 0.0 ? "0" : fmt("%.1e", v); }

std::string triple(const nlohmann::ordered_json& q) {
    return sci(q["median"].get<double>()) + " / " + sci(q["p99"].get<double>()) + " / " +
           sci(q["max"].get<double>());
}

}  // namespace

std::string markdown_report(const nlohmann::ordered_json& study) {
    const nlohmann::ordered_json& speed = study["speed"];
    const nlohmann::ordered_json& accuracy = study["accuracy"];
    const nlohmann::ordered_json& machine = study["machine"];
    const nlohmann::ordered_json* random = nullptr;
    for (const auto& c : accuracy)
        if (c["case"] == "random") random = &c;

    std::string md;
    md += "Machine: " + machine["cpu"].get<std::string>() + ", " + machine["compiler"].get<std::string>() +
          ", " + machine["flags"].get<std::string>() + ", git " + machine["git_revision"].get<std::string>() +
          (machine["git_dirty"].get<bool>() ? " (modified)" : "") + ". Single thread; median of " +
          std::to_string(study["settings"]["runs"].get<int>()) + " runs.\n\n";

    md += "| method | bytes/record | Mtests/s, L2-resident (min-max) | Mtests/s, 4 Mi records (beyond L3) | vs projection |"
          " t rel. error (median / p99 / max) | beta abs. error (median / p99 / max) | misclassified (random) |\n";
    md += "|---|---:|---:|---:|---:|---|---|---:|\n";
    const double projection_rate = speed.contains(std::string(ProjectionTri::name())) ? speed[std::string(ProjectionTri::name())]["small_mtests_per_s"].get<double>() : 0.0;
    for (const auto& [name, s] : speed.items()) {
        const double rate = s["small_mtests_per_s"].get<double>();
        md += "| " + name + " | " + std::to_string(s["bytes_per_record"].get<int>()) + " | " +
              fmt("%.1f", rate) + " (" + fmt("%.1f", s["small_min"].get<double>()) + "-" +
              fmt("%.1f", s["small_max"].get<double>()) + ") | " + fmt("%.1f", s["large_mtests_per_s"].get<double>()) +
              " | " + (projection_rate > 0 ? fmt("%+.0f%%", 100.0 * (rate / projection_rate - 1.0)) : "") + " | ";
        const std::string accuracy_name =
            s.contains("same_answers_as") ? s["same_answers_as"].get<std::string>() : name;
        if (random && random->at("methods").contains(accuracy_name)) {
            const auto& m = random->at("methods")[accuracy_name];
            md += triple(m["t_rel_err"]) + " | " + triple(m["beta_err"]) + " | " +
                  std::to_string(m["false_misses"].get<int>() + m["false_hits"].get<int>()) + " of " +
                  std::to_string(random->at("rays").get<int>()) + " |\n";
        } else {
            md += " | | |\n";
        }
    }

    // Hard cases: misclassifications (pairs) or holes / double hits (meshes).
    std::vector<std::string> names;  // the methods with their own answers (packs repeat theirs)
    for (const auto& [name, s] : speed.items())
        if (!s.contains("same_answers_as")) names.push_back(name);
    md += "\nMisclassified rays per hard case (pairs: false misses + false hits, with the largest "
          "relative distance to an edge or t-range end among them; meshes: holes / double hits).\n\n";
    md += "| case | regime | rays |";
    for (const auto& n : names) md += " " + n + " |";
    md += "\n|---|---|---:|";
    for (std::size_t i = 0; i < names.size(); ++i) md += "---|";
    md += "\n";
    for (const auto& c : accuracy) {
        md += "| " + c["case"].get<std::string>() + " | " + c["param"].get<std::string>() + " | " +
              std::to_string(c["rays"].get<int>()) + " |";
        for (const auto& n : names) {
            if (!c["methods"].contains(n)) {
                md += " |";
                continue;
            }
            const auto& m = c["methods"][n];
            if (c["kind"] == "mesh") {
                md += " " + std::to_string(m["holes"].get<int>()) + " / " +
                      std::to_string(m["double_hits"].get<int>()) + " |";
            } else {
                const int mis = m["false_misses"].get<int>() + m["false_hits"].get<int>();
                md += " " + std::to_string(mis) +
                      (mis ? " (" + sci(m["max_misclassified_margin"].get<double>()) + ")" : "") +
                      (m["nan_results"].get<int>() ? " NaN!" : "") + " |";
            }
        }
        md += "\n";
    }

    md += "\np99 of the absolute beta error (barycentric units) per hard case.\n\n";
    md += "| case | regime |";
    for (const auto& n : names) md += " " + n + " |";
    md += "\n|---|---|";
    for (std::size_t i = 0; i < names.size(); ++i) md += "---:|";
    md += "\n";
    for (const auto& c : accuracy) {
        if (c["kind"] != "pairs" || c["exact_hits"].get<int>() == 0) continue;
        md += "| " + c["case"].get<std::string>() + " | " + c["param"].get<std::string>() + " |";
        for (const auto& n : names)
            md += " " + (c["methods"].contains(n) ? sci(c["methods"][n]["beta_err"]["p99"].get<double>()) : "") + " |";
        md += "\n";
    }
    return md;
}

}  // namespace tripla::study
