// tripla_regression_refs: writes the stored references of the image regression tests and
// measures the noise their thresholds are set from. tools/make_refs.sh is the documented way
// to run it (README.md in this directory).
//
//   tripla_regression_refs make [--case NAME] [--out-dir DIR] [--force]
//   tripla_regression_refs noise [--case NAME] [--isect RECORD] [--pairs K] [--spp N]
//
// RECORD is any shipped triangle record (geom/records.h's ShippedRecords, `tripla --help`
// lists them); the default is the registry's first, the record the references are made with.
// `make` renders each case at ref_spp with the reference seed and writes half-float EXRs
// (refuses to replace an existing file without --force). `noise` prints, per case, the
// metrics of regression_case.h between two seeds at test_spp (K pairs), of K test renders
// against the stored reference, and of those renders scaled by 1.05, as a markdown table.
// Exit codes: 0 done, 1 an image could not be written or read, 2 a bad command line.
#include <CLI/CLI.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

#include "image/exr_io.h"
#include "image/image_metrics.h"
#include "regression_case.h"

namespace reg = tripla::regression;

namespace {

std::vector<const reg::Case*> selected(const std::string& name) {
    std::vector<const reg::Case*> out;
    for (const reg::Case& c : reg::cases())
        if (name.empty() || c.name == name) out.push_back(&c);
    return out;
}

// Half keeps 11 significant bits, i.e. a relative rounding error <= 2^-12 per value, so its
// rel_mse contribution is <= 2^-24 ~ 6e-8: far below any threshold in the table. Checked
// here against the float image instead of trusted.
int make(const std::string& name, const std::filesystem::path& out_dir, bool force) {
    const auto todo = selected(name);
    if (!force) {
        bool exists = false;
        for (const reg::Case* c : todo) {
            const auto path = out_dir / reg::reference_path(*c).filename();
            if (std::filesystem::exists(path)) {
                std::fprintf(stderr, "tripla_regression_refs: %s exists (use --force to replace it)\n",
                             path.c_str());
                exists = true;
            }
        }
        if (exists) return 1;
    }
    for (const reg::Case* c : todo) {
        const auto path = out_dir / reg::reference_path(*c).filename();
        const tripla::Image image =
            reg::render_case(*c, tripla::IsectKind{}, c->ref_spp, reg::kReferenceSeed);
        const std::vector<tripla::ImageAttribute> metadata = {
            {"tripla:scene", std::string(c->scene)},
            {"tripla:isect", std::string(tripla::isect_name(tripla::IsectKind{}))},
            {"tripla:spp", static_cast<int>(c->ref_spp)},
            {"tripla:seed", static_cast<int>(reg::kReferenceSeed)}};
        try {
            tripla::write_exr(path, image, metadata, tripla::ExrPixelType::half, force);
            const tripla::Image back = tripla::read_exr(path).image;
            std::printf("%s: %dx%d, %u spp, %ju bytes, rel_mse(half, float) %.2e\n", path.c_str(),
                        image.width, image.height, c->ref_spp,
                        static_cast<std::uintmax_t>(std::filesystem::file_size(path)),
                        tripla::rel_mse(back, image));
        } catch (const tripla::ImageIoError& e) {
            std::fprintf(stderr, "tripla_regression_refs: %s\n", e.what());
            return 1;
        }
    }
    return 0;
}

struct Summary {
    double mean = 0, max = 0;
    void add(double v, int n) {
        mean += v / n;
        max = std::max(max, v);
    }
};

struct Row {
    Summary rel_mse, block, ratio;
    void add(const reg::Metrics& m, int n) {
        rel_mse.add(m.rel_mse, n);
        block.add(m.block_rel_mse, n);
        ratio.add(m.mean_ratio, n);
    }
};

void print_row(const char* scene, const char* what, const Row& r) {
    std::printf("| %s | %s | %.2e / %.2e | %.2e / %.2e | %.2e / %.2e |\n", scene, what,
                r.rel_mse.mean, r.rel_mse.max, r.block.mean, r.block.max, r.ratio.mean,
                r.ratio.max);
}

int noise(const std::string& name, tripla::IsectKind isect, int pairs, std::uint32_t spp_override) {
    std::printf("isect %s, %d seed pairs; each cell: mean / max over the pairs or seeds\n\n",
                std::string(tripla::isect_name(isect)).c_str(), pairs);
    std::printf("| case | compared | rel_mse | block_rel_mse | mean_ratio |\n|---|---|---|---|---|\n");
    for (const reg::Case* c : selected(name)) {
        tripla::Image reference;
        try {
            reference = tripla::read_exr(reg::reference_path(*c)).image;
        } catch (const tripla::ImageIoError& e) {
            std::fprintf(stderr, "tripla_regression_refs: %s\n", e.what());
            return 1;
        }
        const std::uint32_t spp = spp_override ? spp_override : c->test_spp;
        Row seeds, vs_ref, biased;
        for (int k = 0; k < pairs; ++k) {
            // Seeds 100 + 2k and 101 + 2k: never the test's or the reference's.
            const auto seed = static_cast<std::uint32_t>(100 + 2 * k);
            const tripla::Image a = reg::render_case(*c, isect, spp, seed);
            const tripla::Image b = reg::render_case(*c, isect, spp, seed + 1);
            seeds.add(reg::compare(a, b), pairs);
            vs_ref.add(reg::compare(a, reference), pairs);
            tripla::Image scaled = a;
            for (float& v : scaled.pixels) v *= 1.05f;
            biased.add(reg::compare(scaled, reference), pairs);
        }
        const std::string label = std::string(c->name) + " (" + std::to_string(c->width) + "x" +
                                  std::to_string(c->height) + ", " + std::to_string(spp) +
                                  " spp)";
        print_row(label.c_str(), "seed vs seed", seeds);
        print_row("", "test vs reference", vs_ref);
        print_row("", "1.05 x test vs reference", biased);
        const reg::Thresholds& t = c->thresholds;
        std::printf("| | thresholds | %.2e | %.2e | %.2e |\n", t.rel_mse, t.block_rel_mse,
                    t.mean_ratio);
        std::fflush(stdout);
    }
    return 0;
}

}  // namespace

