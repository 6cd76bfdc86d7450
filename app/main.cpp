// The tripla command line. It parses and validates options and calls into tripla_core; no
// rendering logic lives here.
#include <CLI/CLI.hpp>

#include <chrono>
#include <cstdio>
#include <string>

#include "scene/gltf_load.h"
#include "scene/scene_summary.h"

namespace {

// `tripla --info`: load, print the summary, exit 0; or print the loader's one-line error and
// exit 1.
int print_info(const std::string& file, const std::string& camera) {
    try {
        const auto start = std::chrono::steady_clock::now();
        const tripla::Scene scene = tripla::load_gltf(file);
        const std::chrono::duration<double, std::milli> load = std::chrono::steady_clock::now() - start;
        std::fputs(tripla::scene_summary(scene, load.count()).c_str(), stdout);
        if (!camera.empty())
            std::printf("camera:     [%zu] selected\n", tripla::select_camera(scene.cameras, camera));
        return 0;
    } catch (const tripla::SceneError& e) {
        std::fprintf(stderr, "tripla: %s\n", e.what());
        return 1;
    }
}

}  // namespace

int main(int argc, char** argv) {
    if (!__builtin_cpu_supports("avx2") || !__builtin_cpu_supports("fma")) {
        std::fprintf(stderr, "tripla: this CPU lacks AVX2/FMA; tripla is built for x86-64-v3\n");
        return 1;
    }
    CLI::App app{"tripla: a path tracer built on the three-plane ray-triangle test"};
    app.set_version_flag("--version", "tripla 0.1.0");
    std::string scene;
    app.add_option("scene", scene, "glTF 2.0 scene (.gltf or .glb)")->check(CLI::ExistingFile);
    bool info = false;
    app.add_flag("--info", info, "print a summary of the scene and exit");
    std::string camera;
    app.add_option("--camera", camera, "camera index or name (default: the first perspective one)");
    CLI11_PARSE(app, argc, argv);
    if (info) {
        if (scene.empty()) {
            std::fprintf(stderr, "tripla: --info needs a scene file\n");
            return 1;
        }
        return print_info(scene, camera);
    }
    std::fprintf(stderr,
                 "tripla: rendering is not built yet (issue 5); see tools/ for the "
                 "intersection study\n");
    return 2;
}
