// Film: box filter = exact plain average, AOV channels, sample counts, non-finite samples.
#include "image/film.h"

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

namespace tripla {
namespace {

TEST(Film, PixelIsPlainAverageOfItsSamples) {
    Film film(3, 2);
    film.add_sample(1, 0, {1.0f, 2.0f, 3.0f});
    film.add_sample(1, 0, {0.5f, 0.0f, 0.25f});
    film.add_sample(1, 0, {0.0f, 1.0f, 0.0f});
    film.add_sample(2, 1, {4.0f, 4.0f, 4.0f});
    const Image img = film.resolve();
    ASSERT_EQ(img.channels, (std::vector<std::string>{"R", "G", "B"}));
    // Sums in double, one division, one rounding: the correctly rounded mean.
    EXPECT_EQ(img.at(1, 0, 0), static_cast<float>(1.5 / 3));
    EXPECT_EQ(img.at(1, 0, 1), 1.0f);
    EXPECT_EQ(img.at(1, 0, 2), static_cast<float>(3.25 / 3));
    EXPECT_EQ(img.at(2, 1, 0), 4.0f);
    EXPECT_EQ(img.at(0, 0, 0), 0.0f);  // no samples
    EXPECT_EQ(film.sample_count(1, 0), 3u);
    EXPECT_EQ(film.total_samples(), 4u);
}

TEST(Film, DoubleAccumulationKeepsSmallSamples) {
    // 2^20 samples of 1 then 2^20 of 2^-20: a float sum stalls at 2^20 (adding 2^-20 is
    // below half an ulp); the double sum gives the exact mean (1 + 2^-20) / 2.
    Film film(1, 1);
    for (int i = 0; i < (1 << 20); ++i) film.add_sample(0, 0, {1.0f, 1.0f, 1.0f});
    for (int i = 0; i < (1 << 20); ++i) film.add_sample(0, 0, {0x1p-20f, 0x1p-20f, 0x1p-20f});
    EXPECT_EQ(film.resolve().at(0, 0, 0), static_cast<float>((1.0 + 0x1p-20) / 2.0));
}

TEST(Film, AovChannels) {
    Film film(2, 2, AovSelection{true, true, true});
    AovSample a;
    a.albedo = {0.5f, 0.25f, 1.0f};
    a.normal = {0.0f, 0.0f, 1.0f};
    a.depth = 2.0f;
    AovSample b = a;
    b.depth = 4.0f;
    b.normal = {1.0f, 0.0f, 0.0f};
    film.add_sample(0, 1, {1, 1, 1}, a);
    film.add_sample(0, 1, {1, 1, 1}, b);
    const Image img = film.resolve();
    ASSERT_EQ(img.channel_count(), 10);
    EXPECT_EQ(img.at(0, 1, img.channel_index("albedo.G")), 0.25f);
    EXPECT_EQ(img.at(0, 1, img.channel_index("N.X")), 0.5f);
    EXPECT_EQ(img.at(0, 1, img.channel_index("N.Z")), 0.5f);
    EXPECT_EQ(img.at(0, 1, img.channel_index("Z")), 3.0f);
    Film depth_only(1, 1, AovSelection{false, false, true});
    EXPECT_EQ(depth_only.resolve().channels, (std::vector<std::string>{"R", "G", "B", "Z"}));
}

TEST(Film, NonFiniteSamplesCountAsZero) {
    Film film(1, 1);
    film.add_sample(0, 0, {2.0f, 2.0f, 2.0f});
    film.add_sample(0, 0, {NAN, 0.0f, 0.0f});
    film.add_sample(0, 0, {INFINITY, 0.0f, 0.0f});
    film.add_sample(0, 0, {2.0f, 2.0f, 2.0f});
    EXPECT_EQ(film.nonfinite_samples(), 2u);
    EXPECT_EQ(film.resolve().at(0, 0, 0), 1.0f);  // (2 + 0 + 0 + 2) / 4
}

TEST(Film, RejectsEmptySize) {
    EXPECT_THROW(Film(0, 5), std::invalid_argument);
    EXPECT_THROW(Film(5, -1), std::invalid_argument);
}

}  // namespace
}  // namespace tripla
