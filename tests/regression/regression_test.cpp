// Image regression: every case of regression_case.cpp rendered at its test_spp with both
// records and compared with its stored reference (refs/*.exr), and the proof that the
// comparison can fail: a 5 % brighter image, 5 % brighter lights and a missing light must
// each exceed a threshold, as must the layers case without its clearcoat or its sheen.
// Numbers and commands: README.md.
#include <gtest/gtest.h>

#include <cstdio>
#include <ostream>
#include <string>
#include <utility>
#include <vector>

#include "image/exr_io.h"
#include "regression_case.h"
#include "scene_edit.h"

namespace tripla::regression {
namespace {

Image reference(const Case& c) {
    const Image ref = read_exr(reference_path(c)).image;
    // A reference from another case table (size, channels) is a stale file: say how to fix it.
    EXPECT_EQ(ref.width, static_cast<int>(c.width)) << "regenerate with tools/make_refs.sh --force";
    EXPECT_EQ(ref.height, static_cast<int>(c.height)) << "regenerate with tools/make_refs.sh --force";
    EXPECT_EQ(ref.channels, (std::vector<std::string>{"R", "G", "B"}));
    return ref;
}

struct Param {
    const Case* c;
    IsectKind isect;
};

void PrintTo(const Param& p, std::ostream* os) { *os << p.c->name << " " << isect_name(p.isect); }

std::vector<Param> every_case_and_record() {
    std::vector<Param> out;
    for (const Case& c : cases())
        for (const IsectKind k : isect_kinds()) out.push_back({&c, k});
    return out;
}

std::string test_name(const ::testing::TestParamInfo<Param>& info) {
    std::string name = std::string(info.param.c->name) + "_" + std::string(isect_name(info.param.isect));
    for (char& ch : name)
        if (ch == '-') ch = '_';
    return name;
}

class ImageRegression : public ::testing::TestWithParam<Param> {};

TEST_P(ImageRegression, MatchesItsReference) {
    const Case& c = *GetParam().c;
    const Image ref = reference(c);
    const Metrics m = compare(render_case(c, GetParam().isect, c.test_spp, kTestSeed), ref);
    EXPECT_EQ(failures(m, c.thresholds), "") << to_string(m);
}

// The thresholds are not tuned to one lucky seed: another seed passes too.
TEST_P(ImageRegression, AnotherSeedPassesToo) {
    const Case& c = *GetParam().c;
    const Image ref = reference(c);
    const Metrics m = compare(render_case(c, GetParam().isect, c.test_spp, kTestSeed + 1), ref);
    EXPECT_EQ(failures(m, c.thresholds), "") << to_string(m);
}

INSTANTIATE_TEST_SUITE_P(Cases, ImageRegression, ::testing::ValuesIn(every_case_and_record()),
                         test_name);

std::vector<Param> every_case() {
    std::vector<Param> out;
    for (const Case& c : cases()) out.push_back({&c, IsectKind{}});
    return out;
}

class BiasDetection : public ::testing::TestWithParam<Param> {};

// A bias as small as 5 % must exceed a threshold while the unbiased render passes
// (ImageRegression.MatchesItsReference, same seed).
TEST_P(BiasDetection, FivePercentBrighterImageFails) {
    const Case& c = *GetParam().c;
    Image test = render_case(c, IsectKind{}, c.test_spp, kTestSeed);
    for (float& v : test.pixels) v *= 1.05f;
    const Metrics m = compare(test, reference(c));
    EXPECT_NE(failures(m, c.thresholds), "") << "a 5 % bias passed: " << to_string(m);
}

// The same bias entering through the scene: all lights 5 % brighter (these scenes have no
// other light, so the expected image is 1.05 times the reference).
TEST_P(BiasDetection, FivePercentBrighterLightsFail) {
    const Case& c = *GetParam().c;
    const Scene brighter = scaled_lights(cached_scene(c.scene), 1.05f);
    const Metrics m = compare(render_case(c, brighter, IsectKind{}, c.test_spp, kTestSeed),
                              reference(c));
    EXPECT_NE(failures(m, c.thresholds), "") << "5 % brighter lights passed: " << to_string(m);
}

// A missing light: each punctual light removed in turn, then the emissive triangles' light.
// Removing a light must fail the comparison when the light matters at the 5 % level the
// thresholds are built for: its share of the image mean, measured at the same seed with and
// without it, is at least 5 %. A light that adds less to this view (the rim spot seen from
// the orthographic top camera adds 0.7 %) is below what the noise thresholds can see, and is
// reported, not asserted.
double image_mean(const Image& image) {
    double sum = 0;
    for (float v : image.pixels) sum += static_cast<double>(v);
    return sum / static_cast<double>(image.pixels.size());
}

TEST_P(BiasDetection, MissingLightFails) {
    const Case& c = *GetParam().c;
    const Scene& scene = cached_scene(c.scene);
    const Image ref = reference(c);
    const double full_mean = image_mean(render_case(c, scene, IsectKind{}, c.test_spp, kTestSeed));
    std::vector<Scene> edited;
    for (std::size_t i = 0; i < scene.lights.size(); ++i) edited.push_back(without_light(scene, i));
    if (!scene.emissive_triangles.empty() && !scene.lights.empty())  // else the image is black
        edited.push_back(without_emission(scene));
    int asserted = 0;
    for (std::size_t i = 0; i < edited.size(); ++i) {
        const Image without = render_case(c, edited[i], IsectKind{}, c.test_spp, kTestSeed);
        const double share = 1.0 - image_mean(without) / full_mean;
        const std::string what = i < scene.lights.size() ? "punctual light " + std::to_string(i)
                                                         : std::string("emission");
        const Metrics m = compare(without, ref);
        if (share < 0.05) {
            std::printf("%s adds %.2f %% to %s: below the 5 %% the thresholds detect; %s\n", what.c_str(),
                        100.0 * share, std::string(c.name).c_str(), to_string(m).c_str());
            continue;
        }
        ++asserted;
        EXPECT_NE(failures(m, c.thresholds), "") << "without " << what << " (" << 100.0 * share
                                                 << " % of the image) passed: " << to_string(m);
    }
    if (!edited.empty()) {
        EXPECT_GT(asserted, 0) << "no light of " << c.name << " reaches 5 %";
    }
}

INSTANTIATE_TEST_SUITE_P(Cases, BiasDetection, ::testing::ValuesIn(every_case()), test_name);

// The layers case with one layer dropped from every material (KHR_materials_clearcoat's
// factor or KHR_materials_sheen's colour set to 0, which disables it) must fail.
template <class Edit>
void expect_layer_edit_fails(Edit edit, const char* what) {
    const Case& c = find_case("layers");
    Scene s = cached_scene(c.scene);
    bool edited = false;
    for (Material& m : s.materials) edited = edit(m) || edited;
    ASSERT_TRUE(edited) << "the layers scene has no material to edit for: " << what;
    const Metrics m = compare(render_case(c, s, IsectKind{}, c.test_spp, kTestSeed), reference(c));
    std::printf("layers %s: %s\n", what, to_string(m).c_str());  // README.md here
    EXPECT_NE(failures(m, c.thresholds), "") << what << " passed: " << to_string(m);
}

TEST(LayerBias, DroppedClearcoatFails) {
    expect_layer_edit_fails([](Material& m) { return std::exchange(m.clearcoat, 0.0f) > 0; }, "without clearcoat");
}

TEST(LayerBias, DroppedSheenFails) {
    expect_layer_edit_fails([](Material& m) { return std::exchange(m.sheen_color, Vec3f{0, 0, 0}).x > 0; },
                            "without sheen");
}

}  // namespace
}  // namespace tripla::regression
