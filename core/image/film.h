#pragma once
/// Film: per-pixel accumulation of radiance samples with a box filter (a pixel is the
/// plain average of the samples taken in it, which the image-diff tests rely on), plus
/// optional AOVs (albedo, shading normal, depth) averaged the same way.
///
/// Accumulation is in double (deliberately: at 2^16 spp a float sum keeps ~8 bits of each
/// new sample). Determinism: the sum of a pixel depends on the order of its samples, so
/// the integrator adds a pixel's samples in sample-index order; then the image is
/// bit-identical for any thread count.
/// Thread safety: add_sample on different pixels from different threads is safe; one
/// pixel must be written by one thread at a time. resolve() must not overlap writes.
/// NaN/Inf: a non-finite radiance sample is counted as a sample of value 0 and in
/// `nonfinite_samples()`, so one bad path cannot turn a pixel into NaN unnoticed.
#include <cstdint>
#include <string>
#include <vector>

#include "image/image.h"
#include "math/vec.h"
#include "shading/spectrum.h"

namespace tripla {

struct AovSelection {
    bool albedo = false;
    bool normal = false;
    bool depth = false;
};

/// What one camera sample saw at its first hit (the integrator chooses the conventions,
/// e.g. depth 0 and normal 0 for a miss; the film averages whatever it is given).
struct AovSample {
    Spectrum albedo{};
    Vec3f normal{};
    float depth = 0;
};

class Film {
public:
    /// Throws std::invalid_argument unless width, height > 0.
    Film(int width, int height, AovSelection aovs = {});

    void add_sample(int x, int y, Spectrum radiance) noexcept;
    void add_sample(int x, int y, Spectrum radiance, const AovSample& aov) noexcept;

    /// The averaged image: channels R, G, B, then albedo.R/G/B, N.X/Y/Z, Z for the
    /// selected AOVs. A pixel with no samples is 0.
    Image resolve() const;

    int width() const noexcept { return width_; }
    int height() const noexcept { return height_; }
    const AovSelection& aovs() const noexcept { return aovs_; }
    std::uint32_t sample_count(int x, int y) const noexcept { return pixel(x, y).count; }
    std::uint64_t total_samples() const noexcept;
    std::uint64_t nonfinite_samples() const noexcept;

private:
    struct Pixel {
        double rgb[3] = {0, 0, 0};
        std::uint32_t count = 0;
        std::uint32_t nonfinite = 0;
    };
    static constexpr int kAovValues = 7;  // albedo rgb, normal xyz, depth

    std::size_t offset(int x, int y) const noexcept {
        return static_cast<std::size_t>(y) * static_cast<std::size_t>(width_) +
               static_cast<std::size_t>(x);
    }
    const Pixel& pixel(int x, int y) const noexcept { return pixels_[offset(x, y)]; }
    bool any_aov() const noexcept { return aovs_.albedo || aovs_.normal || aovs_.depth; }

    int width_, height_;
    AovSelection aovs_;
    std::vector<Pixel> pixels_;
    std::vector<double> aov_sums_;  // kAovValues per pixel, empty without AOVs
};

}  // namespace tripla