int main(int argc, char** argv) {
    CLI::App app{"Writes the image regression references and measures their noise"};
    app.require_subcommand(1);
    std::string name, isect_value(tripla::isect_name(tripla::IsectKind{}));
    std::filesystem::path out_dir = reg::reference_path(reg::cases()[0]).parent_path();
    bool force = false;
    int pairs = 8;
    std::uint32_t spp = 0;
    CLI::App* make_cmd = app.add_subcommand("make", "render the references (half-float EXR)");
    make_cmd->add_option("--case", name, "only this case (default: all)");
    make_cmd->add_option("--out-dir", out_dir, "directory (default: tests/regression/refs)")
        ->check(CLI::ExistingDirectory)
        ->capture_default_str();
    make_cmd->add_flag("-f,--force", force, "replace existing references");
    CLI::App* noise_cmd = app.add_subcommand("noise", "measure the metrics' seed-to-seed noise");
    noise_cmd->add_option("--case", name, "only this case (default: all)");
    noise_cmd->add_option("--isect", isect_value, "ray-triangle test: " + tripla::isect_help())
        ->capture_default_str();
    noise_cmd->add_option("--pairs", pairs, "seed pairs")->check(CLI::Range(1, 1000))->capture_default_str();
    noise_cmd->add_option("--spp", spp, "samples per pixel (default: the case's test_spp)")
        ->check(CLI::Range(1u, 1u << 20));
    try {
        app.parse(argc, argv);
    } catch (const CLI::ParseError& e) {
        // --help prints and succeeds; every other parse error is a usage error, exit 2.
        const int code = app.exit(e);
        return code == 0 ? 0 : 2;
    }
    if (!name.empty()) {
        try {
            reg::find_case(name);
        } catch (const std::invalid_argument& e) {
            std::fprintf(stderr, "tripla_regression_refs: %s\n", e.what());
            return 2;
        }
    }
    if (*make_cmd) return make(name, out_dir, force);
    const auto isect = tripla::parse_isect(isect_value);
    if (!isect) {
        std::fprintf(stderr, "tripla_regression_refs: unknown --isect %s\n", isect_value.c_str());
        return 2;
    }
    return noise(name, *isect, pairs, spp);
}
