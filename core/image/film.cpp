#include "image/film.h"

#include <cmath>
#include <limits>
#include <stdexcept>

#include "math/assert.h"

namespace tripla {

Film::Film(int width, int height, AovSelection aovs)
    : width_(width), height_(height), aovs_(aovs) {
    if (width <= 0 || height <= 0)
        throw std::invalid_argument("Film: width and height must be positive, got " +
                                    std::to_string(width) + " x " + std::to_string(height));
    pixels_.resize(static_cast<std::size_t>(width) * static_cast<std::size_t>(height));
    if (aovs_.any()) aov_sums_.assign(pixels_.size() * kAovValues, 0.0);
}

void Film::add_sample(int x, int y, Spectrum radiance) noexcept {
    TRIPLA_ASSERT(x >= 0 && x < width_ && y >= 0 && y < height_);
    Pixel& p = pixels_[offset(x, y)];
    ++p.count;
    if (!is_finite(radiance)) {
        ++p.nonfinite;
        return;
    }
    p.rgb[0] += static_cast<double>(radiance.r);
    p.rgb[1] += static_cast<double>(radiance.g);
    p.rgb[2] += static_cast<double>(radiance.b);
}

void Film::add_sample(int x, int y, Spectrum radiance, const AovSample& aov) noexcept {
    add_sample(x, y, radiance);
    if (aov_sums_.empty()) return;
    double* a = &aov_sums_[offset(x, y) * kAovValues];
    a[0] += static_cast<double>(aov.albedo.r);
    a[1] += static_cast<double>(aov.albedo.g);
    a[2] += static_cast<double>(aov.albedo.b);
    a[3] += static_cast<double>(aov.normal.x);
    a[4] += static_cast<double>(aov.normal.y);
    a[5] += static_cast<double>(aov.normal.z);
    if (std::isfinite(aov.depth)) {
        a[6] += static_cast<double>(aov.depth);
        a[7] += 1.0;
    }
}

FilmAverages Film::averages() const {
    const std::size_t n = pixels_.size();
    FilmAverages out;
    out.rgb.assign(3 * n, 0.0f);
    if (aovs_.albedo) out.albedo.assign(3 * n, 0.0f);
    if (aovs_.normal) out.normal.assign(3 * n, 0.0f);
    if (aovs_.depth) {
        out.depth.assign(n, std::numeric_limits<float>::infinity());
        out.depth_hits.assign(n, 0);
    }
    for (std::size_t i = 0; i < n; ++i) {
        const Pixel& p = pixels_[i];
        if (p.count == 0) continue;
        const double inv = 1.0 / p.count;
        for (int k = 0; k < 3; ++k) out.rgb[3 * i + k] = static_cast<float>(p.rgb[k] * inv);
        if (aov_sums_.empty()) continue;
        const double* a = &aov_sums_[i * kAovValues];
        if (aovs_.albedo)
            for (int k = 0; k < 3; ++k) out.albedo[3 * i + k] = static_cast<float>(a[k] * inv);
        if (aovs_.normal)
            for (int k = 0; k < 3; ++k) out.normal[3 * i + k] = static_cast<float>(a[3 + k] * inv);
        if (aovs_.depth && a[7] > 0) {
            out.depth[i] = static_cast<float>(a[6] / a[7]);
            out.depth_hits[i] = static_cast<std::uint32_t>(a[7]);
        }
    }
    return out;
}

std::uint64_t Film::total_samples() const noexcept {
    std::uint64_t n = 0;
    for (const Pixel& p : pixels_) n += p.count;
    return n;
}

std::uint64_t Film::nonfinite_samples() const noexcept {
    std::uint64_t n = 0;
    for (const Pixel& p : pixels_) n += p.nonfinite;
    return n;
}

}  // namespace tripla
