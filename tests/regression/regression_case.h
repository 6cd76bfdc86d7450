#pragma once
/// The image regression cases: which scene, camera, resolution and sample counts each
/// stored reference is rendered with, the thresholds its low-spp comparison must stay
/// under, and the one comparison that the tests (regression_test.cpp), the reference
/// generator (make_refs.cpp, tools/make_refs.sh) and the noise measurement all share, so
/// the numbers in README.md are measured with the code that applies them.
///
/// The comparison has three metrics, each with a threshold a small factor above its
/// measured seed-to-seed noise (README.md, "Noise and thresholds"):
/// - rel_mse at full resolution: per-pixel garbage (NaN-free but wrong pixels, acne,
///   fireflies, a broken texture lookup);
/// - rel_mse of 8 x 8 block means (core/image/box_downsample.h): local biases, which
///   per-pixel noise hides at low spp;
/// - the per-channel ratio of image means: a global bias (a lost factor pi, a light 5 %
///   too bright).
/// Thread safety: the functions are pure except the scene cache, which is not thread safe.
#include <cstdint>
#include <filesystem>
#include <span>
#include <string>
#include <string_view>

#include "image/image.h"
#include "render/render.h"
#include "render/render_options.h"
#include "scene/scene.h"

namespace tripla::regression {

/// Side of the square blocks averaged before the block rel_mse: 8 x 8 = 64 pixels divide
/// the noise's part of rel_mse by ~64 (README.md, table 1, shows it), and a 64 x 48 image
/// still has 48 blocks to localise a bias.
inline constexpr int kBlock = 8;

/// Seeds: the references use one no test render uses, so test and reference noise are
/// independent (Owen scrambling with different seeds is).
inline constexpr std::uint32_t kReferenceSeed = 1000;
inline constexpr std::uint32_t kTestSeed = 1;

struct Thresholds {
    double rel_mse = 0;        ///< full resolution, epsilon 1e-2 (image_metrics.h)
    double block_rel_mse = 0;  ///< of kBlock x kBlock block means
    double mean_ratio = 0;     ///< max over R, G, B of |mean(test) / mean(ref) - 1|
};

struct Case {
    std::string_view name;    ///< also the reference file name: refs/<name>.exr
    std::string_view scene;   ///< file in scenes/
    std::string_view camera;  ///< RenderOptions::camera: index or name; empty = the first
    std::uint32_t max_depth = 0;
    std::uint32_t width = 0, height = 0;
    std::uint32_t test_spp = 0, ref_spp = 0;
    Thresholds thresholds;
};

std::span<const Case> cases();
/// Throws std::invalid_argument for an unknown name.
const Case& find_case(std::string_view name);

std::filesystem::path scene_path(const Case& c);
/// tests/regression/refs/<name>.exr in the source tree.
std::filesystem::path reference_path(const Case& c);

/// Loads a project scene once per process (not thread safe).
const Scene& cached_scene(std::string_view file);

/// The case's camera, max_depth and size; all hardware threads.
RenderOptions options(const Case& c, IsectKind isect, std::uint32_t spp, std::uint32_t seed);

/// The R, G, B channels of a render.
Image rgb_image(const RenderResult& r);

/// Renders `scene` (the case's scene unless another, e.g. a modified copy, is given).
Image render_case(const Case& c, IsectKind isect, std::uint32_t spp, std::uint32_t seed);
Image render_case(const Case& c, const Scene& scene, IsectKind isect, std::uint32_t spp,
                  std::uint32_t seed);

struct Metrics {
    double rel_mse = 0;
    double block_rel_mse = 0;
    double mean_ratio = 0;  ///< max over channels of |ratio - 1| (inf if a mean is 0)
    std::size_t nonfinite_pixels = 0;
};

/// The three metrics of `test` against `reference` (same size, channels R, G, B). Calls
/// image_metrics and box_downsample only; throws std::invalid_argument on a mismatch.
Metrics compare(const Image& test, const Image& reference);

/// Empty when every metric is under its threshold and no pixel is non-finite; else one
/// line per failure, "metric value > threshold".
std::string failures(const Metrics& m, const Thresholds& t);

/// "rel_mse 1.2e-02 block 3.4e-04 mean_ratio 5.6e-03" for messages and tools.
std::string to_string(const Metrics& m);

}  // namespace tripla::regression
