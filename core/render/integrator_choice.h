#pragma once
/// Which integrator renders a scene (`--integrator`), decided once per render: the per-path
/// loop (render/integrator.h) renders everything; the batched stream
/// (render/batched_integrator.h) renders scenes whose materials are all Lambertian, with no
/// alpha mask or blend and no normal map. Asked for a scene it does not support, the
/// batched integrator falls back to the per-path loop, and the timing report says why.
/// `auto` picks batched only where it was measured faster than the per-path loop
/// (kAutoPicksBatched). Both integrators give the same image, bit for bit.
#include <optional>
#include <string>
#include <string_view>

#include "render/render_options.h"
#include "scene/scene.h"

namespace tripla {

/// The measurement behind `auto` (docs/performance.md, "Batched integrator"): whether the
/// batched integrator rendered the supported scenes faster than the per-path loop. Not by a
/// margin the shared machine resolves: with camera rays in 8-ray packets, at equal spp its
/// CPU time is 0.87 of the per-path loop's on the Cornell box with 1 thread and 0.98 with 2,
/// 0.99 / 0.93 on the furnace and 0.93 / 0.96 on the engine under an area light
/// (tools/bench_integrator, medians of 7 alternating runs), but single runs still go
/// either way (batched slower in 1-3 of the 7 runs of every scene and thread count). No
/// scene class is faster in every run, so `auto` keeps the per-path loop.
inline constexpr bool kAutoPicksBatched = false;

struct IntegratorChoice {
    bool batched = false;
    /// Why the per-path loop renders when batched was asked for or `auto` chose; empty
    /// when the choice is what was asked.
    std::string reason;
};

/// Empty when the batched integrator supports the scene, else what it does not support.
/// `lambert`: the render uses LambertBsdf (render/render.cpp).
std::string batched_unsupported(const Scene& scene, bool lambert);

IntegratorChoice choose_integrator(const Scene& scene, IntegratorKind kind, bool lambert);

/// "auto", "path", "batched": the `--integrator` values and the report's names.
std::string_view integrator_name(IntegratorKind kind) noexcept;
std::optional<IntegratorKind> parse_integrator(std::string_view name) noexcept;

}  // namespace tripla
