#pragma once
/// Error metrics between a test image and a reference of the same size and channels,
/// shared by tools/image_diff and the regression tests (one implementation, so the tool
/// and the tests cannot disagree). All sums run in double.
///
/// Definitions (over every compared pixel p and channel c, t = test, r = reference):
///   rel_mse          = mean of (t - r)^2 / (r^2 + epsilon)
///   mean_abs_error   = mean of |t - r|
///   max_abs_error    = max of |t - r| (and where)
///   mean_ratio[c]    = mean_p(t) / mean_p(r) for channel c (IEEE: x/0 is inf or NaN)
///   fraction_over    = fraction of pixels whose pixel error (below) exceeds a threshold
/// The pixel error is max_c |t - r| (absolute) or max_c |t - r| / (|r| + epsilon)
/// (relative). A pixel with a NaN or Inf in either image is counted in
/// `nonfinite_pixels` and left out of every other metric, so a tool can fail on it
/// explicitly instead of printing NaN. Throws std::invalid_argument on a size or channel
/// mismatch. Pure functions, thread safe.
#include <cstddef>
#include <vector>

#include "image/image.h"

namespace tripla {

enum class PixelErrorKind { absolute, relative };

struct ImageDiffOptions {
    /// Regulariser of rel_mse and relative pixel errors: keeps near-black reference pixels
    /// from dominating (with 1e-2, a pixel of value 0.1 is weighted half as relative, half
    /// as absolute error).
    double epsilon = 1e-2;
    PixelErrorKind pixel_error = PixelErrorKind::relative;
    double threshold = 0.05;  // for fraction_over_threshold
};

struct ImageDiff {
    double rel_mse = 0;
    double mean_abs_error = 0;
    double max_abs_error = 0;
    int max_x = -1, max_y = -1, max_channel = -1;
    std::vector<double> mean_ratio;  // per channel
    double fraction_over_threshold = 0;
    std::size_t compared_pixels = 0;
    std::size_t nonfinite_pixels = 0;
};

ImageDiff compare_images(const Image& test, const Image& reference,
                         const ImageDiffOptions& options = {});

double rel_mse(const Image& test, const Image& reference, double epsilon = 1e-2);
double mean_abs_error(const Image& test, const Image& reference);
double max_abs_error(const Image& test, const Image& reference);
std::vector<double> mean_ratio(const Image& test, const Image& reference);
double fraction_over_threshold(const Image& test, const Image& reference, double threshold,
                               PixelErrorKind kind = PixelErrorKind::relative,
                               double epsilon = 1e-2);

/// The pixel error of options.pixel_error at (x, y), NaN if either pixel is non-finite.
double pixel_error(const Image& test, const Image& reference, int x, int y,
                   const ImageDiffOptions& options);

/// An RGB picture of the pixel error for people: 0 is black, then blue, cyan, green,
/// yellow, red, and errors >= max_error white; non-finite pixels are magenta. Colours
/// are stored linear, so that write_png_preview's sRGB encoding shows the ramp as
/// designed.
Image false_colour_error(const Image& test, const Image& reference, double max_error,
                         const ImageDiffOptions& options = {});

}  // namespace tripla
