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
#include "merge_command.h"
#include "output.h"
#include "progress.h"
#include "render/render.h"
#include "render/render_part.h"
#include "render/scene_hash.h"
#include "render/timing_report.h"
#include "scene/gltf_load.h"
#include "scene/scene_summary.h"

namespace {

double ms_since(std::chrono::steady_clock::time_point start) {
    return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
}

// `tripla --info`: load, print the summary, exit 0; or print the loader's one-line error and
// exit 1.
int print_info(const std::string& file, const std::string& camera) {
    try {
        const auto start = std::chrono::steady_clock::now();
        const tripla::Scene scene = tripla::load_gltf(file);
        std::fputs(tripla::scene_summary(scene, ms_since(start)).c_str(), stdout);
        if (!camera.empty())
            std::printf("camera:     [%zu] selected\n", tripla::select_camera(scene.cameras, camera));
        return 0;
    } catch (const tripla::SceneError& e) {
        std::fprintf(stderr, "tripla: %s\n", e.what());
        return 1;
    }
}

int render_scene(const tripla::app::CliOptions& o) {
    tripla::ReportContext context;
    context.scene_path = o.scene;
    context.output_path = o.output;
    context.seed = o.render.seed;
    context.max_depth = o.render.max_depth;
    tripla::Scene scene;
    try {
        const auto start = std::chrono::steady_clock::now();
        scene = tripla::load_gltf(o.scene);
        context.load_ms = ms_since(start);
        context.triangles = scene.triangles.size();
        // Choosing the camera may fail on a bad --camera: check before the long part.
        if (!o.render.camera.empty()) tripla::select_camera(scene.cameras, o.render.camera);
    } catch (const tripla::SceneError& e) {
        std::fprintf(stderr, "tripla: %s\n", e.what());
        return 1;
    }
    for (const std::string& w : scene.warnings) std::fprintf(stderr, "tripla: warning: %s: %s\n", o.scene.c_str(), w.c_str());
    // A part of a split render must fit the image, whose height may come from the camera.
    const tripla::ImageSize size = tripla::image_size(scene, o.render);
    if (const std::string why = tripla::split_error(o.render, size); !why.empty()) {
        std::fprintf(stderr, "tripla: %s\n", why.c_str());
        return 2;
    }
    tripla::RenderProvenance provenance;
    try {
        provenance.scene_hash = tripla::scene_hash(o.scene);
    } catch (const std::exception& e) {
        std::fprintf(stderr, "tripla: %s\n", e.what());
        return 1;
    }
    provenance.scene = o.scene;
    provenance.seed = o.render.seed;
    provenance.max_depth = o.render.max_depth;
    provenance.environment = o.render.environment;
    provenance.load_ms = context.load_ms;
    // Refuse early when an output cannot be written, rather than after the render.
    for (const std::string& path : {o.output, o.report, o.preview}) {
        if (path.empty()) continue;
        std::string why;
        if (!tripla::app::output_writable(path, o.force, why)) {
            std::fprintf(stderr, "tripla: %s: %s\n", path.c_str(), why.c_str());
            return 1;
        }
    }

    const tripla::PixelRegion region = o.render.crop.value_or(tripla::PixelRegion{0, 0, size.width, size.height});
    const std::uint32_t spp = o.render.sample_count ? o.render.sample_count : o.render.spp - o.render.sample_first;
    const std::uint64_t samples = static_cast<std::uint64_t>(spp) * region.width() * region.height();
    tripla::app::ProgressBar bar(samples);
    tripla::RenderResult result;
    try {
        result = tripla::render(scene, o.render, [&](double f) { bar.update(f); });
    } catch (const std::exception& e) {
        bar.finish();
        std::fprintf(stderr, "tripla: %s: %s\n", o.scene.c_str(), e.what());
        return 1;
    }
    bar.finish();
    try {
        const auto start = std::chrono::steady_clock::now();
        tripla::app::write_image(o, result, provenance);
        context.write_ms = ms_since(start);
        if (!o.report.empty())
            tripla::write_text_atomically(o.report, tripla::timing_report_json(result.stats, context), o.force);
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
    int exit_code = 0;
    const auto options = tripla::app::parse_cli(argc, argv, exit_code);
    if (!options) return exit_code;
    if (options->merge) return tripla::app::run_merge(*options->merge);
    if (options->info) return print_info(options->scene, options->render.camera);
    return render_scene(*options);
}
