// GltfBsdf and LambertBsdf: the spec's values at known configurations, reciprocity,
// sample/eval/pdf consistency, pdf normalisation, chi-square of sample() against pdf(),
// and the white furnace (quick grid here; the fine sweep is bsdf_furnace_sweep_test.cpp).
#include "shading/bsdf_gltf.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <utility>
#include <vector>

#include "unit/sampling/chi_square.h"
#include "unit/shading/bsdf_test_util.h"

namespace tripla {
namespace {

using test::direction_at;
using test::white;

GltfMaterialParams random_params(std::mt19937& rng) {
    std::uniform_real_distribution<float> u(0.0f, 1.0f);
    GltfMaterialParams p;
    p.base_color = {u(rng), u(rng), u(rng)};
    p.metallic = u(rng) < 0.2f ? 0.0f : u(rng);
    p.roughness = u(rng);
    p.specular = u(rng) < 0.2f ? 0.0f : u(rng);
    p.specular_color = {2 * u(rng), 2 * u(rng), 30 * u(rng)};
    return p;
}

Vec3f random_upper(std::mt19937& rng) {
    std::uniform_real_distribution<float> u(0.0f, 1.0f);
    Vec3f w = sample_uniform_hemisphere({u(rng), u(rng)});
    w.z = std::max(w.z, 1e-3f);
    return normalize(w);
}

TEST(GltfBsdf, SpecValuesAtNormalIncidence) {
    // wo = wi = n: h = n, w = 0, V = 1/4, D = 1 / (pi alpha^2). KHR_materials_specular:
    // f0 = min(0.04 specularColor, 1) * specular, clamped before the product.
    GltfMaterialParams p;
    p.base_color = {0.5f, 0.25f, 1.0f};
    p.metallic = 0.0f;
    p.roughness = 0.5f;  // alpha = 0.25
    p.specular = 0.8f;
    p.specular_color = {2.0f, 30.0f, 0.5f};
    const Vec3f n{0, 0, 1};
    const float spec = 0.25f / (kPi * 0.0625f);
    const Spectrum f0{0.08f * 0.8f, 1.0f * 0.8f, 0.02f * 0.8f};
    const Spectrum expected = f0 * spec + p.base_color * ((1.0f - 0.8f) * kInvPi);
    const Spectrum got = GltfBsdf(p).eval(n, n);
    // ~20 float operations on each side: 1e-5 relative.
    EXPECT_NEAR(got.r, expected.r, 1e-5f * expected.r);
    EXPECT_NEAR(got.g, expected.g, 1e-5f * expected.g);
    EXPECT_NEAR(got.b, expected.b, 1e-5f * expected.b);

    // Metal: f = base_color V D. Half metal: the normative mix of the two.
    p.metallic = 1.0f;
    const Spectrum metal = GltfBsdf(p).eval(n, n);
    EXPECT_NEAR(metal.g, 0.25f * spec, 1e-5f * spec);
    p.metallic = 0.5f;
    const Spectrum half = GltfBsdf(p).eval(n, n);
    const Spectrum mix = 0.5f * expected + 0.5f * (p.base_color * spec);
    EXPECT_NEAR(half.r, mix.r, 1e-5f * mix.r);
    EXPECT_NEAR(half.g, mix.g, 1e-5f * mix.g);
}

TEST(GltfBsdf, DefaultDielectricHasCoreSpecF0) {
    // Without the extension (specular 1, colour 1): f0 = 0.04, diffuse weight 0.96.
    GltfMaterialParams p = white(0.0f, 1.0f);  // alpha 1: D = 1/pi
    const Vec3f n{0, 0, 1};
    const float expected = 0.04f * 0.25f * kInvPi + 0.96f * kInvPi;
    EXPECT_NEAR(GltfBsdf(p).eval(n, n).r, expected, 1e-6f);
}

TEST(GltfBsdf, Reciprocity) {
    // f(wo, wi) = f(wi, wo): every factor of the model is symmetric (V, D of h, and the
    // Schlick weight of wo.h = wi.h). Tolerance 1e-5 relative: wo.h and wi.h round
    // differently, and (1 - x)^5 amplifies that near grazing half vectors.
    std::mt19937 rng(41);
    for (int k = 0; k < 20000; ++k) {
        const GltfBsdf b(random_params(rng));
        const Vec3f wo = random_upper(rng), wi = random_upper(rng);
        const Spectrum a = b.eval(wo, wi) / wi.z;
        const Spectrum c = b.eval(wi, wo) / wo.z;
        ASSERT_NEAR(a.r, c.r, 1e-5f * std::max(a.r, 1e-3f)) << k;
        ASSERT_NEAR(a.g, c.g, 1e-5f * std::max(a.g, 1e-3f)) << k;
        ASSERT_NEAR(a.b, c.b, 1e-5f * std::max(a.b, 1e-3f)) << k;
    }
}

TEST(GltfBsdf, SampleWeightIsEvalOverPdf) {
    std::mt19937 rng(42);
    std::uniform_real_distribution<float> u(0.0f, 1.0f);
    int valid = 0;
    for (int k = 0; k < 20000; ++k) {
        const GltfMaterialParams p = random_params(rng);
        const GltfBsdf b(p);
        const Vec3f wo = random_upper(rng);
        const BsdfSample s = b.sample(wo, {u(rng), u(rng)}, u(rng));
        ASSERT_FALSE(s.is_delta);
        if (s.pdf == 0.0f) continue;
        ++valid;
        ASSERT_GT(s.wi.z, 0.0f);
        ASSERT_NEAR(length(s.wi), 1.0f, 1e-5f);
        EXPECT_EQ(s.pdf, b.pdf(wo, s.wi));
        const Spectrum f = b.eval(wo, s.wi);
        // The Lambertian path returns base_color, equal to f / pdf up to ~4 roundings.
        EXPECT_NEAR(s.weight.r, f.r / s.pdf, 1e-5f * std::max(1.0f, s.weight.r)) << k;
        EXPECT_NEAR(s.weight.b, f.b / s.pdf, 1e-5f * std::max(1.0f, s.weight.b)) << k;
    }
    EXPECT_GT(valid, 15000);  // most samples are valid; the construction is not vacuous
}

TEST(GltfBsdf, ZeroBelowHorizon) {
    const GltfBsdf b(white(0.5f, 0.5f));
    const Vec3f up{0, 0, 1}, down = direction_at(-0.5f);
    EXPECT_TRUE(is_black(b.eval(up, down)));
    EXPECT_TRUE(is_black(b.eval(down, up)));
    EXPECT_EQ(b.pdf(up, down), 0.0f);
    EXPECT_EQ(b.sample(down, {0.3f, 0.3f}, 0.3f).pdf, 0.0f);
}

TEST(GltfBsdf, LambertianMaterialsTakeTheDiffusePath) {
    Material m;
    EXPECT_FALSE(is_lambertian(m));  // the glTF default is metallic 1
    m.metallic = 0.0f;
    EXPECT_FALSE(is_lambertian(m));  // a dielectric still has its 4% specular lobe
    m.specular = 0.0f;
    EXPECT_TRUE(is_lambertian(m));
    std::vector<Material> ms(3, m);
    EXPECT_TRUE(all_lambertian(ms));
    ms[1].metallic = 0.1f;
    EXPECT_FALSE(all_lambertian(ms));

    GltfMaterialParams p = white(0.0f, 0.3f, 0.0f);
    p.base_color = {0.7f, 0.2f, 0.1f};
    const GltfBsdf g(p);
    const LambertBsdf l(p);
    EXPECT_FALSE(g.has_specular());
    std::mt19937 rng(43);
    std::uniform_real_distribution<float> u(0.0f, 1.0f);
    for (int k = 0; k < 1000; ++k) {
        const Vec3f wo = random_upper(rng), wi = random_upper(rng);
        EXPECT_EQ(g.eval(wo, wi), l.eval(wo, wi));
        EXPECT_EQ(g.pdf(wo, wi), l.pdf(wo, wi));
        const Vec2f u2{u(rng), u(rng)};
        const BsdfSample a = g.sample(wo, u2, 0.5f), b = l.sample(wo, u2, 0.5f);
        EXPECT_EQ(a.wi, b.wi);
        EXPECT_EQ(a.weight, b.weight);
        EXPECT_EQ(a.weight, p.base_color);
    }
}

TEST(GltfBsdf, LobeProbabilities) {
    const Vec3f wo = direction_at(0.7f);
    EXPECT_EQ(GltfBsdf(white(0.0f, 0.5f, 0.0f)).specular_probability(wo), 0.0f);
    EXPECT_EQ(GltfBsdf(white(1.0f, 0.5f)).specular_probability(wo), 1.0f);
    const float p = GltfBsdf(white(0.5f, 0.5f)).specular_probability(wo);
    EXPECT_GT(p, 0.0f);
    EXPECT_LT(p, 1.0f);
    // A black metal at normal incidence: zero estimate, but the lobe is sampled.
    GltfMaterialParams black = white(0.5f, 0.5f);
    black.base_color = {0, 0, 0};
    black.specular = 0.0f;
    EXPECT_EQ(GltfBsdf(black).specular_probability({0, 0, 1}), 1.0f);  // no diffuse lobe
}

// Integral of pdf(wo, .) over the hemisphere on a (theta, phi) midpoint grid of
// 1024 x 512 cells; roughness >= 0.3 keeps the lobe (alpha >= 0.09) many cells wide.
double integrate_pdf(const GltfBsdf& b, Vec3f wo) {
    constexpr int kT = 1024, kP = 512;
    double sum = 0;
    for (int i = 0; i < kT; ++i) {
        const double theta = (i + 0.5) / kT * M_PI / 2;
        const double st = std::sin(theta), ct = std::cos(theta);
        for (int j = 0; j < kP; ++j) {
            const double phi = (j + 0.5) / kP * 2 * M_PI;
            const Vec3f wi{static_cast<float>(st * std::cos(phi)),
                           static_cast<float>(st * std::sin(phi)), static_cast<float>(ct)};
            sum += static_cast<double>(b.pdf(wo, wi)) * st;
        }
    }
    return sum * (M_PI / 2 / kT) * (2 * M_PI / kP);
}

TEST(GltfBsdf, PdfIntegratesToSampleSuccessRate) {
    // The pdf integrates to the probability that sample() returns a direction (VNDF
    // reflections below the horizon are lost), which is 1 for diffuse-only materials.
    // Tolerance: 4 binomial standard errors of the success rate (N = 200000, <= 0.0045)
    // plus 1e-3 for the grid.
    std::mt19937 rng(44);
    std::uniform_real_distribution<float> u(0.0f, 1.0f);
    for (float m : {0.0f, 0.5f, 1.0f}) {
        for (float r : {0.3f, 0.7f, 1.0f}) {
            for (float c : {0.9f, 0.3f}) {
                const GltfBsdf b(white(m, r));
                const Vec3f wo = direction_at(c, 0.4f);
                constexpr int kN = 200000;
                int ok = 0;
                for (int k = 0; k < kN; ++k) ok += b.sample(wo, {u(rng), u(rng)}, u(rng)).pdf > 0;
                const double rate = double(ok) / kN;
                const double tol = 4 * std::sqrt(rate * (1 - rate) / kN) + 1e-3;
                EXPECT_NEAR(integrate_pdf(b, wo), rate, tol) << m << " " << r << " " << c;
            }
        }
    }
    EXPECT_NEAR(integrate_pdf(GltfBsdf(white(0.0f, 0.5f, 0.0f)), direction_at(0.5f)), 1.0, 1e-4);
}

// Chi-square of sample() directions against the pdf of `pdf_bsdf` (20 x 40 (theta, phi)
// cells; expected counts integrate the pdf over 4 x 4 midpoints per cell).
double sample_p_value(const GltfBsdf& b, const GltfBsdf& pdf_bsdf, Vec3f wo, unsigned seed) {
    constexpr int kT = 20, kP = 40, kSub = 4, kN = 200000;
    std::vector<double> obs(kT * kP + 1, 0.0), expected(kT * kP + 1, 0.0);
    std::mt19937 rng(seed);
    std::uniform_real_distribution<float> u(0.0f, 1.0f);
    for (int k = 0; k < kN; ++k) {
        const BsdfSample s = b.sample(wo, {u(rng), u(rng)}, u(rng));
        if (s.pdf == 0) {
            ++obs[kT * kP];  // the "no sample" cell
            continue;
        }
        const double theta = std::acos(std::min(1.0, static_cast<double>(s.wi.z)));
        double phi = std::atan2(static_cast<double>(s.wi.y), static_cast<double>(s.wi.x));
        if (phi < 0) phi += 2 * M_PI;
        const int it = std::min(static_cast<int>(theta / (M_PI / 2) * kT), kT - 1);
        const int ip = std::min(static_cast<int>(phi / (2 * M_PI) * kP), kP - 1);
        ++obs[static_cast<std::size_t>(it * kP + ip)];
    }
    double total = 0;
    for (int it = 0; it < kT; ++it)
        for (int ip = 0; ip < kP; ++ip) {
            double sum = 0;
            for (int a = 0; a < kSub; ++a)
                for (int c = 0; c < kSub; ++c) {
                    const double theta = (it + (a + 0.5) / kSub) / kT * M_PI / 2;
                    const double phi = (ip + (c + 0.5) / kSub) / kP * 2 * M_PI;
                    const Vec3f wi{static_cast<float>(std::sin(theta) * std::cos(phi)),
                                   static_cast<float>(std::sin(theta) * std::sin(phi)),
                                   static_cast<float>(std::cos(theta))};
                    sum += static_cast<double>(pdf_bsdf.pdf(wo, wi)) * std::sin(theta);
                }
            const double cell = sum / (kSub * kSub) * (M_PI / 2 / kT) * (2 * M_PI / kP);
            expected[static_cast<std::size_t>(it * kP + ip)] = cell * kN;
            total += cell;
        }
    expected[kT * kP] = std::max(0.0, 1.0 - total) * kN;
    return test::chi_square(obs, expected).p_value;
}

TEST(GltfBsdf, SamplesFollowPdf) {
    unsigned seed = 200;
    for (float m : {0.0f, 0.5f, 1.0f}) {
        for (float r : {0.4f, 1.0f}) {
            for (float c : {0.95f, 0.4f}) {
                GltfMaterialParams p = white(m, r);
                p.base_color = {0.8f, 0.5f, 0.3f};
                const GltfBsdf b(p);
                EXPECT_GT(sample_p_value(b, b, direction_at(c, 1.0f), seed++),
                          test::kChiSquareSignificance)
                    << m << " " << r << " " << c;
            }
        }
    }
}

TEST(GltfBsdf, SampleChiSquareDetectsWrongRoughness) {
    // Power check: samples of roughness 0.5 against the pdf of roughness 0.53 (metal).
    const GltfBsdf b(white(1.0f, 0.5f)), wrong(white(1.0f, 0.53f));
    EXPECT_LT(sample_p_value(b, wrong, direction_at(0.8f), 9), test::kChiSquareSignificance);
}

TEST(GltfBsdf, WhiteLambertianFurnaceIsOne) {
    // specularFactor 0 and metallic 0: a Lambertian BRDF, whose albedo is exactly 1.
    // With its own sampling every weight is 1; the independent uniform-hemisphere
    // estimator (eval only) must agree within its statistical bound.
    const GltfBsdf b(white(0.0f, 0.5f, 0.0f));
    for (float c : {1.0f, 0.5f, 0.05f}) {
        const Vec3f wo = direction_at(c);
        const test::Estimate s = test::albedo_by_sampling(b, wo, 10000, 1);
        EXPECT_EQ(s.mean, 1.0);
        std::mt19937 rng(2);
        std::uniform_real_distribution<float> u(0.0f, 1.0f);
        double sum = 0, sum2 = 0;
        constexpr int kN = 100000;
        for (int k = 0; k < kN; ++k) {
            const Vec3f wi = sample_uniform_hemisphere({u(rng), u(rng)});
            const double w = static_cast<double>(b.eval(wo, wi).r) /
                             static_cast<double>(uniform_hemisphere_pdf());
            sum += w;
            sum2 += w * w;
        }
        const double mean = sum / kN, se = std::sqrt((sum2 / kN - mean * mean) / kN);
        EXPECT_NEAR(mean, 1.0, test::kSigmas * se + test::kRoundingSlack) << c;
    }
}

TEST(GltfBsdf, WhiteFurnaceAtNormalIncidenceStaysAtMostOne) {
    // Where the model conserves energy (every metallic/roughness at wo = n; see
    // MetalFurnaceStaysAtMostOne for all angles), the albedo is <= 1 + statistical bound.
    for (float m : {0.0f, 0.25f, 0.5f, 0.75f, 1.0f}) {
        for (float r : {0.0f, 0.1f, 0.25f, 0.5f, 0.75f, 1.0f}) {
            const test::Estimate e =
                test::albedo_by_sampling(GltfBsdf(white(m, r)), {0, 0, 1}, 20000, 3);
            EXPECT_LE(e.mean, 1.0 + test::kSigmas * e.std_error + test::kRoundingSlack)
                << "metallic " << m << " roughness " << r;
            EXPECT_GT(e.mean, 0.25);  // not vacuous: 1 - ln 2 = 0.307 is the minimum
        }
    }
}

TEST(GltfBsdf, MetalFurnaceStaysAtMostOne) {
    for (float r : {0.0f, 0.1f, 0.25f, 0.5f, 0.75f, 1.0f}) {
        for (float c : {1.0f, 0.7f, 0.4f, 0.1f, 0.02f}) {
            const test::Estimate e =
                test::albedo_by_sampling(GltfBsdf(white(1.0f, r)), direction_at(c), 20000, 4);
            EXPECT_LE(e.mean, 1.0 + test::kSigmas * e.std_error + test::kRoundingSlack)
                << "roughness " << r << " cos " << c;
        }
    }
}

TEST(GltfBsdf, MetalFurnaceAtRoughnessOneIsOneMinusLn2) {
    // Analytic value: alpha = 1 makes D = 1/pi and G2 = 2 mu_i / (1 + mu_i) at wo = n, so
    // the albedo is (1/2) integral_0^1 2 mu / (1 + mu) dmu = 1 - ln 2.
    const test::Estimate e =
        test::albedo_by_sampling(GltfBsdf(white(1.0f, 1.0f)), {0, 0, 1}, 100000, 5);
    EXPECT_NEAR(e.mean, 1.0 - std::log(2.0), test::kSigmas * e.std_error);
}

TEST(GltfBsdf, DielectricFresnelMixGainsEnergyAtGrazing) {
    // The specified dielectric_brdf weights the diffuse lobe by 1 - F(wo.h) per wi; at
    // grazing wo the specular lobe reflects ~F(wo.n) ~ 0.8 of the light while most wi
    // still give the diffuse lobe weight ~0.96, so a white dielectric reflects ~1.5x what
    // it receives (measured 1.55 at cos 0.1, roughness 0). This is the glTF model as
    // written, not a bug of ours; this test pins it so a change of model is deliberate.
    const test::Estimate e =
        test::albedo_by_sampling(GltfBsdf(white(0.0f, 0.0f)), direction_at(0.1f), 20000, 6);
    EXPECT_GT(e.mean, 1.3);
}

TEST(GltfBsdf, SamplingAndEvalEstimatorsAgree) {
    // Independent estimators of the same albedo: sample() weights vs eval() on cosine
    // directions. They agree within 4 combined standard errors for every grid point
    // (rough lobes only: the cosine estimator's variance explodes for sharp ones).
    for (float m : {0.0f, 0.5f, 1.0f}) {
        for (float r : {0.4f, 0.7f, 1.0f}) {
            for (float c : {1.0f, 0.5f, 0.15f}) {
                const GltfBsdf b(white(m, r));
                const Vec3f wo = direction_at(c);
                const test::Estimate a = test::albedo_by_sampling(b, wo, 50000, 7);
                const test::Estimate d = test::albedo_by_cosine_eval(b, wo, 50000, 8);
                const double se = std::sqrt(a.std_error * a.std_error + d.std_error * d.std_error);
                EXPECT_NEAR(a.mean, d.mean, test::kSigmas * se) << m << " " << r << " " << c;
            }
        }
    }
}

// --shading cycles: Burley's diffuse (shading/burley_diffuse.h), as in Cycles 3.4's
// Principled BSDF, in place of Appendix B's (1 - F) Lambertian.
double burley_reference(Vec3f wo_f, Vec3f wi_f, double roughness) {
    // In double, from the formula (Burley 2012, sec. 5.3), not from the float helper.
    const Vec3d wo(wo_f), wi(wi_f);
    const Vec3d h = wo + wi;
    const double cos_d = dot(wi, h) / length(h);
    const double fd90 = 0.5 + 2.0 * roughness * cos_d * cos_d;
    const double fl = std::pow(1.0 - wi.z, 5.0), fv = std::pow(1.0 - wo.z, 5.0);
    return (1.0 + (fd90 - 1.0) * fl) * (1.0 + (fd90 - 1.0) * fv);
}

TEST(GltfBsdf, BurleyDiffuseHasItsFormulasValues) {
    GltfMaterialParams p = white(0.0f, 1.0f, 0.0f);  // no specular lobe: f = diffuse only
    p.base_color = {0.8f, 0.5f, 0.3f};
    p.burley_diffuse = true;
    // wo = wi at 60 degrees, roughness 1: cos_d = 1, F_D90 = 2.5, (1 - 0.5)^5 = 1/32, so
    // the factor is (1 + 1.5 / 32)^2 = 1.095947265625.
    const Vec3f w = direction_at(0.5f);
    EXPECT_NEAR(GltfBsdf(p).eval(w, w).r, 0.8f * kInvPi * 1.095947265625f * 0.5f, 1e-6f);
    // Normal incidence and view: the factor is 1 for every roughness.
    for (float r : {0.0f, 0.5f, 1.0f}) {
        p.roughness = r;
        EXPECT_NEAR(GltfBsdf(p).eval({0, 0, 1}, {0, 0, 1}).g, 0.5f * kInvPi, 1e-7f) << r;
    }
    // Elsewhere against the double formula: smooth surfaces darken at grazing angles,
    // rough ones brighten (F_D90 from 0.5 to 2.5).
    std::mt19937 rng(45);
    for (int k = 0; k < 2000; ++k) {
        p.roughness = std::uniform_real_distribution<float>(0.0f, 1.0f)(rng);
        const Vec3f wo = random_upper(rng), wi = random_upper(rng);
        const double expected = 0.8 * burley_reference(wo, wi, static_cast<double>(p.roughness)) /
                                M_PI * static_cast<double>(wi.z);
        ASSERT_NEAR(GltfBsdf(p).eval(wo, wi).r, expected, 2e-5 * expected + 1e-9) << k;
    }
    // With the 4 % specular lobe: the diffuse is not weighted by 1 - F (Appendix B's 0.96).
    p = white(0.0f, 1.0f);
    p.burley_diffuse = true;
    const Vec3f n{0, 0, 1};
    EXPECT_NEAR(GltfBsdf(p).eval(n, n).r, 0.04f * 0.25f * kInvPi + 1.0f * kInvPi, 1e-6f);
}

TEST(GltfBsdf, BurleyDiffuseIsReciprocalAndSampledConsistently) {
    std::mt19937 rng(46);
    std::uniform_real_distribution<float> u(0.0f, 1.0f);
    for (int k = 0; k < 20000; ++k) {
        GltfMaterialParams p = random_params(rng);
        p.burley_diffuse = true;
        const GltfBsdf b(p);
        const Vec3f wo = random_upper(rng), wi = random_upper(rng);
        const Spectrum a = b.eval(wo, wi) / wi.z, c = b.eval(wi, wo) / wo.z;
        // 2e-5 relative, twice Reciprocity's: cos_d is wi.h in one order and wo.h in the
        // other, equal in exact arithmetic, and F_D90 squares it.
        ASSERT_NEAR(a.r, c.r, 2e-5f * std::max(a.r, 1e-3f)) << k;
        const BsdfSample s = b.sample(wo, {u(rng), u(rng)}, u(rng));
        if (s.pdf == 0.0f) continue;
        EXPECT_EQ(s.pdf, b.pdf(wo, s.wi));
        const Spectrum f = b.eval(wo, s.wi);
        ASSERT_NEAR(s.weight.g, f.g / s.pdf, 1e-5f * std::max(1.0f, s.weight.g)) << k;
    }
    // The directions still follow the pdf (the diffuse lobe stays cosine-sampled).
    unsigned seed = 300;
    for (float spec : {0.0f, 1.0f}) {
        GltfMaterialParams p = white(0.0f, 0.8f, spec);
        p.burley_diffuse = true;
        const GltfBsdf b(p);
        EXPECT_GT(sample_p_value(b, b, direction_at(0.4f, 1.0f), seed++), test::kChiSquareSignificance) << spec;
    }
}

// --shading cycles: the base's GGX lobe masks as Cycles 3.4's GGX reflection does, with the
// separable G1(o) G1(i) (Walter et al. 2007, eq. 23 and 34), not glTF's height-correlated
// term: a metal's f is F D G1(o) G1(i) / (4 cos_o cos_i), computed here in double, and it stays
// sampled consistently.
TEST(GltfBsdf, CyclesMaskingIsSeparableSmith) {
    const auto g1 = [](double cos_theta, double alpha) {
        const double tan2 = (1.0 - cos_theta * cos_theta) / (cos_theta * cos_theta);
        return 2.0 / (1.0 + std::sqrt(1.0 + alpha * alpha * tan2));
    };
    GltfMaterialParams p = white(1.0f, 0.5f);  // white metal: F = 1
    p.separable_masking = true;
    const GltfBsdf b(p);
    GltfMaterialParams correlated = p;
    correlated.separable_masking = false;
    const double alpha = 0.25;  // roughness 0.5
    // The layers scene's low sun on the cube's top face, seen from the camera: cosines 0.26
    // and 0.17 on opposite sides; and a pair nearer the normal.
    for (const auto& [ci, co] : {std::pair{0.26, 0.17}, std::pair{0.9, 0.8}}) {
        const Vec3f wi{static_cast<float>(std::sqrt(1 - ci * ci)), 0.0f, static_cast<float>(ci)};
        const Vec3f wo{static_cast<float>(-std::sqrt(1 - co * co)), 0.0f, static_cast<float>(co)};
        const Vec3d h = normalize(static_cast<Vec3d>(wo) + static_cast<Vec3d>(wi));
        const double c2 = h.z * h.z;
        const double d = alpha * alpha / (M_PI * std::pow(c2 * (alpha * alpha - 1.0) + 1.0, 2.0));
        const double expected = d * g1(co, alpha) * g1(ci, alpha) / (4.0 * co * ci) * ci;
        EXPECT_NEAR(static_cast<double>(b.eval(wo, wi).r), expected, 2e-5 * expected) << ci << " " << co;
        // Below glTF's height-correlated value, by 4 % at the grazing pair.
        if (ci < 0.5) {
            const double ratio = static_cast<double>(b.eval(wo, wi).r / GltfBsdf(correlated).eval(wo, wi).r);
            EXPECT_NEAR(ratio, 0.958, 0.005);
        }
    }
    std::mt19937 rng(47);
    std::uniform_real_distribution<float> u(0.0f, 1.0f);
    for (int k = 0; k < 5000; ++k) {
        GltfMaterialParams q = random_params(rng);
        q.separable_masking = true;
        const GltfBsdf r(q);
        const Vec3f wo = random_upper(rng);
        const BsdfSample s = r.sample(wo, {u(rng), u(rng)}, u(rng));
        if (s.pdf == 0.0f) continue;
        const Spectrum f = r.eval(wo, s.wi);
        ASSERT_NEAR(s.weight.g, f.g / s.pdf, 1e-5f * std::max(1.0f, s.weight.g)) << k;
    }
}

TEST(GltfBsdf, CyclesShadingSelectsSeparableMasking) {
    Material m;
    EXPECT_FALSE(resolve_material(m, {}, TexCoord{}).separable_masking);
    m.specular_masking = SpecularMasking::separable;
    EXPECT_TRUE(resolve_material(m, {}, TexCoord{}).separable_masking);
}

TEST(GltfBsdf, BurleyMaterialsAreNotLambertian) {
    // LambertBsdf has no Burley shape, so such a material must not select it.
    Material m;
    m.metallic = 0.0f;
    m.specular = 0.0f;
    m.diffuse_model = DiffuseModel::burley;
    EXPECT_FALSE(is_lambertian(m));
    GltfMaterialParams p = white(0.0f, 1.0f, 0.0f);
    p.burley_diffuse = true;
    const Vec3f w = direction_at(0.2f);
    EXPECT_NE(GltfBsdf(p).eval(w, w), LambertBsdf(p).eval(w, w));
    EXPECT_TRUE(resolve_material(m, {}, TexCoord{}).burley_diffuse);
}

TEST(ResolveMaterial, AppliesFactorsAndTextures) {
    Material m;
    m.base_color = {0.5f, 1.0f, 0.25f};
    m.alpha = 0.5f;
    m.metallic = 0.8f;
    m.roughness = 0.6f;
    m.specular = 0.3f;
    m.specular_color = {1.0f, 2.0f, 3.0f};
    std::vector<Texture> textures(2);
    for (Texture& t : textures) {
        t.width = t.height = 1;
        t.filter = Filter::nearest;
    }
    textures[0].texels = {Rgba{0.5f, 0.5f, 1.0f, 0.5f}};
    textures[1].texels = {Rgba{0.0f, 0.5f, 0.25f, 1.0f}};
    GltfMaterialParams p = resolve_material(m, textures, {0.3f, 0.3f});
    EXPECT_EQ(p.base_color, (Spectrum{0.5f, 1.0f, 0.25f}));  // no texture: the factors
    m.base_color_texture = 0;
    m.metallic_roughness_texture = 1;
    p = resolve_material(m, textures, {0.3f, 0.3f});
    EXPECT_EQ(p.base_color, (Spectrum{0.25f, 0.5f, 0.25f}));
    EXPECT_EQ(p.alpha, 0.25f);
    EXPECT_EQ(p.metallic, 0.8f * 0.25f);  // B channel
    EXPECT_EQ(p.roughness, 0.6f * 0.5f);  // G channel
    EXPECT_EQ(p.specular, 0.3f);
    EXPECT_EQ(p.specular_color, (Spectrum{1.0f, 2.0f, 3.0f}));
}

}  // namespace
}  // namespace tripla
