#pragma once
// Writing what a run produced: the EXR (with AOV channels and provenance metadata), the
// PNG preview and the timing report. Every output is checked before any work (check_outputs)
// and written through image/atomic_file.h: all files are encoded and written as unnamed
// temporaries first, then committed together, so a failure in any leaves the files from
// before (none, or the old ones with --force).
// Nothing is replaced unless --force, and --force replaces only regular files.
#include <string>
#include <vector>

#include "cli.h"
#include "image/atomic_file.h"
#include "render/render.h"
#include "split/render_part.h"
#include "scene/scene.h"

namespace tripla::app {

/// An output path and the option that named it, for messages ("--report r.json: ...").
struct OutputPath {
    std::string option;
    std::string path;
    bool image = false;  ///< an image: OpenImageIO must have a writer for its extension
};

/// Empty when every output can be written; else one line naming the option and file and
/// the reason: two outputs (or an output and an input) are the same file, a directory is
/// missing or refuses new files, no writer for the extension, the target exists (without
/// `force`) or is not a regular file (a directory, device, FIFO or symlink, even with
/// `force`), or its name (or the hidden names derived from it) is too long for the file
/// system. Creates nothing of its own; first it finishes or removes, with a note on stderr,
/// what a killed run left beside these outputs and inputs (recover_interrupted_outputs).
std::string check_outputs(const std::vector<OutputPath>& outputs,
                          const std::vector<std::string>& inputs, bool force);

/// One encoded output.
struct EncodedOutput {
    std::string path;
    std::vector<unsigned char> bytes;
};

/// Writes every output as an unnamed temporary, then commits them together
/// (image/atomic_file.h). Throws ImageIoError naming the file; then no output was made.
void write_outputs(const std::vector<EncodedOutput>& outputs, bool force);

/// The EXR (split/render_part.h: channels, metadata, a crop's data window) and, if asked,
/// the PNG preview of a render, encoded.
std::vector<EncodedOutput> encode_images(const CliOptions& options, const RenderResult& result,
                                         const RenderProvenance& provenance);

}  // namespace tripla::app
