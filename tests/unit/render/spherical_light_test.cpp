// Emissive triangles sampled by solid angle or by area (render/light_sampler.h): the points
// sample() makes follow pdf_triangle() (chi-square over cells of equal parameter area on
// the triangle, whose expected counts integrate the pdf over each cell's exact solid angle),
// for triangles large and near, small and far, small and nearly equidistant, just uneven
// enough for the solid angle strategy, grazing, very thin and almost around the reference
// point; the strategy is the documented function of solid angle and distance ratio; a pdf 5 % wrong in shape fails the same test; pdf_triangle() returns the
// pdf sample() reported for every point (to rounding), across the switch between the two
// strategies; and
// the float map agrees with a double one at the smallest solid angle it is used for.
#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <random>
#include <utility>
#include <vector>

#include "render/light_sampler.h"
#include "sampling/spherical_triangle.h"
#include "unit/sampling/chi_square.h"

namespace tripla {
// A named namespace: the unity build joins this file with the other render tests.
namespace spherical_light_test {

Scene triangle_light(Vec3f v0, Vec3f v1, Vec3f v2) {
    Scene s;
    s.triangles = {Triangle{v0, v1, v2}};
    s.triangle_material = {0};
    s.triangle_vertices = {{0, 1, 2}};
    const Vec3f n = normalize(cross(v1 - v0, v2 - v0));
    s.vertex_normal = {n, n, n};
    Material m;
    m.emissive = {1, 1, 1};
    m.double_sided = true;
    s.materials = {m};
    s.emissive_triangles = {0};
    return s;
}

const double kMinOmega = static_cast<double>(LightSampler::kMinSphericalSolidAngle);
const double kMaxOmega = static_cast<double>(LightSampler::kMaxSphericalSolidAngle);

Vec3d to_d(Vec3f v) { return {static_cast<double>(v.x), static_cast<double>(v.y), static_cast<double>(v.z)}; }
Vec3f to_f(Vec3d v) { return {static_cast<float>(v.x), static_cast<float>(v.y), static_cast<float>(v.z)}; }

struct Case {
    Vec3f v0, v1, v2, p, n;
};

// Cells: the triangle cut into K^2 similar triangles by a K-step barycentric grid; cell of
// (b1, b2) is (i, j, upper) with i = floor(K b1), j = floor(K b2).
constexpr int kCells = 16;
constexpr int kSub = 4;  // each cell's expected count: kSub^2 midpoints of its own sub-triangles
constexpr int kSamples = 200000;

std::size_t cell_of(double b1, double b2) {
    const double x = std::clamp(b1 * kCells, 0.0, kCells - 1e-9), y = std::clamp(b2 * kCells, 0.0, kCells - 1e-9);
    int i = static_cast<int>(x), j = static_cast<int>(y);
    bool upper = (x - i) + (y - j) > 1.0;
    if (i + j > kCells - 1) {  // rounding past the hypotenuse: the nearest lower cell
        upper = false;
        if (i > 0) --i; else --j;
    }
    if (i + j == kCells - 1) upper = false;
    return static_cast<std::size_t>(2 * (i * kCells + j) + (upper ? 1 : 0));
}

// The chi-square of sample()'s points against pdf_triangle() x shape (1 for the true pdf),
// with the expected counts renormalised to the sample count so a wrong shape, not a wrong
// total, is what is tested. `integral` receives the pdf's integral over the triangle.
test::ChiSquareResult triangle_chi_square(const Case& c, unsigned seed,
                                          const std::function<double(double, double)>& shape,
                                          double* integral = nullptr) {
    const Scene s = triangle_light(c.v0, c.v1, c.v2);
    const LightSampler lights(s);
    const Vec3d d0 = to_d(c.v0), d1 = to_d(c.v1), d2 = to_d(c.v2), p = to_d(c.p);
    std::vector<double> observed(2 * kCells * kCells + 1, 0.0), expected(observed.size(), 0.0);
    std::mt19937 rng(seed);
    std::uniform_real_distribution<float> u(0.0f, 1.0f);
    const Vec3d e1 = d1 - d0, e2 = d2 - d0;
    const double g11 = dot(e1, e1), g12 = dot(e1, e2), g22 = dot(e2, e2), det = g11 * g22 - g12 * g12;
    for (int k = 0; k < kSamples; ++k) {
        LightSample ls;
        const Vec2f us{u(rng), u(rng)}, up{u(rng), u(rng)};
        if (!lights.sample(c.p, c.n, us, up, ls)) {
            ++observed.back();  // a lost sample: expected never
            continue;
        }
        const Vec3d r = to_d(ls.point) - d0;
        const double r1 = dot(r, e1), r2 = dot(r, e2);
        const double b1 = (g22 * r1 - g12 * r2) / det, b2 = (g11 * r2 - g12 * r1) / det;
        ++observed[cell_of(b1, b2)];
    }
    const auto point = [&](double b1, double b2) { return d0 + b1 * e1 + b2 * e2; };
    const auto direction = [&](Vec3d q) { return normalize(q - p); };
    double total = 0, total_true = 0;
    const auto add_triangle = [&](std::size_t cell, double a1, double a2, double b1, double b2, double c1,
                                  double c2) {
        // kSub^2 sub-triangles of the cell, each pdf(centroid) x its exact solid angle.
        for (int i = 0; i < kSub; ++i) {
            for (int j = 0; j + i < kSub; ++j) {
                for (int up = 0; up < (i + j < kSub - 1 ? 2 : 1); ++up) {
                    const double x[3][2] = {{double(i), double(j)},
                                            {double(i + 1), double(j)},
                                            {double(i), double(j + 1)}};
                    const double y[3][2] = {{double(i + 1), double(j)},
                                            {double(i + 1), double(j + 1)},
                                            {double(i), double(j + 1)}};
                    const auto& t = up ? y : x;
                    double bary[3][2];
                    for (int v = 0; v < 3; ++v) {
                        const double s1 = t[v][0] / kSub, s2 = t[v][1] / kSub;
                        bary[v][0] = a1 + s1 * (b1 - a1) + s2 * (c1 - a1);
                        bary[v][1] = a2 + s1 * (b2 - a2) + s2 * (c2 - a2);
                    }
                    const double m1 = (bary[0][0] + bary[1][0] + bary[2][0]) / 3;
                    const double m2 = (bary[0][1] + bary[1][1] + bary[2][1]) / 3;
                    const double omega = spherical_triangle_solid_angle(direction(point(bary[0][0], bary[0][1])),
                                                                        direction(point(bary[1][0], bary[1][1])),
                                                                        direction(point(bary[2][0], bary[2][1])));
                    const double pdf = static_cast<double>(
                        lights.pdf_triangle(0, c.p, c.n, to_f(point(m1, m2)), normalize(cross(c.v1 - c.v0, c.v2 - c.v0))));
                    expected[cell] += pdf * shape(m1, m2) * omega;
                    total_true += pdf * omega;
                }
            }
        }
    };
    for (int i = 0; i < kCells; ++i) {
        for (int j = 0; i + j < kCells; ++j) {
            const double h = 1.0 / kCells;
            add_triangle(2 * (i * kCells + j), i * h, j * h, (i + 1) * h, j * h, i * h, (j + 1) * h);
            if (i + j < kCells - 1)
                add_triangle(2 * (i * kCells + j) + 1, (i + 1) * h, j * h, (i + 1) * h, (j + 1) * h, i * h, (j + 1) * h);
        }
    }
    for (double e : expected) total += e;
    for (double& e : expected) e *= kSamples / total;
    if (integral) *integral = total_true;
    return test::chi_square(observed, expected);
}

double true_shape(double, double) { return 1.0; }
// 5 % too much pdf where b1 > b2 and 5 % too little elsewhere (before renormalising).
double wrong_shape(double b1, double b2) { return b1 > b2 ? 1.05 : 0.95; }

const Case kLargeNear{{-2, -1, 1}, {2, -1, 1}, {0, 2, 1}, {0, 0, 0}, {0, 0, 1}};
const Case kLargeNearTilted{{-2, -1, 1}, {2, -1, 1}, {0, 2, 1}, {0, 0, 0}, normalize(Vec3f{0.8f, 0.1f, 0.3f})};
const Case kLargeNearNoNormal{{-2, -1, 1}, {2, -1, 1}, {0, 2, 1}, {0, 0, 0}, {0, 0, 0}};
const Case kSmallFar{{0, 0, 20}, {0.2f, 0, 20}, {0, 0.2f, 20}, {0, 0, 0}, {0, 0, 1}};  // below the threshold
// Above the minimum solid angle but its vertices nearly equidistant: by area.
const Case kSmallEquidistant{{0, 0, 2.5f}, {0.3f, 0, 2.5f}, {0, 0.3f, 2.5f}, {0, 0, 0}, {0, 0, 1}};
// Its farthest vertex just over kMinSphericalDistanceRatio times the nearest: by solid angle.
const Case kJustUneven{{0, 0, 1}, {0.1f, 0, 1}, {0, 1.45f, 1}, {0, 0, 0}, {0, 0, 1}};
const Case kGrazing{{1, -0.5f, 0}, {3, 0, 0}, {1, 0.5f, 0}, {0, 0, 0.05f}, {1, 0, 0}};
const Case kVeryThin{{-1, 0, 1}, {1, 0, 1}, {0, 0.01f, 1}, {0, 0, 0}, {0, 0, 1}};
const Case kAroundThePoint{{-2, -1, 0}, {2, -1, 0}, {0, 2, 0}, {0.1f, 0.2f, 1e-3f}, {0, 0, 1}};  // ~2 pi sr

double solid_angle_of(const Case& c) {
    return spherical_triangle_solid_angle(normalize(to_d(c.v0) - to_d(c.p)), normalize(to_d(c.v1) - to_d(c.p)),
                                          normalize(to_d(c.v2) - to_d(c.p)));
}

// The farthest vertex's squared distance over the nearest of the vertices' and the centroid's.
double distance_ratio2_of(const Case& c) {
    const Vec3d p = to_d(c.p), v[3] = {to_d(c.v0), to_d(c.v1), to_d(c.v2)};
    const Vec3d centroid = (v[0] + v[1] + v[2]) / 3.0;
    double far2 = 0, near2 = dot(centroid - p, centroid - p);
    for (const Vec3d& x : v) {
        far2 = std::max(far2, dot(x - p, x - p));
        near2 = std::min(near2, dot(x - p, x - p));
    }
    return far2 / near2;
}

void expect_follows_pdf(const Case& c, unsigned seed) {
    double integral = 0;
    const test::ChiSquareResult r = triangle_chi_square(c, seed, true_shape, &integral);
    EXPECT_GT(r.p_value, test::kChiSquareSignificance)
        << "chi2 " << r.statistic << " dof " << r.dof << " solid angle " << solid_angle_of(c);
    // The midpoint rule's error is largest for the area pdf around the point (d^3 / h).
    EXPECT_NEAR(integral, 1.0, 5e-3) << "the pdf's integral over the triangle";
}

TEST(SphericalLight, SolidAnglesOfTheCasesSpanBothStrategies) {
    EXPECT_NEAR(static_cast<double>(LightSampler::kTanHalfMinSolidAngle), std::tan(0.5 * kMinOmega), 1e-7 * kMinOmega);
    EXPECT_GT(solid_angle_of(kLargeNear), 1.0);
    EXPECT_LT(solid_angle_of(kSmallFar), kMinOmega);
    EXPECT_GT(solid_angle_of(kSmallEquidistant), kMinOmega);
    EXPECT_LT(solid_angle_of(kSmallEquidistant), 3 * kMinOmega);
    EXPECT_GT(solid_angle_of(kAroundThePoint), kMaxOmega);
    const double ratio2 = static_cast<double>(LightSampler::kMinSphericalDistanceRatio2);
    EXPECT_GT(distance_ratio2_of(kJustUneven), ratio2);
    EXPECT_LT(distance_ratio2_of(kJustUneven), 1.1 * ratio2);
    const std::pair<const Case*, bool> strategies[] = {{&kLargeNear, true},         {&kSmallFar, false},
                                                       {&kSmallEquidistant, false}, {&kJustUneven, true},
                                                       {&kGrazing, true},           {&kVeryThin, false},
                                                       {&kAroundThePoint, false}};
    for (const auto& [c, by_solid_angle] : strategies) {
        const Scene s = triangle_light(c->v0, c->v1, c->v2);
        EXPECT_EQ(LightSampler(s).samples_by_solid_angle(0, c->p), by_solid_angle)
            << "solid angle " << solid_angle_of(*c) << " distance ratio^2 " << distance_ratio2_of(*c);
    }
}

TEST(SphericalLight, StrategyFollowsTheSolidAngleAndTheDistanceRatio) {
    // By solid angle exactly where the triangle subtends between the two bounds and its
    // farthest vertex is more than kMinSphericalDistanceRatio times as far as the nearest
    // point among vertices and centroid (checked in double, away from the boundaries).
    const Vec3f v0{-1, -0.5f, 0}, v1{1.5f, -0.7f, 0.2f}, v2{0.1f, 1.2f, -0.1f};
    const Scene s = triangle_light(v0, v1, v2);
    const LightSampler lights(s);
    std::mt19937 rng(32);
    std::uniform_real_distribution<float> sym(-1.0f, 1.0f);
    const double ratio2 = static_cast<double>(LightSampler::kMinSphericalDistanceRatio2);
    int spherical = 0, by_area = 0;
    for (int i = 0; i < 20000; ++i) {
        const float distance = std::pow(10.0f, sym(rng) * 2.0f);
        const Vec3f p = distance * normalize(Vec3f{sym(rng), sym(rng), sym(rng)});
        const Case c{v0, v1, v2, p, {0, 0, 1}};
        const double omega = solid_angle_of(c), r2 = distance_ratio2_of(c);
        const bool near_boundary = std::abs(omega / kMinOmega - 1) < 0.01 || std::abs(omega / kMaxOmega - 1) < 0.01 ||
                                   std::abs(r2 / ratio2 - 1) < 0.01;
        if (near_boundary) continue;
        const bool expected = omega >= kMinOmega && omega <= kMaxOmega && r2 > ratio2;
        ASSERT_EQ(lights.samples_by_solid_angle(0, p), expected) << i << " omega " << omega << " ratio^2 " << r2;
        ++(expected ? spherical : by_area);
    }
    EXPECT_GT(spherical, 1000);
    EXPECT_GT(by_area, 1000);
}

TEST(SphericalLight, LargeNearSamplesFollowThePdf) { expect_follows_pdf(kLargeNear, 1); }
TEST(SphericalLight, LargeNearTiltedReceiverSamplesFollowThePdf) { expect_follows_pdf(kLargeNearTilted, 2); }
TEST(SphericalLight, WithoutAReceiverNormalSamplesFollowThePdf) { expect_follows_pdf(kLargeNearNoNormal, 3); }
TEST(SphericalLight, SmallFarSamplesFollowThePdf) { expect_follows_pdf(kSmallFar, 4); }
TEST(SphericalLight, SmallEquidistantSamplesFollowThePdf) { expect_follows_pdf(kSmallEquidistant, 5); }
TEST(SphericalLight, JustUnevenSamplesFollowThePdf) { expect_follows_pdf(kJustUneven, 9); }
TEST(SphericalLight, GrazingSamplesFollowThePdf) { expect_follows_pdf(kGrazing, 6); }
TEST(SphericalLight, VeryThinSamplesFollowThePdf) { expect_follows_pdf(kVeryThin, 7); }
TEST(SphericalLight, AroundThePointSamplesFollowThePdf) { expect_follows_pdf(kAroundThePoint, 8); }

TEST(SphericalLight, LargeNearLightIsSampledBySolidAngle) {
    // Without a receiver normal the pdf is 1 / solid angle at every sample (by area it would
    // follow d^2 / cos, which varies 3.5x over this triangle); with the normal, the
    // irradiance estimate cos / pdf has a relative variance under 0.1 (by area: 0.9).
    const Scene s = triangle_light(kLargeNear.v0, kLargeNear.v1, kLargeNear.v2);
    const LightSampler lights(s);
    const double omega = solid_angle_of(kLargeNear);
    std::mt19937 rng(40);
    std::uniform_real_distribution<float> u(0.0f, 1.0f);
    double sum = 0, sum2 = 0;
    const int n = 100000;
    for (int i = 0; i < n; ++i) {
        LightSample ls;
        ASSERT_TRUE(lights.sample(kLargeNear.p, {0, 0, 0}, {u(rng), u(rng)}, {u(rng), u(rng)}, ls));
        ASSERT_NEAR(static_cast<double>(ls.pdf) * omega, 1.0, 1e-5) << i;
        ASSERT_TRUE(lights.sample(kLargeNear.p, kLargeNear.n, {u(rng), u(rng)}, {u(rng), u(rng)}, ls));
        const double e = static_cast<double>(std::max(0.0f, dot(kLargeNear.n, ls.wi)) / ls.pdf);
        sum += e;
        sum2 += e * e;
    }
    const double mean = sum / n;
    EXPECT_LT((sum2 / n - mean * mean) / (mean * mean), 0.1);
}

TEST(SphericalLight, ChiSquareDetectsAPdfFivePercentWrong) {
    const Case cases[] = {kLargeNear, kLargeNearTilted, kSmallFar, kSmallEquidistant, kJustUneven,
                          kGrazing,   kVeryThin,        kAroundThePoint};
    unsigned seed = 20;
    for (const Case& c : cases) {
        const test::ChiSquareResult r = triangle_chi_square(c, seed++, wrong_shape);
        EXPECT_LT(r.p_value, test::kChiSquareSignificance)
            << "chi2 " << r.statistic << " dof " << r.dof << " solid angle " << solid_angle_of(c);
    }
}

TEST(SphericalLight, PdfTriangleReturnsThePdfOfEverySample) {
    // Reference points from far (area sampling) to near (solid angle) to on top of the
    // triangle (area again), random normals: pdf_triangle() at the sampled point is the
    // pdf sample() reported.
    const Vec3f v0{-1, -0.5f, 0}, v1{1.5f, -0.7f, 0.2f}, v2{0.1f, 1.2f, -0.1f};
    const Scene s = triangle_light(v0, v1, v2);
    const LightSampler lights(s);
    std::mt19937 rng(30);
    std::uniform_real_distribution<float> u(0.0f, 1.0f), sym(-1.0f, 1.0f);
    int spherical = 0, by_area = 0;
    for (int i = 0; i < 20000; ++i) {
        const float distance = std::pow(10.0f, sym(rng) * 2.5f);  // 3e-3 .. 300
        const Vec3f p = distance * normalize(Vec3f{sym(rng), sym(rng), sym(rng)}) + Vec3f{0.1f, 0.1f, 0.0f};
        const Vec3f n = i % 4 == 0 ? Vec3f{0, 0, 0} : normalize(Vec3f{sym(rng), sym(rng), sym(rng)});
        LightSample ls;
        if (!lights.sample(p, n, {u(rng), u(rng)}, {u(rng), u(rng)}, ls)) continue;
        const Vec3f a = normalize(v0 - p), b = normalize(v1 - p), c = normalize(v2 - p);
        const float omega = spherical_triangle_solid_angle(a, b, c);
        const bool by_solid_angle = lights.samples_by_solid_angle(0, p);
        const float pdf = lights.pdf_triangle(0, p, n, ls.point, ls.point_normal);
        if (by_solid_angle) {
            // sample() reports the warp's density at the u it drew; pdf_triangle() inverts
            // the map at the point: the same to float rounding (a strategy mismatch, area
            // against solid angle, differs by percents to factors). 1e-3: near the upper
            // bound of 6.22 sr the inversion loses digits, and clang's build rounded one
            // point of 6.16 sr to 2.3e-4 where GCC's stays under 2e-4.
            ASSERT_NEAR(pdf, ls.pdf, 1e-3f * ls.pdf) << i << " solid angle " << omega;
            ++spherical;
        } else {
            ASSERT_EQ(pdf, ls.pdf) << i;  // the same operations on the same bits
            ++by_area;
        }
    }
    EXPECT_GT(spherical, 1000);
    EXPECT_GT(by_area, 1000);
}

TEST(SphericalLight, FloatMapAgreesWithDoubleAtTheThreshold) {
    // At the smallest solid angle sampled spherically, the float map's directions stay
    // within 1e-4 of the triangle's angular size (sqrt of its solid angle) of the double
    // map's for the same u, with the reference point and vertices a few units from the
    // origin as in a scene (the float directions to the vertices carry their rounding).
    std::mt19937 rng(31);
    std::uniform_real_distribution<double> u(0.0, 1.0), sym(-1.0, 1.0);
    double worst = 0;
    for (int i = 0; i < 2000; ++i) {
        const Vec3d p{4 * sym(rng), 4 * sym(rng), 4 * sym(rng)};
        const Vec3d axis = normalize(Vec3d{sym(rng), sym(rng), sym(rng)});
        const double distance = 1 + 9 * u(rng);
        const double size = distance * std::sqrt(2 * kMinOmega) * (1 + u(rng));
        Vec3f v[3];
        for (Vec3f& x : v) x = to_f(p + distance * axis + size * Vec3d{sym(rng), sym(rng), sym(rng)});
        const Vec3f pf = to_f(p);
        const Vec3f af = normalize(v[0] - pf), bf = normalize(v[1] - pf), cf = normalize(v[2] - pf);
        const Vec3d ad = normalize(to_d(v[0]) - to_d(pf)), bd = normalize(to_d(v[1]) - to_d(pf)),
                    cd = normalize(to_d(v[2]) - to_d(pf));
        const double omega = spherical_triangle_solid_angle(ad, bd, cd);
        if (omega < kMinOmega) continue;
        const float omega_f = spherical_triangle_solid_angle(af, bf, cf);
        for (int k = 0; k < 8; ++k) {
            const float ux = static_cast<float>(u(rng)), uy = static_cast<float>(u(rng));
            const Vec3f wf = sample_spherical_triangle(af, bf, cf, omega_f, SphericalUv<float>{ux, uy});
            const Vec3d wd = sample_spherical_triangle(ad, bd, cd, omega, SphericalUv<double>{static_cast<double>(ux), static_cast<double>(uy)});
            worst = std::max(worst, length(to_d(wf) - wd) / std::sqrt(omega));
        }
    }
    EXPECT_LT(worst, 1e-4);
}

}  // namespace spherical_light_test
}  // namespace tripla
