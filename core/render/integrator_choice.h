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
/// margin the shared machine resolves: at equal spp its CPU time is 0.88-0.93 of the
/// per-path loop's on the Cornell box with 1 thread but 0.96-1.03 with 2, 0.94-1.05 on the
/// furnace and 0.95-1.07 on the engine under an area light (tools/bench_integrator, medians
/// of 7 and 11 alternating runs), and it executes 4 % more instructions on the Cornell box
/// (callgrind). No scene class is faster in every measurement, so `auto` keeps the per-path
/// loop.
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
