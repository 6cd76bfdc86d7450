// tripla_study: the speed-vs-error study of the ray-triangle intersectors. Reproduces and
// extends Havel 2008, Table 1: million tests per second per method (single thread), the
// memory cost of 48-byte records against 36-byte vertex triples, and the errors and
// misclassifications of every method against the exact reference on every named hard case.
// Writes study.json, study.md and speed_vs_error.png to the output folder.
#include <CLI/CLI.hpp>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <string>
#include <thread>

#include "parse_command_line.h"
#include "image/atomic_file.h"
#include "render/machine_info.h"
#include "study.h"

int main(int argc, char** argv) {
    CLI::App app{"tripla_study: speed against error of the ray-triangle intersectors"};
    std::string out_dir = "out/study";
    tripla::study::SpeedOptions speed;
    bool quick = false, no_plot = false;
    std::uint64_t seed = 1;
    app.add_option("-o,--out", out_dir, "output folder for study.json, study.md, the plot")
        ->capture_default_str();
    app.add_option("--runs", speed.runs, "timed runs per method (median reported)")
        ->check(CLI::Range(5, 1000))->capture_default_str();
    app.add_option("--seed", seed, "seed of the random triangles and rays")->capture_default_str();
    app.add_flag("--quick", quick, "fewer rays and shorter runs (a smoke test, not for the README)");
    app.add_flag("--no-plot", no_plot, "skip the matplotlib plot");
    if (const auto exit_code = tripla::tools::parse_command_line(app, argc, argv, "tripla_study")) return *exit_code;
    if (quick) {
        speed.min_seconds = 0.02;
        speed.large_rays = 1 << 14;
    }

    try {
        std::filesystem::create_directories(out_dir);
        nlohmann::ordered_json study;
        const tripla::Provenance p = tripla::provenance();
        study["machine"] = {{"cpu", p.cpu},
                            {"hardware_threads", p.hardware_threads},
                            {"compiler", p.compiler},
                            {"flags", p.flags},
                            {"git_revision", p.git_revision},
                            {"git_dirty", p.git_dirty}};
        study["settings"] = {{"runs", speed.runs}, {"seed", seed}, {"quick", quick},
                             {"tris_per_ray", speed.tris_per_ray},
                             {"min_seconds_per_run", speed.min_seconds}};
        std::cerr << "tripla_study: accuracy against the exact reference...\n";
        study["accuracy"] = tripla::study::run_accuracy(quick, seed);
        std::cerr << "tripla_study: timing (" << speed.runs << " runs per method)...\n";
        study["speed"] = tripla::study::run_speed(speed, seed);

        const std::filesystem::path dir(out_dir);
        tripla::write_text_atomically(dir / "study.json", study.dump(2) + "\n", true);
        tripla::write_text_atomically(dir / "study.md", tripla::study::markdown_report(study), true);
        std::cout << tripla::study::markdown_report(study);
        if (!no_plot) {
            // Debian's python3-matplotlib belongs to the system interpreter, which a user's
            // PATH may shadow (pyenv, venv).
            const std::string python =
                std::filesystem::exists("/usr/bin/python3") ? "/usr/bin/python3" : "python3";
            const std::string cmd = python + " " TRIPLA_SOURCE_DIR "/tools/study_isect/plot.py '" +
                                    (dir / "study.json").string() + "' '" +
                                    (dir / "speed_vs_error.png").string() + "'";
            if (std::system(cmd.c_str()) != 0)
                std::cerr << "tripla_study: the plot failed (is python3-matplotlib installed?)\n";
        }
        std::cerr << "tripla_study: wrote " << (dir / "study.json").string() << ", study.md"
                  << (no_plot ? "" : ", speed_vs_error.png") << "\n";
    } catch (const std::exception& e) {
        std::cerr << "tripla_study: " << e.what() << "\n";
        return 1;
    }
    return 0;
}
