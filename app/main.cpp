// The tripla command line. It parses and validates options and calls into tripla_core; no
// rendering logic lives here.
#include <CLI/CLI.hpp>

#include <cstdio>
#include <string>

int main(int argc, char** argv) {
    if (!__builtin_cpu_supports("avx2") || !__builtin_cpu_supports("fma")) {
        std::fprintf(stderr, "tripla: this CPU lacks AVX2/FMA; tripla is built for x86-64-v3\n");
        return 1;
    }
    CLI::App app{"tripla: a path tracer built on the three-plane ray-triangle test"};
    app.set_version_flag("--version", "tripla 0.1.0");
    std::string scene;
    app.add_option("scene", scene, "glTF 2.0 scene (.gltf or .glb)")->check(CLI::ExistingFile);
    CLI11_PARSE(app, argc, argv);
    std::fprintf(stderr,
                 "tripla: rendering is not built yet (issue 5); see tools/ for the "
                 "intersection study\n");
    return 2;
}
