// The spherical triangle map: its stable forms agree with Arvo's formulas as printed, its
// inverse undoes it, the float solid angle agrees with a double reference, and the
// bilinear warp's pdf integrates to 1 and its inverse undoes it. (Chi-square tests of the
// sampled directions, through the light sampler, are in tests/unit/render.)
#include "sampling/spherical_triangle.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

namespace tripla {
namespace {

// Arvo 1995, Fig. 2, as printed (Girard's area and the plain differences): the reference
// the stable forms must agree with where neither loses precision (double, moderate sizes).
Vec3d arvo_as_printed(Vec3d a, Vec3d b, Vec3d c, double u1, double u2) {
    const auto angle_at = [](Vec3d x, Vec3d y, Vec3d z) {
        const Vec3d nxy = normalize(cross(x, y)), nxz = normalize(cross(x, z));
        return std::acos(std::clamp(dot(nxy, nxz), -1.0, 1.0));
    };
    const double alpha = angle_at(a, b, c), beta = angle_at(b, c, a), gamma = angle_at(c, a, b);
    const double area = alpha + beta + gamma - M_PI;
    const double area_part = u1 * area;
    const double s = std::sin(area_part - alpha), t = std::cos(area_part - alpha);
    const double u = t - std::cos(alpha);
    const double v = s + std::sin(alpha) * dot(a, b);
    const double q = ((v * t - u * s) * std::cos(alpha) - v) / ((v * s + u * t) * std::sin(alpha));
    const Vec3d c_prime = q * a + std::sqrt(std::max(0.0, 1.0 - q * q)) * normalize(c - dot(c, a) * a);
    const double z = 1.0 - u2 * (1.0 - dot(c_prime, b));
    return z * b + std::sqrt(std::max(0.0, 1.0 - z * z)) * normalize(c_prime - dot(c_prime, b) * b);
}

struct Tri {
    Vec3d a, b, c;
};

// Random triangles on the unit sphere, from small (0.05 rad across) to most of a hemisphere.
Tri random_triangle(std::mt19937& rng) {
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    std::uniform_real_distribution<double> size(0.05, 1.2);
    const Vec3d centre = normalize(Vec3d{u(rng), u(rng), u(rng)});
    const double s = size(rng);
    const auto vertex = [&] { return normalize(centre + s * Vec3d{u(rng), u(rng), u(rng)}); };
    return {vertex(), vertex(), vertex()};
}

TEST(SphericalTriangle, StableFormsAgreeWithArvosFormulas) {
    std::mt19937 rng(11);
    std::uniform_real_distribution<double> u01(0.0, 1.0);
    for (int i = 0; i < 2000; ++i) {
        const Tri t = random_triangle(rng);
        const double area = spherical_triangle_solid_angle(t.a, t.b, t.c);
        if (area < 1e-3) continue;  // the printed formulas lose digits below (the point of the stable ones)
        const double u1 = u01(rng), u2 = u01(rng);
        const Vec3d w = sample_spherical_triangle(t.a, t.b, t.c, area, SphericalUv<double>{u1, u2});
        const Vec3d ref = arvo_as_printed(t.a, t.b, t.c, u1, u2);
        ASSERT_LT(length(w - ref), 1e-6) << i;
    }
}

TEST(SphericalTriangle, SolidAngleIsGirardsExcess) {
    std::mt19937 rng(12);
    for (int i = 0; i < 2000; ++i) {
        const Tri t = random_triangle(rng);
        const auto angle_at = [](Vec3d x, Vec3d y, Vec3d z) {
            return std::acos(std::clamp(dot(normalize(cross(x, y)), normalize(cross(x, z))), -1.0, 1.0));
        };
        const double girard = angle_at(t.a, t.b, t.c) + angle_at(t.b, t.c, t.a) + angle_at(t.c, t.a, t.b) - M_PI;
        ASSERT_NEAR(spherical_triangle_solid_angle(t.a, t.b, t.c), girard, 1e-9) << i;
    }
}

TEST(SphericalTriangle, FloatSolidAngleAgreesWithDouble) {
    // Down to 1e-6 sr the float form keeps 1e-4 relative (Girard's sum of angles in float
    // would keep nothing there: pi's ulp is 2.4e-7 sr).
    std::mt19937 rng(13);
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    for (double size = 1e-3; size < 1.0; size *= 1.7) {
        for (int i = 0; i < 200; ++i) {
            const Vec3d centre = normalize(Vec3d{u(rng), u(rng), u(rng)});
            const auto vertex = [&] {
                const Vec3d v = normalize(centre + size * Vec3d{u(rng), u(rng), u(rng)});
                return Vec3f{static_cast<float>(v.x), static_cast<float>(v.y), static_cast<float>(v.z)};
            };
            const Vec3f a = vertex(), b = vertex(), c = vertex();
            const auto d = [](Vec3f v) {
                return normalize(Vec3d{static_cast<double>(v.x), static_cast<double>(v.y), static_cast<double>(v.z)});
            };
            const double ref = spherical_triangle_solid_angle(d(a), d(b), d(c));
            if (ref < 1e-6) continue;
            const double got = static_cast<double>(spherical_triangle_solid_angle(a, b, c));
            ASSERT_NEAR(got, ref, 1e-4 * ref) << size << " " << i;
        }
    }
}

TEST(SphericalTriangle, InverseUndoesTheMap) {
    std::mt19937 rng(14);
    std::uniform_real_distribution<double> u01(0.0, 1.0);
    for (int i = 0; i < 2000; ++i) {
        const Tri t = random_triangle(rng);
        const double area = spherical_triangle_solid_angle(t.a, t.b, t.c);
        if (area < 1e-3) continue;
        const SphericalUv<double> u{u01(rng), u01(rng)};
        const Vec3d w = sample_spherical_triangle(t.a, t.b, t.c, area, u);
        const SphericalUv<double> back = invert_spherical_triangle_sample(t.a, t.b, t.c, area, w);
        ASSERT_NEAR(back.x, u.x, 1e-7) << i;
        ASSERT_NEAR(back.y, u.y, 1e-6) << i;
    }
}

TEST(BilinearWarp, PdfIntegratesToOneAndInverseUndoesTheWarp) {
    const BilinearWeights<double> w{0.2, 1.0, 0.01, 3.0};
    double sum = 0;
    const int n = 400;
    for (int i = 0; i < n; ++i)
        for (int j = 0; j < n; ++j) sum += bilinear_pdf(w, SphericalUv<double>{(i + 0.5) / n, (j + 0.5) / n});
    EXPECT_NEAR(sum / (n * n), 1.0, 1e-9);
    std::mt19937 rng(15);
    std::uniform_real_distribution<double> u01(0.0, 1.0);
    for (int i = 0; i < 1000; ++i) {
        const SphericalUv<double> xi{u01(rng), u01(rng)};
        const SphericalUv<double> u = sample_bilinear(w, xi);
        const SphericalUv<double> back = invert_bilinear(w, u);
        ASSERT_NEAR(back.x, xi.x, 1e-9);
        ASSERT_NEAR(back.y, xi.y, 1e-9);
    }
    // Equal weights: the identity.
    const BilinearWeights<double> flat{1, 1, 1, 1};
    const SphericalUv<double> u = sample_bilinear(flat, SphericalUv<double>{0.3, 0.7});
    EXPECT_NEAR(u.x, 0.3, 1e-12);
    EXPECT_NEAR(u.y, 0.7, 1e-12);
}

}  // namespace
}  // namespace tripla
