// The tripla command line. It parses and validates options and calls into tripla_core; no
// rendering logic lives here. Exit codes: 0 success, 1 a bad scene or an I/O failure (the
// message names the file), 2 a bad command line.
#include <chrono>
#include <cstdio>
#include <exception>
#include <filesystem>
#include <fstream>
#include <string>

#include "cli.h"
#include "env_option.h"
#include "exposure_check.h"
#include "input_files.h"
#include "merge_command.h"
#include "output.h"
#include "progress.h"
#include "signals.h"
#include "render/render.h"
#include "split/render_part.h"
#include "scene/scene_hash.h"
#include "render/timing_report.h"
#include "scene/gltf_load.h"
#include "io/elapsed.h"
#include "io/memory_budget.h"
#include "scene/scene_summary.h"

namespace {

tripla::LoadOptions load_options(const tripla::app::CliOptions& o) {
    tripla::LoadOptions options;
    options.max_memory_bytes = o.max_memory;
    options.light_units = o.light_units;
    options.instancing = o.instancing;
    options.shading = o.shading;
    return options;
}

// `tripla --info`: load, print the summary, exit 0; or print the loader's one-line error and
// exit 1.
int print_info(const tripla::app::CliOptions& o) {
    try {
        const auto start = std::chrono::steady_clock::now();
        const tripla::Scene scene = tripla::load_gltf(o.scene, load_options(o));
        std::fputs(tripla::scene_summary(scene, tripla::ms_since(start)).c_str(), stdout);
        if (!o.render.camera.empty())
            std::printf("camera:     [%zu] selected\n", tripla::select_camera(scene.cameras, o.render.camera));
        return 0;
    } catch (const tripla::SceneError& e) {
        const std::string what = e.what();
        // select_camera's messages do not know the file; the loader's start with it.
        if (what.rfind(o.scene, 0) == 0) std::fprintf(stderr, "tripla: %s\n", what.c_str());
        else std::fprintf(stderr, "tripla: %s: --camera %s: %s\n", o.scene.c_str(), o.render.camera.c_str(), what.c_str());
        return 1;
    }
}

int render_scene(const tripla::app::CliOptions& o) {
    // Every output is checked before any work: distinct, writable, replaceable.
    if (const std::string why = tripla::app::check_outputs(
            {{"--output", o.output, true}, {"--preview", o.preview, true}, {"--report", o.report, false}},
            o.env_file.empty() ? std::vector<std::string>{o.scene} : std::vector<std::string>{o.scene, o.env_file},
            o.force);
        !why.empty()) {
        std::fprintf(stderr, "tripla: %s\n", why.c_str());
        return 1;
    }
    tripla::ReportContext context;
    context.scene_path = o.scene;
    context.output_path = o.output;
    context.seed = o.render.seed;
    context.max_depth = o.render.max_depth;
    tripla::Scene scene;
    try {
        const auto start = std::chrono::steady_clock::now();
        scene = tripla::load_gltf(o.scene, load_options(o));
        context.load_ms = tripla::ms_since(start);
        context.triangles = scene.triangles.size();
    } catch (const tripla::SceneError& e) {
        std::fprintf(stderr, "tripla: %s\n", e.what());
        return 1;
    }
    if (const std::string why = tripla::app::output_overwriting_input(
            {{"--output", o.output}, {"--preview", o.preview}, {"--report", o.report}}, scene.input_files);
        !why.empty()) {
        std::fprintf(stderr, "tripla: %s\n", why.c_str());
        return 1;
    }
    for (const std::string& w : scene.warnings) std::fprintf(stderr, "tripla: warning: %s: %s\n", o.scene.c_str(), w.c_str());
    // Every decision before the long part, made once (render/render_plan.h).
    tripla::RenderPlan plan;
    try {
        plan = tripla::plan_render(scene, o.render);
    } catch (const tripla::PlanError& e) {
        std::fprintf(stderr, "tripla: %s: %s\n", o.scene.c_str(), e.what());
        return e.kind == tripla::PlanError::Kind::bad_scene_choice ? 1 : 2;
    }
    if (const tripla::RenderMemory& m = plan.memory; m.total() > o.max_memory) {
        std::fprintf(stderr,
                     "tripla: %s: the render needs an estimated %s (scene %s, acceleration structure %s, "
                     "image %s), over the memory limit of %s (--max-memory)\n",
                     o.scene.c_str(), tripla::format_bytes(m.total()).c_str(), tripla::format_bytes(m.scene).c_str(),
                     tripla::format_bytes(m.accel).c_str(), tripla::format_bytes(m.film).c_str(),
                     tripla::format_bytes(o.max_memory).c_str());
        return 1;
    }
    tripla::RenderOptions render_options = o.render;
    render_options.phase_times = !o.report.empty();  // the report's trace / shade / sample / film
    // The map is checked and budgeted from its header before its pixels are read.
    if (!o.env_file.empty()) {
        if (const std::string why = tripla::app::load_env_map(o.env_file, o.max_memory, plan.memory.total(),
                                                              render_options, context.env_load_ms);
            !why.empty()) {
            std::fprintf(stderr, "tripla: %s\n", why.c_str());
            return 1;
        }
        context.env_file = o.env_file;
    }
    tripla::RenderProvenance provenance;
    provenance.scene_hash = tripla::scene_hash(scene);
    provenance.scene = o.scene;
    provenance.seed = o.render.seed;
    provenance.max_depth = o.render.max_depth;
    provenance.environment = o.render.environment * o.render.environment_scale;
    if (render_options.environment_map)
        provenance.environment_map = tripla::environment_provenance(*render_options.environment_map,
                                                                    render_options.environment_scale,
                                                                    render_options.environment_rotate_deg);
    provenance.load_ms = context.load_ms;
    provenance.light_units = tripla::light_units_name(o.light_units);
    provenance.shading = tripla::shading_convention_name(o.shading);
    provenance.exposure_ev = o.exposure_ev;
    provenance.instancing = o.instancing == tripla::Instancing::flatten ? "off" : "auto";
    provenance.bvh_quality = o.render.bvh_quality == tripla::BvhQuality::high ? "high" : "fast";
    provenance.light_pick = o.render.light_pick == tripla::LightPick::power ? "alias"
                            : o.render.light_pick == tripla::LightPick::light_bvh ? "bvh"
                                                                                  : "auto";

    tripla::app::ProgressBar bar(plan.samples());
    tripla::RenderResult result;
    try {
        result = tripla::render(scene, plan, render_options, [&](double f) { bar.update(f); });
    } catch (const std::exception& e) {
        bar.finish();
        std::fprintf(stderr, "tripla: %s: %s\n", o.scene.c_str(), e.what());
        return 1;
    }
    bar.finish();
    try {
        const auto start = std::chrono::steady_clock::now();
        // Encoded and written as unnamed temporaries, then committed together: either every
        // output appears or none does.
        if (const std::string why = tripla::app::apply_checked_exposure(result.rgb, o.exposure_ev); !why.empty()) {
            std::fprintf(stderr, "tripla: %s\n", why.c_str());
            return 1;
        }
        std::vector<tripla::app::EncodedOutput> outputs = tripla::app::encode_images(o, result, provenance);
        context.write_ms = tripla::ms_since(start);
        if (!o.report.empty()) {
            const std::string json = tripla::timing_report_json(result.stats, context);
            outputs.push_back({o.report, std::vector<unsigned char>(json.begin(), json.end())});
        }
        tripla::app::write_outputs(outputs, o.force);
    } catch (const std::exception& e) {
        std::fprintf(stderr, "tripla: %s\n", e.what());
        return 1;
    }
    std::fprintf(stderr, "tripla: wrote %s: %s\n", o.output.c_str(),
                 tripla::timing_summary(result.stats, context).c_str());
    return 0;
}

}  // namespace

int main(int argc, char** argv) {
    if (!__builtin_cpu_supports("avx2") || !__builtin_cpu_supports("fma")) {
        std::fprintf(stderr, "tripla: this CPU lacks AVX2/FMA; tripla is built for x86-64-v3\n");
        return 1;
    }
    tripla::app::install_signal_handlers();
    int exit_code = 0;
    const auto options = tripla::app::parse_cli(argc, argv, exit_code);
    if (!options) return exit_code;
    if (options->merge) return tripla::app::run_merge(*options->merge);
    if (options->info) return print_info(*options);
    return render_scene(*options);
}
