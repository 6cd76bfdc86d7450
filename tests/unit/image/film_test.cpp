// Film: box filter = exact plain average, AOV averages (depth over hits only), sample
// counts, non-finite samples.
#include "image/film.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <stdexcept>

namespace tripla {
namespace {

TEST(Film, PixelIsPlainAverageOfItsSamples) {
    Film film(3, 2);
    film.add_sample(1, 0, {1.0f, 2.0f, 3.0f});
    film.add_sample(1, 0, {0.5f, 0.0f, 0.25f});
    film.add_sample(1, 0, {0.0f, 1.0f, 0.0f});
    film.add_sample(2, 1, {4.0f, 4.0f, 4.0f});
    const FilmAverages a = film.averages();
    ASSERT_EQ(a.rgb.size(), 3u * 6u);
    EXPECT_TRUE(a.albedo.empty() && a.normal.empty() && a.depth.empty() && a.depth_hits.empty());
    // Sums in double, one division, one rounding: the correctly rounded mean.
    const std::size_t p = 1;  // pixel (1, 0)
    EXPECT_EQ(a.rgb[3 * p], static_cast<float>(1.5 / 3));
    EXPECT_EQ(a.rgb[3 * p + 1], 1.0f);
    EXPECT_EQ(a.rgb[3 * p + 2], static_cast<float>(3.25 / 3));
    EXPECT_EQ(a.rgb[3 * 5], 4.0f);  // pixel (2, 1)
    EXPECT_EQ(a.rgb[0], 0.0f);      // no samples
    EXPECT_EQ(film.sample_count(1, 0), 3u);
    EXPECT_EQ(film.total_samples(), 4u);
}

TEST(Film, DoubleAccumulationKeepsSmallSamples) {
    // 2^20 samples of 1 then 2^20 of 2^-20: a float sum stalls at 2^20 (adding 2^-20 is
    // below half an ulp); the double sum gives the exact mean (1 + 2^-20) / 2.
    Film film(1, 1);
    for (int i = 0; i < (1 << 20); ++i) film.add_sample(0, 0, {1.0f, 1.0f, 1.0f});
    for (int i = 0; i < (1 << 20); ++i) film.add_sample(0, 0, {0x1p-20f, 0x1p-20f, 0x1p-20f});
    EXPECT_EQ(film.averages().rgb[0], static_cast<float>((1.0 + 0x1p-20) / 2.0));
}

TEST(Film, AovAveragesAndDepthOverHitsOnly) {
    Film film(2, 2, AovSelection{true, true, true});
    AovSample a;
    a.albedo = {0.5f, 0.25f, 1.0f};
    a.normal = {0.0f, 0.0f, 1.0f};
    a.depth = 2.0f;
    AovSample b = a;
    b.depth = 4.0f;
    b.normal = {1.0f, 0.0f, 0.0f};
    AovSample miss;
    miss.depth = std::numeric_limits<float>::infinity();
    film.add_sample(0, 1, {1, 1, 1}, a);
    film.add_sample(0, 1, {1, 1, 1}, b);
    film.add_sample(0, 1, {1, 1, 1}, miss);
    film.add_sample(1, 1, {0, 0, 0}, miss);
    const FilmAverages r = film.averages();
    const std::size_t p = 2;  // pixel (0, 1)
    EXPECT_EQ(r.albedo[3 * p + 1], static_cast<float>(0.5 / 3));  // the miss adds albedo 0
    EXPECT_EQ(r.normal[3 * p], static_cast<float>(1.0 / 3));
    EXPECT_EQ(r.normal[3 * p + 2], static_cast<float>(1.0 / 3));
    EXPECT_EQ(r.depth[p], 3.0f);  // (2 + 4) / 2 hits: the miss is not averaged in
    EXPECT_EQ(r.depth_hits[p], 2u);
    EXPECT_EQ(r.depth[p + 1], std::numeric_limits<float>::infinity());  // only a miss
    EXPECT_EQ(r.depth_hits[p + 1], 0u);
    EXPECT_EQ(r.depth[0], std::numeric_limits<float>::infinity());  // no samples
    Film depth_only(1, 1, AovSelection{false, false, true});
    const FilmAverages d = depth_only.averages();
    EXPECT_TRUE(d.albedo.empty() && d.normal.empty());
    EXPECT_EQ(d.depth.size(), 1u);
}

TEST(Film, NonFiniteSamplesCountAsZero) {
    Film film(1, 1);
    film.add_sample(0, 0, {2.0f, 2.0f, 2.0f});
    film.add_sample(0, 0, {NAN, 0.0f, 0.0f});
    film.add_sample(0, 0, {INFINITY, 0.0f, 0.0f});
    film.add_sample(0, 0, {2.0f, 2.0f, 2.0f});
    EXPECT_EQ(film.nonfinite_samples(), 2u);
    EXPECT_EQ(film.averages().rgb[0], 1.0f);  // (2 + 0 + 0 + 2) / 4
}

TEST(Film, RejectsEmptySize) {
    EXPECT_THROW(Film(0, 5), std::invalid_argument);
    EXPECT_THROW(Film(5, -1), std::invalid_argument);
}

}  // namespace
}  // namespace tripla
