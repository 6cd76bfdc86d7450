#pragma once
// Writing what a render produced: the EXR (with AOV channels and provenance metadata), the
// PNG preview and the timing report, each atomically (never a partial file under the
// final name) and never replacing an existing file unless --force.
#include <string>

#include "cli.h"
#include "image/atomic_file.h"
#include "render/render.h"
#include "render/render_part.h"
#include "scene/scene.h"

namespace tripla::app {

/// False (with the reason) when `path` cannot be written: its directory is missing or not
/// writable, or the file exists and `force` is off. Checked before rendering.
bool output_writable(const std::string& path, bool force, std::string& why);

/// The EXR (render/render_part.h: channels, metadata, a crop's data window) and, if asked,
/// the PNG preview. Throws ImageIoError naming the file.
void write_image(const CliOptions& options, const RenderResult& result, const RenderProvenance& provenance);

}  // namespace tripla::app
