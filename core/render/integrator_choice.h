#pragma once
/// Which integrator renders a scene (`--integrator`), decided once per render: the per-path
/// loop (render/integrator.h) renders everything; the batched stream
/// (render/batched_integrator.h) renders every scene too, every BSDF class, alpha MASK and
/// BLEND and normal maps included. `--integrator batched` always renders batched; `auto`
/// picks batched where it is faster for the render's BSDF class (batched_pays), and where
/// it keeps the per-path loop the timing report says why; process CPU time at equal spp, 1 and 2 threads, medians of
/// alternating runs (tools/bench_integrator/bench.py):
/// - LambertBsdf: the surface hit, the BSDF sample and the light sample on rows of 8 lanes;
///   0.72-0.88 of the per-path loop's on the Cornell box, the furnace and the engine under
///   an area light, faster in 40 of 42 runs (docs/performance.md "The batched integrator");
///   on the Cornell box with alpha BLEND or textured MASK blocks and on the Lambertian
///   normal-map scene (tools/bench_integrator/alpha_normal_scenes.py) its render time is
///   0.82-0.98 of the loop's, faster in 39 of 42 runs (cut-away lanes leave their group, and
///   shadow rays blocked in a scene with cut-outs are walked again one by one).
/// - GltfTransmissionBsdf: the BSDF's steps per lane; 0.90-0.95 on normal-glass.gltf
///   (0.85-0.87 without its normal maps) and 0.96-0.98 on blender/glass.glb (one set of 7
///   runs on the loaded machine gave 1.27 there at 1 thread): the stream's batched
///   traversals pay for the long glass paths.
/// - GltfBsdf: a base-only BSDF's light-sample eval and pdf and its BSDF sample on rows of 8
///   lanes (shading/gltf_base_lanes.h), the layered ones per lane; render time 0.79-0.84 on
///   materials.gltf and 0.66-0.69 on blender/textured.glb at 1 and 2 threads (CPU time
///   0.82-0.89 and 0.81-0.86), 7 alternating runs each (before the rows: 1.00-1.14 on
///   materials.gltf, where `auto` kept the per-path loop).
/// Both integrators give the same image, bit for bit.
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

#include "render/render_options.h"

namespace tripla {

struct IntegratorChoice {
    bool batched = false;
    /// Why the per-path loop renders when batched was asked for or `auto` chose; empty
    /// when the choice is what was asked.
    std::string reason;
};

/// The BSDF class of a render, chosen from its materials (render/render.cpp;
/// RenderStats::bsdf names it).
enum class BsdfClass : std::uint8_t { lambert, gltf, gltf_transmission };

/// Whether `auto` picks the batched integrator for a render of this BSDF class:
/// where it was measured faster than the per-path loop (above).
bool batched_pays(BsdfClass bsdf) noexcept;

IntegratorChoice choose_integrator(IntegratorKind kind, BsdfClass bsdf);

/// "auto", "path", "batched": the `--integrator` values and the report's names.
std::string_view integrator_name(IntegratorKind kind) noexcept;
std::optional<IntegratorKind> parse_integrator(std::string_view name) noexcept;

}  // namespace tripla
