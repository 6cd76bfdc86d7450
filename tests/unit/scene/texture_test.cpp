#include "scene/texture.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "color/srgb.h"
#include "io/scene_error.h"

namespace tripla {
namespace {

// A 4x1 texture with red = x, for wrap tests.
Texture ramp(Wrap w, Filter f) {
    Texture t;
    t.width = 4;
    t.height = 1;
    for (int x = 0; x < 4; ++x) t.texels.push_back({static_cast<float>(x), 0, 0, 1});
    t.wrap_s = t.wrap_t = w;
    t.filter = f;
    return t;
}

TEST(Texture, NearestWrapModes) {
    // Texel x covers u in [x/4, (x+1)/4).
    const Texture r = ramp(Wrap::repeat, Filter::nearest);
    EXPECT_EQ(sample_texture(r, 0.1f, 0.5f).r, 0.0f);
    EXPECT_EQ(sample_texture(r, 1.3f, 0.5f).r, 1.0f);
    EXPECT_EQ(sample_texture(r, -0.1f, 0.5f).r, 3.0f);
    const Texture c = ramp(Wrap::clamp_to_edge, Filter::nearest);
    EXPECT_EQ(sample_texture(c, 7.0f, 0.5f).r, 3.0f);
    EXPECT_EQ(sample_texture(c, -7.0f, 0.5f).r, 0.0f);
    const Texture m = ramp(Wrap::mirrored_repeat, Filter::nearest);
    EXPECT_EQ(sample_texture(m, 1.1f, 0.5f).r, 3.0f);   // mirrored: texel 4 -> 3
    EXPECT_EQ(sample_texture(m, 1.9f, 0.5f).r, 0.0f);   // texel 7 -> 0
    EXPECT_EQ(sample_texture(m, -0.1f, 0.5f).r, 0.0f);  // texel -1 -> 0
    EXPECT_EQ(sample_texture(m, 2.1f, 0.5f).r, 0.0f);   // period 2: texel 8 -> 0
}

TEST(Texture, BilinearInterpolatesBetweenTexelCentres) {
    const Texture c = ramp(Wrap::clamp_to_edge, Filter::linear);
    EXPECT_FLOAT_EQ(sample_texture(c, 0.125f, 0.5f).r, 0.0f);  // centre of texel 0
    EXPECT_FLOAT_EQ(sample_texture(c, 0.25f, 0.5f).r, 0.5f);   // halfway to texel 1
    EXPECT_FLOAT_EQ(sample_texture(c, 0.0f, 0.5f).r, 0.0f);    // clamped at the edge
    const Texture r = ramp(Wrap::repeat, Filter::linear);
    EXPECT_FLOAT_EQ(sample_texture(r, 0.0f, 0.5f).r, 1.5f);    // between texel 3 and texel 0
}

TEST(Texture, NanAndHugeUvStayInBounds) {
    const float nan = std::numeric_limits<float>::quiet_NaN();
    for (const Wrap w : {Wrap::repeat, Wrap::clamp_to_edge, Wrap::mirrored_repeat})
        for (const Filter f : {Filter::nearest, Filter::linear}) {
            const Texture t = ramp(w, f);
            const Rgba a = sample_texture(t, nan, nan);
            const Rgba b = sample_texture(t, 3e38f, -3e38f);
            EXPECT_TRUE(a.r >= 0 && a.r <= 3);
            EXPECT_TRUE(b.r >= 0 && b.r <= 3);
        }
}

TEST(Texture, SrgbTransferFunction) {
    EXPECT_EQ(srgb_to_linear(0.0f), 0.0f);
    EXPECT_FLOAT_EQ(srgb_to_linear(1.0f), 1.0f);
    EXPECT_FLOAT_EQ(srgb_to_linear(0.04045f), 0.04045f / 12.92f);
    // 0.5 -> 0.21404 (IEC 61966-2-1), to 1e-5 relative.
    EXPECT_NEAR(srgb_to_linear(0.5f), 0.214041f, 1e-5f * 0.214041f);
}

TEST(Texture, UndecodableBytesThrowNamingTheImage) {
    const unsigned char junk[] = {1, 2, 3, 4, 5, 6, 7, 8, 9};
    try {
        decode_texture(junk, true, "image 3");
        FAIL() << "no throw";
    } catch (const SceneError& e) {
        EXPECT_NE(std::string(e.what()).find("image 3: not a PNG or JPEG"), std::string::npos);
    }
    // A PNG signature followed by garbage reaches OpenImageIO, which must fail cleanly.
    const unsigned char fake_png[] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n', 0, 0, 0, 13,
                                      'I', 'H', 'D', 'R', 0xff, 0xff};
    EXPECT_THROW(decode_texture(fake_png, false, "image 4"), SceneError);
}

}  // namespace
}  // namespace tripla
