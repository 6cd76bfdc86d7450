#pragma once
/// Film: per-pixel accumulation of radiance samples with a box filter (a pixel is the
/// plain average of the samples taken in it, which the image-diff tests rely on), plus
/// optional AOVs (albedo, shading normal, depth) averaged the same way; the renderer's
/// accumulation (render/render_with.h).
///
/// Accumulation is in double (deliberately: at 2^16 spp a float sum keeps ~8 bits of each
/// new sample). Determinism: the sum of a pixel depends on the order of its samples, so
/// the renderer adds a pixel's samples in sample-index order; then the image is
/// bit-identical for any thread count.
/// Depth averages only the samples that hit (a finite depth); a pixel where every sample
/// missed has depth +inf, and depth_hits says how many samples each average holds (what a
/// merge of split renders weights by, split/merge_parts.cpp).
/// Thread safety: add_sample on different pixels from different threads is safe; one
/// pixel must be written by one thread at a time. averages() must not overlap writes.
/// NaN/Inf: a non-finite radiance sample is counted as a sample of value 0 and in
/// `nonfinite_samples()`, so one bad path cannot turn a pixel into NaN unnoticed (the
/// integrator already drops such paths; this is the film's own guarantee).
#include <cstdint>
#include <string>
#include <vector>

#include "color/spectrum.h"
#include "math/vec.h"

namespace tripla {

struct AovSelection {
    bool albedo = false;  ///< base colour at the first hit
    bool normal = false;  ///< shading normal at the first hit, world space
    bool depth = false;   ///< distance to the first hit (inf on a miss)
    bool any() const noexcept { return albedo || normal || depth; }
};

/// What one camera sample saw at its first hit (the integrator chooses the conventions;
/// a non-finite depth is a miss and not part of the depth average).
struct AovSample {
    Spectrum albedo{};
    Vec3f normal{};
    float depth = 0;
};

/// The film's pixel averages, row 0 at the top; AOV vectors are empty unless selected.
struct FilmAverages {
    std::vector<float> rgb;                 ///< 3 per pixel (0 for a pixel with no samples)
    std::vector<float> albedo;              ///< 3 per pixel
    std::vector<float> normal;              ///< 3 per pixel
    std::vector<float> depth;               ///< 1 per pixel, +inf where no sample hit
    std::vector<std::uint32_t> depth_hits;  ///< with depth: the samples each depth averages
};

class Film {
public:
    /// Throws std::invalid_argument unless width, height > 0.
    Film(int width, int height, AovSelection aovs = {});

    void add_sample(int x, int y, Spectrum radiance) noexcept;
    void add_sample(int x, int y, Spectrum radiance, const AovSample& aov) noexcept;

    FilmAverages averages() const;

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
    /// Per pixel with AOVs: albedo rgb, normal xyz, depth sum, depth hits (exact in double).
    static constexpr int kAovValues = 8;

    std::size_t offset(int x, int y) const noexcept {
        return static_cast<std::size_t>(y) * static_cast<std::size_t>(width_) +
               static_cast<std::size_t>(x);
    }
    const Pixel& pixel(int x, int y) const noexcept { return pixels_[offset(x, y)]; }

    int width_, height_;
    AovSelection aovs_;
    std::vector<Pixel> pixels_;
    std::vector<double> aov_sums_;  // kAovValues per pixel, empty without AOVs
};

}  // namespace tripla
