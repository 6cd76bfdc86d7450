#pragma once
// The outputs of a render against the files its scene read. output.h's check_outputs runs
// before the load and knows only the scene file and --env; the buffers and images a scene
// reads are known only once it is loaded (Scene::input_files), so this check runs right
// after the load and before the render. No output may be one of them, also not with --force.
#include <string>
#include <vector>

#include "scene/scene.h"

namespace tripla::app {

/// An output and the option that named it ("--preview"), for the message.
struct NamedOutput {
    std::string option;
    std::string path;  ///< empty: the option was not given
};

/// Empty when no output is one of `inputs`; else one line naming the output and the input:
/// "--preview tex/albedo.png: the same file as the scene's image tex/albedo.png; it would be
/// overwritten". An output that exists is compared by device and inode (stat(2) follows
/// symlinks, so a symlink to an input, a hard link of one, or a path through a symlinked
/// directory all match); one that does not exist yet cannot be an input.
std::string output_overwriting_input(const std::vector<NamedOutput>& outputs,
                                     const std::vector<SceneInputFile>& inputs);

}  // namespace tripla::app
