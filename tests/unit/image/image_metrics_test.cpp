// image_metrics: every metric against values computed by hand on small images.
#include "image/image_metrics.h"

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

namespace tripla {
namespace {

Image make(int w, int h, std::initializer_list<float> v) {
    Image img(w, h, {"R", "G", "B"});
    std::copy(v.begin(), v.end(), img.pixels.begin());
    return img;
}

TEST(ImageMetrics, HandComputedValues) {
    const Image ref = make(2, 1, {1, 1, 1, 0, 0, 0});
    const Image test = make(2, 1, {1.5f, 1, 1, 0, 0.1f, 0});
    ImageDiffOptions o;
    o.epsilon = 0.01;
    o.pixel_error = PixelErrorKind::absolute;
    o.threshold = 0.2;
    const ImageDiff d = compare_images(test, ref, o);
    // rel_mse = (0.25 / 1.01 + 0.01 / 0.01) / 6 (0.1f as a double is 0.100000001...).
    const double d01 = static_cast<double>(0.1f);
    EXPECT_NEAR(d.rel_mse, (0.25 / 1.01 + d01 * d01 / 0.01) / 6, 1e-12);
    EXPECT_NEAR(d.mean_abs_error, (0.5 + d01) / 6, 1e-12);
    EXPECT_EQ(d.max_abs_error, 0.5);
    EXPECT_EQ(d.max_x, 0);
    EXPECT_EQ(d.max_channel, 0);
    EXPECT_EQ(d.mean_ratio[0], 1.5);  // (1.5 + 0) / (1 + 0)
    EXPECT_NEAR(d.mean_ratio[1], (1 + d01) / 1, 1e-12);
    EXPECT_EQ(d.fraction_over_threshold, 0.5);  // pixel 0 (0.5 > 0.2), not pixel 1 (0.1)
    EXPECT_EQ(d.compared_pixels, 2u);
    // Relative pixel error: pixel 1 is 0.1 / (0 + 0.01) = 10 > 0.2.
    EXPECT_EQ(fraction_over_threshold(test, ref, 0.2, PixelErrorKind::relative, 0.01), 1.0);
    EXPECT_EQ(rel_mse(ref, ref), 0.0);
    EXPECT_EQ(max_abs_error(test, ref), 0.5);
}

TEST(ImageMetrics, NonFinitePixelsAreCountedNotAveraged) {
    const Image ref = make(2, 1, {1, 1, 1, 1, 1, 1});
    const Image test = make(2, 1, {NAN, 1, 1, 2, 1, 1});
    const ImageDiff d = compare_images(test, ref);
    EXPECT_EQ(d.nonfinite_pixels, 1u);
    EXPECT_EQ(d.compared_pixels, 1u);
    EXPECT_NEAR(d.mean_abs_error, 1.0 / 3, 1e-12);
    EXPECT_TRUE(std::isfinite(d.rel_mse));
}

TEST(ImageMetrics, RejectsMismatchedImages) {
    EXPECT_THROW(compare_images(make(2, 1, {}), make(1, 2, {})), std::invalid_argument);
    Image four(2, 1, {"R", "G", "B", "Z"});
    EXPECT_THROW(compare_images(four, make(2, 1, {})), std::invalid_argument);
}

TEST(ImageMetrics, FalseColourRamp) {
    const Image ref = make(4, 1, {0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0});
    const Image test = make(4, 1, {0, 0, 0, 0.5f, 0, 0, 2, 0, 0, NAN, 0, 0});
    ImageDiffOptions o;
    o.pixel_error = PixelErrorKind::absolute;
    const Image fc = false_colour_error(test, ref, 1.0, o);
    // 0 -> black; 0.5 -> between cyan and green (display 0, 1, 0.5); >= 1 -> white; NaN
    // -> magenta. Stored linear: srgb_to_linear(0.5) = 0.214.
    EXPECT_EQ(fc.at(0, 0, 0), 0.0f);
    EXPECT_EQ(fc.at(0, 0, 2), 0.0f);
    EXPECT_NEAR(fc.at(1, 0, 1), 1.0f, 1e-6f);
    EXPECT_NEAR(fc.at(1, 0, 2), 0.2140f, 1e-3f);
    EXPECT_NEAR(fc.at(2, 0, 0), 1.0f, 1e-6f);
    EXPECT_NEAR(fc.at(2, 0, 1), 1.0f, 1e-6f);
    EXPECT_NEAR(fc.at(3, 0, 0), 1.0f, 1e-6f);
    EXPECT_EQ(fc.at(3, 0, 1), 0.0f);
}

}  // namespace
}  // namespace tripla
