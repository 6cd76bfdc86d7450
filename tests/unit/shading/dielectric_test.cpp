// The dielectric interface (shading/dielectric.h, fresnel_dielectric.h): Fresnel against
// textbook values, the f0 the loader derives from ior (scene/material.h), Snell's law,
// sampling against the pdf (chi-square over the sphere, with a power check), generalised
// reciprocity, energy (white furnace with the radiance scaling undone) and the smooth delta
// limit.
#include "shading/dielectric.h"

#include "scene/material.h"
#include "shading/bsdf_transmission.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <random>
#include <vector>

#include "unit/sampling/chi_square.h"
#include "unit/shading/bsdf_test_util.h"

namespace tripla {
namespace {

TEST(FresnelDielectric, KnownValues) {
    // Normal incidence: ((n - 1) / (n + 1))^2, glass 0.04 and water (1.333) 0.0203732.
    EXPECT_NEAR(fresnel_dielectric(1.0f, 1.5f), 0.04f, 1e-7f);
    EXPECT_NEAR(fresnel_dielectric(1.0f, 1.333f), 0.0203732f, 1e-6f);
    // The same from inside (cos < 0 means incidence from the -z side, index 1 / eta).
    EXPECT_NEAR(fresnel_dielectric(-1.0f, 1.5f), 0.04f, 1e-7f);
    // 45 degrees into glass: Rs = 0.092014, Rp = 0.008466 (Hecht, "Optics", sec. 4.6.2
    // formulas), F = 0.050240.
    EXPECT_NEAR(fresnel_dielectric(std::sqrt(0.5f), 1.5f), 0.050240f, 2e-6f);
    // Brewster's angle, tan(theta) = n: Rp = 0, F = Rs / 2 = ((n^2 - 1) / (n^2 + 1))^2 / 2.
    const float brewster_cos = std::cos(std::atan(1.5f));
    EXPECT_NEAR(fresnel_dielectric(brewster_cos, 1.5f), 0.0739645f, 2e-6f);
    // Grazing incidence reflects everything; beyond the critical angle inside glass
    // (sin > 1 / 1.5, i.e. cos < 0.745) total internal reflection.
    EXPECT_EQ(fresnel_dielectric(0.0f, 1.5f), 1.0f);
    EXPECT_EQ(fresnel_dielectric(-0.7f, 1.5f), 1.0f);
    EXPECT_LT(fresnel_dielectric(-0.76f, 1.5f), 1.0f);
    // eta = 1 is no interface at all.
    EXPECT_EQ(fresnel_dielectric(0.3f, 1.0f), 0.0f);
    // ior 1.5 gives the core spec's constant bit for bit (images without KHR_materials_ior
    // are unchanged).
    EXPECT_EQ(dielectric_f0_from_ior(1.5f), 0.04f);
    EXPECT_NEAR(dielectric_f0_from_ior(2.0f), 1.0f / 9.0f, 1e-8f);
}

TEST(FresnelDielectric, RefractObeysSnellAndRoundTrips) {
    std::mt19937 rng(3);
    std::uniform_real_distribution<float> u(0.0f, 1.0f);
    for (int k = 0; k < 1000; ++k) {
        // cos >= 0.05: nearer grazing the inverse map is ill-conditioned (dz/dz_t -> inf).
        const Vec3f w = test::direction_at(0.05f + 0.95f * u(rng), 6.2831853f * u(rng));
        const Vec3f n{0, 0, 1};
        Vec3f t;
        ASSERT_TRUE(refract(w, n, 1.5f, t));
        const float sin_i = std::sqrt(1 - w.z * w.z), sin_t = std::sqrt(1 - t.z * t.z);
        EXPECT_NEAR(sin_i, 1.5f * sin_t, 1e-5f);
        EXPECT_LT(t.z, 0.0f);
        Vec3f back;
        // The reverse path: from t's side (normal -z) back out, relative index 1 / 1.5.
        ASSERT_TRUE(refract(t, n * -1.0f, 1.0f / 1.5f, back));
        EXPECT_NEAR(back.x, w.x, 1e-5f);
        EXPECT_NEAR(back.z, w.z, 1e-5f);
    }
}

// Chi-square of sample() against pdf() over the whole sphere: 32 cells in cos(theta) in
// [-1, 1] by 32 in phi; the expected counts integrate pdf() over each cell by a 12 x 6
// midpoint rule (the lobes at roughness >= 0.5 are > 14 degrees wide, the subcells < 6).
template <class B>
double sphere_p_value(const B& sampled, const B& evaluated, Vec3f wo, unsigned seed) {
    constexpr int kZ = 32, kPhi = 32, kSubZ = 12, kSubPhi = 6, kN = 300000;
    std::vector<double> obs(kZ * kPhi, 0.0), expected(kZ * kPhi, 0.0);
    const auto cell = [&](Vec3f w) {
        double phi = std::atan2(static_cast<double>(w.y), static_cast<double>(w.x));
        if (phi < 0) phi += 2 * M_PI;
        const int iz =
            std::clamp(static_cast<int>((static_cast<double>(w.z) + 1.0) / 2.0 * kZ), 0, kZ - 1);
        const int ip = std::clamp(static_cast<int>(phi / (2 * M_PI) * kPhi), 0, kPhi - 1);
        return static_cast<std::size_t>(iz * kPhi + ip);
    };
    std::mt19937 rng(seed);
    std::uniform_real_distribution<float> u(0.0f, 1.0f);
    for (int k = 0; k < kN; ++k) {
        const Vec2f u2{u(rng), u(rng)};
        const BsdfSample s = sampled.sample(wo, u2, u(rng));
        if (s.pdf > 0) ++obs[cell(s.wi)];
    }
    const double dz = 2.0 / (kZ * kSubZ), dphi = 2 * M_PI / (kPhi * kSubPhi);
    for (int iz = 0; iz < kZ * kSubZ; ++iz) {
        const double z = -1.0 + (iz + 0.5) * dz;
        const double r = std::sqrt(1.0 - z * z);
        for (int ip = 0; ip < kPhi * kSubPhi; ++ip) {
            const double phi = (ip + 0.5) * dphi;
            const Vec3f wi{static_cast<float>(r * std::cos(phi)), static_cast<float>(r * std::sin(phi)),
                           static_cast<float>(z)};
            expected[cell(wi)] += static_cast<double>(evaluated.pdf(wo, wi)) * dz * dphi * kN;
        }
    }
    return test::chi_square(obs, expected).p_value;
}

struct Config {
    float eta;
    bool thin;
    const char* name;
};
const Config kConfigs[] = {{1.5f, false, "into glass"}, {1.0f / 1.5f, false, "out of glass"},
                           {1.5f, true, "thin-walled"}};

TEST(DielectricBsdf, SamplesFollowPdf) {
    unsigned seed = 200;
    for (const Config& c : kConfigs)
        for (float roughness : {0.5f, 0.8f})
            for (float cos_o : {0.9f, 0.5f, 0.2f}) {
                const DielectricBsdf b(c.eta, roughness, {1, 1, 1}, c.thin);
                const Vec3f wo = test::direction_at(cos_o, 0.3f);
                EXPECT_GT(sphere_p_value(b, b, wo, seed++), test::kChiSquareSignificance)
                    << c.name << " roughness " << roughness << " cos_o " << cos_o;
            }
}

TEST(DielectricBsdf, ChiSquareDetectsWrongIndex) {
    // Power check: a pdf for ior 1.6 where the sampler uses 1.5 must be rejected.
    const DielectricBsdf sampled(1.5f, 0.5f, {1, 1, 1}, false), wrong(1.6f, 0.5f, {1, 1, 1}, false);
    EXPECT_LT(sphere_p_value(sampled, wrong, test::direction_at(0.7f), 9), test::kChiSquareSignificance);
}

TEST(DielectricBsdf, GeneralisedReciprocity) {
    // f(wo, wi) / n_o^2 = f(wi, wo) / n_i^2 (Veach 1997, eq. 5.14), n the index on each
    // direction's side: +z is index 1, -z index eta. eval returns f |cos_i|.
    std::mt19937 rng(5);
    std::uniform_real_distribution<float> u(0.0f, 1.0f);
    int tested = 0, transmissions = 0;
    double max_rel = 0;
    for (const Config& c : kConfigs) {
        const DielectricBsdf b(c.eta, 0.4f, {1, 1, 1}, c.thin);
        const auto n_of = [&](Vec3f w) { return c.thin || w.z > 0 ? 1.0f : c.eta; };
        for (int k = 0; k < 20000; ++k) {
            const Vec3f wo = sample_uniform_sphere({u(rng), u(rng)});
            const Vec3f wi = sample_uniform_sphere({u(rng), u(rng)});
            const float f_oi = b.eval(wo, wi).r / std::abs(wi.z);
            const float f_io = b.eval(wi, wo).r / std::abs(wo.z);
            if (!(f_oi > 1e-3f)) continue;
            ++tested;
            transmissions += wo.z * wi.z < 0;
            const float lhs = f_oi / (n_of(wo) * n_of(wo)), rhs = f_io / (n_of(wi) * n_of(wi));
            max_rel = std::max(max_rel,
                               static_cast<double>(std::abs(lhs - rhs)) / static_cast<double>(rhs));
        }
    }
    // Float rounding only: the two evaluations build the half vector from different sums
    // (eta' wi + wo against wi + wo / eta'), and D, G and the Jacobian amplify its error
    // near grazing; measured max over these pairs is below the bound.
    EXPECT_LT(max_rel, 2e-3);
    std::printf("max relative reciprocity error %.3g over %d pairs\n", max_rel, tested);
    // The regime is constructed, not hoped for: thousands of transmitting pairs.
    EXPECT_GT(transmissions, 3000);
    EXPECT_GT(tested, transmissions + 1000);
}

// The white furnace of the interface: the mean of sample weights, with each transmitted
// weight times eta'^2 (undoing the radiance scaling, which moves no energy), is the
// directional albedo; <= 1 always, exactly 1 for the smooth interface.
test::Estimate interface_albedo(const DielectricBsdf& b, Vec3f wo, int n, unsigned seed) {
    std::mt19937 rng(seed);
    std::uniform_real_distribution<float> u(0.0f, 1.0f);
    double sum = 0, sum2 = 0;
    for (int k = 0; k < n; ++k) {
        const Vec2f u2{u(rng), u(rng)};
        const BsdfSample s = b.sample(wo, u2, u(rng));
        if (!(s.pdf > 0)) continue;
        double w = static_cast<double>(s.weight.r);
        if (s.wi.z * wo.z < 0 && !b.is_thin_walled()) {
            const double etap =
                wo.z > 0 ? static_cast<double>(b.eta()) : 1.0 / static_cast<double>(b.eta());
            w *= etap * etap;
        }
        sum += w;
        sum2 += w * w;
    }
    test::Estimate e;
    e.mean = sum / n;
    e.std_error = std::sqrt(std::max(0.0, sum2 / n - e.mean * e.mean) / n);
    return e;
}

TEST(DielectricBsdf, WhiteFurnaceNeverGainsEnergy) {
    unsigned seed = 300;
    for (const Config& c : kConfigs)
        for (float roughness : {0.0f, 0.1f, 0.4f, 0.8f, 1.0f})
            for (float cos_o : {1.0f, 0.7f, 0.3f, 0.05f}) {
                const DielectricBsdf b(c.eta, roughness, {1, 1, 1}, c.thin);
                const test::Estimate e = interface_albedo(b, test::direction_at(cos_o), 100000, seed++);
                std::printf("%-13s roughness %.1f cos_o %.2f albedo %.4f +- %.4f\n", c.name,
                            static_cast<double>(roughness), static_cast<double>(cos_o), e.mean,
                            e.std_error);
                EXPECT_LE(e.mean, 1.0 + test::kSigmas * e.std_error + test::kRoundingSlack)
                    << c.name << " roughness " << roughness << " cos_o " << cos_o;
                if (roughness == 0.0f) {
                    EXPECT_NEAR(e.mean, 1.0, 1e-6) << c.name << " cos_o " << cos_o;
                }
                // Single scattering loses energy to masking; at these roughnesses it keeps most.
                if (roughness <= 0.4f && cos_o >= 0.7f) {
                    EXPECT_GT(e.mean, 0.9) << c.name << " roughness " << roughness << " cos_o " << cos_o;
                }
            }
}

TEST(DielectricBsdf, SmoothLimitIsADeltaLobe) {
    const DielectricBsdf b(1.5f, 0.0f, {0.5f, 1, 1}, false);
    EXPECT_TRUE(b.is_smooth());
    const Vec3f wo = test::direction_at(0.8f, 1.0f);
    const float f = fresnel_dielectric(0.8f, 1.5f);
    const BsdfSample r = b.sample(wo, {0.5f, 0.5f}, 0.5f * f);  // u1 < F: reflection
    EXPECT_TRUE(r.is_delta);
    EXPECT_NEAR(r.wi.x, -wo.x, 1e-7f);
    EXPECT_NEAR(r.wi.z, wo.z, 1e-7f);
    EXPECT_FLOAT_EQ(r.pdf, f);
    EXPECT_EQ(r.weight, (Spectrum{1, 1, 1}));
    const BsdfSample t = b.sample(wo, {0.5f, 0.5f}, 0.5f + 0.5f * f);  // transmission
    EXPECT_TRUE(t.is_delta);
    EXPECT_LT(t.wi.z, 0.0f);
    EXPECT_NEAR(std::sqrt(1 - t.wi.z * t.wi.z) * 1.5f, std::sqrt(1 - wo.z * wo.z), 1e-6f);
    EXPECT_FLOAT_EQ(t.pdf, 1 - f);
    // Radiance entering glass is divided by eta^2 (and tinted).
    EXPECT_FLOAT_EQ(t.weight.r, 0.5f / 2.25f);
    EXPECT_FLOAT_EQ(t.weight.g, 1.0f / 2.25f);
    // eval and pdf never see a delta lobe.
    EXPECT_TRUE(is_black(b.eval(wo, r.wi)));
    EXPECT_EQ(b.pdf(wo, t.wi), 0.0f);
    // Thin-walled: straight through, no eta^2.
    const DielectricBsdf thin(1.5f, 0.0f, {1, 1, 1}, true);
    const BsdfSample tt = thin.sample(wo, {0.5f, 0.5f}, 0.99f);
    EXPECT_EQ(tt.wi, -wo);
    EXPECT_EQ(tt.weight, (Spectrum{1, 1, 1}));
}

GltfMaterialParams glass_params(float transmission, float metallic, float roughness) {
    GltfMaterialParams p;
    p.base_color = {0.9f, 0.8f, 0.7f};
    p.metallic = metallic;
    p.roughness = roughness;
    p.transmission = transmission;
    p.ior = 1.5f;
    p.thin_walled = false;
    return p;
}

TEST(GltfTransmissionBsdf, MixtureSamplesFollowItsPdf) {
    unsigned seed = 400;
    for (const bool inside : {false, true})
        for (float cos_o : {0.9f, 0.4f}) {
            GltfMaterialParams p = glass_params(0.6f, 0.2f, 0.5f);
            p.from_inside = inside;
            const GltfTransmissionBsdf b(p);
            EXPECT_GT(sphere_p_value(b, b, test::direction_at(cos_o, 0.3f), seed++),
                      test::kChiSquareSignificance)
                << "inside " << inside << " cos_o " << cos_o;
        }
}

TEST(GltfTransmissionBsdf, ReducesToItsParts) {
    // transmission 0: GltfBsdf bit for bit; transmission 1 on a dielectric: the interface.
    std::mt19937 rng(8);
    std::uniform_real_distribution<float> u(0.0f, 1.0f);
    const GltfMaterialParams opaque = glass_params(0.0f, 0.3f, 0.4f);
    const GltfTransmissionBsdf t0(opaque);
    const GltfBsdf g(opaque);
    const GltfTransmissionBsdf t1(glass_params(1.0f, 0.0f, 0.4f));
    const DielectricBsdf d(1.5f, 0.4f, {0.9f, 0.8f, 0.7f}, false);
    for (int k = 0; k < 2000; ++k) {
        const Vec3f wo = sample_uniform_hemisphere({u(rng), u(rng)});
        const Vec3f wi = sample_uniform_sphere({u(rng), u(rng)});
        ASSERT_EQ(t0.eval(wo, wi), g.eval(wo, wi));
        ASSERT_EQ(t0.pdf(wo, wi), g.pdf(wo, wi));
        ASSERT_EQ(t1.eval(wo, wi), d.eval(wo, wi));
        ASSERT_EQ(t1.pdf(wo, wi), d.pdf(wo, wi));
    }
    // The metallic weight is kept: k = transmission (1 - metallic) of the glass.
    EXPECT_FLOAT_EQ(GltfTransmissionBsdf(glass_params(0.5f, 0.5f, 0.4f)).glass_weight(), 0.25f);
}

TEST(GltfBsdf, IorSetsTheDielectricF0) {
    // KHR_materials_ior changes the opaque dielectric's f0 too (glTF 2.0 Appendix B.3.4):
    // at normal incidence the Schlick weight is 0, so f scales with f0 exactly.
    Material m;
    m.base_color = {0, 0, 0};
    m.metallic = 0;
    m.roughness = 0.3f;
    const GltfMaterialParams p15 = resolve_material(m, {}, TexCoord{});
    m.ior = 2.0f;
    m.dielectric_f0 = dielectric_f0_from_ior(m.ior);  // as the loader sets it
    const GltfMaterialParams p20 = resolve_material(m, {}, TexCoord{});
    EXPECT_EQ(p15.dielectric_f0, 0.04f);
    EXPECT_NEAR(p20.dielectric_f0, 1.0f / 9.0f, 1e-8f);
    const Vec3f n{0, 0, 1};
    const float f15 = GltfBsdf(p15).eval(n, n).r, f20 = GltfBsdf(p20).eval(n, n).r;
    EXPECT_NEAR(f20 / f15, (1.0f / 9.0f) / 0.04f, 1e-5f);
}

}  // namespace
}  // namespace tripla
