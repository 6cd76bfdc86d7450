#include "input_files.h"

#include <sys/stat.h>

#include "io/message_text.h"

namespace tripla::app {

namespace {

std::string role_name(SceneInputFile::Role role) {
    switch (role) {
        case SceneInputFile::Role::scene:
            return "the scene file";
        case SceneInputFile::Role::buffer:
            return "the scene's buffer";
        case SceneInputFile::Role::image:
            return "the scene's image";
        case SceneInputFile::Role::other:
            break;
    }
    return "the scene's file";
}

}  // namespace

std::string output_overwriting_input(const std::vector<NamedOutput>& outputs,
                                     const std::vector<SceneInputFile>& inputs) {
    for (const NamedOutput& o : outputs) {
        struct stat st {};
        if (o.path.empty() || ::stat(o.path.c_str(), &st) != 0) continue;
        for (const SceneInputFile& in : inputs)
            if (static_cast<std::uint64_t>(st.st_dev) == in.device && static_cast<std::uint64_t>(st.st_ino) == in.inode)
                return o.option + " " + printable(o.path, 400) + ": the same file as " + role_name(in.role) + " " +
                       printable(in.name, 400) + "; it would be overwritten";
    }
    return {};
}

}  // namespace tripla::app
