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
#include "signals.h"
#include "image/exposure.h"
#include "render/render.h"
#include "split/render_part.h"
#include "scene/scene_hash.h"
#include "render/timing_report.h"
#include "scene/gltf_load.h"
#include "scene/memory_budget.h"
#include "scene/scene_summary.h"

namespace {

double ms_since(std::chrono::steady_clock::time_point start) {
    return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
}

tripla::LoadOptions load_options(const tripla::app::CliOptions& o) {
    tripla::LoadOptions options;
    options.max_memory_bytes = o.max_memory;
    options.light_units = o.light_units;
    return options;
}

// `tripla --info`: load, print the summary, exit 0; or print the loader's one-line error and
// exit 1.
int print_info(const tripla::app::CliOptions& o) {
    try {
        const auto start = std::chrono::steady_clock::now();
        const tripla::Scene scene = tripla::load_gltf(o.scene, load_options(o));
        std::fputs(tripla::scene_summary(scene, ms_since(start)).c_str(), stdout);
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

// Render-time memory per triangle beyond the scene's own arrays: the leaf records (48 B,
// geom/record_concept.h), tri_id, BVH nodes and the SAH builder's temporaries. Measured
// (README, "Reliability", memory estimate): peak RSS minus the scene's arrays minus the
// 130 MiB baseline of the process is 233 B per triangle at 2M triangles and 279 B at 500k;
// 300 B covers both.
constexpr std::uint64_t kRenderBytesPerTriangle = 300;

// The film: per pixel three double sums and two counters (image/film.h), eight more
// doubles with AOVs, and the result's floats (3 RGB + 7 AOV) and the EXR's copy of them.
std::uint64_t film_bytes(std::uint64_t pixels, bool aovs) {
    const std::uint64_t film = 3 * sizeof(double) + 2 * sizeof(std::uint32_t) + (aovs ? 8 * sizeof(double) : 0);
    const std::uint64_t result = (3 + (aovs ? 7 : 0)) * sizeof(float) * 2;
    return pixels * (film + result);
}

int render_scene(const tripla::app::CliOptions& o) {
    // Every output is checked before any work: distinct, writable, replaceable.
    if (const std::string why = tripla::app::check_outputs(
            {{"--output", o.output, true}, {"--preview", o.preview, true}, {"--report", o.report, false}},
            {o.scene}, o.force);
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
        context.load_ms = ms_since(start);
        context.triangles = scene.triangles.size();
    } catch (const tripla::SceneError& e) {
        std::fprintf(stderr, "tripla: %s\n", e.what());
        return 1;
    }
    // Choosing the camera may fail on a bad --camera: check before the long part.
    try {
        if (!o.render.camera.empty()) tripla::select_camera(scene.cameras, o.render.camera);
    } catch (const tripla::SceneError& e) {
        std::fprintf(stderr, "tripla: %s: --camera %s: %s\n", o.scene.c_str(), o.render.camera.c_str(), e.what());
        return 1;
    }
    for (const std::string& w : scene.warnings) std::fprintf(stderr, "tripla: warning: %s: %s\n", o.scene.c_str(), w.c_str());
    const tripla::ImageSize size = tripla::image_size(scene, o.render);
    // The height may come from the camera's aspectRatio: the same cap as --height.
    if (size.height == 0 || size.height > tripla::app::kMaxImageSide) {
        std::fprintf(stderr,
                     "tripla: %s: the camera's aspectRatio gives a %u x %u image for --width %u; the height "
                     "must be 1 to %u (set --height, or another --width)\n",
                     o.scene.c_str(), size.width, size.height, size.width, tripla::app::kMaxImageSide);
        return 2;
    }
    // A part of a split render must fit the image, whose height may come from the camera.
    if (const std::string why = tripla::split_error(o.render, size); !why.empty()) {
        std::fprintf(stderr, "tripla: %s\n", why.c_str());
        return 2;
    }
    const tripla::PixelRegion region = o.render.crop.value_or(tripla::PixelRegion{0, 0, size.width, size.height});
    {
        const bool aovs = o.render.aovs.albedo || o.render.aovs.normal || o.render.aovs.depth;
        const std::uint64_t scene_bytes = tripla::scene_bytes(scene);
        const std::uint64_t accel = scene.triangles.size() * kRenderBytesPerTriangle;
        const std::uint64_t film = film_bytes(std::uint64_t{region.width()} * region.height(), aovs);
        const std::uint64_t total = scene_bytes + accel + film;
        if (total > o.max_memory) {
            std::fprintf(stderr,
                         "tripla: %s: the render needs an estimated %s (scene %s, acceleration structure %s, "
                         "image %s), over the memory limit of %s (--max-memory)\n",
                         o.scene.c_str(), tripla::format_bytes(total).c_str(), tripla::format_bytes(scene_bytes).c_str(),
                         tripla::format_bytes(accel).c_str(), tripla::format_bytes(film).c_str(),
                         tripla::format_bytes(o.max_memory).c_str());
            return 1;
        }
    }
    tripla::RenderProvenance provenance;
    provenance.scene_hash = tripla::scene_hash(scene);
    provenance.scene = o.scene;
    provenance.seed = o.render.seed;
    provenance.max_depth = o.render.max_depth;
    provenance.environment = o.render.environment;
    provenance.load_ms = context.load_ms;
    provenance.light_units = tripla::light_units_name(o.light_units);
    provenance.exposure_ev = o.exposure_ev;

    const std::uint32_t spp = tripla::samples_taken(o.render);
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
        // Encoded and written as unnamed temporaries, then committed together: either every
        // output appears or none does.
        tripla::apply_exposure(result.rgb, o.exposure_ev);
        std::vector<tripla::app::EncodedOutput> outputs = tripla::app::encode_images(o, result, provenance);
        context.write_ms = ms_since(start);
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
