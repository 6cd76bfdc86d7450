#include "render/integrator_choice.h"

namespace tripla {

bool batched_pays(BsdfClass bsdf) noexcept {
    switch (bsdf) {
        case BsdfClass::lambert:
        case BsdfClass::gltf:
        case BsdfClass::gltf_transmission: return true;
    }
    return false;
}

IntegratorChoice choose_integrator(IntegratorKind kind, BsdfClass bsdf) {
    if (kind == IntegratorKind::path) return {false, {}};
    if (kind == IntegratorKind::automatic && !batched_pays(bsdf))
        return {false, "auto keeps the per-path loop for this BSDF, where batched was measured no faster"};
    return {true, {}};
}

std::string_view integrator_name(IntegratorKind kind) noexcept {
    switch (kind) {
        case IntegratorKind::path: return "path";
        case IntegratorKind::batched: return "batched";
        case IntegratorKind::automatic: break;
    }
    return "auto";
}

std::optional<IntegratorKind> parse_integrator(std::string_view name) noexcept {
    for (const IntegratorKind k : {IntegratorKind::automatic, IntegratorKind::path, IntegratorKind::batched})
        if (integrator_name(k) == name) return k;
    return std::nullopt;
}

}  // namespace tripla
