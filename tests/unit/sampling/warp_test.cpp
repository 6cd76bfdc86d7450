// Warps: samples stay in their domain, every pdf integrates to 1, and samples follow the
// pdf (chi-square against cell probabilities integrated from the pdf itself, so a warp and
// a pdf that disagree fail). Samples use std::mt19937 with fixed seeds (independent draws,
// as the chi-square test assumes).
#include "sampling/warp.h"

#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <random>
#include <vector>

#include "unit/sampling/chi_square.h"

namespace tripla {
namespace {

Vec2f uniform2(std::mt19937& rng) {
    std::uniform_real_distribution<float> u(0.0f, 1.0f);
    return {u(rng), u(rng)};
}

// Integral of a direction pdf over the sphere by the midpoint rule on (z, phi) cells,
// where the solid-angle measure is dz dphi. 512 x 512 cells: the rule's error on these
// smooth pdfs is ~1e-6 (checked by the tolerance below holding for all of them).
double integrate_sphere(const std::function<double(Vec3f)>& pdf, int n = 512) {
    double sum = 0;
    for (int i = 0; i < n; ++i) {
        for (int j = 0; j < n; ++j) {
            const double z = -1.0 + 2.0 * (i + 0.5) / n;
            const double phi = 2.0 * M_PI * (j + 0.5) / n;
            const double r = std::sqrt(1.0 - z * z);
            const Vec3f w{static_cast<float>(r * std::cos(phi)),
                          static_cast<float>(r * std::sin(phi)), static_cast<float>(z)};
            sum += pdf(w);
        }
    }
    return sum * (2.0 / n) * (2.0 * M_PI / n);
}

// Chi-square of direction samples against the pdf on a (z, phi) grid; the expected count
// per cell integrates the pdf over the cell with 4 x 4 midpoints.
test::ChiSquareResult direction_chi_square(const std::function<Vec3f(Vec2f)>& warp,
                                           const std::function<double(Vec3f)>& pdf,
                                           unsigned seed, int samples = 200000) {
    constexpr int kZ = 20, kPhi = 40, kSub = 4;
    std::vector<double> obs(kZ * kPhi, 0.0), expected(kZ * kPhi, 0.0);
    std::mt19937 rng(seed);
    for (int s = 0; s < samples; ++s) {
        const Vec3f w = warp(uniform2(rng));
        double phi = std::atan2(static_cast<double>(w.y), static_cast<double>(w.x));
        if (phi < 0) phi += 2.0 * M_PI;
        const int iz = std::clamp(static_cast<int>((static_cast<double>(w.z) + 1.0) * 0.5 * kZ), 0, kZ - 1);
        const int ip = std::clamp(static_cast<int>(phi / (2.0 * M_PI) * kPhi), 0, kPhi - 1);
        ++obs[static_cast<std::size_t>(iz * kPhi + ip)];
    }
    for (int iz = 0; iz < kZ; ++iz) {
        for (int ip = 0; ip < kPhi; ++ip) {
            double sum = 0;
            for (int a = 0; a < kSub; ++a) {
                for (int b = 0; b < kSub; ++b) {
                    const double z = -1.0 + 2.0 * (iz + (a + 0.5) / kSub) / kZ;
                    const double phi = 2.0 * M_PI * (ip + (b + 0.5) / kSub) / kPhi;
                    const double r = std::sqrt(1.0 - z * z);
                    sum += pdf(Vec3f{static_cast<float>(r * std::cos(phi)),
                                     static_cast<float>(r * std::sin(phi)),
                                     static_cast<float>(z)});
                }
            }
            const double cell = (2.0 / kZ) * (2.0 * M_PI / kPhi);
            expected[static_cast<std::size_t>(iz * kPhi + ip)] = sum / (kSub * kSub) * cell * samples;
        }
    }
    return test::chi_square(obs, expected);
}

// Tolerance for the pdf integrals: 1e-4 relative, well above the midpoint rule's error
// (~1e-6) and float rounding of the pdf values (~1e-7), far below any real mistake (a
// factor like 2 or pi).
constexpr double kIntegralTol = 1e-4;

double hemisphere_pdf(Vec3f w) {
    return w.z >= 0 ? static_cast<double>(uniform_hemisphere_pdf()) : 0.0;
}
double cosine_pdf(Vec3f w) { return static_cast<double>(cosine_hemisphere_pdf(w.z)); }
double sphere_pdf(Vec3f) { return static_cast<double>(uniform_sphere_pdf()); }

TEST(Warp, DirectionPdfsIntegrateToOne) {
    EXPECT_NEAR(integrate_sphere(hemisphere_pdf), 1.0, kIntegralTol);
    EXPECT_NEAR(integrate_sphere(cosine_pdf), 1.0, kIntegralTol);
    EXPECT_NEAR(integrate_sphere(sphere_pdf), 1.0, kIntegralTol);
    for (float c : {-0.5f, 0.0f, 0.8f}) {  // cone edges fall on z grid lines: exact cells
        auto cone = [c](Vec3f w) {
            return w.z >= c ? static_cast<double>(uniform_cone_pdf(c)) : 0.0;
        };
        EXPECT_NEAR(integrate_sphere(cone, 500), 1.0, 1e-3) << c;  // edge cells: 1/500 step
    }
}

TEST(Warp, DirectionsAreUnitAndInDomain) {
    std::mt19937 rng(1);
    for (int i = 0; i < 100000; ++i) {
        const Vec2f u = uniform2(rng);
        for (const Vec3f w : {sample_uniform_hemisphere(u), sample_cosine_hemisphere(u),
                              sample_uniform_sphere(u), sample_uniform_cone(u, 0.9f)}) {
            ASSERT_NEAR(length(w), 1.0f, 1e-6f);  // a few float roundings
        }
        ASSERT_GE(sample_uniform_hemisphere(u).z, 0.0f);
        ASSERT_GE(sample_cosine_hemisphere(u).z, 0.0f);
        ASSERT_GE(sample_uniform_cone(u, 0.9f).z, 0.9f - 1e-7f);
    }
}

TEST(Warp, HemisphereSamplesFollowPdf) {
    EXPECT_GT(direction_chi_square(sample_uniform_hemisphere, hemisphere_pdf, 1).p_value,
              test::kChiSquareSignificance);
}
TEST(Warp, CosineHemisphereSamplesFollowPdf) {
    EXPECT_GT(direction_chi_square(sample_cosine_hemisphere, cosine_pdf, 2).p_value,
              test::kChiSquareSignificance);
}
TEST(Warp, SphereSamplesFollowPdf) {
    EXPECT_GT(direction_chi_square(sample_uniform_sphere, sphere_pdf, 3).p_value,
              test::kChiSquareSignificance);
}
TEST(Warp, ConeSamplesFollowPdf) {
    const float c = 0.3f;  // the cone edge is on a z grid line (cells of width 0.1)
    auto warp = [c](Vec2f u) { return sample_uniform_cone(u, c); };
    auto pdf = [c](Vec3f w) { return w.z >= c ? static_cast<double>(uniform_cone_pdf(c)) : 0.0; };
    EXPECT_GT(direction_chi_square(warp, pdf, 4).p_value, test::kChiSquareSignificance);
}
TEST(Warp, ChiSquareDetectsWrongPdf) {
    // Power check: uniform hemisphere samples tested against the cosine pdf must fail.
    EXPECT_LT(direction_chi_square(sample_uniform_hemisphere, cosine_pdf, 5).p_value,
              test::kChiSquareSignificance);
}

TEST(Warp, DiskIsUniform) {
    // Uniform on the disk: r^2 and phi are uniform; a 10 x 20 grid in (r^2, phi).
    constexpr int kR = 10, kPhi = 20, kN = 100000;
    std::vector<double> obs(kR * kPhi, 0.0), expected(kR * kPhi, double(kN) / (kR * kPhi));
    std::mt19937 rng(6);
    for (int i = 0; i < kN; ++i) {
        const Vec2f d = sample_uniform_disk_concentric(uniform2(rng));
        const double r2 = static_cast<double>(d.x) * static_cast<double>(d.x) +
                          static_cast<double>(d.y) * static_cast<double>(d.y);
        ASSERT_LE(r2, 1.0 + 1e-6);
        double phi = std::atan2(double(d.y), double(d.x));
        if (phi < 0) phi += 2 * M_PI;
        const int ir = std::min(static_cast<int>(r2 * kR), kR - 1);
        const int ip = std::min(static_cast<int>(phi / (2 * M_PI) * kPhi), kPhi - 1);
        ++obs[static_cast<std::size_t>(ir * kPhi + ip)];
    }
    EXPECT_GT(test::chi_square(obs, expected).p_value, test::kChiSquareSignificance);
    // 1 / area of the unit disk
    EXPECT_NEAR(static_cast<double>(uniform_disk_pdf()) * M_PI, 1.0, 1e-7);
}

TEST(Warp, TriangleStaysInside) {
    // Includes the corners of the unit square and values next to 1.
    const float one_minus = std::nextafter(1.0f, 0.0f);
    std::vector<Vec2f> us = {{0, 0}, {one_minus, one_minus}, {0, one_minus}, {one_minus, 0}};
    std::mt19937 rng(7);
    for (int i = 0; i < 100000; ++i) us.push_back(uniform2(rng));
    for (const Vec2f u : us) {
        const Vec2f b = sample_uniform_triangle(u);
        ASSERT_GE(b.x, 0.0f);
        ASSERT_GE(b.y, 0.0f);
        ASSERT_LE(b.x + b.y, 1.0f) << u.x << " " << u.y;
    }
}

TEST(Warp, TriangleIsUniform) {
    // Grid of n x n cells on (beta, gamma): cells below the diagonal have area 1/n^2,
    // cells on it 1/(2 n^2), the triangle 1/2.
    constexpr int kN = 16, kSamples = 200000;
    std::vector<double> obs(kN * kN, 0.0), expected(kN * kN, 0.0);
    for (int i = 0; i < kN; ++i)
        for (int j = 0; j < kN; ++j) {
            const double area = i + j < kN - 1 ? 1.0 : (i + j == kN - 1 ? 0.5 : 0.0);
            expected[static_cast<std::size_t>(i * kN + j)] = area / (kN * kN) * 2.0 * kSamples;
        }
    std::mt19937 rng(8);
    for (int s = 0; s < kSamples; ++s) {
        const Vec2f b = sample_uniform_triangle(uniform2(rng));
        const int i = std::min(static_cast<int>(b.x * kN), kN - 1);
        const int j = std::min(static_cast<int>(b.y * kN), kN - 1);
        ++obs[static_cast<std::size_t>(i * kN + j)];
    }
    EXPECT_GT(test::chi_square(obs, expected).p_value, test::kChiSquareSignificance);
}

}  // namespace
}  // namespace tripla
