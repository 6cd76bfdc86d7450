#include "image/box_downsample.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <stdexcept>

namespace tripla {
namespace {

TEST(BoxDownsample, BlockMeansIncludingThePartialEdgeBlocks) {
    Image image(5, 3, {"R", "G"});
    for (int y = 0; y < 3; ++y)
        for (int x = 0; x < 5; ++x) {
            image.at(x, y, 0) = static_cast<float>(x + 10 * y);
            image.at(x, y, 1) = 1.0f;
        }
    const Image small = box_downsample(image, 2);
    ASSERT_EQ(small.width, 3);
    ASSERT_EQ(small.height, 2);
    EXPECT_EQ(small.channels, image.channels);
    EXPECT_FLOAT_EQ(small.at(0, 0, 0), (0 + 1 + 10 + 11) / 4.0f);
    EXPECT_FLOAT_EQ(small.at(2, 0, 0), (4 + 14) / 2.0f);  // last column: 1 x 2 pixels
    EXPECT_FLOAT_EQ(small.at(1, 1, 0), (22 + 23) / 2.0f);  // last row: 2 x 1 pixels
    EXPECT_FLOAT_EQ(small.at(2, 1, 0), 24.0f);             // corner: 1 pixel
    for (int y = 0; y < 2; ++y)
        for (int x = 0; x < 3; ++x) EXPECT_FLOAT_EQ(small.at(x, y, 1), 1.0f);
}

TEST(BoxDownsample, BlockOneIsTheIdentityAndNaNPropagates) {
    Image image(2, 2, {"Z"});
    image.pixels = {1, 2, 3, std::numeric_limits<float>::quiet_NaN()};
    const Image same = box_downsample(image, 1);
    EXPECT_EQ(same.pixels[2], 3.0f);
    EXPECT_TRUE(std::isnan(box_downsample(image, 2).pixels[0]));
    EXPECT_THROW(box_downsample(image, 0), std::invalid_argument);
}

}  // namespace
}  // namespace tripla
