// EnvironmentLight: the lat-long convention pinned by single bright texels (lookup and
// sampling, with and without --env-rotate), sampling against pdf() (chi-square over sphere
// cells that are not the texels), the pdf's normalisation, a uniform map's pdf with and
// without the collapse to the constant, black maps, and zero texels never sampled.
#include "render/env_map_light.h"

#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <memory>
#include <numbers>
#include <random>
#include <vector>

#include "unit/sampling/chi_square.h"

namespace tripla {
namespace {

constexpr double kPiD = std::numbers::pi;

std::shared_ptr<const EnvironmentMap> map_of(std::uint32_t w, std::uint32_t h, Spectrum fill = {}) {
    auto m = std::make_shared<EnvironmentMap>();
    m->width = w;
    m->height = h;
    m->texels.assign(std::size_t{w} * h, fill);
    return m;
}

std::shared_ptr<const EnvironmentMap> one_bright_texel(std::uint32_t w, std::uint32_t h,
                                                       std::uint32_t x, std::uint32_t y) {
    auto m = std::const_pointer_cast<EnvironmentMap>(map_of(w, h));
    m->texels[std::size_t{y} * w + x] = {5, 5, 5};
    return m;
}

/// A map with structure at every scale: a sky gradient, a bright spot, black rows at the
/// bottom and a black column.
std::shared_ptr<const EnvironmentMap> structured_map() {
    auto m = std::const_pointer_cast<EnvironmentMap>(map_of(40, 20));
    for (std::uint32_t y = 0; y < 20; ++y)
        for (std::uint32_t x = 0; x < 40; ++x) {
            const float sky =
                y < 10 ? 1.0f + 0.2f * static_cast<float>(y) : (y >= 17 ? 0.0f : 0.3f);
            m->texels[y * 40 + x] = {sky, sky * 0.8f, x == 7 ? 0.0f : sky * 0.5f};
            if (x == 7) m->texels[y * 40 + x] = {};
        }
    m->texels[4 * 40 + 30] = {400, 380, 300};
    return m;
}

TEST(EnvironmentLight, SingleBrightTexelPinsTheConvention) {
    // 4 x 2: texel (1, 0) spans u in [1/4, 1/2) (longitude from +X to +Z) above the horizon.
    const EnvironmentLight light(one_bright_texel(4, 2, 1, 0), 1.0f, 0.0f);
    EXPECT_EQ(light.eval({1, 1, 1}).r, 5.0f);   // between +X and +Z, up
    EXPECT_EQ(light.eval({1, 1, -1}).r, 0.0f);  // between +X and -Z: texel (0, 0)
    EXPECT_EQ(light.eval({-1, 1, 1}).r, 0.0f);  // between -X and +Z: texel (2, 0)
    EXPECT_EQ(light.eval({1, -1, 1}).r, 0.0f);  // below the horizon: row 1
    // Every sample lands in the texel: x > 0, y > 0, z > 0, with the texel's radiance.
    std::mt19937 rng(1);
    std::uniform_real_distribution<float> u01(0.0f, 1.0f);
    for (int i = 0; i < 1000; ++i) {
        EnvironmentSample s;
        ASSERT_TRUE(light.sample({u01(rng), u01(rng)}, s));
        ASSERT_GE(s.wi.x, 0.0f);
        ASSERT_GE(s.wi.y, 0.0f);
        ASSERT_GE(s.wi.z, 0.0f);
        ASSERT_EQ(s.radiance.g, 5.0f);
        ASSERT_NEAR(length(s.wi), 1.0f, 1e-6f);
    }
    // The axes on a 360 x 180 map: +X at column 90, +Z at 180, -X at 270, -Z at 0; +Y row 0.
    const EnvironmentLight big(one_bright_texel(360, 180, 0, 0), 1.0f, 0.0f);
    using T = std::array<std::uint32_t, 2>;
    EXPECT_EQ(big.texel_of({1, 0.01f, 0}), (T{90, 89}));
    EXPECT_EQ(big.texel_of({0, 0.01f, 1}), (T{180, 89}));
    EXPECT_EQ(big.texel_of({-1, -0.01f, 0}), (T{270, 90}));
    EXPECT_EQ(big.texel_of({0.01f, -0.01f, -1}), (T{0, 90}));
    EXPECT_EQ(big.texel_of({-0.01f, -0.01f, -1}), (T{359, 90}));
    EXPECT_EQ(big.texel_of({0, 1, 0}).at(1), 0u);
    EXPECT_EQ(big.texel_of({0, -1, 0}).at(1), 179u);
}

TEST(EnvironmentLight, RotateTurnsTheMapAboutUp) {
    // --env-rotate 90: what the map shows toward +X appears toward -Z (R_y(90) X = -Z), and
    // the map's +Z toward +X. Texel (90, 89) spans longitudes [90, 91) degrees just above
    // the horizon, i.e. from the map's +X a degree toward its +Z.
    const EnvironmentLight light(one_bright_texel(360, 180, 90, 89), 1.0f, 90.0f);
    EXPECT_EQ(light.eval({0.008f, 0.005f, -1.0f}).r, 5.0f);
    EXPECT_EQ(light.eval({-0.008f, 0.005f, -1.0f}).r, 0.0f);
    EXPECT_EQ(light.eval({1.0f, 0.005f, 0.0f}).r, 0.0f);
    EnvironmentSample s;
    ASSERT_TRUE(light.sample({0.3f, 0.7f}, s));
    EXPECT_LT(s.wi.z, -0.999f);
    EXPECT_NEAR(s.wi.x, 0.0f, 0.02f);
    // -90 turns it the other way, to +Z.
    const EnvironmentLight back(one_bright_texel(360, 180, 90, 89), 1.0f, -90.0f);
    EXPECT_EQ(back.eval({-0.008f, 0.005f, 1.0f}).r, 5.0f);
    EXPECT_EQ(back.eval({0.008f, 0.005f, 1.0f}).r, 0.0f);
}

TEST(EnvironmentLight, SampleAgreesWithEvalAndPdf) {
    const EnvironmentLight light(structured_map(), 2.0f, 37.0f);
    std::mt19937 rng(2);
    std::uniform_real_distribution<float> u01(0.0f, 1.0f);
    int agree = 0;
    const int n = 20000;
    for (int i = 0; i < n; ++i) {
        EnvironmentSample s;
        ASSERT_TRUE(light.sample({u01(rng), u01(rng)}, s));
        ASSERT_GT(s.pdf, 0.0f);
        ASSERT_GT(max_component(s.radiance), 0.0f);  // black texels are never sampled
        // Looked up again from the direction, the same texel except within rounding of its
        // edges.
        if (s.radiance == light.eval(s.wi) && std::abs(light.pdf(s.wi) - s.pdf) <= 1e-5f * s.pdf)
            ++agree;
    }
    EXPECT_GE(agree, n - 20);
}

// Cells of 30 longitudes x 16 bands equal in cos theta, none aligned with the 40 x 20 texels
// nor with the 37 degree rotation; expected counts integrate pdf() over each cell with a
// 24 x 24 midpoint rule in (phi, cos theta), in which the measure is d phi d cos theta.
TEST(EnvironmentLight, SamplesFollowThePdf) {
    const EnvironmentLight light(structured_map(), 1.0f, 37.0f);
    constexpr int kPhi = 30, kZ = 16, kSub = 24;
    const auto cell_of = [&](Vec3f d) {
        double phi = std::atan2(static_cast<double>(d.x), -static_cast<double>(d.z));
        if (phi < 0) phi += 2 * kPiD;
        const int i = std::min(kPhi - 1, static_cast<int>(phi / (2 * kPiD) * kPhi));
        const int j =
            std::min(kZ - 1, static_cast<int>((1.0 - static_cast<double>(d.y)) / 2.0 * kZ));
        return j * kPhi + i;
    };
    std::vector<double> expected(kPhi * kZ, 0.0), observed(kPhi * kZ, 0.0);
    double integral = 0;
    for (int j = 0; j < kZ; ++j)
        for (int i = 0; i < kPhi; ++i)
            for (int a = 0; a < kSub; ++a)
                for (int b = 0; b < kSub; ++b) {
                    const double phi = 2 * kPiD * (i + (a + 0.5) / kSub) / kPhi;
                    const double z = 1.0 - 2.0 * (j + (b + 0.5) / kSub) / kZ;
                    const double area = (2 * kPiD / (kPhi * kSub)) * (2.0 / (kZ * kSub));
                    const double p =
                        static_cast<double>(light.pdf(latlong_direction(phi, z))) * area;
                    expected[j * kPhi + i] += p;
                    integral += p;
                }
    EXPECT_NEAR(integral, 1.0, 2e-2);  // the midpoint rule cuts the texel edges
    std::mt19937 rng(3);
    std::uniform_real_distribution<float> u01(0.0f, 1.0f);
    const int n = 300000;
    for (int k = 0; k < n; ++k) {
        EnvironmentSample s;
        ASSERT_TRUE(light.sample({u01(rng), u01(rng)}, s));
        observed[cell_of(s.wi)] += 1;
    }
    for (double& e : expected) e *= n / integral;
    const test::ChiSquareResult r = test::chi_square(observed, expected);
    EXPECT_GT(r.dof, 300);
    EXPECT_GT(r.p_value, test::kChiSquareSignificance)
        << "chi2 " << r.statistic << " dof " << r.dof;
    // Power: the same samples against the map turned by one more texel (9 degrees) fail.
    const EnvironmentLight turned(structured_map(), 1.0f, 46.0f);
    std::vector<double> wrong(kPhi * kZ, 0.0);
    for (int j = 0; j < kZ; ++j)
        for (int i = 0; i < kPhi; ++i)
            for (int a = 0; a < kSub; ++a)
                for (int b = 0; b < kSub; ++b) {
                    const double phi = 2 * kPiD * (i + (a + 0.5) / kSub) / kPhi;
                    const double z = 1.0 - 2.0 * (j + (b + 0.5) / kSub) / kZ;
                    wrong[j * kPhi + i] +=
                        static_cast<double>(turned.pdf(latlong_direction(phi, z)));
                }
    double wrong_sum = 0;
    for (double w : wrong) wrong_sum += w;
    for (double& w : wrong) w *= n / wrong_sum;
    EXPECT_LT(test::chi_square(observed, wrong).p_value, test::kChiSquareSignificance);
}

// The pdf integrates to 1 exactly over the texels: pdf is pmf / solid angle per texel, so
// the sum of pdf(texel centre) x solid angle over all texels is the sum of the pmf.
TEST(EnvironmentLight, PdfIntegratesToOne) {
    const EnvironmentLight light(structured_map(), 1.0f, 0.0f);
    double sum = 0;
    for (std::uint32_t y = 0; y < 20; ++y)
        for (std::uint32_t x = 0; x < 40; ++x) {
            const double z0 = std::cos(kPiD * y / 20), z1 = std::cos(kPiD * (y + 1) / 20);
            const double omega = 2 * kPiD / 40 * (z0 - z1);
            const Vec3f centre = latlong_direction(2 * kPiD * (x + 0.5) / 40, 0.5 * (z0 + z1));
            sum += static_cast<double>(light.pdf(centre)) * omega;
        }
    EXPECT_NEAR(sum, 1.0, 1e-5);
}

// A uniform map sampled through its 2D distribution (no collapse) is uniform over the sphere
// to float rounding: the pdf is a product of CDF steps, each a difference of two floats below
// 1 (rounded by at most 2^-25 each); the smallest step is a polar row's, (1 - cos(pi / 32)) / 2
// = 2.4e-3 for 32 rows, so the pdf is within 2^-24 / 2.4e-3 = 2.5e-5 (3e-5 with the texel's
// solid angle rounding) of 1 / (4 pi); measured 1.09e-5. With the collapse (the default) it
// is the constant environment, bit for bit.
TEST(EnvironmentLight, UniformMapIsTheConstantEnvironment) {
    const Spectrum c{0.25f, 0.5f, 2.0f};
    const EnvironmentLight table(map_of(64, 32, c), 1.0f, 0.0f, false);
    ASSERT_FALSE(table.collapsed_uniform());
    const float uniform = static_cast<float>(1.0 / (4.0 * kPiD));
    std::mt19937 rng(4);
    std::uniform_real_distribution<float> u01(0.0f, 1.0f);
    double worst = 0;
    for (int i = 0; i < 20000; ++i) {
        EnvironmentSample s;
        ASSERT_TRUE(table.sample({u01(rng), u01(rng)}, s));
        worst = std::max(worst,
                         std::abs(static_cast<double>(s.pdf) / static_cast<double>(uniform) - 1.0));
        ASSERT_EQ(s.radiance, c);
    }
    EXPECT_LT(worst, 3e-5) << "largest relative deviation of the pdf from 1 / (4 pi): " << worst;

    const EnvironmentLight collapsed(map_of(64, 32, c), 1.0f, 0.0f);
    const EnvironmentLight constant = EnvironmentLight::constant(c, 1.0f);
    EXPECT_TRUE(collapsed.collapsed_uniform());
    EXPECT_EQ(collapsed.width(), 1u);
    EXPECT_EQ(collapsed.power(3.0), constant.power(3.0));
    for (int i = 0; i < 1000; ++i) {
        const Vec2f u{u01(rng), u01(rng)};
        EnvironmentSample a, b;
        ASSERT_TRUE(collapsed.sample(u, a));
        ASSERT_TRUE(constant.sample(u, b));
        using Bits = std::array<float, 3>;
        ASSERT_EQ(std::bit_cast<Bits>(a.wi), std::bit_cast<Bits>(b.wi));
        ASSERT_EQ(std::bit_cast<std::uint32_t>(a.pdf), std::bit_cast<std::uint32_t>(b.pdf));
        ASSERT_EQ(a.radiance, b.radiance);
    }
    // The constant's own pdf is uniform too.
    EnvironmentSample s;
    ASSERT_TRUE(constant.sample({0.3f, 0.6f}, s));
    EXPECT_NEAR(s.pdf, uniform, 1e-6f * uniform);
}

TEST(EnvironmentLight, BlackMapOrZeroScaleIsNoLight) {
    const EnvironmentLight black(map_of(8, 4), 1.0f, 0.0f);
    EXPECT_TRUE(black.black());
    EnvironmentSample s;
    EXPECT_FALSE(black.sample({0.5f, 0.5f}, s));
    EXPECT_EQ(black.pdf({0, 1, 0}), 0.0f);
    EXPECT_TRUE(EnvironmentLight(structured_map(), 0.0f, 0.0f).black());
    EXPECT_TRUE(EnvironmentLight().black());
    EXPECT_EQ(EnvironmentLight().eval({1, 0, 0}), Spectrum{});
}

TEST(EnvironmentLight, ScaleMultipliesTheRadiance) {
    const EnvironmentLight one(structured_map(), 1.0f, 0.0f), three(structured_map(), 3.0f, 0.0f);
    const Vec3f d{0.3f, 0.5f, -0.2f};
    EXPECT_EQ(three.eval(d), one.eval(d) * 3.0f);
    EXPECT_FLOAT_EQ(three.pdf(d), one.pdf(d));  // the distribution does not change
}

TEST(EnvironmentLight, NonFiniteDirectionsStayInBounds) {
    const EnvironmentLight light(structured_map(), 1.0f, 10.0f);
    for (const Vec3f d :
         {Vec3f{NAN, 0, 0}, Vec3f{0, 0, 0}, Vec3f{INFINITY, 1, 0}, Vec3f{0, NAN, 1}}) {
        const auto t = light.texel_of(d);
        EXPECT_LT(t[0], 40u);
        EXPECT_LT(t[1], 20u);
        (void)light.eval(d);
        (void)light.pdf(d);
    }
}

}  // namespace
}  // namespace tripla
