#pragma once
/// `plan_render(scene, options)`: every decision a render makes before its long part, made
/// once: the camera, the image size, the pixels and samples of this run, and the memory it
/// will need. The app plans first (so a bad --camera, an impossible height, a crop outside
/// the image or a render over --max-memory fail in milliseconds, with the reason) and then
/// renders that plan; `render(scene, plan, options)` decides nothing again.
#include <cstdint>
#include <stdexcept>
#include <string>

#include "render/render_options.h"
#include "scene/camera.h"
#include "scene/scene.h"

namespace tripla {

/// Largest image side, from --width, --height or a camera's aspect ratio: 32768 = 2^15 (a
/// 32768² float RGB image is already 12 GiB).
inline constexpr std::uint32_t kMaxImageSide = 1u << 15;

struct ImageSize {
    std::uint32_t width = 0, height = 0;
};

/// The estimate checked against --max-memory before the render allocates (scene bytes as
/// loaded, the acceleration structure and the film).
struct RenderMemory {
    std::uint64_t scene = 0, accel = 0, film = 0;
    std::uint64_t total() const noexcept { return scene + accel + film; }
};

struct RenderPlan {
    Camera camera;
    std::string camera_name;  ///< the glTF camera's name, "camera" if unnamed, or "auto-framed"
    ImageSize image;          ///< the full image
    PixelRegion region;       ///< the pixels rendered: --crop, else the full image
    std::uint32_t sample_first = 0;       ///< first sample index taken
    std::uint32_t samples_per_pixel = 0;  ///< sample indices taken from sample_first on
    RenderMemory memory;

    /// Camera samples of the whole run (the progress bar's 100 %).
    std::uint64_t samples() const noexcept {
        return std::uint64_t{samples_per_pixel} * region.width() * region.height();
    }
};

/// Why a plan is impossible. `bad_scene_choice`: --camera names no camera of the scene (the
/// app exits 1, as for any problem with the scene). `bad_command_line`: the options cannot
/// work with this scene: zero spp, a height from the camera's aspect ratio outside
/// [1, kMaxImageSide], a crop or sample range outside the image (the app exits 2).
struct PlanError : std::invalid_argument {
    enum class Kind { bad_scene_choice, bad_command_line };
    PlanError(Kind k, const std::string& what) : std::invalid_argument(what), kind(k) {}
    Kind kind;
};

/// Throws PlanError with a message in the command line's words.
RenderPlan plan_render(const Scene& scene, const RenderOptions& options);

/// Empty when the crop lies inside an image of `size` and the sample range inside
/// [0, spp); else what is wrong, in the command line's words (e.g. "--crop 0,0,700,10
/// reaches outside the 640 x 480 image").
std::string split_error(const RenderOptions& options, ImageSize size);

}  // namespace tripla
