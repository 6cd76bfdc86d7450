// tripla_blender_match: renders every Blender case (blender_case.h) with several seeds at
// the test's spp and prints the metrics against its Cycles reference, the numbers the
// thresholds and README.md's "Blender scenes" table come from.
//   tripla_blender_match [--seeds N] [--spp S] [--case NAME]
#include <CLI/CLI.hpp>

#include <algorithm>
#include <cstdio>

#include "blender_case.h"
#include "image/exr_io.h"

int main(int argc, char** argv) {
    using namespace tripla;
    using namespace tripla::regression;
    CLI::App app{"Metrics of tripla against Cycles on the Blender scenes, over seeds 100.."};
    std::uint32_t seeds = 8, spp = kBlenderTestSpp;
    std::string only;
    app.add_option("--seeds", seeds, "seeds per case")->check(CLI::Range(1u, 64u));
    app.add_option("--spp", spp, "samples per pixel")->check(CLI::Range(1u, 1u << 20));
    app.add_option("--case", only, "only this case");
    CLI11_PARSE(app, argc, argv);
    std::printf("| case | rel_mse mean / max | block_rel_mse mean / max | mean_ratio mean / max |\n");
    std::printf("|---|---|---|---|\n");
    for (const BlenderCase& c : blender_cases()) {
        if (!only.empty() && c.name != only) continue;
        const Image ref = read_exr(blender_reference_path(c)).image;
        Metrics sum, worst;
        for (std::uint32_t s = 0; s < seeds; ++s) {
            const Metrics m = compare(render_blender(blender_scene(c), IsectKind{}, spp, 100 + s), ref);
            sum.rel_mse += m.rel_mse;
            sum.block_rel_mse += m.block_rel_mse;
            sum.mean_ratio += m.mean_ratio;
            worst.rel_mse = std::max(worst.rel_mse, m.rel_mse);
            worst.block_rel_mse = std::max(worst.block_rel_mse, m.block_rel_mse);
            worst.mean_ratio = std::max(worst.mean_ratio, m.mean_ratio);
        }
        const double n = seeds;
        std::printf("| %s | %.2e / %.2e | %.2e / %.2e | %.2e / %.2e |\n", std::string(c.name).c_str(),
                    sum.rel_mse / n, worst.rel_mse, sum.block_rel_mse / n, worst.block_rel_mse,
                    sum.mean_ratio / n, worst.mean_ratio);
    }
    return 0;
}
