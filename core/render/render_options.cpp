#include "render/render_options.h"

namespace tripla {

std::string_view isect_name(IsectKind kind) noexcept {
    switch (kind) {
        case IsectKind::planes: return "planes";
        case IsectKind::planes_robust: return "planes-robust";
        case IsectKind::planes_local: return "planes-local";
        case IsectKind::planes_local_robust: return "planes-local-robust";
        case IsectKind::projection: return "projection";
    }
    return "?";
}

std::optional<IsectKind> parse_isect(std::string_view name) noexcept {
    if (name == "planes") return IsectKind::planes;
    if (name == "planes-robust") return IsectKind::planes_robust;
    if (name == "planes-local") return IsectKind::planes_local;
    if (name == "planes-local-robust") return IsectKind::planes_local_robust;
    if (name == "projection") return IsectKind::projection;
    return std::nullopt;
}

}  // namespace tripla
