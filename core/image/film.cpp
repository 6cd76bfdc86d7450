#include "image/film.h"

#include <cmath>
#include <stdexcept>

#include "math/assert.h"

namespace tripla {

Film::Film(int width, int height, AovSelection aovs)
    : width_(width), height_(height), aovs_(aovs) {
    if (width <= 0 || height <= 0)
        throw std::invalid_argument("Film: width and height must be positive, got " +
                                    std::to_string(width) + " x " + std::to_string(height));
    pixels_.resize(static_cast<std::size_t>(width) * static_cast<std::size_t>(height));
    if (any_aov()) aov_sums_.assign(pixels_.size() * kAovValues, 0.0);
}

void Film::add_sample(int x, int y, Spectrum radiance) noexcept {
    TRIPLA_ASSERT(x >= 0 && x < width_ && y >= 0 && y < height_);
    Pixel& p = pixels_[offset(x, y)];
    ++p.count;
    if (!is_finite(radiance)) {
        ++p.nonfinite;
        return;
    }
    p.rgb[0] += double{radiance.r};
    p.rgb[1] += double{radiance.g};
    p.rgb[2] += double{radiance.b};
}

void Film::add_sample(int x, int y, Spectrum radiance, const AovSample& aov) noexcept {
    add_sample(x, y, radiance);
    if (aov_sums_.empty()) return;
    double* a = &aov_sums_[offset(x, y) * kAovValues];
    a[0] += double{aov.albedo.r};
    a[1] += double{aov.albedo.g};
    a[2] += double{aov.albedo.b};
    a[3] += double{aov.normal.x};
    a[4] += double{aov.normal.y};
    a[5] += double{aov.normal.z};
    a[6] += double{aov.depth};
}

Image Film::resolve() const {
    std::vector<std::string> names = {"R", "G", "B"};
    if (aovs_.albedo) names.insert(names.end(), {"albedo.R", "albedo.G", "albedo.B"});
    if (aovs_.normal) names.insert(names.end(), {"N.X", "N.Y", "N.Z"});
    if (aovs_.depth) names.emplace_back("Z");
    Image img(width_, height_, std::move(names));
    for (int y = 0; y < height_; ++y) {
        for (int x = 0; x < width_; ++x) {
            const Pixel& p = pixel(x, y);
            if (p.count == 0) continue;
            const double inv = 1.0 / p.count;
            float* out = &img.pixels[img.index(x, y, 0)];
            int c = 0;
            for (int k = 0; k < 3; ++k) out[c++] = static_cast<float>(p.rgb[k] * inv);
            if (aov_sums_.empty()) continue;
            const double* a = &aov_sums_[offset(x, y) * kAovValues];
            if (aovs_.albedo)
                for (int k = 0; k < 3; ++k) out[c++] = static_cast<float>(a[k] * inv);
            if (aovs_.normal)
                for (int k = 3; k < 6; ++k) out[c++] = static_cast<float>(a[k] * inv);
            if (aovs_.depth) out[c++] = static_cast<float>(a[6] * inv);
        }
    }
    return img;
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
