// Instancing (scene/instances.h, render/accel.h): the loader's rule, the two-level BVH
// against the flattened one on the same rays, and whole renders of scenes/instanced.gltf
// with and without instancing.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <random>
#include <string>

#include "../scene/gltf_test_util.h"
#include "geom/records.h"
#include "render/accel.h"
#include "render/render.h"
#include "small_render.h"
#include "render/render_plan.h"
#include "render/surface.h"
#include "scene/gltf_load.h"
#include "scene/scene_summary.h"

namespace tripla {
namespace {

const std::string kScenes = TRIPLA_SOURCE_DIR "/scenes/";

LoadOptions with(Instancing i) {
    LoadOptions o;
    o.instancing = i;
    return o;
}

const Scene& instanced_scene(Instancing i) {
    static const Scene flat = load_gltf(kScenes + "instanced.gltf", with(Instancing::flatten));
    static const Scene inst = load_gltf(kScenes + "instanced.gltf", with(Instancing::automatic));
    return i == Instancing::flatten ? flat : inst;
}

TEST(LoadGltfInstancing, FlattenIsTheLoadersDefault) {
    test::TestGltf g;
    const int m = g.mesh_of(test::kSquare, {0, 1, 2, 0, 2, 3});
    g.root({{"mesh", m}, {"translation", {10, 0, 0}}});
    g.root({{"mesh", m}, {"translation", {20, 0, 0}}});
    const Scene s = g.load();
    EXPECT_TRUE(s.instances.empty());
    EXPECT_EQ(s.triangles.size(), 4u);
    EXPECT_EQ(s.drawn_triangle_count, 4u);
}

TEST(LoadGltfInstancing, MeshOfTwoNodesIsStoredOnceInObjectSpace) {
    test::TestGltf g;
    const int shared = g.mesh_of(test::kSquare, {0, 1, 2, 0, 2, 3});
    const int single = g.mesh_of(test::kSquare, {0, 1, 2});
    g.root({{"mesh", shared}, {"translation", {10, 0, 0}}});
    g.root({{"mesh", single}, {"translation", {0, 0, 5}}});
    g.root({{"mesh", shared}, {"translation", {20, 0, 0}}, {"scale", {-2, 1, 1}}});
    const Scene s = g.load(with(Instancing::automatic));
    ASSERT_EQ(s.prototypes.size(), 1u);
    ASSERT_EQ(s.instances.size(), 2u);
    // The single-use mesh is flattened first; the prototype follows in object space.
    EXPECT_EQ(world_triangle_count(s), 1u);
    ASSERT_EQ(s.triangles.size(), 3u);
    EXPECT_EQ(s.triangles[0].v0, (Vec3f{0, 0, 5}));
    EXPECT_EQ(s.prototypes[0].first_triangle, 1u);
    EXPECT_EQ(s.prototypes[0].triangle_count, 2u);
    EXPECT_EQ(s.triangles[1].v0, (Vec3f{0, 0, 0}));
    EXPECT_EQ(s.drawn_triangle_count, 5u);
    // The flattened triangle keeps the RAYS.md primID it has when everything is flattened
    // (the first node's two triangles come before it in the walk).
    EXPECT_EQ(s.raysmd_prim_id[0], 2u);
    EXPECT_EQ(s.raysmd_prim_id[1], kNoRaysPrimId);
    EXPECT_EQ(s.instances[1].world_from_object.m[0][0], -2.0f);
    EXPECT_EQ(s.instances[1].object_from_world.m[0][0], -0.5f);
    EXPECT_EQ(s.instances[1].object_from_world.m[0][3], 10.0f);
    // World bounds as the flattened copies': x up to 20 (the mirrored copy spans 18..20).
    EXPECT_EQ(s.bounds, Bounds3f({0, 0, 0}, {20, 1, 5}));
}

TEST(LoadGltfInstancing, SingularNodeTransformIsFlattened) {
    test::TestGltf g;
    const int m = g.mesh_of(test::kSquare, {0, 1, 2, 0, 2, 3});
    g.root({{"mesh", m}});
    g.root({{"mesh", m}, {"scale", {0, 1, 1}}});
    const Scene s = g.load(with(Instancing::automatic));
    ASSERT_EQ(s.instances.size(), 1u);
    EXPECT_EQ(world_triangle_count(s), 2u);  // the zero-scale copy, degenerate
    EXPECT_EQ(s.degenerate_triangles, 2u);
}

// A scene without shared meshes loads exactly as flattened: the rule costs nothing.
TEST(LoadGltfInstancing, OneNodePerMeshLoadsAsFlattened) {
    for (const char* name : {"cornell-box.gltf", "materials.gltf"}) {
        LoadOptions o = with(Instancing::flatten);
        o.load_textures = false;  // geometry only
        const Scene a = load_gltf(kScenes + name, o);
        o.instancing = Instancing::automatic;
        const Scene b = load_gltf(kScenes + name, o);
        EXPECT_TRUE(b.instances.empty()) << name;
        ASSERT_EQ(a.triangles.size(), b.triangles.size()) << name;
        for (std::size_t t = 0; t < a.triangles.size(); ++t) {
            EXPECT_EQ(a.triangles[t].v0, b.triangles[t].v0);
            EXPECT_EQ(a.triangles[t].v2, b.triangles[t].v2);
        }
        EXPECT_EQ(a.raysmd_prim_id, b.raysmd_prim_id) << name;
        EXPECT_EQ(a.emissive_triangles, b.emissive_triangles) << name;
        EXPECT_EQ(a.bounds, b.bounds) << name;
    }
}

TEST(LoadGltfInstancing, InstancedSceneFollowsTheRule) {
    const Scene& flat = instanced_scene(Instancing::flatten);
    const Scene& s = instanced_scene(Instancing::automatic);
    // The sphere (6 nodes) and the block (4 nodes); the lamp (2 nodes) emits: flattened.
    ASSERT_EQ(s.prototypes.size(), 2u);
    EXPECT_EQ(s.instances.size(), 10u);
    EXPECT_EQ(s.emissive_triangles, flat.emissive_triangles);
    EXPECT_EQ(s.emissive_triangles.size(), 4u);
    EXPECT_EQ(s.drawn_triangle_count, flat.triangles.size());
    EXPECT_LT(s.triangles.size(), flat.triangles.size() / 4);
    // Flattened triangles keep their primIDs and vertices.
    for (std::uint32_t t = 0; t < world_triangle_count(s); ++t) {
        const std::uint32_t id = s.raysmd_prim_id[t];
        ASSERT_LT(id, flat.triangles.size());
        EXPECT_EQ(flat.raysmd_prim_id[id], id);
        EXPECT_EQ(s.triangles[t].v0, flat.triangles[id].v0);
        EXPECT_EQ(s.triangles[t].v1, flat.triangles[id].v1);
    }
    // The instances' bounds hold the flattened bounds (boxes of transformed boxes).
    for (int a = 0; a < 3; ++a) {
        EXPECT_LE(s.bounds.lo[a], flat.bounds.lo[a]);
        EXPECT_GE(s.bounds.hi[a], flat.bounds.hi[a]);
    }
}

// The two-level BVH finds what the flattened one finds: rays from around the scene aimed at
// interior points of the flattened triangles, closest and any hit, for each shipped record.
// Where both hit, the hit point, normals, uv and material agree (shading correctness).
template <PackedRecord R>
void expect_same_hits_as_flattened() {
    const Scene& flat = instanced_scene(Instancing::flatten);
    const Scene& inst = instanced_scene(Instancing::automatic);
    const Accel<R> a(flat);
    const Accel<R> b(inst);
    EXPECT_EQ(b.report().instances, 10u);
    std::mt19937 rng(1);
    std::uniform_real_distribution<float> u01(0.0f, 1.0f);
    const Vec3f lo = flat.bounds.lo, hi = flat.bounds.hi;
    int hits = 0, disagree = 0, mirrored_hits = 0;
    const int trials = 4000;
    for (int trial = 0; trial < trials; ++trial) {
        const Triangle& t =
            flat.triangles[static_cast<std::size_t>(trial) * 7919 % flat.triangles.size()];
        const float b1 = 0.1f + 0.4f * u01(rng), b2 = 0.1f + 0.4f * u01(rng);
        const Vec3f target = (1.0f - b1 - b2) * t.v0 + b1 * t.v1 + b2 * t.v2;
        const Vec3f o{lo.x + (hi.x - lo.x) * (1.5f * u01(rng) - 0.25f),
                      lo.y + (hi.y - lo.y) * 1.2f * u01(rng), hi.z + 1.0f + 2.0f * u01(rng)};
        const Ray ray{o, 0.0f, target - o, INFINITY};
        TraceHit ha, hb;
        std::uint32_t ta = 0, tb = 0, ia = 0, ib = 0;
        const bool fa = a.closest(ray, ha, ta, ia);
        const bool fb = b.closest(ray, hb, tb, ib);
        EXPECT_EQ(ia, kNoInstance);
        EXPECT_EQ(a.occluded(ray), fa);
        EXPECT_EQ(b.occluded(ray), fb);
        if (fa != fb) {
            ++disagree;
            continue;
        }
        if (!fa) continue;
        ++hits;
        const SurfaceHit sa = make_surface_hit(flat, ta, ia, ha.beta, ha.gamma);
        const SurfaceHit sb = make_surface_hit(inst, tb, ib, hb.beta, hb.gamma);
        const float scale = max_component(abs(sa.point.p)) + 1.0f;
        if (length(sa.point.p - sb.point.p) > 1e-4f * scale) {
            // A different triangle at a nearly equal distance (an edge); counted, bounded below.
            ++disagree;
            continue;
        }
        // The two geometries round differently (world vertices rounded once from double vs
        // object vertices and a float ray transform): up to ~2e-5 relative at grazing hits.
        EXPECT_NEAR(ha.t, hb.t, 1e-4f * ha.t) << trial;
        EXPECT_GT(dot(sa.ng, sb.ng), 0.9999f) << trial;
        EXPECT_GT(dot(sa.ns, sb.ns), 0.999f) << trial;
        EXPECT_EQ(sa.material,
                  &flat.materials[static_cast<std::size_t>(sb.material - inst.materials.data())]);
        EXPECT_NEAR(sa.uv.u, sb.uv.u, 1e-4f);
        EXPECT_NEAR(sa.uv.v, sb.uv.v, 1e-4f);
        if (ib != kNoInstance && determinant3(inst.instances[ib].world_from_object) < 0)
            ++mirrored_hits;
    }
    // Edges and grazing angles only: under 0.5 % of the rays.
    EXPECT_LE(disagree, trials / 200);
    EXPECT_GE(hits, trials * 9 / 10);
    EXPECT_GE(mirrored_hits, 50);  // the mirrored sphere and block were really tested
}

TEST(InstancedAccel, FindsTheFlattenedHitsWithTheSameShading) {
    ShippedRecords::for_each([]<class R>() {
        SCOPED_TRACE(std::string(R::name()));
        expect_same_hits_as_flattened<R>();
    });
}

// Exact ties across levels: three instances of one square at the same place, and in the
// second scene the same square once more as a flattened mesh. Integer translations make
// the object rays exact, so every level hits at the same t bit for bit. The tie goes to
// the flattened triangles, else to the lowest instance id, whatever order the top level
// enters the instances in (render/accel.h).
TEST(InstancedAccel, ExactTiesGoToTheFlattenedTrianglesThenTheLowestInstance) {
    for (const bool with_flattened : {false, true}) {
        test::TestGltf g;
        const int shared = g.mesh_of(test::kSquare, {0, 1, 2, 0, 2, 3});
        for (int i = 0; i < 3; ++i) g.root({{"mesh", shared}, {"translation", {2, 3, 0}}});
        if (with_flattened) g.root({{"mesh", g.mesh_of(test::kSquare, {0, 1, 2, 0, 2, 3})}, {"translation", {2, 3, 0}}});
        const Scene s = g.load(with(Instancing::automatic));
        ASSERT_EQ(s.instances.size(), 3u);
        ASSERT_EQ(world_triangle_count(s), with_flattened ? 2u : 0u);
        ShippedRecords::for_each([&]<class R>() {
            SCOPED_TRACE(std::string(R::name()) + (with_flattened ? " with the flattened copy" : ""));
            const Accel<R> accel(s);
            int hits = 0;
            for (int i = 1; i < 8; ++i)
                for (int j = 1; j < 8; ++j) {
                    const Vec3f o{2.0f + 0.125f * static_cast<float>(i), 3.0f + 0.125f * static_cast<float>(j), 4.0f};
                    for (const Vec3f d : {Vec3f{0, 0, -1}, Vec3f{0.0625f, -0.125f, -1}}) {
                        TraceHit hit;
                        std::uint32_t triangle = 0, instance = 0;
                        if (!accel.closest(Ray{o, 0.0f, d, INFINITY}, hit, triangle, instance)) continue;
                        ++hits;
                        EXPECT_EQ(instance, with_flattened ? kNoInstance : 0u) << i << " " << j;
                    }
                }
            EXPECT_GT(hits, 60);  // of 98 rays (some tilted ones pass the square)
        });
    }
}

// The loader's budget and plan_render's estimate count each prototype once plus a small
// record per instance (copied, 100k triangles x 5,000 nodes would be estimated, and held, as
// 5.2 GB).
TEST(InstancedMemory, EstimatesCountUniqueTrianglesAndInstances) {
    test::TestGltf g;
    std::vector<float> xyz;
    std::vector<std::uint16_t> idx;
    // A strip of 2,000 triangles, drawn by 200 nodes.
    for (int i = 0; i <= 1000; ++i) {
        xyz.insert(xyz.end(), {static_cast<float>(i), 0.0f, 0.0f, static_cast<float>(i), 1.0f, 0.0f});
        if (i < 1000) {
            const auto v = static_cast<std::uint16_t>(2 * i);
            idx.insert(idx.end(), {v, static_cast<std::uint16_t>(v + 2), static_cast<std::uint16_t>(v + 1),
                                   static_cast<std::uint16_t>(v + 1), static_cast<std::uint16_t>(v + 2),
                                   static_cast<std::uint16_t>(v + 3)});
        }
    }
    const int m = g.mesh_of(xyz, idx);
    for (int i = 0; i < 200; ++i) g.root({{"mesh", m}, {"translation", {0, 2 * i, 0}}});
    const Scene flat = g.load(with(Instancing::flatten));
    const Scene inst = g.load(with(Instancing::automatic));
    ASSERT_EQ(flat.triangles.size(), 400000u);
    ASSERT_EQ(inst.triangles.size(), 2000u);
    ASSERT_EQ(inst.instances.size(), 200u);
    // The load's peak: one copy's worth plus the instance records (and the file itself).
    const Scene one = [&] {
        test::TestGltf g1;
        g1.root({{"mesh", g1.mesh_of(xyz, idx)}});
        return g1.load();
    }();
    EXPECT_LT(inst.estimated_bytes, 2 * one.estimated_bytes + 200 * 400);
    EXPECT_LT(inst.estimated_bytes * 50, flat.estimated_bytes);
    // Scene data: within 2x one copy's plus 100 bytes per instance (the instancing target).
    EXPECT_LE(scene_bytes(inst), 2 * scene_bytes(one) + 200 * 100);
    RenderOptions o;
    o.width = 32;
    o.height = 32;
    const RenderMemory a = plan_render(flat, o).memory, b = plan_render(inst, o).memory;
    // 200 copies against one copy and 200 instances.
    EXPECT_LT(b.accel * 50, a.accel);
    EXPECT_GT(b.accel * 250, a.accel);
}

RenderOptions small(std::uint32_t spp, std::uint32_t threads) {
    return test::small_render(64, 48, spp, threads, 3);
}

double mean(const std::vector<float>& v) {
    double s = 0;
    for (const float x : v) s += static_cast<double>(x);
    return s / static_cast<double>(v.size());
}

// A scene without shared meshes renders bit for bit as before, whatever the option says.
TEST(InstancedRender, SceneWithoutSharedMeshesIsBitIdentical) {
    const Scene a = load_gltf(kScenes + "cornell-box.gltf", with(Instancing::flatten));
    const Scene b = load_gltf(kScenes + "cornell-box.gltf", with(Instancing::automatic));
    const RenderResult ra = render(a, small(4, 2));
    const RenderResult rb = render(b, small(4, 2));
    EXPECT_TRUE(ra.rgb == rb.rgb);
    EXPECT_EQ(ra.stats.bytes_per_tri, rb.stats.bytes_per_tri);
}

// scenes/instanced.gltf with and without instancing: the same sampler draws, so the images
// differ only where float rounding of the two geometries sends a path elsewhere (a ray
// transformed into an instance vs. world-space copies of its triangles).
TEST(InstancedRender, MatchesTheFlattenedRender) {
    const RenderResult flat = render(instanced_scene(Instancing::flatten), small(16, 2));
    const RenderResult inst = render(instanced_scene(Instancing::automatic), small(16, 2));
    ASSERT_EQ(flat.rgb.size(), inst.rgb.size());
    const double ratio = mean(inst.rgb) / mean(flat.rgb);
    EXPECT_NEAR(ratio, 1.0, 0.005);
    std::size_t same = 0, pixels = flat.rgb.size() / 3;
    double sq = 0, ref = 0;
    for (std::size_t i = 0; i < flat.rgb.size(); ++i) {
        const double d = static_cast<double>(inst.rgb[i]) - static_cast<double>(flat.rgb[i]);
        sq += d * d;
        ref += static_cast<double>(flat.rgb[i]) * static_cast<double>(flat.rgb[i]);
    }
    for (std::size_t p = 0; p < pixels; ++p)
        if (flat.rgb[3 * p] == inst.rgb[3 * p] && flat.rgb[3 * p + 1] == inst.rgb[3 * p + 1] &&
            flat.rgb[3 * p + 2] == inst.rgb[3 * p + 2])
            ++same;
    EXPECT_LT(sq / ref, 1e-3);
    // Most pixels see no path change at all.
    EXPECT_GT(same, pixels / 2);
    EXPECT_GT(mean(flat.rgb), 0.01);
}

TEST(InstancedRender, SameImageForAnyThreadCount) {
    const Scene& s = instanced_scene(Instancing::automatic);
    const RenderResult one = render(s, small(4, 1));
    const RenderResult two = render(s, small(4, 2));
    EXPECT_TRUE(one.rgb == two.rgb);
}

}  // namespace
}  // namespace tripla
