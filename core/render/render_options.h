#pragma once
/// What `tripla` renders and how: the options the command line validates and passes to
/// `render()`. Values only.
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "color/spectrum.h"
#include "image/film.h"
#include "render/bounce_trace.h"
#include "render/light_pick.h"

namespace tripla {

/// The BVH build quality: fast (binned SAH) or high (with spatial splits; render/accel.h).
enum class BvhQuality : std::uint8_t { fast, high };

struct EnvironmentMap;

/// The triangle record a render traverses with (`--isect`): an index into ShippedRecords,
/// the registry of geom/records.h, whose first record is the default. render() chooses the
/// record's template from it once (render/render.cpp); everything below is a
/// template on the record type. Names, parsing and help are derived from the registry.
struct IsectKind {
    std::uint8_t index = 0;
    friend bool operator==(IsectKind, IsectKind) = default;
};

/// The record's name(): the `--isect` value and the report's "isect".
std::string_view isect_name(IsectKind kind) noexcept;
/// Parses an `--isect` value; nullopt when unknown.
std::optional<IsectKind> parse_isect(std::string_view name) noexcept;
/// Every `--isect` value, in the registry's order.
std::vector<IsectKind> isect_kinds();
/// "name: summary; ..." for `--help`.
std::string isect_help();

/// The integrator (`--integrator`): the per-path loop (render/integrator.h), the batched
/// stream (render/batched_integrator.h), or automatic: batched where it is supported and was
/// measured faster (render/integrator_choice.h). Both give the same image, bit for bit.
enum class IntegratorKind : std::uint8_t { automatic, path, batched };

/// The AOVs to write (`--aov`): the film's selection (image/film.h).
using AovSet = AovSelection;

/// A rectangle of pixels of the full image, [x0, x1) x [y0, y1), rows from the top
/// (`--crop x0,y0,x1,y1`).
struct PixelRegion {
    std::uint32_t x0 = 0, y0 = 0, x1 = 0, y1 = 0;
    std::uint32_t width() const noexcept { return x1 - x0; }
    std::uint32_t height() const noexcept { return y1 - y0; }
    bool empty() const noexcept { return x1 <= x0 || y1 <= y0; }
    friend bool operator==(const PixelRegion&, const PixelRegion&) = default;
};

struct RenderOptions {
    IsectKind isect;  ///< default: the registry's first record
    std::uint32_t spp = 16;  ///< samples per pixel of the whole render: sample indices [0, spp)
    std::uint32_t width = 0;   ///< 0: 640
    std::uint32_t height = 0;  ///< 0: from the camera's aspect ratio, else 3/4 of the width
    std::uint32_t max_depth = 8;  ///< path vertices after the camera (1 = direct light only)
    std::uint32_t threads = 0;    ///< 0: all hardware threads
    std::uint32_t seed = 0;
    std::string camera;          ///< index or name; empty: the first camera, else framed
    Spectrum environment{0, 0, 0};  ///< constant radiance of escaped rays
    AovSet aovs;
    double time_limit_s = 0;  ///< 0: none; else stop after the pass running at that time

    // A part of a split render (`--crop`, `--sample-range`; split/merge_parts.h puts parts
    // back together). Every sample is a pure function of (pixel of the full image, sample
    // index, seed), so a part computes exactly the values the whole render would there.
    std::optional<PixelRegion> crop;  ///< only these pixels of the full image; nullopt: all
    std::uint32_t sample_first = 0;   ///< first sample index taken
    std::uint32_t sample_count = 0;   ///< samples taken from sample_first; 0: up to spp

    // The HDR environment (`--env FILE`, `--env-scale`, `--env-rotate`; render/env_map_light.h).
    std::shared_ptr<const EnvironmentMap> environment_map;  ///< null: the constant `environment`
    float environment_scale = 1;       ///< multiplies the map or the constant
    float environment_rotate_deg = 0;  ///< turns the map about +Y (right-handed)
    /// Profile the render's phases (trace / shade / sample / film, render/phase_timer.h);
    /// `tripla --report` sets it. Images are the same bits either way.
    bool phase_times = false;
    /// The BVH build (`--bvh-quality`): fast, or high with spatial splits (bvh/sah_spatial.h),
    /// which cost build time and memory and pay on scenes of long, overlapping triangles.
    BvhQuality bvh_quality = BvhQuality::fast;
    IntegratorKind integrator = IntegratorKind::automatic;
    /// How the batched integrator traces bounce rays (render/bounce_trace.h): by the BVH's
    /// size, or forced (the tests force each). Images are the same bits either way.
    BounceTrace bounce_trace = BounceTrace::automatic;
    /// How next-event estimation picks a light (`--light-pick`, render/light_pick.h): the
    /// images converge to the same values either way; the noise differs.
    LightPick light_pick = LightPick::automatic;
};

/// The spatial-split budget of a BVH quality (SahBuildOptions::spatial_splits): high allows
/// 30 % more references, the value measured in docs/performance.md.
constexpr float spatial_split_budget(BvhQuality quality) noexcept {
    return quality == BvhQuality::high ? 0.3f : 0.0f;
}

/// The sample indices a render (or a part of one) takes per pixel: sample_count from
/// sample_first, or all up to spp when sample_count is 0.
inline std::uint32_t samples_taken(const RenderOptions& o) noexcept {
    return o.sample_count ? o.sample_count : o.spp - o.sample_first;
}

}  // namespace tripla
