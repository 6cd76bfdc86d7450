// GGX: normalisation of D, the visible-area identity of G1, the visibility closed form,
// and VNDF sampling against its pdf (chi-square, with a power check).
#include "shading/ggx.h"

#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <random>
#include <vector>

#include "unit/sampling/chi_square.h"

namespace tripla {
namespace {

// Microfacet normals are parametrised by s in [0, 1) with tan(theta) = alpha s / (1 - s),
// which puts half the cells inside the lobe's width whatever alpha is, so the midpoint
// rule stays accurate for alpha down to kGgxMinAlpha.
struct LobeGrid {
    float alpha;
    int ns, nphi;
    // Calls f(m, weight) with weight = the cell's solid angle.
    void for_each(const std::function<void(Vec3f, double)>& f) const {
        for (int i = 0; i < ns; ++i) {
            const double s = (i + 0.5) / ns;
            const double t = static_cast<double>(alpha) * s / (1.0 - s);
            const double theta = std::atan(t);
            const double dtheta_ds =
                static_cast<double>(alpha) / ((1.0 - s) * (1.0 - s)) / (1.0 + t * t);
            for (int j = 0; j < nphi; ++j) {
                const double phi = 2.0 * M_PI * (j + 0.5) / nphi;
                const Vec3f m{static_cast<float>(std::sin(theta) * std::cos(phi)),
                              static_cast<float>(std::sin(theta) * std::sin(phi)),
                              static_cast<float>(std::cos(theta))};
                f(m, std::sin(theta) * dtheta_ds / ns * 2.0 * M_PI / nphi);
            }
        }
    }
};

const float kAlphas[] = {kGgxMinAlpha, 0.01f, 0.1f, 0.4f, 0.7f, 1.0f};

// Tolerance of the integrals: 2e-4 relative. The midpoint rule on 2000 cells in s has an
// error ~1e-6 for these smooth integrands; float evaluation of D and G1 adds ~1e-6; the
// bound leaves room for the tail beyond s = 1 - 1/4000 (theta close to 90 degrees), whose
// share of D cos is ~alpha^2 (1-s)^2 < 1e-7.
constexpr double kTol = 2e-4;

TEST(Ggx, DistributionIsNormalised) {
    for (float alpha : kAlphas) {
        double sum = 0;
        LobeGrid{alpha, 2000, 1}.for_each([&](Vec3f m, double w) {
            sum += static_cast<double>(ggx_d(m, alpha)) * static_cast<double>(m.z) * w;
        });
        EXPECT_NEAR(sum, 1.0, kTol) << "alpha " << alpha;
    }
}

TEST(Ggx, VisibleAreaIdentity) {
    // Heitz 2014, eq. 13: the projected area of visible microfacets equals that of the
    // macro-surface, for every wo. It pins Lambda (a wrong Lambda breaks it).
    for (float alpha : {0.01f, 0.2f, 0.6f, 1.0f}) {
        for (float cos_o : {1.0f, 0.8f, 0.4f, 0.1f}) {
            const Vec3f wo{std::sqrt(1.0f - cos_o * cos_o), 0.0f, cos_o};
            double sum = 0;
            LobeGrid{alpha, 1000, 256}.for_each([&](Vec3f m, double w) {
                sum += static_cast<double>(ggx_g1(wo, alpha)) *
                       std::max(0.0, static_cast<double>(dot(wo, m))) *
                       static_cast<double>(ggx_d(m, alpha)) * w;
            });
            EXPECT_NEAR(sum / static_cast<double>(cos_o), 1.0, 1e-3) << alpha << " " << cos_o;
        }
    }
}

TEST(Ggx, VisibilityEqualsG2Quotient) {
    std::mt19937 rng(31);
    std::uniform_real_distribution<float> u(0.05f, 1.0f);
    for (int i = 0; i < 10000; ++i) {
        const float alpha = u(rng);
        const float co = u(rng), ci = u(rng);
        const Vec3f wo{std::sqrt(1 - co * co), 0, co};
        const Vec3f wi{0, std::sqrt(1 - ci * ci), ci};
        const float quotient = ggx_g2(wo, wi, alpha) / (4.0f * co * ci);
        // Both forms are ~15 float operations apart: 1e-5 relative.
        EXPECT_NEAR(ggx_visibility(wo, wi, alpha), quotient, 1e-5f * quotient);
        EXPECT_EQ(ggx_visibility(wo, wi, alpha), ggx_visibility(wi, wo, alpha));
    }
    EXPECT_EQ(ggx_visibility({0, 0, 1}, {0, 0, -1}, 0.5f), 0.0f);
    EXPECT_TRUE(std::isfinite(ggx_visibility({1, 0, 0}, {0, 0, 1}, 0.5f)));  // horizon
}

TEST(Ggx, NormalIncidenceValues) {
    // At m = n: D = 1 / (pi alpha^2); for wo at the pole Lambda = 0 and G1 = 1.
    for (float alpha : kAlphas) {
        EXPECT_NEAR(ggx_d({0, 0, 1}, alpha), 1.0f / (kPi * alpha * alpha),
                    1e-6f / (alpha * alpha));
        EXPECT_EQ(ggx_g1({0, 0, 1}, alpha), 1.0f);
    }
    EXPECT_EQ(ggx_alpha_from_roughness(0.0f), kGgxMinAlpha);
    EXPECT_EQ(ggx_alpha_from_roughness(0.5f), 0.25f);
    EXPECT_EQ(ggx_alpha_from_roughness(2.0f), 1.0f);
}

// Chi-square of VNDF samples drawn with alpha_sample against ggx_pdf_vndf with alpha_pdf,
// on a (s, phi) grid of the LobeGrid parametrisation (20 x 32 cells).
double vndf_p_value(Vec3f wo, float alpha_sample, float alpha_pdf, unsigned seed) {
    constexpr int kS = 20, kPhi = 32, kSub = 4, kN = 200000;
    std::vector<double> obs(kS * kPhi, 0.0), expected(kS * kPhi, 0.0);
    std::mt19937 rng(seed);
    std::uniform_real_distribution<float> u(0.0f, 1.0f);
    for (int k = 0; k < kN; ++k) {
        const Vec3f m = ggx_sample_vndf(wo, alpha_sample, {u(rng), u(rng)});
        const double sin_t =
            std::sqrt(std::max(0.0, 1.0 - static_cast<double>(m.z) * static_cast<double>(m.z)));
        const double t = sin_t / static_cast<double>(m.z) / static_cast<double>(alpha_pdf);
        const double s = t / (1.0 + t);
        double phi = std::atan2(static_cast<double>(m.y), static_cast<double>(m.x));
        if (phi < 0) phi += 2 * M_PI;
        const int is = std::min(static_cast<int>(s * kS), kS - 1);
        const int ip = std::min(static_cast<int>(phi / (2 * M_PI) * kPhi), kPhi - 1);
        ++obs[static_cast<std::size_t>(is * kPhi + ip)];
    }
    LobeGrid{alpha_pdf, kS * kSub, kPhi * kSub}.for_each([&](Vec3f m, double w) {
        const double sin_t =
            std::sqrt(std::max(0.0, 1.0 - static_cast<double>(m.z) * static_cast<double>(m.z)));
        const double t = sin_t / static_cast<double>(m.z) / static_cast<double>(alpha_pdf);
        const double s = t / (1.0 + t);
        double phi = std::atan2(static_cast<double>(m.y), static_cast<double>(m.x));
        if (phi < 0) phi += 2 * M_PI;
        const int is = std::min(static_cast<int>(s * kS), kS - 1);
        const int ip = std::min(static_cast<int>(phi / (2 * M_PI) * kPhi), kPhi - 1);
        expected[static_cast<std::size_t>(is * kPhi + ip)] +=
            static_cast<double>(ggx_pdf_vndf(wo, m, alpha_pdf)) * w * kN;
    });
    return test::chi_square(obs, expected).p_value;
}

TEST(Ggx, VndfSamplesFollowPdf) {
    unsigned seed = 100;
    for (float alpha : {0.05f, 0.3f, 1.0f}) {
        for (float cos_o : {1.0f, 0.6f, 0.15f}) {
            const Vec3f wo{std::sqrt(1.0f - cos_o * cos_o), 0.0f, cos_o};
            EXPECT_GT(vndf_p_value(wo, alpha, alpha, seed++), test::kChiSquareSignificance)
                << "alpha " << alpha << " cos_o " << cos_o;
        }
    }
}

TEST(Ggx, VndfChiSquareDetectsWrongAlpha) {
    // Power check: a 5% error in alpha must be rejected.
    const Vec3f wo{0.6f, 0.0f, 0.8f};
    EXPECT_LT(vndf_p_value(wo, 0.3f, 0.315f, 7), test::kChiSquareSignificance);
}

TEST(Ggx, VndfSamplesAreVisibleUnitNormals) {
    std::mt19937 rng(32);
    std::uniform_real_distribution<float> u(0.0f, 1.0f);
    for (int k = 0; k < 100000; ++k) {
        const float alpha = std::max(u(rng), kGgxMinAlpha);
        const float cos_o = std::max(u(rng), 1e-3f);
        const Vec3f wo{std::sqrt(1 - cos_o * cos_o), 0, cos_o};
        const Vec3f m = ggx_sample_vndf(wo, alpha, {u(rng), u(rng)});
        ASSERT_NEAR(length(m), 1.0f, 1e-6f);
        ASSERT_GE(m.z, 0.0f);
        ASSERT_GE(dot(wo, m), -1e-6f);  // visible, up to rounding
    }
}

}  // namespace
}  // namespace tripla
