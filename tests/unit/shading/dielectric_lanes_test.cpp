// shading/dielectric_lanes.h: every lane's DielectricBsdf and GltfTransmissionBsdf eval, pdf
// and sample (direction, weight, pdf, delta, whether it is a sample) equal to the scalar
// classes', bit for bit, over random glass: both sides of the surface, total internal
// reflection, grazing directions, roughness 0, 1e-3 and 1, thin-walled, transmission 0 and 1,
// metallic, and directions near the mirror and the refracted ones where the rough lobes are
// large.
#include "shading/dielectric_lanes.h"

#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <cstdint>
#include <new>
#include <random>

namespace tripla {
namespace {

std::uint32_t glass_lane_bits(float v) { return std::bit_cast<std::uint32_t>(v); }

float glass_end_or_random(std::mt19937& rng, float a, float b) {
    std::uniform_real_distribution<float> unit(0.0f, 1.0f);
    const int k = std::uniform_int_distribution<int>(0, 3)(rng);
    return k == 0 ? a : (k == 1 ? b : a + (b - a) * unit(rng));
}

/// A random glass material: each parameter often at an end of its range, at times viewed
/// from inside its volume (relative index 1 / ior).
GltfMaterialParams random_glass_material(std::mt19937& rng) {
    std::uniform_real_distribution<float> unit(0.0f, 1.0f);
    std::uniform_int_distribution<int> pick(0, 3);
    GltfMaterialParams p;
    p.base_color = pick(rng) == 0 ? Spectrum{1, 1, 1} : Spectrum{unit(rng), unit(rng), unit(rng)};
    p.metallic = pick(rng) == 0 ? glass_end_or_random(rng, 0.0f, 1.0f) : 0.0f;
    const int r = pick(rng);
    p.roughness = r == 0 ? 0.0f : (r == 1 ? 1e-3f : glass_end_or_random(rng, 0.0f, 1.0f));
    p.specular = glass_end_or_random(rng, 0.0f, 1.0f);
    p.transmission = glass_end_or_random(rng, 0.0f, 1.0f);
    const int e = pick(rng);
    p.ior = e == 0 ? 1.5f : (e == 1 ? 1.0f : 1.0f + 1.5f * unit(rng));
    p.thin_walled = pick(rng) == 0;
    p.from_inside = pick(rng) < 2;
    return p;
}

/// A unit direction on either side, at times grazing or on the plane.
Vec3f random_glass_direction(std::mt19937& rng) {
    std::uniform_real_distribution<float> signed_unit(-1.0f, 1.0f);
    std::uniform_int_distribution<int> pick(0, 7);
    Vec3f v{signed_unit(rng), signed_unit(rng), signed_unit(rng)};
    switch (pick(rng)) {
        case 0: v.z = 0.0f; break;
        case 1: v.z = 1e-4f * v.z; break;
        case 2: v.x = v.y = 0.0f; v.z = v.z < 0.0f ? -1.0f : 1.0f; break;
        default: break;
    }
    const float len = length(v);
    return len > 0.0f ? v / len : Vec3f{0, 0, 1};
}

/// wi for wo: random, or near wo's mirror, its refraction or the thin sheet's straight line.
Vec3f random_glass_wi(std::mt19937& rng, Vec3f wo, float eta, int l) {
    const Vec3f jitter = 0.05f * random_glass_direction(rng);
    switch (l % 4) {
        case 0: return normalize(Vec3f{-wo.x, -wo.y, wo.z} + jitter);
        case 1: {
            Vec3f t;
            const Vec3f n{0.0f, 0.0f, wo.z > 0.0f ? 1.0f : -1.0f};
            if (refract(wo, n, wo.z > 0.0f ? eta : 1.0f / eta, t)) return normalize(t + jitter);
            return normalize(-wo + jitter);
        }
        case 2: return normalize(-wo + jitter);
        default: return random_glass_direction(rng);
    }
}

void put_glass_lane(V8& rows, int l, Vec3f v) {
    alignas(32) float x[8], y[8], z[8];
    _mm256_store_ps(x, rows.x), _mm256_store_ps(y, rows.y), _mm256_store_ps(z, rows.z);
    x[l] = v.x, y[l] = v.y, z[l] = v.z;
    rows = {_mm256_load_ps(x), _mm256_load_ps(y), _mm256_load_ps(z)};
}

void put_glass_lane(Vec3Lanes& rows, int l, Vec3f v) { rows.x[l] = v.x, rows.y[l] = v.y, rows.z[l] = v.z; }

Vec3f glass_lane_of(const V8& rows, int l) {
    alignas(32) float x[8], y[8], z[8];
    _mm256_store_ps(x, rows.x), _mm256_store_ps(y, rows.y), _mm256_store_ps(z, rows.z);
    return {x[l], y[l], z[l]};
}

float glass_lane_of(__m256 row, int l) {
    alignas(32) float v[8];
    _mm256_store_ps(v, row);
    return v[l];
}

#define EXPECT_SAME_BITS3(lanes, scalar, what)                                                             \
    do {                                                                                                   \
        const Vec3f a_ = (lanes), b_ = (scalar);                                                           \
        ASSERT_EQ(glass_lane_bits(a_.x), glass_lane_bits(b_.x)) << what << ".x, round " << round << " lane " << l; \
        ASSERT_EQ(glass_lane_bits(a_.y), glass_lane_bits(b_.y)) << what << ".y, round " << round << " lane " << l; \
        ASSERT_EQ(glass_lane_bits(a_.z), glass_lane_bits(b_.z)) << what << ".z, round " << round << " lane " << l; \
    } while (0)

Vec3f glass_rgb(Spectrum s) { return {s.r, s.g, s.b}; }

/// Lane l of a lane sample against the scalar sample bs: the same "sampled" bit and pdf bits,
/// and where it sampled the same delta bit, direction and weight bits.
void expect_lane_sample(const SampleLanes& s, unsigned sampled, int l, const BsdfSample& bs, int round) {
    const bool is_sample = bs.pdf > 0.0f;
    ASSERT_EQ((sampled >> l & 1u) != 0, is_sample) << "round " << round << " lane " << l;
    ASSERT_EQ(glass_lane_bits(glass_lane_of(s.pdf, l)), glass_lane_bits(bs.pdf)) << "round " << round << " lane " << l;
    if (!is_sample) return;
    ASSERT_EQ((s.delta >> l & 1u) != 0, bs.is_delta) << "round " << round << " lane " << l;
    EXPECT_SAME_BITS3(glass_lane_of(s.wi, l), bs.wi, "sample wi");
    EXPECT_SAME_BITS3(glass_lane_of(s.weight, l), glass_rgb(bs.weight), "sample weight");
}

/// Eight random transmission BSDFs on rows, with directions and draws.
struct GlassGroup {
    alignas(GltfTransmissionBsdf) unsigned char storage[8][sizeof(GltfTransmissionBsdf)];
    GltfTransmissionBsdf* bsdf[8];
    GltfTransmissionLanes params;
    V8 wo{}, wi{};
    alignas(32) float ux[8], uy[8], u1[8];

