#include "image/image_metrics.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "color/srgb.h"

namespace tripla {

namespace {

void check_compatible(const Image& t, const Image& r) {
    if (t.width != r.width || t.height != r.height || t.channel_count() != r.channel_count())
        throw std::invalid_argument(
            "images differ in size: " + std::to_string(t.width) + "x" + std::to_string(t.height) +
            "x" + std::to_string(t.channel_count()) + " vs " + std::to_string(r.width) + "x" +
            std::to_string(r.height) + "x" + std::to_string(r.channel_count()));
    if (t.channels != r.channels)
        throw std::invalid_argument("images have different channel names");
    if (t.pixels.size() != r.pixels.size())
        throw std::invalid_argument("pixel buffer does not match the image size");
}

bool pixel_finite(const Image& img, int x, int y) {
    for (int c = 0; c < img.channel_count(); ++c)
        if (!std::isfinite(img.at(x, y, c))) return false;
    return true;
}

}  // namespace

double pixel_error(const Image& t, const Image& r, int x, int y, const ImageDiffOptions& o) {
    if (!pixel_finite(t, x, y) || !pixel_finite(r, x, y)) return static_cast<double>(NAN);
    double e = 0;
    for (int c = 0; c < t.channel_count(); ++c) {
        const double d =
            std::abs(static_cast<double>(t.at(x, y, c)) - static_cast<double>(r.at(x, y, c)));
        e = std::max(e, o.pixel_error == PixelErrorKind::absolute
                            ? d
                            : d / (std::abs(static_cast<double>(r.at(x, y, c))) + o.epsilon));
    }
    return e;
}

ImageDiff compare_images(const Image& t, const Image& r, const ImageDiffOptions& o) {
    check_compatible(t, r);
    const int nc = t.channel_count();
    ImageDiff d;
    std::vector<double> sum_t(static_cast<std::size_t>(nc), 0.0), sum_r(sum_t);
    double sum_rel = 0, sum_abs = 0;
    std::size_t over = 0;
    for (int y = 0; y < t.height; ++y) {
        for (int x = 0; x < t.width; ++x) {
            if (!pixel_finite(t, x, y) || !pixel_finite(r, x, y)) {
                ++d.nonfinite_pixels;
                continue;
            }
            ++d.compared_pixels;
            for (int c = 0; c < nc; ++c) {
                const double tv = static_cast<double>(t.at(x, y, c));
                const double rv = static_cast<double>(r.at(x, y, c));
                const double diff = tv - rv;
                sum_rel += diff * diff / (rv * rv + o.epsilon);
                sum_abs += std::abs(diff);
                if (std::abs(diff) > d.max_abs_error) {
                    d.max_abs_error = std::abs(diff);
                    d.max_x = x;
                    d.max_y = y;
                    d.max_channel = c;
                }
                sum_t[static_cast<std::size_t>(c)] += tv;
                sum_r[static_cast<std::size_t>(c)] += rv;
            }
            if (pixel_error(t, r, x, y, o) > o.threshold) ++over;
        }
    }
    const double values = static_cast<double>(d.compared_pixels) * nc;
    if (d.compared_pixels > 0) {
        d.rel_mse = sum_rel / values;
        d.mean_abs_error = sum_abs / values;
        d.fraction_over_threshold =
            static_cast<double>(over) / static_cast<double>(d.compared_pixels);
    }
    for (int c = 0; c < nc; ++c)
        d.mean_ratio.push_back(sum_t[static_cast<std::size_t>(c)] /
                               sum_r[static_cast<std::size_t>(c)]);
    return d;
}

double rel_mse(const Image& t, const Image& r, double epsilon) {
    ImageDiffOptions o;
    o.epsilon = epsilon;
    return compare_images(t, r, o).rel_mse;
}
double mean_abs_error(const Image& t, const Image& r) { return compare_images(t, r).mean_abs_error; }
double max_abs_error(const Image& t, const Image& r) { return compare_images(t, r).max_abs_error; }
std::vector<double> mean_ratio(const Image& t, const Image& r) {
    return compare_images(t, r).mean_ratio;
}
double fraction_over_threshold(const Image& t, const Image& r, double threshold,
                               PixelErrorKind kind, double epsilon) {
    ImageDiffOptions o;
    o.threshold = threshold;
    o.pixel_error = kind;
    o.epsilon = epsilon;
    return compare_images(t, r, o).fraction_over_threshold;
}

Image false_colour_error(const Image& t, const Image& r, double max_error,
                         const ImageDiffOptions& o) {
    check_compatible(t, r);
    // Display-space (sRGB-encoded) ramp stops at 0, 1/5, ..., 1 of max_error.
    static constexpr float kRamp[6][3] = {{0, 0, 0}, {0, 0, 1}, {0, 1, 1},
                                          {0, 1, 0}, {1, 1, 0}, {1, 0, 0}};
    Image out(t.width, t.height, {"R", "G", "B"});
    for (int y = 0; y < t.height; ++y) {
        for (int x = 0; x < t.width; ++x) {
            const double e = pixel_error(t, r, x, y, o);
            float rgb[3];
            if (std::isnan(e)) {
                rgb[0] = 1, rgb[1] = 0, rgb[2] = 1;
            } else if (!(e < max_error)) {
                rgb[0] = rgb[1] = rgb[2] = 1;
            } else {
                const double s = std::max(e / max_error, 0.0) * 5.0;
                const int i = std::min(static_cast<int>(s), 4);
                const float f = static_cast<float>(s - i);
                for (int c = 0; c < 3; ++c)
                    rgb[c] = kRamp[i][c] + (kRamp[i + 1][c] - kRamp[i][c]) * f;
            }
            for (int c = 0; c < 3; ++c) out.at(x, y, c) = srgb_to_linear(rgb[c]);
        }
    }
    return out;
}

}  // namespace tripla
