#include "shading/sheen.h"

#include "shading/sheen_albedo_table.h"

namespace tripla {

float sheen_directional_albedo(float cos_o, float roughness) noexcept {
    constexpr int n = detail::kSheenAlbedoSize;
    constexpr float last = static_cast<float>(n - 1);
    // NaN clamps to 0 here (std::clamp would keep it and index out of the table).
    const float x = cos_o > 0.0f ? std::min(cos_o, 1.0f) * last : 0.0f;
    const float y = roughness > 0.0f ? std::min(roughness, 1.0f) * last : 0.0f;
    const int i = std::min(static_cast<int>(x), n - 2);
    const int j = std::min(static_cast<int>(y), n - 2);
    const float fx = x - static_cast<float>(i), fy = y - static_cast<float>(j);
    const auto& t = detail::kSheenAlbedo;
    const float lo = t[j][i] + (t[j][i + 1] - t[j][i]) * fx;
    const float hi = t[j + 1][i] + (t[j + 1][i + 1] - t[j + 1][i]) * fx;
    return lo + (hi - lo) * fy;
}

}  // namespace tripla
