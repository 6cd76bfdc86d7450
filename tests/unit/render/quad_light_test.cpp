// Emissive rectangles of two triangles sampled as one light (render/light_sampler.h,
// sampling/spherical_rectangle.h): the pair is detected (and a parallelogram that is not a
// rectangle, or two materials, is not); the spherical rectangle's map agrees with its
// inverse and its solid angle with two spherical triangles; sample()'s points follow
// pdf_triangle() by chi-square over cells of the rectangle (expected counts integrate the
// pdf over each cell's exact solid angle), by solid angle and by area, and a pdf 5 % wrong
// in shape fails the same test; pdf_triangle() on either triangle returns the pdf sample()
// reported.
#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <random>
#include <vector>

#include "render/light_sampler.h"
#include "sampling/spherical_rectangle.h"
#include "unit/sampling/chi_square.h"

namespace tripla {
// A named namespace: the unity build joins this file with the other render tests.
namespace quad_light_test {

Vec3d to_d(Vec3f v) { return {static_cast<double>(v.x), static_cast<double>(v.y), static_cast<double>(v.z)}; }
Vec3f to_f(Vec3d v) { return {static_cast<float>(v.x), static_cast<float>(v.y), static_cast<float>(v.z)}; }

/// The rectangle c00 + [0, 1] x + [0, 1] y as triangles (c00, c10, c11) and (c00, c11, c01).
struct Quad {
    Vec3f c00, x, y;
    Vec3f c10() const { return c00 + x; }
    Vec3f c01() const { return c00 + y; }
    Vec3f c11() const { return c00 + x + y; }
};

Scene quad_light(const Quad& q, bool two_materials = false) {
    Scene s;
    s.triangles = {Triangle{q.c00, q.c10(), q.c11()}, Triangle{q.c00, q.c11(), q.c01()}};
    s.triangle_material = {0, two_materials ? 1u : 0u};
    s.triangle_vertices = {{0, 1, 2}, {0, 2, 3}};
    const Vec3f n = normalize(cross(q.x, q.y));
    s.vertex_normal = {n, n, n, n};
    Material m;
    m.emissive = {1, 1, 1};
    m.double_sided = true;
    s.materials = {m, m};
    s.emissive_triangles = {0, 1};
    return s;
}

const Quad kSquare{{-1, -1, 1}, {2, 0, 0}, {0, 2, 0}};
const Quad kTiltedRect{{-0.5f, -1.5f, 0.8f}, {2.0f, 0.0f, 0.6f}, {0.0f, 1.2f, 0.0f}};

TEST(QuadLight, TwoTrianglesOfARectangleAreOneLight) {
    const Scene s = quad_light(kSquare);
    const LightSampler lights(s);
    EXPECT_EQ(lights.quad_count(), 1u);
    EXPECT_EQ(lights.triangle_pick_pmf(0, {}, {}), 1.0f);
    EXPECT_EQ(lights.triangle_pick_pmf(1, {}, {}), 1.0f);
    // Not rectangles, or not one material: two lights.
    const Quad sheared{{-1, -1, 1}, {2, 0, 0}, {0.3f, 2, 0}};
    EXPECT_EQ(LightSampler(quad_light(sheared)).quad_count(), 0u);
    EXPECT_EQ(LightSampler(quad_light(sheared)).triangle_pick_pmf(0, {}, {}), 0.5f);
    EXPECT_EQ(LightSampler(quad_light(kSquare, true)).quad_count(), 0u);
}

// A degenerate emissive triangle (two equal vertices) that shares an edge with another is
// no quad (an index past the vertex arrays before: AddressSanitizer reported it on a scene
// moved 1e4 times its size away, where rounding collapses vertices).
TEST(QuadLight, DegenerateTriangleSharingAnEdgeIsNoQuad) {
    // (c00, c00, c11) shares the diagonal (c00, c11) with (c00, c10, c11), and c00 of the
    // first matches two of its vertices; in either order, and with the equal vertices placed
    // anywhere in the triangle.
    const Vec3f c00 = kSquare.c00, c11 = kSquare.c11();
    const Triangle degenerate[3] = {{c00, c00, c11}, {c11, c00, c00}, {c00, c11, c00}};
    for (const Triangle& d : degenerate)
        for (int order = 0; order < 2; ++order) {
            Scene s = quad_light(kSquare);
            s.triangles[1] = d;
            if (order) std::swap(s.triangles[0], s.triangles[1]);
            EXPECT_EQ(LightSampler(s).quad_count(), 0u) << order;
        }
}

TEST(SphericalRectangle, SolidAngleIsTwoTrianglesAndInverseUndoesTheMap) {
    const Vec3d p{0.1, 0.2, 0.0};
    const Vec3d s{-1, -0.5, 1.3}, ex{1.7, 0, 0.4}, ey{0, 1.1, 0};
    const SphericalRectangle<double> r = spherical_rectangle(p, s, ex, ey);
    const auto dir = [&](Vec3d q) { return normalize(q - p); };
    const double omega = spherical_triangle_solid_angle(dir(s), dir(s + ex), dir(s + ex + ey)) +
                         spherical_triangle_solid_angle(dir(s), dir(s + ex + ey), dir(s + ey));
    EXPECT_NEAR(r.solid_angle, omega, 1e-12);
    // The map's inverse (pdf_triangle's) returns the u it was given.
    std::mt19937 rng(5);
    std::uniform_real_distribution<double> u(0.0, 1.0);
    for (int i = 0; i < 1000; ++i) {
        const SphericalUv<double> a{u(rng), u(rng)};
        const SphericalUv<double> l = sample_spherical_rectangle(r, a);
        const SphericalUv<double> b = invert_spherical_rectangle_sample(r, l.x, l.y);
        ASSERT_NEAR(a.x, b.x, 1e-9);
        ASSERT_NEAR(a.y, b.y, 1e-9);
    }
    // The corners of the square go to the rectangle's corners.
    const SphericalUv<double> c11 = sample_spherical_rectangle(r, {1.0, 1.0});
    EXPECT_NEAR(c11.x, r.x1, 1e-9);
    EXPECT_NEAR(c11.y, r.y1, 1e-9);
}

struct Case {
    Quad q;
    Vec3f p, n;
};

constexpr int kCells = 16;
constexpr int kSub = 3;
constexpr int kSamples = 120000;

// The chi-square of sample()'s points against pdf_triangle() x shape(s, t), with the
// expected counts renormalised to the sample count (a wrong shape is what is tested).
test::ChiSquareResult quad_chi_square(const Case& c, unsigned seed, const std::function<double(double, double)>& shape) {
    const Scene scene = quad_light(c.q);
    const LightSampler lights(scene);
    EXPECT_EQ(lights.quad_count(), 1u);
    const Vec3d o = to_d(c.q.c00), x = to_d(c.q.x), y = to_d(c.q.y), p = to_d(c.p);
    const Vec3f normal = normalize(cross(c.q.x, c.q.y));
    std::vector<double> observed(kCells * kCells + 1, 0.0), expected(observed.size(), 0.0);
    std::mt19937 rng(seed);
    std::uniform_real_distribution<float> u(0.0f, 1.0f);
    const auto cell_index = [](double v) { return std::clamp(static_cast<int>(v * kCells), 0, kCells - 1); };
    for (int k = 0; k < kSamples; ++k) {
        LightSample ls;
        const Vec2f us{u(rng), u(rng)}, up{u(rng), u(rng)};
        if (!lights.sample(c.p, c.n, us, up, ls)) {
            ++observed.back();
            continue;
        }
        const Vec3d r = to_d(ls.point) - o;
        const double s = dot(r, x) / dot(x, x), t = dot(r, y) / dot(y, y);
        ++observed[static_cast<std::size_t>(cell_index(s) * kCells + cell_index(t))];
    }
    const auto dir = [&](double s, double t) { return normalize(o + s * x + t * y - p); };
    const double h = 1.0 / (kCells * kSub);
    double total = 0;
    for (int i = 0; i < kCells * kSub; ++i)
        for (int j = 0; j < kCells * kSub; ++j) {
            const double s0 = i * h, t0 = j * h, s1 = s0 + h, t1 = t0 + h;
            const double omega = spherical_triangle_solid_angle(dir(s0, t0), dir(s1, t0), dir(s1, t1)) +
                                 spherical_triangle_solid_angle(dir(s0, t0), dir(s1, t1), dir(s0, t1));
            const double sm = s0 + h / 2, tm = t0 + h / 2;
            // The midpoint's own triangle: (c00, c10, c11) holds s >= t.
            const std::uint32_t tri = sm >= tm ? 0u : 1u;
            const double pdf = static_cast<double>(
                lights.pdf_triangle(tri, c.p, c.n, to_f(o + sm * x + tm * y), normal));
            expected[static_cast<std::size_t>((i / kSub) * kCells + j / kSub)] += pdf * shape(sm, tm) * omega;
        }
    for (double e : expected) total += e;
    for (double& e : expected) e *= kSamples / total;
    return test::chi_square(observed, expected);
}

double true_shape(double, double) { return 1.0; }
double wrong_shape(double s, double t) { return s > t ? 1.05 : 0.95; }

const Case kNearSquare{kSquare, {0.2f, 0.1f, 0.0f}, {0, 0, 1}};
const Case kNearTilted{kTiltedRect, {0.0f, 0.0f, 0.0f}, normalize(Vec3f{0.7f, 0.2f, 0.4f})};
const Case kNearNoNormal{kTiltedRect, {0.3f, -0.2f, 0.1f}, {0, 0, 0}};
const Case kFar{{{-0.1f, -0.1f, 6}, {0.2f, 0, 0}, {0, 0.15f, 0}}, {0, 0, 0}, {0, 0, 1}};
const Case kGrazing{kSquare, {2.5f, 0.0f, 0.95f}, {0, 0, 1}};

void expect_follows_pdf(const Case& c, unsigned seed) {
    const test::ChiSquareResult r = quad_chi_square(c, seed, true_shape);
    EXPECT_GT(r.p_value, test::kChiSquareSignificance) << "chi2 " << r.statistic << " dof " << r.dof;
}

TEST(QuadLight, CasesSpanBothStrategies) {
    const auto spherical = [](const Case& c) { return LightSampler(quad_light(c.q)).samples_by_solid_angle(0, c.p); };
    EXPECT_TRUE(spherical(kNearSquare));
    EXPECT_TRUE(spherical(kNearTilted));
    EXPECT_TRUE(spherical(kGrazing));
    EXPECT_FALSE(spherical(kFar));
}

TEST(QuadLight, NearSamplesFollowThePdf) { expect_follows_pdf(kNearSquare, 1); }
TEST(QuadLight, NearTiltedSamplesFollowThePdf) { expect_follows_pdf(kNearTilted, 2); }
TEST(QuadLight, WithoutAReceiverNormalSamplesFollowThePdf) { expect_follows_pdf(kNearNoNormal, 3); }
TEST(QuadLight, FarSamplesFollowThePdf) { expect_follows_pdf(kFar, 4); }
TEST(QuadLight, GrazingSamplesFollowThePdf) { expect_follows_pdf(kGrazing, 5); }

TEST(QuadLight, ChiSquareDetectsAPdfFivePercentWrong) {
    for (const Case& c : {kNearSquare, kNearTilted, kNearNoNormal, kFar, kGrazing}) {
        const test::ChiSquareResult r = quad_chi_square(c, 11, wrong_shape);
        EXPECT_LT(r.p_value, test::kChiSquareSignificance) << "chi2 " << r.statistic << " dof " << r.dof;
    }
}

TEST(QuadLight, PdfTriangleReturnsThePdfOfEverySample) {
    const Scene scene = quad_light(kTiltedRect);
    const LightSampler lights(scene);
    std::mt19937 rng(7);
    std::uniform_real_distribution<float> u(0.0f, 1.0f), w(-3.0f, 3.0f);
    int spherical = 0, by_area = 0;
    for (int k = 0; k < 20000; ++k) {
        const Vec3f p{w(rng), w(rng), w(rng) * 0.5f - 1.0f};
        Vec3f n = normalize(Vec3f{w(rng), w(rng), w(rng)});
        if (k % 5 == 0) n = {0, 0, 0};
        LightSample ls;
        if (!lights.sample(p, n, {u(rng), u(rng)}, {u(rng), u(rng)}, ls)) continue;
        const bool by_solid_angle = lights.samples_by_solid_angle(0, p);
        ASSERT_EQ(by_solid_angle, lights.samples_by_solid_angle(1, p));
        (by_solid_angle ? spherical : by_area)++;
        for (std::uint32_t tri : {0u, 1u}) {
            const float pdf = lights.pdf_triangle(tri, p, n, ls.point, ls.point_normal);
            if (by_solid_angle)
                ASSERT_NEAR(pdf / ls.pdf, 1.0f, 2e-3f) << "p " << p.x << " " << p.y << " " << p.z;
            else
                ASSERT_EQ(pdf, ls.pdf);
        }
    }
    EXPECT_GT(spherical, 1000);
    EXPECT_GT(by_area, 1000);
}

}  // namespace quad_light_test
}  // namespace tripla
