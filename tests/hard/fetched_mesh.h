#pragma once
/// A real mesh of scenes/fetched/ (tools/fetch_scenes.sh) for a hard-case test, loaded
/// without textures. Missing, the test skips, except under CI (the CI variable set, as
/// .ci/run does), which fetches the meshes first, so there a missing file fails the test:
///   TRIPLA_LOAD_FETCHED_MESH(scene, "armadillo.glb");
/// Needs TRIPLA_SOURCE_DIR (tests/hard/CMakeLists.txt).
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <optional>
#include <string>

#include "scene/gltf_load.h"

namespace tripla::hard {

struct FetchedMesh {
    std::optional<Scene> scene;
    std::string missing;  ///< why there is no scene
    bool required = false;
};

inline FetchedMesh load_fetched_mesh(const std::string& name) {
    const std::filesystem::path file = std::filesystem::path(TRIPLA_SOURCE_DIR) / "scenes/fetched" / name;
    FetchedMesh out;
    if (!std::filesystem::exists(file)) {
        out.required = std::getenv("CI") != nullptr;
        out.missing = file.string() + " is missing: run tools/fetch_scenes.sh" +
                      (out.required ? " (CI is set, and .ci/run fetches it)" : "");
        return out;
    }
    LoadOptions options;
    options.load_textures = false;
    out.scene = load_gltf(file, options);
    return out;
}

}  // namespace tripla::hard

/// Declares `const Scene& var`, or skips (fails under CI) the calling test.
#define TRIPLA_LOAD_FETCHED_MESH(var, name)                                   \
    const ::tripla::hard::FetchedMesh var##_fetched = ::tripla::hard::load_fetched_mesh(name); \
    if (!var##_fetched.scene) {                                               \
        if (var##_fetched.required) FAIL() << var##_fetched.missing;          \
        GTEST_SKIP() << var##_fetched.missing;                                \
    }                                                                         \
    const ::tripla::Scene& var = *var##_fetched.scene
