#pragma once
/// Internal to the glTF loader (gltf_load.cpp): the callbacks through which tinygltf reads
/// every file besides the scene itself (buffers, images) and keeps images undecoded. Not a
/// public header.
#include <tiny_gltf.h>

#include <cstdint>
#include <string>

#include "io/memory_budget.h"
#include "scene/load_options.h"
#include "scene/scene.h"
#include "scene/scene_hash.h"

namespace tripla::detail {

// The state tinygltf's file callbacks share with the load: every external file goes through
// read_external (gltf_files.cpp), so each is a regular file read up to the limits, charged
// to the budget, hashed (Scene::content_hash) and recorded (Scene::input_files), and nothing
// outside the scene's folder is opened: a URI that leads out of it, by '../' (also
// percent-encoded) or through a symlink that resolves outside, is refused.
struct FileReads {
    const LoadOptions* options = nullptr;
    MemoryBudget* budget = nullptr;
    std::string prefix;  // the base directory as tinygltf joins it, with its '/'
    std::string root;    // the scene's folder, resolved by realpath(3); empty if it cannot be
    std::string refused;  // why the first URI that leads outside the folder was refused
    std::vector<SceneInputFile> files;  // every file opened, in order (roles set afterwards)
    std::uint64_t hash = fnv1a64_basis;
    std::string budget_error;  // set when a file would exceed the budget (not thrown
                               // through tinygltf's frames)
};

/// Points `loader`'s image loader and file callbacks at `reads`, which must outlive the
/// load: external files are read as above, images are kept as their encoded bytes, and
/// nothing is written.
void use_checked_files(tinygltf::TinyGLTF& loader, FileReads& reads);

/// The scene's folder for FileReads::root: realpath of `base_dir` ("" is the working
/// directory), or empty when it cannot be resolved (then no external file is opened).
std::string resolved_folder(const std::string& base_dir);

/// A URI as tinygltf 2.7 decodes it before joining it to the folder (its dlib::urldecode:
/// %XX is the byte XX, '+' is a space), so roles and messages match the paths it opens.
std::string decoded_uri(const std::string& uri);

/// Sets the role of each of `reads.files` (buffer or image) from the model's URIs.
void assign_roles(FileReads& reads, const tinygltf::Model& model);

}  // namespace tripla::detail
