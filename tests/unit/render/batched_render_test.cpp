// The batched integrator (render/batched_integrator.h) against the per-path loop
// (render/integrator.h), its oracle: whole renders of small scenes compared bit for bit,
// Lambertian ones and ones of the glTF BSDFs (metal, rough, specular, textured,
// clearcoat, sheen, glass with and without a volume), over thread counts, path depths (1,
// 2, 8: Russian roulette from the fourth vertex), with and without an environment, with
// AOVs, in passes (--time-limit) and in parts (--crop, --sample-range), with alpha
// cut-outs and normal maps; and the choice of integrator.
#include "render/render.h"
#include "../scene/gltf_test_util.h"
#include "small_render.h"
#include "test_sphere_scene.h"

#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <map>
#include <string>
#include <utility>

#include "geom/records.h"
#include "math/bounds.h"
#include "render/accel.h"
#include "render/bounce_trace.h"
#include "render/integrator_choice.h"
#include "scene/gltf_load.h"
#include "shading/bsdf_gltf.h"

namespace tripla {
namespace {

const Scene& batched_scene(const std::string& name) {
    static std::map<std::string, Scene> cache;
    auto it = cache.find(name);
    if (it == cache.end()) it = cache.emplace(name, load_gltf(std::string(TRIPLA_SOURCE_DIR "/scenes/") + name)).first;
    return it->second;
}

/// A scene file loaded with the given shading convention (`--shading`), once per test run.
const Scene& batched_scene(const std::string& name, ShadingConvention shading) {
    static std::map<std::pair<std::string, ShadingConvention>, Scene> cache;
    const auto key = std::make_pair(name, shading);
    auto it = cache.find(key);
    if (it == cache.end()) {
        LoadOptions options;
        options.shading = shading;
        it = cache.emplace(key, load_gltf(std::string(TRIPLA_SOURCE_DIR "/scenes/") + name, options)).first;
    }
    return it->second;
}

RenderResult render_by(const Scene& s, RenderOptions o, IntegratorKind kind) {
    o.integrator = kind;
    return render(s, o);
}

/// Counts the values of `a` and `b` (same size) whose bits differ.
std::size_t bits_differ(const std::vector<float>& a, const std::vector<float>& b) {
    EXPECT_EQ(a.size(), b.size());
    std::size_t n = 0;
    for (std::size_t i = 0; i < a.size() && i < b.size(); ++i)
        n += std::bit_cast<std::uint32_t>(a[i]) != std::bit_cast<std::uint32_t>(b[i]);
    return n;
}

/// Renders with both integrators and expects the same bits in every channel.
/// `bsdf`, unless empty: the BSDF class both renders must use (RenderStats::bsdf).
void expect_same_image(const Scene& s, const RenderOptions& o, const std::string& what,
                       const std::string& bsdf = {}) {
    const RenderResult path = render_by(s, o, IntegratorKind::path);
    const RenderResult batched = render_by(s, o, IntegratorKind::batched);
    ASSERT_EQ(path.stats.integrator, "path") << what;
    ASSERT_EQ(batched.stats.integrator, "batched") << what << ": " << batched.stats.integrator_reason;
    if (!bsdf.empty()) {
        ASSERT_EQ(path.stats.bsdf, bsdf) << what;
        ASSERT_EQ(batched.stats.bsdf, bsdf) << what;
    }
    std::size_t lit = 0;
    for (const float v : path.rgb) lit += v > 0.0f;
    EXPECT_GT(lit, path.rgb.size() / 4) << what << ": too dark a picture to compare";
    EXPECT_EQ(bits_differ(path.rgb, batched.rgb), 0u) << what;
    EXPECT_EQ(bits_differ(path.albedo, batched.albedo), 0u) << what;
    EXPECT_EQ(bits_differ(path.normal, batched.normal), 0u) << what;
    EXPECT_EQ(bits_differ(path.depth, batched.depth), 0u) << what;
    EXPECT_EQ(path.depth_hits, batched.depth_hits) << what;
    EXPECT_EQ(path.stats.camera_rays, batched.stats.camera_rays) << what;
    EXPECT_EQ(path.stats.bounce_rays, batched.stats.bounce_rays) << what;
    EXPECT_EQ(path.stats.shadow_rays, batched.stats.shadow_rays) << what;
}

TEST(BatchedRender, SameBitsAsThePerPathLoopOverDepthsThreadsAndEnvironment) {
    for (const char* name : {"cornell-box.gltf", "furnace.gltf"})
        for (const std::uint32_t threads : {1u, 2u})
            for (const std::uint32_t depth : {1u, 2u, 8u})
                for (const bool environment : {false, true}) {
                    RenderOptions o = test::small_render(16, 16, 4, threads, 3);
                    o.max_depth = depth;
                    if (environment) o.environment = {0.3f, 0.5f, 0.7f};
                    expect_same_image(batched_scene(name), o,
                                      std::string(name) + " threads " + std::to_string(threads) + " depth " +
                                          std::to_string(depth) + (environment ? " env" : ""));
                }
}

// Deep paths: the furnace's sphere sees only the emitter, so with --max-depth 8 most paths
// reach the fourth vertex, where Russian roulette draws its dimension.
TEST(BatchedRender, SameBitsWhereRussianRouletteEndsPaths) {
    RenderOptions shallow = test::small_render(16, 16, 4, 2, 5);
    shallow.max_depth = 3;  // roulette never runs: it starts at the fourth vertex
    RenderOptions deep = shallow;
    deep.max_depth = 8;
    const RenderResult at3 = render_by(batched_scene("cornell-box.gltf"), shallow, IntegratorKind::batched);
    const RenderResult at8 = render_by(batched_scene("cornell-box.gltf"), deep, IntegratorKind::batched);
    // Roulette ended some paths before depth 8: fewer bounces than 8 per camera ray.
    EXPECT_GT(at8.stats.bounce_rays, at3.stats.bounce_rays);
    EXPECT_LT(at8.stats.bounce_rays, 7 * at8.stats.camera_rays);
    expect_same_image(batched_scene("cornell-box.gltf"), deep, "cornell depth 8");
    RenderOptions deeper = deep;
    deeper.max_depth = 40;
    deeper.environment = {1, 1, 1};
    expect_same_image(batched_scene("furnace.gltf"), deeper, "furnace depth 40 in a white environment");
}

TEST(BatchedRender, SameBitsWithAovsPassesAndParts) {
    RenderOptions o = test::small_render(20, 12, 3, 2, 9);  // tiles cut by the image's edges
    o.aovs.albedo = o.aovs.normal = o.aovs.depth = true;
    expect_same_image(batched_scene("cornell-box.gltf"), o, "aovs");
    RenderOptions passes = o;
    passes.time_limit_s = 1e6;  // one pass per sample index, never stopped early
    expect_same_image(batched_scene("cornell-box.gltf"), passes, "passes");
    RenderOptions part = o;
    part.spp = 8;
    part.crop = PixelRegion{3, 2, 17, 11};
    part.sample_first = 2;
    part.sample_count = 5;
    expect_same_image(batched_scene("cornell-box.gltf"), part, "part");
}

/// Every material made Lambertian (metallic and specular 0): the batched integrator's
/// Lambertian shading body renders it.
Scene lambertian(Scene s) {
    for (Material& m : s.materials) m.metallic = m.specular = 0.0f;
    return s;
}

TEST(BatchedRender, InstancedSceneSameBits) {
    LoadOptions instanced;
    instanced.instancing = Instancing::automatic;
    const Scene s = lambertian(load_gltf(std::string(TRIPLA_SOURCE_DIR "/scenes/instanced.gltf"), instanced));
    ASSERT_FALSE(s.instances.empty());
    expect_same_image(s, test::small_render(16, 16, 2, 2, 1), "instanced");
}

// Base colour from a texture, resolved per hit (no constant parameters), in an environment.
TEST(BatchedRender, TexturedSceneSameBits) {
    Material m;
    m.base_color_texture = 0;
    Scene s = lambertian(test::sphere_scene(m, false, 8, 16));
    Texture checker;
    checker.width = checker.height = 4;
    for (int i = 0; i < 16; ++i)
        checker.texels.push_back(((i + i / 4) % 2) ? Rgba{0.9f, 0.2f, 0.1f, 1} : Rgba{0.1f, 0.6f, 0.8f, 1});
    s.textures.push_back(checker);
    RenderOptions o = test::small_render(16, 16, 4, 2, 2);
    o.environment = {1.0f, 0.9f, 0.8f};
    o.aovs.albedo = true;
    expect_same_image(s, o, "textured sphere");
}

// Delta lights: a point light inside the box (shadow rays end at the light's position, not
// at an offset surface point) and a directional light (shadow rays of infinite length), with
// the box's own area light: the three kinds of shadow ray in the same lane groups.
TEST(BatchedRender, PunctualLightsSameBits) {
    const Scene& box_only = batched_scene("cornell-box.gltf");
    Bounds3f box;
    for (const Triangle& t : box_only.triangles) box = expand(expand(expand(box, t.v0), t.v1), t.v2);
    const Vec3f centre = 0.5f * (box.lo + box.hi);
    PunctualLight point;
    point.type = PunctualLight::Type::point;
    point.position = {static_cast<double>(centre.x), static_cast<double>(centre.y), static_cast<double>(centre.z)};
    point.intensity = 0.5f;
    // Travelling into the box through its open front (the camera looks down +z at it).
    PunctualLight sun;
    sun.type = PunctualLight::Type::directional;
    sun.direction = {0.1, -0.3, 0.9487};
    sun.intensity = 2.0f;
    Scene with_point = box_only;
    with_point.lights.push_back(point);
    Scene with_both = with_point;
    with_both.lights.push_back(sun);
    RenderOptions o = test::small_render(16, 16, 4, 2, 4);
    o.max_depth = 4;
    // Each light carries light into the picture.
    const RenderResult box_image = render_by(box_only, o, IntegratorKind::path);
    const RenderResult point_image = render_by(with_point, o, IntegratorKind::path);
    const RenderResult both_image = render_by(with_both, o, IntegratorKind::path);
    EXPECT_GT(bits_differ(point_image.rgb, box_image.rgb), 16u * 16u);
    EXPECT_GT(bits_differ(both_image.rgb, point_image.rgb), 16u * 16u / 4u);
    expect_same_image(with_both, o, "point and directional lights");
}

// Exact ties: every triangle of the Cornell box twice, the copy in another colour and
// grown 1.5x about its centroid within its plane (so that it lands in other leaves than the
// original; on the axis-aligned walls both compute the same t bit for bit: unit normal
// along an axis, d exact), so that the walls' hits are ties of triangles in different
// leaves and which one a traversal names shows in the picture. The batched integrator's
// stream kernels (packets for camera rays) must name the per-path loop's triangle.
TEST(BatchedRender, CoincidentTrianglesSameBits) {
    Scene s = batched_scene("cornell-box.gltf");
    const std::size_t n = s.triangles.size();
    ASSERT_EQ(s.triangle_material.size(), n);
    std::vector<std::uint32_t> copy_material(s.materials.size());
    for (std::size_t m = 0; m < copy_material.size(); ++m) {
        Material other = s.materials[m];
        other.base_color = Vec3f{other.base_color.z, 0.9f, other.base_color.x};
        copy_material[m] = static_cast<std::uint32_t>(s.materials.size());
        s.materials.push_back(other);
    }
    for (std::size_t i = 0; i < n; ++i) {
        const Triangle t = s.triangles[i];
        const Vec3f c = (t.v0 + t.v1 + t.v2) / 3.0f;
        s.triangles.push_back({c + 1.5f * (t.v0 - c), c + 1.5f * (t.v1 - c), c + 1.5f * (t.v2 - c)});
        s.triangle_material.push_back(copy_material[s.triangle_material[i]]);
        if (!s.raysmd_prim_id.empty()) s.raysmd_prim_id.push_back(s.raysmd_prim_id[i]);
        if (!s.triangle_vertices.empty()) s.triangle_vertices.push_back(s.triangle_vertices[i]);
    }
    s.emissive_triangles.clear();
    for (std::uint32_t i = 0; i < s.triangles.size(); ++i) {
        const Vec3f e = s.materials[s.triangle_material[i]].emissive;
        if (e.x > 0.0f || e.y > 0.0f || e.z > 0.0f) s.emissive_triangles.push_back(i);
    }
    RenderOptions o = test::small_render(24, 24, 4, 2, 4);
    o.max_depth = 3;
    // The copies are named somewhere (the picture changes with their colour).
    const RenderResult single = render_by(batched_scene("cornell-box.gltf"), o, IntegratorKind::path);
    EXPECT_GT(bits_differ(render_by(s, o, IntegratorKind::path).rgb, single.rgb), 24u * 24u / 4u);
    expect_same_image(s, o, "coincident copies");
}

TEST(BatchedRender, FinelySplitSceneSameBits) {
    // The Cornell box with every triangle split 4 times into 4 (256 pieces each, ~9k
    // triangles): a deeper tree, leaves of many packs and shared edges everywhere, so that
    // the bounce rays' kernel (render/trace_batch.h) walks paths of different lengths and
    // its rays finish at different turns; the pieces keep their triangle's material and
    // vertices (the walls are flat: the same normal at every vertex).
    const Scene& box = batched_scene("cornell-box.gltf");
    Scene s = box;
    s.triangles.clear();
    s.triangle_material.clear();
    s.raysmd_prim_id.clear();
    s.triangle_vertices.clear();
    for (std::size_t i = 0; i < box.triangles.size(); ++i) {
        std::vector<Triangle> pieces{box.triangles[i]};
        for (int level = 0; level < 4; ++level) {
            std::vector<Triangle> finer;
            for (const Triangle& t : pieces) {
                const Vec3f a = 0.5f * (t.v0 + t.v1), b = 0.5f * (t.v1 + t.v2), c = 0.5f * (t.v2 + t.v0);
                finer.insert(finer.end(), {{t.v0, a, c}, {a, t.v1, b}, {c, b, t.v2}, {a, b, c}});
            }
            pieces = std::move(finer);
        }
        for (const Triangle& t : pieces) {
            s.triangles.push_back(t);
            s.triangle_material.push_back(box.triangle_material[i]);
            if (!box.raysmd_prim_id.empty()) s.raysmd_prim_id.push_back(kNoRaysPrimId);
            if (!box.triangle_vertices.empty()) s.triangle_vertices.push_back(box.triangle_vertices[i]);
        }
    }
    ASSERT_EQ(s.triangles.size(), 256 * box.triangles.size());
    s.emissive_triangles.clear();
    for (std::uint32_t i = 0; i < s.triangles.size(); ++i) {
        const Vec3f e = s.materials[s.triangle_material[i]].emissive;
        if (e.x > 0.0f || e.y > 0.0f || e.z > 0.0f) s.emissive_triangles.push_back(i);
    }
    RenderOptions o = test::small_render(24, 24, 4, 2, 7);
    o.max_depth = 4;
    for (const BounceTrace bounce : {BounceTrace::interleaved, BounceTrace::one_ray}) {
        o.bounce_trace = bounce;
        expect_same_image(s, o, bounce == BounceTrace::interleaved ? "finely split box, interleaved bounces"
                                                                   : "finely split box, one-ray bounces");
    }
}

TEST(BatchedRender, InterleavedBounceRaysSameBitsOverDepthsAndEnvironment) {
    // The bounce rays of the Cornell box through the interleaved kernel (forced: the box's
    // BVH is far below the automatic choice's size), with and without an environment (rays
    // that leave the box miss), over path depths and thread counts.
    const Scene& box = batched_scene("cornell-box.gltf");
    for (const std::uint32_t depth : {2u, 8u})
        for (const std::uint32_t threads : {1u, 2u}) {
            RenderOptions o = test::small_render(20, 16, 4, threads, 11);
            o.max_depth = depth;
            o.bounce_trace = BounceTrace::interleaved;
            expect_same_image(box, o, "interleaved, depth " + std::to_string(depth));
            o.environment = {0.3f, 0.5f, 0.7f};
            expect_same_image(box, o, "interleaved with environment, depth " + std::to_string(depth));
        }
}

TEST(BatchedRender, BounceRaysInterleaveOnlyPastTheCacheSizedThreshold) {
    EXPECT_FALSE(interleave_bounces(BounceTrace::automatic, kInterleaveBounceBytes));
    EXPECT_TRUE(interleave_bounces(BounceTrace::automatic, kInterleaveBounceBytes + 1));
    EXPECT_TRUE(interleave_bounces(BounceTrace::interleaved, 0));
    EXPECT_FALSE(interleave_bounces(BounceTrace::one_ray, ~std::size_t{0}));
    const Scene& box = batched_scene("cornell-box.gltf");
    EXPECT_FALSE(Accel<PlanesTri>(box).interleaves_bounces());
    EXPECT_TRUE(Accel<PlanesTri>(box, {}, BounceTrace::interleaved).interleaves_bounces());
}

/// A texture of side x side texels, each `texel(i)` (row-major), nearest or bilinear.
Texture texture_of(int side, Filter filter, Rgba (*texel)(int i, int side)) {
    Texture t;
    t.width = t.height = side;
    t.filter = filter;
    for (int i = 0; i < side * side; ++i) t.texels.push_back(texel(i, side));
    return t;
}

/// An alpha checker: opaque cells and cells of coverage 0.2, in two colours.
Rgba alpha_checker(int i, int side) {
    return ((i + i / side) % 2) ? Rgba{0.9f, 0.3f, 0.2f, 1} : Rgba{0.2f, 0.7f, 0.8f, 0.2f};
}

/// A sphere lit by the environment and by a point light beside the camera's view
/// (test_sphere_scene.h), Lambertian.
Scene lit_sphere(const Material& m, bool with_tangents) {
    Scene s = lambertian(test::sphere_scene(m, with_tangents, 8, 16));
    PunctualLight point;
    point.type = PunctualLight::Type::point;
    point.position = {2.5, 2.0, 3.0};
    point.intensity = 20.0f;
    s.lights.push_back(point);
    return s;
}

/// expect_same_image over threads 1 and 2 and depths 1, 2 and 8, with the AOVs, in a
/// constant environment.
void expect_same_images_over_depths_and_threads(const Scene& s, const std::string& what, std::uint32_t spp = 4) {
    for (const std::uint32_t threads : {1u, 2u})
        for (const std::uint32_t depth : {1u, 2u, 8u}) {
            RenderOptions o = test::small_render(16, 16, spp, threads, 6);
            o.max_depth = depth;
            o.environment = {0.8f, 0.9f, 1.0f};
            o.aovs.albedo = o.aovs.normal = o.aovs.depth = true;
            expect_same_image(s, o, what + ", threads " + std::to_string(threads) + ", depth " + std::to_string(depth));
        }
}

// Alpha MASK from a texture's alpha: camera and bounce rays pass the cells below the cutoff
// to the sphere's inside; shadow rays from the inside pass them or are blocked by the
// opaque cells, towards the point light and the environment.
TEST(BatchedRender, AlphaMaskSameBits) {
    Material m;
    m.base_color_texture = 0;
    m.alpha_mode = AlphaMode::mask;
    m.double_sided = true;
    Scene s = lit_sphere(m, false);
    s.textures.push_back(texture_of(4, Filter::nearest, alpha_checker));
    // Some camera rays pass a cut-out (the AOVs' depth is then measured from it).
    RenderOptions o = test::small_render(16, 16, 1, 1, 0);
    o.aovs.depth = true;
    Scene opaque = s;
    opaque.materials[0].alpha_mode = AlphaMode::opaque;
    EXPECT_GT(bits_differ(render_by(s, o, IntegratorKind::path).depth, render_by(opaque, o, IntegratorKind::path).depth),
              16u);
    expect_same_images_over_depths_and_threads(s, "alpha mask");
}

// Alpha BLEND: coverage 0.4 from the factor and the texture's bilinear alpha, so that the
// ray hash decides each hit of camera, bounce and shadow rays.
TEST(BatchedRender, AlphaBlendSameBits) {
    Material m;
    m.base_color_texture = 0;
    m.alpha = 0.4f;
    m.alpha_mode = AlphaMode::blend;
    Scene s = lit_sphere(m, false);
    s.textures.push_back(texture_of(4, Filter::linear, alpha_checker));
    expect_same_images_over_depths_and_threads(s, "alpha blend");
    Scene constant = s;  // the constant parameters' alpha (no texture)
    constant.materials[0].base_color_texture = -1;
    expect_same_images_over_depths_and_threads(constant, "alpha blend, constant coverage");
}

// Alpha BLEND on instances (scene/instances.h): the instanced lanes' SurfaceHits and the
// two-level closest-hit walk of shadow rays.
TEST(BatchedRender, InstancedAlphaBlendSameBits) {
    LoadOptions instanced;
    instanced.instancing = Instancing::automatic;
    Scene s = lambertian(load_gltf(std::string(TRIPLA_SOURCE_DIR "/scenes/instanced.gltf"), instanced));
    ASSERT_FALSE(s.instances.empty());
    for (std::size_t i = 0; i < s.materials.size(); i += 2) {
        s.materials[i].alpha_mode = AlphaMode::blend;
        s.materials[i].alpha = 0.5f;
    }
    RenderOptions o = test::small_render(16, 16, 2, 2, 1);
    o.aovs.depth = true;
    expect_same_image(s, o, "instanced, alpha blend");
}

// Normal maps: scenes/blender/normal-map.glb (a floor and a cube under a grazing point light
// and a sun, tangents made at load) made Lambertian.
TEST(BatchedRender, NormalMappedSceneSameBits) {
    const Scene s = lambertian(batched_scene("blender/normal-map.glb"));
    ASSERT_FALSE(s.vertex_tangent.empty());
    ASSERT_GE(s.materials[0].normal_texture, 0);
    // The map changes the picture.
    Scene unmapped = s;
    unmapped.materials[0].normal_texture = -1;
    const RenderOptions o = test::small_render(16, 16, 2, 1, 3);
    EXPECT_GT(bits_differ(render_by(s, o, IntegratorKind::path).rgb, render_by(unmapped, o, IntegratorKind::path).rgb),
              16u * 16u);
    expect_same_images_over_depths_and_threads(s, "normal-map.glb", 2);
}

// A normal map and an alpha mask on one material: the shading normal mapped on the lanes
// that are shaded, the cut-outs passed.
TEST(BatchedRender, NormalMappedAlphaMaskSameBits) {
    Material m;
    m.base_color_texture = 0;
    m.normal_texture = 1;
    m.normal_scale = 2.0f;
    m.alpha_mode = AlphaMode::mask;
    m.double_sided = true;
    Scene s = lit_sphere(m, true);
    s.textures.push_back(texture_of(4, Filter::nearest, alpha_checker));
    s.textures.push_back(texture_of(4, Filter::linear, [](int i, int) {
        return Rgba{0.5f + 0.4f * static_cast<float>((i * 7) % 5 - 2) / 2.0f,
                    0.5f + 0.4f * static_cast<float>((i * 3) % 5 - 2) / 2.0f, 0.8f, 1.0f};
    }));
    expect_same_images_over_depths_and_threads(s, "normal map and alpha mask");
}

// Long walks through cut-outs: a white wall at z = 0 seen from z = 3 (+z is up to the
// environment) through stacks of fully cut-away squares: 63 over a quarter of the wall (a
// shadow ray from the wall gets through with its 64th query), 70 over another (camera rays
// stop after their 64th cut-out, shadow rays are blocked after 64 queries), and an opaque
// roof over part of both at z = 2.5, which blocks shadow rays behind the cut-outs.
TEST(BatchedRender, LongWalksThroughCutOutsSameBits) {
    test::TestGltf g;
    g.doc["materials"] = {{{"pbrMetallicRoughness", {{"baseColorFactor", {0.8, 0.8, 0.8, 1}}, {"metallicFactor", 0}}}},
                          {{"alphaMode", "MASK"},
                           {"doubleSided", true},
                           {"pbrMetallicRoughness", {{"baseColorFactor", {0.2, 0.9, 0.2, 0}}, {"metallicFactor", 0}}}}};
    const auto square = [&](float x0, float y0, float x1, float y1, float z) {
        return std::vector<float>{x0, y0, z, x1, y0, z, x1, y1, z, x0, y1, z};
    };
    const auto add_mesh = [&](const std::vector<float>& xyz, int material) {
        std::vector<std::uint16_t> idx;
        for (std::uint16_t q = 0; q < xyz.size() / 12; ++q) {
            const auto b = static_cast<std::uint16_t>(4 * q);
            idx.insert(idx.end(), {b, static_cast<std::uint16_t>(b + 1), static_cast<std::uint16_t>(b + 2), b,
                                   static_cast<std::uint16_t>(b + 2), static_cast<std::uint16_t>(b + 3)});
        }
        const int mesh = g.mesh_of(xyz, idx);
        g.doc["meshes"][static_cast<std::size_t>(mesh)]["primitives"][0]["material"] = material;
        g.root({{"mesh", mesh}});
    };
    add_mesh(square(-2, -2, 2, 2, 0), 0);                      // the wall
    add_mesh(square(-1.2f, 0.8f, -0.2f, 1.2f, 2.5f), 0);        // the roof
    std::vector<float> stacks;
    for (int k = 0; k < 70; ++k) {
        const float z = 0.5f + 0.02f * static_cast<float>(k);
        if (k < 63) {
            const std::vector<float> q = square(-1, -1, 0, 1, z);
            stacks.insert(stacks.end(), q.begin(), q.end());
        }
        const std::vector<float> q = square(0, -1, 1, 1, z);
        stacks.insert(stacks.end(), q.begin(), q.end());
    }
    add_mesh(stacks, 1);
    g.doc["cameras"] = {{{"type", "perspective"}, {"perspective", {{"yfov", 1.0}, {"znear", 0.01}, {"aspectRatio", 1}}}}};
    g.root({{"camera", 0}, {"translation", {0, 0, 3}}});
    const Scene s = lambertian(g.load());
    RenderOptions o = test::small_render(16, 16, 2, 2, 8);
    o.environment = {1.0f, 1.0f, 1.0f};
    o.max_depth = 3;
    o.aovs.depth = true;
    // The 70-square stack hides the wall: a path passing more cut-outs would see it.
    const RenderResult r = render_by(s, o, IntegratorKind::path);
    EXPECT_EQ(r.rgb[3 * (8 * 16 + 12)], 0.0f);
    EXPECT_GT(r.rgb[3 * (8 * 16 + 3)], 0.0f);
    for (const std::uint32_t depth : {1u, 3u}) {
        o.max_depth = depth;
        expect_same_image(s, o, "stacks of cut-outs, depth " + std::to_string(depth));
    }
}

TEST(IntegratorChoice, AutoPicksBatchedForAlphaAndNormalMaps) {
    const RenderOptions o = test::small_render(8, 8, 1, 1, 0);
    Scene blend = lambertian(batched_scene("cornell-box.gltf"));
    blend.materials[0].alpha_mode = AlphaMode::blend;
    blend.materials[0].alpha = 0.5f;
    Material bumpy;
    bumpy.normal_texture = 0;
    Scene mapped = lit_sphere(bumpy, true);
    mapped.textures.push_back(texture_of(2, Filter::linear, [](int i, int) { return Rgba{0.3f, 0.2f * static_cast<float>(i), 0.9f, 1}; }));
    for (const Scene* s : {&blend, &mapped}) {
        const RenderResult r = render_by(*s, o, IntegratorKind::automatic);
        EXPECT_EQ(r.stats.integrator, "batched") << r.stats.integrator_reason;
    }
}

// GltfBsdf: materials.gltf's metal and dielectric spheres of five roughnesses, the
// specular-tinted quad, the box whose metallic-roughness texture makes its parameters per
// hit, the alpha MASK quad (cut-outs), the emissive sphere (emission reached by BSDF
// samples, MIS-weighted) and its point, spot and directional lights; over depths (8:
// Russian roulette) and thread counts.
TEST(BatchedRender, GltfMaterialsSameBitsOverDepthsAndThreads) {
    const Scene& s = batched_scene("materials.gltf");
    for (const std::uint32_t depth : {1u, 2u, 8u}) {
        RenderOptions o = test::small_render(16, 12, 4, 2, 21);
        o.max_depth = depth;
        expect_same_image(s, o, "materials depth " + std::to_string(depth), "gltf");
    }
    RenderOptions lit = test::small_render(16, 12, 4, 1, 22);
    lit.environment = {0.2f, 0.3f, 0.4f};
    expect_same_image(s, lit, "materials in an environment, 1 thread", "gltf");
}

// Clearcoat (constant and textured) and sheen (layers.glb), in both layer models: glTF's
// and Cycles' (--shading cycles).
TEST(BatchedRender, ClearcoatAndSheenSameBits) {
    for (const ShadingConvention shading : {ShadingConvention::gltf, ShadingConvention::cycles}) {
        const Scene& s = batched_scene("blender/layers.glb", shading);
        bool coat = false, sheen = false;
        for (const Material& m : s.materials) {
            coat = coat || m.has_clearcoat();
            sheen = sheen || m.has_sheen();
        }
        ASSERT_TRUE(coat && sheen);
        RenderOptions o = test::small_render(16, 12, 4, 2, 23);
        o.max_depth = 8;
        o.environment = {0.3f, 0.3f, 0.3f};
        expect_same_image(s, o, shading == ShadingConvention::cycles ? "layers, cycles" : "layers, gltf", "gltf");
    }
}

// GltfTransmissionBsdf: normal-glass.gltf has a smooth glass sphere with a volume whose
// medium absorbs (delta lobes, the inside of the volume), a rough thin-walled one, and a
// floor and a rough metal wall with normal maps; glass.glb with --shading cycles refracts
// its sphere as a solid. Over depths 1, 2 and 8 (Russian roulette).
TEST(BatchedRender, GlassSameBitsOverDepths) {
    const Scene& volume = batched_scene("normal-glass.gltf");
    bool absorbs = false, rough = false;
    for (const Material& m : volume.materials) {
        absorbs = absorbs || (m.transmission > 0.0f && !m.thin_walled() && std::isfinite(m.attenuation_distance));
        rough = rough || (m.transmission > 0.0f && m.roughness > 0.0f);
    }
    ASSERT_TRUE(absorbs && rough);
    for (const std::uint32_t depth : {1u, 2u, 8u}) {
        RenderOptions o = test::small_render(16, 16, 4, 2, 24);
        o.max_depth = depth;
        o.environment = {0.2f, 0.2f, 0.25f};
        expect_same_image(volume, o, "normal-glass depth " + std::to_string(depth), "gltf-transmission");
    }
    RenderOptions o = test::small_render(16, 12, 4, 1, 25);
    o.max_depth = 8;
    expect_same_image(batched_scene("blender/glass.glb", ShadingConvention::cycles), o, "glass.glb, cycles",
                      "gltf-transmission");
}

// A base-colour texture through KHR_texture_transform (textured.glb, its spot light), with
// AOVs, on 2 threads, whole and in passes.
TEST(BatchedRender, TexturedGltfSceneSameBitsWithAovs) {
    const Scene& s = batched_scene("blender/textured.glb");
    RenderOptions o = test::small_render(20, 12, 4, 2, 26);
    o.aovs.albedo = o.aovs.normal = o.aovs.depth = true;
    o.environment = {0.1f, 0.1f, 0.1f};
    expect_same_image(s, o, "textured.glb", "gltf");
    o.time_limit_s = 1e6;  // one pass per sample index, never stopped early
    expect_same_image(s, o, "textured.glb in passes", "gltf");
}

// No scene feature falls back any more: asked for, batched renders a metal (GltfBsdf) with
// an alpha MASK, bit for bit the per-path loop's picture.
TEST(BatchedRender, RendersEverySceneWhenAskedFor) {
    Scene masked_metal = batched_scene("cornell-box.gltf");
    masked_metal.materials[0].metallic = 1.0f;
    masked_metal.materials[1].alpha_mode = AlphaMode::mask;
    masked_metal.materials[1].alpha = 0.2f;  // under the cut-off: cut away everywhere
    const RenderOptions o = test::small_render(8, 8, 1, 1, 0);
    const RenderResult r = render_by(masked_metal, o, IntegratorKind::batched);
    EXPECT_EQ(r.stats.integrator, "batched");
    EXPECT_EQ(r.stats.integrator_reason, "");
    EXPECT_EQ(bits_differ(r.rgb, render_by(masked_metal, o, IntegratorKind::path).rgb), 0u);
}

TEST(BatchedRender, ReportsFullLanesAndStream) {
    const RenderResult r =
        render_by(batched_scene("cornell-box.gltf"), test::small_render(32, 32, 16, 1, 0), IntegratorKind::batched);
    ASSERT_EQ(r.stats.integrator, "batched");
    EXPECT_GT(r.stats.lane_utilisation, 0.5);
    EXPECT_LE(r.stats.lane_utilisation, 1.0);
    EXPECT_GT(r.stats.stream_occupancy, 0.5);
    EXPECT_LE(r.stats.stream_occupancy, 1.0);
}

TEST(IntegratorChoice, AutoPicksBatchedWhereItSupportsTheScene) {
    const RenderOptions o = test::small_render(8, 8, 1, 1, 0);
    const RenderResult lambertian = render_by(batched_scene("cornell-box.gltf"), o, IntegratorKind::automatic);
    EXPECT_EQ(lambertian.stats.integrator, "batched");
    EXPECT_EQ(lambertian.stats.integrator_reason, "");
    // One material changed: to a transmitting one (the glTF transmission BSDF) or to a metal
    // (the glTF BSDF, whose base lobes run on rows): batched was measured faster for both, so
    // `auto` picks it and gives no reason.
    struct Case {
        const char* what;
        void (*change)(Material&);
        const char* bsdf;
        const char* integrator;
    };
    const Case cases[] = {
        {"glass", [](Material& m) { m.transmission = 1.0f; }, "gltf-transmission", "batched"},
        {"metal", [](Material& m) { m.metallic = 1.0f; }, "gltf", "batched"},
    };
    for (const Case& c : cases) {
        Scene s = batched_scene("cornell-box.gltf");
        c.change(s.materials[0]);
        const RenderResult r = render_by(s, o, IntegratorKind::automatic);
        EXPECT_EQ(r.stats.bsdf, c.bsdf) << c.what;
        EXPECT_EQ(r.stats.integrator, c.integrator) << c.what;
        EXPECT_EQ(r.stats.integrator_reason, "") << c.what;
        EXPECT_EQ(render_by(s, o, IntegratorKind::batched).stats.integrator, "batched") << c.what;
    }
}

TEST(IntegratorChoice, NamesRoundTrip) {
    for (const IntegratorKind k : {IntegratorKind::automatic, IntegratorKind::path, IntegratorKind::batched})
        EXPECT_EQ(parse_integrator(integrator_name(k)), k);
    EXPECT_FALSE(parse_integrator("stream").has_value());
}

}  // namespace
}  // namespace tripla