    explicit GlassGroup(std::mt19937& rng) {
        std::uniform_real_distribution<float> unit(0.0f, 1.0f);
        for (int l = 0; l < 8; ++l) {
            bsdf[l] = ::new (storage[l]) GltfTransmissionBsdf(random_glass_material(rng));
            params.put(l, *bsdf[l]);
            const Vec3f o = random_glass_direction(rng);
            put_glass_lane(wo, l, o);
            put_glass_lane(wi, l, random_glass_wi(rng, o, bsdf[l]->glass().eta(), l + static_cast<int>(rng() % 4)));
            ux[l] = unit(rng), uy[l] = unit(rng), u1[l] = unit(rng);
        }
    }
};

constexpr int kGlassRounds = 3000;

TEST(DielectricLanes, EvalEqualsTheScalarDielectricInEveryLane) {
    std::mt19937 rng(23);
    int lit = 0, transmitted = 0;
    for (int round = 0; round < kGlassRounds; ++round) {
        const GlassGroup g(rng);
        const V8 f = dielectric_eval_x8(g.params.glass, g.wo, g.wi);
        for (int l = 0; l < 8; ++l) {
            const Vec3f o = glass_lane_of(g.wo, l), i = glass_lane_of(g.wi, l);
            const Spectrum fs = g.bsdf[l]->glass().eval(o, i);
            if (!is_black(fs)) ++lit, transmitted += o.z * i.z < 0.0f;
            EXPECT_SAME_BITS3(glass_lane_of(f, l), glass_rgb(fs), "eval");
        }
    }
    EXPECT_GT(lit, 4000);
    EXPECT_GT(transmitted, 1500);
}

TEST(DielectricLanes, PdfEqualsTheScalarDielectricInEveryLane) {
    std::mt19937 rng(29);
    int positive = 0;
    for (int round = 0; round < kGlassRounds; ++round) {
        const GlassGroup g(rng);
        const __m256 pdf = dielectric_pdf_x8(g.params.glass, g.wo, g.wi);
        for (int l = 0; l < 8; ++l) {
            const float ps = g.bsdf[l]->glass().pdf(glass_lane_of(g.wo, l), glass_lane_of(g.wi, l));
            positive += ps > 0.0f;
            ASSERT_EQ(glass_lane_bits(glass_lane_of(pdf, l)), glass_lane_bits(ps)) << "pdf, round " << round << " lane " << l;
        }
    }
    EXPECT_GT(positive, 4000);
}

TEST(DielectricLanes, SampleEqualsTheScalarDielectricInEveryLane) {
    std::mt19937 rng(31);
    int samples = 0, refused = 0, delta = 0, total_internal = 0;
    for (int round = 0; round < kGlassRounds; ++round) {
        const GlassGroup g(rng);
        SampleLanes s;
        const unsigned sampled = dielectric_sample_x8(g.params.glass, g.wo, _mm256_load_ps(g.ux), _mm256_load_ps(g.uy),
                                                      _mm256_load_ps(g.u1), s);
        for (int l = 0; l < 8; ++l) {
            const DielectricBsdf& d = g.bsdf[l]->glass();
            const Vec3f o = glass_lane_of(g.wo, l);
            const BsdfSample bs = d.sample(o, {g.ux[l], g.uy[l]}, g.u1[l]);
            ASSERT_NO_FATAL_FAILURE(expect_lane_sample(s, sampled, l, bs, round));
            if (!(bs.pdf > 0.0f)) {
                ++refused;
                continue;
            }
            ++samples;
            delta += bs.is_delta;
            if (d.is_smooth() && !d.is_thin_walled() && bs.wi.z * o.z > 0.0f &&
                fresnel_dielectric(o.z, d.eta()) == 1.0f)
                ++total_internal;
        }
    }
    EXPECT_GT(samples, 10000);
    EXPECT_GT(refused, 500);
    EXPECT_GT(delta, 3000);
    EXPECT_GT(total_internal, 50);
}

TEST(GltfTransmissionLanes, EvalPdfAndSampleEqualTheScalarBsdfInEveryLane) {
    std::mt19937 rng(37);
    int samples = 0, refused = 0, delta = 0, opaque = 0, lit = 0, rows = 0;
    for (int round = 0; round < kGlassRounds; ++round) {
        const GlassGroup g(rng);
        const V8 f = gltf_transmission_eval_x8(g.params, g.wo, g.wi);
        const __m256 pdf = gltf_transmission_pdf_x8(g.params, g.wo, g.wi);
        SampleLanes s;
        const unsigned sampled = gltf_transmission_sample_x8(g.params, g.wo, _mm256_load_ps(g.ux),
                                                             _mm256_load_ps(g.uy), _mm256_load_ps(g.u1), s);
        for (int l = 0; l < 8; ++l) {
            const GltfTransmissionBsdf& b = *g.bsdf[l];
            ASSERT_TRUE(gltf_transmission_on_rows(b));
            ++rows;
            const Vec3f o = glass_lane_of(g.wo, l), i = glass_lane_of(g.wi, l);
            const Spectrum fs = b.eval(o, i);
            lit += !is_black(fs);
            EXPECT_SAME_BITS3(glass_lane_of(f, l), glass_rgb(fs), "eval");
            ASSERT_EQ(glass_lane_bits(glass_lane_of(pdf, l)), glass_lane_bits(b.pdf(o, i))) << "pdf, round " << round << " lane " << l;
            const BsdfSample bs = b.sample(o, {g.ux[l], g.uy[l]}, g.u1[l]);
            ASSERT_NO_FATAL_FAILURE(expect_lane_sample(s, sampled, l, bs, round));
            if (!(bs.pdf > 0.0f)) {
                ++refused;
                continue;
            }
            ++samples;
            opaque += !(g.u1[l] < b.glass_weight());
            delta += bs.is_delta;
        }
    }
    EXPECT_EQ(rows, 8 * kGlassRounds);
    EXPECT_GT(samples, 10000);
    EXPECT_GT(opaque, 3000);
    EXPECT_GT(delta, 2000);
    EXPECT_GT(refused, 500);
    EXPECT_GT(lit, 4000);
}

TEST(GltfTransmissionLanes, VertexRowsAreTheKernelsResults) {
    std::mt19937 rng(41);
    for (int round = 0; round < 200; ++round) {
        const GlassGroup g(rng);
        const GlassGroup light(rng);  // its wo rows serve as the light directions
        Vec3Lanes wo, light_wi;
        float u[3][8];
        for (int l = 0; l < 8; ++l) {
            put_glass_lane(wo, l, glass_lane_of(g.wo, l));
            put_glass_lane(light_wi, l, glass_lane_of(light.wo, l));
            u[0][l] = g.ux[l], u[1][l] = g.uy[l], u[2][l] = g.u1[l];
        }
        GltfTransmissionVertexLanes out;
        gltf_transmission_vertex_x8(g.params, wo, light_wi, u, out);
        for (int l = 0; l < 8; ++l) {
            const GltfTransmissionBsdf& b = *g.bsdf[l];
            const Vec3f o = glass_lane_of(g.wo, l), i = glass_lane_of(light.wo, l);
            EXPECT_SAME_BITS3((Vec3f{out.light_f.x[l], out.light_f.y[l], out.light_f.z[l]}), glass_rgb(b.eval(o, i)), "light f");
            ASSERT_EQ(glass_lane_bits(out.light_pdf[l]), glass_lane_bits(b.pdf(o, i))) << "round " << round << " lane " << l;
            const BsdfSample bs = b.sample(o, {g.ux[l], g.uy[l]}, g.u1[l]);
            ASSERT_EQ((out.sampled >> l & 1u) != 0, bs.pdf > 0.0f) << "round " << round << " lane " << l;
            ASSERT_EQ(glass_lane_bits(out.pdf[l]), glass_lane_bits(bs.pdf)) << "round " << round << " lane " << l;
            if (!(bs.pdf > 0.0f)) continue;
            ASSERT_EQ((out.delta >> l & 1u) != 0, bs.is_delta) << "round " << round << " lane " << l;
            EXPECT_SAME_BITS3((Vec3f{out.wi.x[l], out.wi.y[l], out.wi.z[l]}), bs.wi, "sample wi");
            EXPECT_SAME_BITS3((Vec3f{out.weight.x[l], out.weight.y[l], out.weight.z[l]}), glass_rgb(bs.weight), "sample weight");
        }
    }
}

#undef EXPECT_SAME_BITS3

}  // namespace
}  // namespace tripla
