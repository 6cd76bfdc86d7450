// render/surface_lanes.h: every lane's hit point, error bound, normals, wo, shading frame
// and wo in it equal to make_surface_hit and make_shading_frame's (bit for bit; a NaN
// equal to a NaN), over front and back faces, degenerate triangles, unusable shading
// normals, and idle lanes.
#include "render/surface_lanes.h"
#include "render/roulette_lanes.h"

#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <cstdint>
#include <random>
#include <vector>

#include "math/frame.h"
#include "render/shading_tables.h"
#include "render/surface.h"

namespace tripla {
namespace {

bool same_lane_value(float a, float b) {
    return std::bit_cast<std::uint32_t>(a) == std::bit_cast<std::uint32_t>(b) || (std::isnan(a) && std::isnan(b));
}

// Triangles of every kind a hit can name, with vertex normals that are unit, zero, flipped
// against the winding, non-finite, or not unit (a scene's contract is unit or zero: the
// others check the lanes follow the scalar tests anyway).
Scene surface_lanes_scene(std::mt19937& rng) {
    Scene scene;
    std::uniform_real_distribution<float> coord(-4.0f, 4.0f), unit(-1.0f, 1.0f);
    scene.materials.push_back(Material{});
    const auto add = [&](Vec3f a, Vec3f b, Vec3f c, Vec3f na, Vec3f nb, Vec3f nc) {
        const auto v = static_cast<std::uint32_t>(scene.vertex_normal.size());
        scene.triangles.push_back({a, b, c});
        scene.triangle_vertices.push_back({v, v + 1, v + 2});
        scene.vertex_normal.insert(scene.vertex_normal.end(), {na, nb, nc});
        scene.triangle_material.push_back(0);
    };
    const auto point = [&] { return Vec3f{coord(rng), coord(rng), coord(rng)}; };
    const auto direction = [&] { return normalize(Vec3f{unit(rng), unit(rng), unit(rng)}); };
    for (int i = 0; i < 200; ++i) {
        const Vec3f a = point(), b = point(), c = point();
        const Vec3f n = normalize(cross(b - a, c - a));
        switch (i % 8) {
            case 0: add(a, b, c, n, n, n); break;                            // flat
            case 1: add(a, b, c, direction(), direction(), direction()); break;  // smooth, any way
            case 2: add(a, b, c, -n, -n, -n); break;                         // normals against the winding
            case 3: add(a, b, c, {}, {}, {}); break;                         // no shading normal
            case 4: add(a, a, a, {}, {}, {}); break;                         // a point: ng is NaN
            case 5: add(a, b, a + 2.0f * (b - a), n, n, n); break;           // collinear
            case 6: add(a, b, c, {INFINITY, 0, 0}, n, n); break;             // non-finite normal
            default: add(a, b, c, 0.3f * n, direction(), n); break;          // not unit
        }
    }
    return scene;
}

TEST(SurfaceLanes, GeometryAndFrameEqualTheScalarFunctionsInEveryLane) {
    std::mt19937 rng(21);
    const Scene scene = surface_lanes_scene(rng);
    const std::vector<TriangleNormals> normals = triangle_normal_table(scene);
    std::uniform_int_distribution<std::uint32_t> pick(0, static_cast<std::uint32_t>(scene.triangles.size() - 1));
    std::uniform_real_distribution<float> unit(0.0f, 1.0f), signed_unit(-1.0f, 1.0f), scale(0.01f, 100.0f);
    int fallbacks = 0, back_faces = 0, checked = 0;
    for (int round = 0; round < 3000; ++round) {
        std::uint32_t triangle[8];
        alignas(32) float beta[8], gamma[8];
        Vec3Lanes d;
        // Idle lanes get triangle numbers past the end: the function must not read them.
        const unsigned mask = round % 5 == 0 ? static_cast<unsigned>(rng() & 0xffu) : 0xffu;
        for (int l = 0; l < 8; ++l) {
            triangle[l] = (mask >> l & 1u) ? pick(rng) : 0xfffffff0u;
            float b = unit(rng), g = unit(rng);
            if (b + g > 1.0f) b = 1.0f - b, g = 1.0f - g;
            if (round % 7 == 0) b = l % 2 ? 0.0f : 1.0f, g = 0.0f;  // on a vertex
            beta[l] = b;
            gamma[l] = g;
            const float s = scale(rng);
            d.x[l] = s * signed_unit(rng), d.y[l] = s * signed_unit(rng), d.z[l] = s * signed_unit(rng);
        }
        SurfaceGeometryLanes geo;
        surface_geometry_x8(scene, normals.data(), triangle, beta, gamma, mask, geo);
        Vec3Lanes wo, wo_local;
        ShadingFrameLanes frame;
        outgoing_x8(d, wo);
        shading_frame_x8(geo.ns, geo.ng, wo, frame, wo_local);
        Vec3Lanes wi_local, wi;
        for (int l = 0; l < 8; ++l)
            wi_local.x[l] = signed_unit(rng), wi_local.y[l] = signed_unit(rng), wi_local.z[l] = unit(rng);
        frame_to_world_x8(frame, wi_local, wi);
        const unsigned above = reflects_above_geometry_x8(frame, wi);
        for (int l = 0; l < 8; ++l) {
            if (!(mask >> l & 1u)) continue;
            const SurfaceHit sh = make_surface_hit(scene, triangle[l], beta[l], gamma[l], normals[triangle[l]]);
            const Vec3f w = -normalize(Vec3f{d.x[l], d.y[l], d.z[l]});
            const ShadingFrame sf = make_shading_frame(sh.ns, sh.ng, w);
            const Vec3f wl = sf.frame.to_local(w);
            const auto expect3 = [&](const Vec3Lanes& rows, Vec3f v, const char* what) {
                ASSERT_TRUE(same_lane_value(rows.x[l], v.x) && same_lane_value(rows.y[l], v.y) && same_lane_value(rows.z[l], v.z))
                    << what << " lane " << l << " triangle " << triangle[l] << ": (" << rows.x[l] << ", " << rows.y[l]
                    << ", " << rows.z[l] << ") vs (" << v.x << ", " << v.y << ", " << v.z << ")";
            };
            ASSERT_NO_FATAL_FAILURE(expect3(geo.p, sh.point.p, "point"));
            ASSERT_NO_FATAL_FAILURE(expect3(geo.error, sh.point.error, "error"));
            ASSERT_NO_FATAL_FAILURE(expect3(geo.ng, sh.ng, "ng"));
            ASSERT_NO_FATAL_FAILURE(expect3(geo.spawn_n, sh.spawn_normal, "spawn normal"));
            ASSERT_NO_FATAL_FAILURE(expect3(geo.ns, sh.ns, "ns"));
            ASSERT_NO_FATAL_FAILURE(expect3(wo, w, "wo"));
            ASSERT_NO_FATAL_FAILURE(expect3(frame.x, sf.frame.x, "frame x"));
            ASSERT_NO_FATAL_FAILURE(expect3(frame.y, sf.frame.y, "frame y"));
            ASSERT_NO_FATAL_FAILURE(expect3(frame.z, sf.frame.z, "frame z"));
            ASSERT_NO_FATAL_FAILURE(expect3(frame.ng, sf.ng, "frame ng"));
            ASSERT_NO_FATAL_FAILURE(expect3(wo_local, wl, "wo local"));
            ASSERT_EQ((frame.fallback >> l & 1u) != 0, sf.used_geometric_fallback) << "lane " << l;
            const Vec3f wi_world = sf.frame.to_world({wi_local.x[l], wi_local.y[l], wi_local.z[l]});
            ASSERT_NO_FATAL_FAILURE(expect3(wi, wi_world, "wi"));
            ASSERT_EQ((above >> l & 1u) != 0, reflects_above_geometry(sf, wi_world)) << "lane " << l;
            fallbacks += sf.used_geometric_fallback;
            back_faces += dot(sh.ng, w) < 0.0f;
            ++checked;
        }
    }
    // Every kind was seen.
    EXPECT_GT(fallbacks, checked / 10);
    EXPECT_GT(back_faces, checked / 3);
}

TEST(RouletteLanes, ThroughputAndSurvivalEqualThePerPathLoopsInEveryLane) {
    std::mt19937 rng(4);
    std::uniform_real_distribution<float> unit(0.0f, 1.0f), big(0.0f, 30.0f);
    const float special[] = {0.0f, -0.0f, 1.0f, 0.0025f, 0.05f * 0.05f, NAN, INFINITY, 1e-40f, 1e30f};
    for (int round = 0; round < 5000; ++round) {
        Vec3Lanes throughput, weight;
        alignas(32) float survive[8];
        Spectrum want_t[8];
        float want_survive[8];
        for (int l = 0; l < 8; ++l) {
            float* t[3] = {&throughput.x[l], &throughput.y[l], &throughput.z[l]};
            float* w[3] = {&weight.x[l], &weight.y[l], &weight.z[l]};
            for (int c = 0; c < 3; ++c) {
                *t[c] = round % 3 == 0 ? special[rng() % 9] : big(rng);
                *w[c] = round % 4 == 0 ? special[rng() % 9] : unit(rng);
            }
            Spectrum s{throughput.x[l], throughput.y[l], throughput.z[l]};
            s *= Spectrum{weight.x[l], weight.y[l], weight.z[l]};
            want_t[l] = s;
            want_survive[l] = russian_roulette_survival(s);
        }
        throughput_and_survival_x8(throughput, weight, survive);
        for (int l = 0; l < 8; ++l) {
            ASSERT_TRUE(same_lane_value(throughput.x[l], want_t[l].r) && same_lane_value(throughput.y[l], want_t[l].g) &&
                        same_lane_value(throughput.z[l], want_t[l].b))
                << "lane " << l;
            ASSERT_TRUE(same_lane_value(survive[l], want_survive[l])) << "lane " << l << ": " << survive[l] << " vs "
                                                            << want_survive[l];
        }
    }
}

}  // namespace
}  // namespace tripla
