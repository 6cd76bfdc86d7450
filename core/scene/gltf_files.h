#pragma once
/// Internal to the glTF loader (gltf_load.cpp): the callbacks through which tinygltf reads
/// every file besides the scene itself (buffers, images) and keeps images undecoded. Not a
/// public header.
#include <tiny_gltf.h>

#include <cstdint>
#include <string>

#include "io/memory_budget.h"
#include "scene/load_options.h"
#include "scene/scene_hash.h"

namespace tripla::detail {

// The state tinygltf's file callbacks share with the load: every external file goes through
// read_external (gltf_files.cpp), so each is a regular file read up to the limits, charged
// to the budget and hashed (Scene::content_hash), and nothing outside the scene's directory
// is found.
struct FileReads {
    const LoadOptions* options = nullptr;
    MemoryBudget* budget = nullptr;
    std::string prefix;  // the base directory as tinygltf joins it, with its '/'
    std::uint64_t hash = fnv1a64_basis;
    std::string budget_error;  // set when a file would exceed the budget (not thrown
                               // through tinygltf's frames)
};

/// Points `loader`'s image loader and file callbacks at `reads`, which must outlive the
/// load: external files are read as above, images are kept as their encoded bytes, and
/// nothing is written.
void use_checked_files(tinygltf::TinyGLTF& loader, FileReads& reads);

}  // namespace tripla::detail
