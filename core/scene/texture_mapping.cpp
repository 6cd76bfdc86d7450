#include "scene/texture_mapping.h"

#include <cmath>

namespace tripla {

TextureMapping texture_transform(std::uint32_t uv_set, double offset_u, double offset_v,
                                 double rotation, double scale_u, double scale_v) noexcept {
    TextureMapping t;
    t.uv_set = uv_set;
    const double c = std::cos(rotation), s = std::sin(rotation);
    t.m = {static_cast<float>(c * scale_u), static_cast<float>(s * scale_v), static_cast<float>(offset_u),
           static_cast<float>(-s * scale_u), static_cast<float>(c * scale_v), static_cast<float>(offset_v)};
    t.identity = t.m == std::array<float, 6>{1, 0, 0, 0, 1, 0};
    return t;
}

}  // namespace tripla
