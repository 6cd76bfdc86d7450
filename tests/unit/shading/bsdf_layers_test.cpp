// GltfBsdf's layers, KHR_materials_clearcoat and KHR_materials_sheen (shading/bsdf_gltf.h,
// "Layers"; shading/sheen.h; shading/cycles_layers.h): factor 0 is the base BRDF bit for
// bit, white furnaces of a white coat and a white sheen over white bases do not gain energy,
// the sheen albedo table is the lobe's albedo, sampled directions follow pdf() (chi-square,
// with a wrong pdf that must fail), and the Cycles layers add to the base.
#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <random>
#include <vector>

#include "shading/bsdf_gltf.h"
#include "shading/cycles_layers.h"
#include "shading/sheen.h"
#include "unit/sampling/chi_square.h"
#include "unit/shading/bsdf_test_util.h"

// Its own namespace: the tests compile as one unit (CMake unity build) with bsdf_gltf_test.cpp.
namespace tripla::layers_test {
namespace {

using test::direction_at;
using test::white;

GltfMaterialParams white_lambert() { return white(0.0f, 0.5f, 0.0f); }

GltfMaterialParams coated(GltfMaterialParams p, float roughness, float factor = 1.0f) {
    p.clearcoat = factor;
    p.clearcoat_roughness = roughness;
    return p;
}

GltfMaterialParams sheened(GltfMaterialParams p, float roughness, Spectrum color = {1, 1, 1}) {
    p.sheen_color = color;
    p.sheen_roughness = roughness;
    return p;
}

Vec3f random_upper(std::mt19937& rng) {
    std::uniform_real_distribution<float> u(0.0f, 1.0f);
    Vec3f w = sample_uniform_hemisphere({u(rng), u(rng)});
    w.z = std::max(w.z, 1e-3f);
    return normalize(w);
}

TEST(GltfLayers, FactorZeroIsTheBaseBrdfExactly) {
    // clearcoatFactor 0 and sheenColorFactor 0 disable the layers (the extensions' words):
    // eval, pdf and sample are bit for bit those of the material without the extensions,
    // whatever the layers' other parameters, under both layer models.
    std::mt19937 rng(7);
    std::uniform_real_distribution<float> u(0.0f, 1.0f);
    for (int k = 0; k < 2000; ++k) {
        GltfMaterialParams base;
        base.base_color = {u(rng), u(rng), u(rng)};
        base.metallic = u(rng) < 0.3f ? 0.0f : u(rng);
        base.roughness = u(rng);
        base.specular = u(rng) < 0.3f ? 0.0f : u(rng);
        base.burley_diffuse = u(rng) < 0.5f;
        GltfMaterialParams off = base;
        off.clearcoat = 0.0f;
        off.clearcoat_roughness = u(rng);
        off.clearcoat_normal = normalize(Vec3f{u(rng) - 0.5f, u(rng) - 0.5f, 1.0f});
        off.sheen_color = {0, 0, 0};
        off.sheen_roughness = u(rng);
        off.cycles_layers = u(rng) < 0.5f;
        const GltfBsdf a(base), b(off);
        ASSERT_FALSE(b.has_layers());
        const Vec3f wo = random_upper(rng), wi = random_upper(rng);
        const Spectrum fa = a.eval(wo, wi), fb = b.eval(wo, wi);
        ASSERT_EQ(fa.r, fb.r);
        ASSERT_EQ(fa.g, fb.g);
        ASSERT_EQ(fa.b, fb.b);
        ASSERT_EQ(a.pdf(wo, wi), b.pdf(wo, wi));
        const Vec2f u2{u(rng), u(rng)};
        const float u1 = u(rng);
        const BsdfSample sa = a.sample(wo, u2, u1), sb = b.sample(wo, u2, u1);
        ASSERT_EQ(sa.pdf, sb.pdf);
        ASSERT_EQ(sa.wi, sb.wi);
        ASSERT_EQ(sa.weight.r, sb.weight.r);
    }
}

TEST(GltfLayers, WhiteClearcoatOverWhiteDoesNotGainEnergy) {
    // Factor 1, every roughness, over the white bases that conserve energy at every angle
    // (Lambertian: specularFactor 0; metal: metallic 1). fresnel_coat mixes the base and
    // the coat's GGX lobe (albedo <= 1, single scattering) with weights summing to 1, so
    // the albedo is at most 1: at most 1 + 4 standard errors + rounding slack, 40000
    // samples each.
    for (const GltfMaterialParams& base : {white_lambert(), white(1.0f, 0.0f), white(1.0f, 0.5f), white(1.0f, 1.0f)}) {
        for (float r : {0.0f, 0.05f, 0.2f, 0.5f, 0.8f, 1.0f}) {
            for (float c : {1.0f, 0.8f, 0.5f, 0.25f, 0.1f, 0.03f}) {
                const GltfBsdf b(coated(base, r));
                ASSERT_TRUE(b.has_layers());
                const test::Estimate e = test::albedo_by_sampling(b, direction_at(c, 0.3f), 40000, 11);
                EXPECT_LE(e.mean, 1.0 + test::kSigmas * e.std_error + test::kRoundingSlack)
                    << "base metallic " << base.metallic << " coat roughness " << r << " cos " << c;
                EXPECT_GT(e.mean, 0.25);  // not vacuous
            }
        }
    }
}

TEST(GltfLayers, WhiteSheenOverWhiteDoesNotGainEnergy) {
    // Albedo scaling: f = sheen_brdf + base (1 - max(E(wo), E(wi))), so the albedo is at most
    // E(wo) + (1 - E(wo)) <= 1 wherever E(wo) <= 1, which holds for cos(theta_o) >= 0.07 at
    // every sheen roughness (the table: E exceeds 1 only at grazing views of roughness < 0.2;
    // GltfLayers.SmoothSheenAloneExceedsOneAtGrazing). Bound as above.
    for (const GltfMaterialParams& base : {white_lambert(), white(1.0f, 0.3f), white(1.0f, 1.0f)}) {
        for (float r : {0.0f, 0.1f, 0.25f, 0.5f, 0.75f, 1.0f}) {
            for (float c : {1.0f, 0.7f, 0.4f, 0.2f, 0.1f, 0.07f}) {
                const GltfBsdf b(sheened(base, r));
                const test::Estimate e = test::albedo_by_sampling(b, direction_at(c, 0.3f), 40000, 12);
                EXPECT_LE(e.mean, 1.0 + test::kSigmas * e.std_error + test::kRoundingSlack)
                    << "base metallic " << base.metallic << " sheen roughness " << r << " cos " << c;
                EXPECT_GT(e.mean, 0.25);
            }
        }
    }
}

TEST(GltfLayers, SheenAndClearcoatTogetherOverWhiteDoNotGainEnergy) {
    for (float r : {0.0f, 0.3f, 1.0f}) {
        for (float c : {1.0f, 0.5f, 0.1f}) {
            const GltfBsdf b(coated(sheened(white_lambert(), r), r));
            const test::Estimate e = test::albedo_by_sampling(b, direction_at(c, 0.3f), 40000, 13);
            EXPECT_LE(e.mean, 1.0 + test::kSigmas * e.std_error + test::kRoundingSlack) << r << " " << c;
        }
    }
}

TEST(GltfLayers, SmoothSheenAloneExceedsOneAtGrazing) {
    // The specified Charlie lobe with its visibility reflects more than it receives at
    // grazing views when it is smooth: the albedo scaling then clamps the base to 0.
    EXPECT_GT(sheen_directional_albedo(0.0f, 0.0f), 2.0f);
    EXPECT_LT(sheen_directional_albedo(0.07f, 0.0f), 1.0f);
    EXPECT_LT(sheen_directional_albedo(0.0f, 0.3f), 1.0f);
}

TEST(GltfLayers, SheenAlbedoTableIsTheLobesAlbedo) {
    // At the table's nodes (no interpolation) a sheen over a black base has albedo E:
    // estimated with eval() on cosine-weighted directions (neither the table nor sample()),
    // within 4 standard errors plus the generator's quadrature error (3.4e-4 at most,
    // tools/sheen_albedo/make_sheen_albedo_table.cpp --check).
    GltfMaterialParams black = white_lambert();
    black.base_color = {0, 0, 0};
    for (int j : {4, 8, 16, 31}) {
        for (int i : {3, 10, 20, 31}) {
            const float r = static_cast<float>(j) / 31.0f, c = static_cast<float>(i) / 31.0f;
            const GltfBsdf b(sheened(black, r));
            const test::Estimate e = test::albedo_by_cosine_eval(b, direction_at(c, 0.7f), 200000, 14);
            EXPECT_NEAR(e.mean, sheen_directional_albedo(c, r), test::kSigmas * e.std_error + 4e-4)
                << "roughness " << r << " cos " << c;
        }
    }
}

// Chi-square of sample() directions against `pdf` (20 x 40 (theta, phi) cells, 4 x 4
// midpoints per cell, plus a "no sample" cell), as bsdf_gltf_test.cpp does for the base.
double sample_p_value(const GltfBsdf& b, const std::function<float(Vec3f)>& pdf, Vec3f wo, unsigned seed) {
    constexpr int kT = 20, kP = 40, kSub = 4, kN = 200000;
    std::vector<double> obs(kT * kP + 1, 0.0), expected(kT * kP + 1, 0.0);
    std::mt19937 rng(seed);
    std::uniform_real_distribution<float> u(0.0f, 1.0f);
    for (int k = 0; k < kN; ++k) {
        const BsdfSample s = b.sample(wo, {u(rng), u(rng)}, u(rng));
        if (s.pdf == 0) {
            ++obs[kT * kP];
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
                    sum += static_cast<double>(pdf(wi)) * std::sin(theta);
                }
            const double cell = sum / (kSub * kSub) * (M_PI / 2 / kT) * (2 * M_PI / kP);
            expected[static_cast<std::size_t>(it * kP + ip)] = cell * kN;
            total += cell;
        }
    expected[kT * kP] = std::max(0.0, 1.0 - total) * kN;
    return test::chi_square(obs, expected).p_value;
}

double own_pdf_p_value(const GltfBsdf& b, Vec3f wo, unsigned seed) {
    return sample_p_value(b, [&](Vec3f wi) { return b.pdf(wo, wi); }, wo, seed);
}

// Coat, sheen and both, over a coloured dielectric and a metal, with the coat on the
// shading normal and on a tilted normal (a clearcoat normal map); one view per
// configuration, near normal and oblique in turn.
void expect_samples_follow_pdf(bool cycles, unsigned seed) {
    GltfMaterialParams base = white(0.0f, 0.6f);
    base.base_color = {0.8f, 0.5f, 0.3f};
    for (const GltfMaterialParams& b0 : {base, white(1.0f, 0.4f)}) {
        for (int layers = 0; layers < 3; ++layers) {
            for (bool tilted : {false, true}) {
                GltfMaterialParams p = b0;
                if (layers != 1) p = coated(p, 0.3f);
                if (layers != 0) p = sheened(p, 0.5f, {0.9f, 0.6f, 0.4f});
                if (tilted) p.clearcoat_normal = normalize(Vec3f{0.3f, -0.2f, 1.0f});
                p.cycles_layers = cycles;
                const GltfBsdf b(p);
                const float c = seed % 2 == 0 ? 0.9f : 0.35f;
                EXPECT_GT(own_pdf_p_value(b, direction_at(c, 1.0f), seed++), test::kChiSquareSignificance)
                    << "cycles " << cycles << " metallic " << b0.metallic << " layers " << layers << " tilted "
                    << tilted << " cos " << c;
            }
        }
    }
}

TEST(GltfLayers, SamplesFollowPdf) { expect_samples_follow_pdf(false, 300); }

TEST(GltfLayers, CyclesLayersSamplesFollowPdf) { expect_samples_follow_pdf(true, 400); }

TEST(GltfLayers, SampleChiSquareDetectsAWrongPdf) {
    // Power checks: the same samples against a pdf that is slightly wrong must fail.
    const Vec3f wo = direction_at(0.8f, 0.2f);
    // The coat lobe's pdf for roughness 0.36 where it samples 0.3. (At 0.33 the p-value
    // depended on the compiler's rounding of the sample stream: 4e-3 under clang 14.)
    const GltfBsdf coat(coated(white(1.0f, 0.6f), 0.3f)), coat_wrong(coated(white(1.0f, 0.6f), 0.36f));
    EXPECT_LT(sample_p_value(coat, [&](Vec3f wi) { return coat_wrong.pdf(wo, wi); }, wo, 21),
              test::kChiSquareSignificance);
    // The sheen lobe's share of the samples taken as uniform, where it is cosine-weighted.
    const GltfBsdf sheen(sheened(white(1.0f, 0.2f), 0.6f));
    const GltfBsdf::LobeProbabilities lp = sheen.layer_probabilities(wo);
    ASSERT_GT(lp.sheen, 0.1f);
    const auto uniform_sheen = [&](Vec3f wi) {
        return sheen.pdf(wo, wi) - lp.sheen * cosine_hemisphere_pdf(wi.z) + lp.sheen * uniform_hemisphere_pdf();
    };
    EXPECT_LT(sample_p_value(sheen, uniform_sheen, wo, 22), test::kChiSquareSignificance);
    // Cycles' GTR1 coat against GGX's pdf of the same alpha.
    GltfMaterialParams cp = coated(white(1.0f, 0.6f), 0.3f);
    cp.cycles_layers = true;
    const GltfBsdf cycles_coat(cp);
    const GltfBsdf::LobeProbabilities cl = cycles_coat.layer_probabilities(wo);
    const float a2 = cycles_clearcoat_a2(0.3f);
    const auto ggx_instead = [&](Vec3f wi) {
        return cycles_coat.pdf(wo, wi) - cl.coat * gtr1_pdf_reflected(wo, wi, a2) +
               cl.coat * ggx_pdf_reflected(wo, wi, std::sqrt(a2));
    };
    EXPECT_LT(sample_p_value(cycles_coat, ggx_instead, wo, 23), test::kChiSquareSignificance);
}

TEST(GltfLayers, GltfCoatDimsTheBaseByItsFresnelAtTheView) {
    // fresnel_coat: f = base (1 - c Fc(wo.n)) + c Fc(wo.n) clearcoat_brdf, Fc Schlick's of 0.04.
    const Vec3f wo = direction_at(0.6f, 0.0f), wi = direction_at(0.8f, 2.0f);
    const GltfBsdf base(white_lambert()), coat(coated(white_lambert(), 0.4f, 0.7f));
    const float fc = 0.04f + 0.96f * std::pow(1.0f - 0.6f, 5.0f);
    const float w = 0.7f * fc;
    const float a = ggx_alpha_from_roughness(0.4f);
    const float layer = ggx_visibility(wo, wi, a) * ggx_d(normalize(wo + wi), a) * wi.z;
    EXPECT_NEAR(coat.eval(wo, wi).r, base.eval(wo, wi).r * (1 - w) + w * layer, 1e-6f);
}

TEST(GltfLayers, CyclesLayersAddToTheBase) {
    // Principled v1's clearcoat and the importer's Velvet BSDF are added to the base, which
    // neither dims; the coat is 0.25 clearcoat times GTR1 with the exact Fresnel of ior 1.5.
    const Vec3f wo = direction_at(0.6f, 0.0f), wi = direction_at(0.8f, 2.0f);
    GltfMaterialParams p = white_lambert();
    p.burley_diffuse = true;
    const GltfBsdf base(p);
    GltfMaterialParams c = coated(sheened(p, 0.4f, {0.5f, 0.25f, 1.0f}), 0.3f, 0.8f);
    c.cycles_layers = true;
    const GltfBsdf layered(c);
    const Vec3f h = normalize(wo + wi);
    const float lambda = 1.0f / (1.0f + ggx_lambda(wo, 0.25f) + ggx_lambda(wi, 0.25f));
    const float a2 = std::pow(0.3f, 4.0f);
    const float coat = 0.25f * 0.8f * fresnel_dielectric(dot(wi, h), 1.5f) * gtr1_d(h.z, a2) * lambda / (4 * wo.z);
    const float velvet = velvet_eval_cos(wo, wi, 0.4f);
    ASSERT_GT(velvet, 0.0f);
    const Spectrum f = layered.eval(wo, wi), fb = base.eval(wo, wi);
    EXPECT_NEAR(f.r, fb.r + 0.5f * velvet + coat, 1e-6f);
    EXPECT_NEAR(f.g, fb.g + 0.25f * velvet + coat, 1e-6f);
    EXPECT_NEAR(f.b, fb.b + 1.0f * velvet + coat, 1e-6f);
}

TEST(GltfLayers, GtrOneIsNormalised) {
    // integral of D(h) cos(theta_h) dh = 1, midpoint rule in cos(theta_h) (whose cells
    // resolve the peak, of width ~alpha^2 in cos, from roughness 0.2 up).
    for (float r : {0.2f, 0.3f, 0.7f, 1.0f}) {
        const float a2 = cycles_clearcoat_a2(r);
        double sum = 0;
        constexpr int kN = 200000;
        for (int k = 0; k < kN; ++k) {
            const double c = (k + 0.5) / kN;
            sum += static_cast<double>(gtr1_d(static_cast<float>(c), a2)) * c * 2 * M_PI / kN;
        }
        EXPECT_NEAR(sum, 1.0, 2e-3) << r;
    }
}

TEST(GltfLayers, LayeredMaterialsAreNotLambertian) {
    Material m;
    m.metallic = 0;
    m.specular = 0;
    EXPECT_TRUE(is_lambertian(m));
    m.clearcoat = 0.5f;
    EXPECT_FALSE(is_lambertian(m));
    m.clearcoat = 0;
    m.sheen_color = {0, 0.1f, 0};
    EXPECT_FALSE(is_lambertian(m));
}

}  // namespace
}  // namespace tripla::layers_test
