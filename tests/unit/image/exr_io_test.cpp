// exr_io: float/half round trips, metadata, atomic no-clobber writes, clear errors, PNG.
#include "image/exr_io.h"

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <random>
#include <string>

#include <unistd.h>

#include "color/srgb.h"

namespace tripla {
namespace {

namespace fs = std::filesystem;

// A fresh directory per test, removed afterwards.
class ExrIo : public ::testing::Test {
protected:
    void SetUp() override {
        const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
        dir_ = fs::temp_directory_path() /
               ("tripla_exr_io_" + std::to_string(::getpid()) + "_" + info->name());
        fs::remove_all(dir_);
        fs::create_directories(dir_);
    }
    void TearDown() override { fs::remove_all(dir_); }

    std::size_t files_in_dir() const {
        std::size_t n = 0;
        for ([[maybe_unused]] const auto& e : fs::directory_iterator(dir_)) ++n;
        return n;
    }
    static std::string bytes_of(const fs::path& p) {
        std::ifstream f(p, std::ios::binary);
        return {std::istreambuf_iterator<char>(f), {}};
    }
    fs::path dir_;
};

Image test_image(int w, int h, std::vector<std::string> names, unsigned seed) {
    Image img(w, h, std::move(names));
    std::mt19937 rng(seed);
    std::uniform_real_distribution<float> u(-10.0f, 10.0f);
    for (float& v : img.pixels) v = u(rng);
    img.pixels[0] = 0x1p-140f;  // a subnormal
    img.pixels[1] = 1e30f;      // beyond half's range
    return img;
}

TEST_F(ExrIo, FloatRoundTripIsBitExact) {
    const Image img = test_image(7, 5, {"R", "G", "B", "albedo.R", "albedo.G", "albedo.B", "Z"}, 1);
    const fs::path p = dir_ / "out.exr";
    write_exr(p, img);
    const ImageFile f = read_exr(p);
    ASSERT_EQ(f.image.width, 7);
    ASSERT_EQ(f.image.height, 5);
    ASSERT_EQ(f.image.channel_count(), img.channel_count());
    for (int c = 0; c < img.channel_count(); ++c) {
        const int fc = f.image.channel_index(img.channels[static_cast<std::size_t>(c)]);
        ASSERT_GE(fc, 0) << img.channels[static_cast<std::size_t>(c)];
        for (int y = 0; y < 5; ++y)
            for (int x = 0; x < 7; ++x) ASSERT_EQ(f.image.at(x, y, fc), img.at(x, y, c));
    }
    EXPECT_EQ(files_in_dir(), 1u);  // no temporary file left behind
}

TEST_F(ExrIo, HalfRoundTripWithinHalfPrecision) {
    const Image img = test_image(4, 4, {"R", "G", "B"}, 2);
    const fs::path p = dir_ / "half.exr";
    write_exr(p, img, {}, ExrPixelType::half);
    const ImageFile f = read_exr(p);
    for (std::size_t i = 2; i < img.pixels.size(); ++i) {
        // Round to nearest half: relative error <= 2^-11 in the normal range |v| >= 2^-14.
        const float v = img.pixels[i];
        const int c = static_cast<int>(i % 3);
        const int x = static_cast<int>(i / 3) % 4, y = static_cast<int>(i / 3) / 4;
        const float got = f.image.at(x, y, f.image.channel_index(img.channels[static_cast<std::size_t>(c)]));
        if (std::abs(v) >= 0x1p-14f) {
            EXPECT_NEAR(got, v, std::abs(v) * 0x1p-11f) << i;
        }
    }
    EXPECT_EQ(f.image.at(0, 0, f.image.channel_index("G")), INFINITY);  // 1e30: half overflow
}

TEST_F(ExrIo, MetadataRoundTrip) {
    const Image img = test_image(2, 2, {"R", "G", "B"}, 3);
    const std::vector<ImageAttribute> meta = {
        {"tripla:spp", 64},
        {"tripla:render_ms", 1234.5f},
        {"tripla:isect", std::string("a record name")},
        {"tripla:git", std::string("a211a65")}};
    const fs::path p = dir_ / "meta.exr";
    write_exr(p, img, meta);
    const ImageFile f = read_exr(p);
    for (const ImageAttribute& a : meta) {
        const ImageAttribute* got = f.find(a.name);
        ASSERT_NE(got, nullptr) << a.name;
        EXPECT_EQ(*got, a);
    }
}

TEST_F(ExrIo, NeverOverwritesUnlessAsked) {
    const fs::path p = dir_ / "keep.exr";
    write_exr(p, test_image(3, 3, {"R", "G", "B"}, 4));
    const std::string before = bytes_of(p);
    try {
        write_exr(p, test_image(3, 3, {"R", "G", "B"}, 5));
        FAIL() << "overwrote without overwrite";
    } catch (const ImageIoError& e) {
        EXPECT_NE(std::string(e.what()).find(p.string()), std::string::npos) << e.what();
    }
    EXPECT_EQ(bytes_of(p), before);
    EXPECT_EQ(files_in_dir(), 1u);
    write_exr(p, test_image(3, 3, {"R", "G", "B"}, 5), {}, ExrPixelType::float32, true);
    EXPECT_NE(bytes_of(p), before);
    EXPECT_EQ(read_exr(p).image.pixels, test_image(3, 3, {"R", "G", "B"}, 5).pixels);
    EXPECT_EQ(files_in_dir(), 1u);
}

TEST_F(ExrIo, FailedWriteLeavesNothing) {
    // A directory that does not exist, and an empty image: errors name the file.
    const fs::path missing = dir_ / "no" / "such" / "dir" / "x.exr";
    try {
        write_exr(missing, test_image(2, 2, {"R", "G", "B"}, 6));
        FAIL();
    } catch (const ImageIoError& e) {
        EXPECT_NE(std::string(e.what()).find(missing.string()), std::string::npos);
    }
    EXPECT_THROW(write_exr(dir_ / "empty.exr", Image{}), ImageIoError);
    EXPECT_EQ(files_in_dir(), 0u);
}

TEST_F(ExrIo, ReadErrorsNameTheFile) {
    const fs::path missing = dir_ / "missing.exr";
    try {
        read_exr(missing);
        FAIL();
    } catch (const ImageIoError& e) {
        EXPECT_EQ(std::string(e.what()).rfind(missing.string(), 0), 0u) << e.what();
    }
    const fs::path junk = dir_ / "junk.exr";
    std::ofstream(junk) << "this is not an EXR file";
    try {
        read_exr(junk);
        FAIL();
    } catch (const ImageIoError& e) {
        EXPECT_EQ(std::string(e.what()).rfind(junk.string(), 0), 0u) << e.what();
    }
}

TEST_F(ExrIo, PngPreviewIsClampedSrgb) {
    Image img(4, 1, {"R", "G", "B"});
    const float values[4] = {0.0f, 0.5f, 2.0f, NAN};
    for (int x = 0; x < 4; ++x)
        for (int c = 0; c < 3; ++c) img.at(x, 0, c) = values[x];
    const fs::path p = dir_ / "preview.png";
    write_png_preview(p, img);
    const ImageFile f = read_exr(p);  // OpenImageIO reads PNG too, as value / 255
    ASSERT_EQ(f.image.channel_count(), 3);
    // sRGB(0.5) = 0.7354 -> 188 (IEC 61966-2-1); 2.0 clamps to 255; NaN shows as 0.
    EXPECT_EQ(std::lround(f.image.at(0, 0, 0) * 255.0f), 0);
    EXPECT_EQ(std::lround(f.image.at(1, 0, 1) * 255.0f), 188);
    EXPECT_EQ(std::lround(f.image.at(2, 0, 2) * 255.0f), 255);
    EXPECT_EQ(std::lround(f.image.at(3, 0, 0) * 255.0f), 0);
    EXPECT_THROW(write_png_preview(p, img), ImageIoError);  // exists
}

TEST(LinearToSrgb, MatchesStandardValues) {
    EXPECT_EQ(linear_to_srgb(0.0f), 0.0f);
    EXPECT_NEAR(linear_to_srgb(1.0f), 1.0f, 1e-6f);
    EXPECT_NEAR(linear_to_srgb(0.0031308f), 0.04045f, 1e-5f);  // the segment joint
    EXPECT_NEAR(linear_to_srgb(0.18f), 0.46135f, 1e-4f);
}

}  // namespace
}  // namespace tripla
