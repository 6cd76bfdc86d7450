// shading/gltf_base_lanes.h: every lane's GltfBsdf eval, pdf and sample (direction, weight,
// pdf, whether it is a sample) equal to the scalar class's, bit for bit, over random
// base-only materials (metals, dielectrics, the Lambertian case, black, roughness 0 and 1)
// and directions below, on, near and above the horizon.
#include "shading/gltf_base_lanes.h"

#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <cstdint>
#include <random>

namespace tripla {
namespace {

std::uint32_t gltf_lane_bits(float v) { return std::bit_cast<std::uint32_t>(v); }

/// A random base-only material: each parameter often at an end of its range.
GltfMaterialParams random_base_material(std::mt19937& rng) {
    std::uniform_real_distribution<float> unit(0.0f, 1.0f);
    std::uniform_int_distribution<int> pick(0, 3);
    const auto end_or_random = [&](float a, float b) {
        const int k = pick(rng);
        return k == 0 ? a : (k == 1 ? b : unit(rng));
    };
    GltfMaterialParams p;
    p.base_color = pick(rng) == 0 ? Spectrum{0, 0, 0} : Spectrum{unit(rng), unit(rng), unit(rng)};
    p.metallic = end_or_random(0.0f, 1.0f);
    p.roughness = pick(rng) == 0 ? 1e-3f : end_or_random(0.0f, 1.0f);
    p.specular = end_or_random(0.0f, 1.0f);
    p.specular_color = pick(rng) == 0 ? Spectrum{1, 1, 1} : Spectrum{2.0f * unit(rng), unit(rng), unit(rng)};
    p.dielectric_f0 = pick(rng) == 0 ? 0.04f : unit(rng);
    return p;
}

/// A unit direction, at times grazing, on or just below the horizon.
Vec3f random_direction(std::mt19937& rng) {
    std::uniform_real_distribution<float> signed_unit(-1.0f, 1.0f);
    std::uniform_int_distribution<int> pick(0, 7);
    Vec3f v{signed_unit(rng), signed_unit(rng), signed_unit(rng)};
    switch (pick(rng)) {
        case 0: v.z = 0.0f; break;
        case 1: v.z = 1e-4f * std::abs(v.z); break;
        case 2: v.z = -1e-6f; break;
        case 3: v.x = v.y = 0.0f; v.z = 1.0f; break;
        default: v.z = std::abs(v.z); break;
    }
    const float len = length(v);
    return len > 0.0f ? v / len : Vec3f{0, 0, 1};
}

void put_lane(V8& rows, int l, Vec3f v) {
    alignas(32) float x[8], y[8], z[8];
    _mm256_store_ps(x, rows.x), _mm256_store_ps(y, rows.y), _mm256_store_ps(z, rows.z);
    x[l] = v.x, y[l] = v.y, z[l] = v.z;
    rows = {_mm256_load_ps(x), _mm256_load_ps(y), _mm256_load_ps(z)};
}

Vec3f lane_of(const V8& rows, int l) {
    alignas(32) float x[8], y[8], z[8];
    _mm256_store_ps(x, rows.x), _mm256_store_ps(y, rows.y), _mm256_store_ps(z, rows.z);
    return {x[l], y[l], z[l]};
}

float lane_of(__m256 row, int l) {
    alignas(32) float v[8];
    _mm256_store_ps(v, row);
    return v[l];
}

void expect_same_bits(Vec3f lanes, Vec3f scalar, const char* what, int round, int l) {
    ASSERT_EQ(gltf_lane_bits(lanes.x), gltf_lane_bits(scalar.x)) << what << ".x, round " << round << " lane " << l;
    ASSERT_EQ(gltf_lane_bits(lanes.y), gltf_lane_bits(scalar.y)) << what << ".y, round " << round << " lane " << l;
    ASSERT_EQ(gltf_lane_bits(lanes.z), gltf_lane_bits(scalar.z)) << what << ".z, round " << round << " lane " << l;
}

TEST(GltfBaseLanes, EvalPdfAndSampleEqualTheScalarBsdfInEveryLane) {
    std::mt19937 rng(17);
    std::uniform_real_distribution<float> unit(0.0f, 1.0f);
    int samples = 0, refused = 0, specular_samples = 0, lit = 0;
    for (int round = 0; round < 6000; ++round) {
        GltfBaseLanes params;
        GltfBsdf* bsdf[8];
        alignas(GltfBsdf) unsigned char storage[8][sizeof(GltfBsdf)];
        V8 wo{}, wi{};
        alignas(32) float ux[8], uy[8], u_lobe[8];
        for (int l = 0; l < 8; ++l) {
            bsdf[l] = ::new (storage[l]) GltfBsdf(random_base_material(rng));
            ASSERT_TRUE(bsdf[l]->base_only());
            params.put(l, bsdf[l]->base_lobes());
            const Vec3f o = random_direction(rng);
            put_lane(wo, l, o);
            // Half the wi near wo's mirror direction, where the specular lobe is large.
            Vec3f i = random_direction(rng);
            if (l % 2 == 0) i = normalize(Vec3f{-o.x, -o.y, o.z} + 0.05f * i);
            put_lane(wi, l, i);
            ux[l] = unit(rng), uy[l] = unit(rng), u_lobe[l] = unit(rng);
        }
        if (round == 0) ux[1] = uy[1] = 0.5f, ux[2] = 1.0f, uy[2] = 0.5f;  // the disk's centre and rim
        const V8 f = gltf_base_eval_x8(params, wo, wi);
        const __m256 pdf = gltf_base_pdf_x8(params, wo, wi);
        GltfSampleLanes s;
        const unsigned sampled =
            gltf_base_sample_x8(params, wo, _mm256_load_ps(ux), _mm256_load_ps(uy), _mm256_load_ps(u_lobe), s);
        for (int l = 0; l < 8; ++l) {
            const GltfBsdf& b = *bsdf[l];
            const Vec3f o = lane_of(wo, l), i = lane_of(wi, l);
            const Spectrum fs = b.eval(o, i);
            if (!is_black(fs)) ++lit;
            expect_same_bits(lane_of(f, l), {fs.r, fs.g, fs.b}, "eval", round, l);
            ASSERT_EQ(gltf_lane_bits(lane_of(pdf, l)), gltf_lane_bits(b.pdf(o, i))) << "pdf, round " << round << " lane " << l;
            const BsdfSample bs = b.sample(o, {ux[l], uy[l]}, u_lobe[l]);
            const bool is_sample = bs.pdf > 0.0f;
            ASSERT_EQ((sampled >> l & 1u) != 0, is_sample) << "round " << round << " lane " << l;
            ASSERT_EQ(gltf_lane_bits(lane_of(s.pdf, l)), gltf_lane_bits(bs.pdf)) << "round " << round << " lane " << l;
            if (!is_sample) {
                ++refused;
                continue;
            }
            ++samples;
            if (b.has_specular() && u_lobe[l] < b.specular_probability(o)) ++specular_samples;
            expect_same_bits(lane_of(s.wi, l), bs.wi, "sample wi", round, l);
            expect_same_bits(lane_of(s.weight, l), {bs.weight.r, bs.weight.g, bs.weight.b}, "sample weight", round, l);
        }
    }
    EXPECT_GT(samples, 15000);
    EXPECT_GT(specular_samples, 5000);
    EXPECT_GT(refused, 5000);
    EXPECT_GT(lit, 15000);
}

}  // namespace
}  // namespace tripla
