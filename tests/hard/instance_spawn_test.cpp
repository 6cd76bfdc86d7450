// Hard case `instance_spawn`: rays spawned from hits on instanced geometry never hit their own
// triangle again (pbrt-v4's Triangle.Reintersect, through the two-level BVH). The ray is
// transformed into the instance on every query, so the spawn offset must cover that
// rounding too (geom/instance_point.h). Regimes constructed, not hoped for: instances at
// 1e4, 1e5 and 1e6 from the origin, radii of 32 floats there (tight), 1 and 1e4 (huge:
// the instance holds the origin), plain and mirrored, each with
// a random rotation; every spawned ray is traced to the side it leaves by (outward from the
// convex prototype, and inward through it).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <random>
#include <string>

#include "geom/records.h"
#include "render/accel.h"
#include "render/surface.h"
#include "scene/scene.h"

namespace tripla {
namespace {

// An octahedron of radius 1 around the object origin, counter-clockwise seen from outside,
// with face normals (flat), as a prototype, drawn by one instance per transform.
Scene octahedron_instances(const std::vector<Mat4d>& world_from_object) {
    Scene s;
    const Vec3f v[6] = {{1, 0, 0}, {-1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}, {0, 0, -1}};
    const int faces[8][3] = {{0, 2, 4}, {2, 1, 4}, {1, 3, 4}, {3, 0, 4},
                             {2, 0, 5}, {1, 2, 5}, {3, 1, 5}, {0, 3, 5}};
    for (const auto& f : faces) {
        const Triangle t{v[f[0]], v[f[1]], v[f[2]]};
        const Vec3f n = normalize(cross(t.v1 - t.v0, t.v2 - t.v0));
        const auto base = static_cast<std::uint32_t>(s.vertex_normal.size());
        for (int k = 0; k < 3; ++k) s.vertex_normal.push_back(n);
        s.triangles.push_back(t);
        s.triangle_material.push_back(0);
        s.raysmd_prim_id.push_back(kNoRaysPrimId);
        s.triangle_vertices.push_back({base, base + 1, base + 2});
    }
    s.materials.push_back(Material{});
    s.prototypes.push_back({0, 8, 0});
    for (const Mat4d& m : world_from_object) {
        MeshInstance inst;
        inst.world_from_object = Affine3f::from(m);
        inst.object_from_world = Affine3f::from(*inverse(m));
        s.instances.push_back(inst);
    }
    return s;
}

struct Regime {
    double offset, scale;
    bool mirrored;
    double squash;  ///< y scale relative to x and z: 0.7, or 0.01 between two rotations (a shear)
};

template <PackedRecord R>
void expect_no_reintersection() {
    std::vector<Regime> regimes;
    for (const double offset : {1e4, 1e5, 1e6})
        // Tight: a radius of offset 2^-18, 32 floats of the position's spacing (2^-23 of it).
        for (const double scale : {std::ldexp(offset, -18), 1.0, 1e4})
            for (const bool mirrored : {false, true})
                for (const double squash : {0.7, 0.01})
                    regimes.push_back({offset, scale, mirrored, squash});
    // One scene per regime, its one instance placed at the offset with a random rotation
    // (the scene has no flattened triangles: the top level alone).
    std::mt19937 rng(11);
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    std::uniform_real_distribution<float> uf(0.0f, 1.0f);
    for (const Regime& r : regimes) {
        const Vec3d at{r.offset, -r.offset * 0.5, r.offset * 0.25};
        // R1 S R2: with a squash, a shear (a scaled parent of a rotated child in glTF), whose
        // inverse's rounding the scale does not cancel (geom/instance_point.h, back_in).
        const Mat4d r2 = r.squash < 0.5 ? rotation(u(rng), u(rng), u(rng), 1.0) : Mat4d::identity();
        const Mat4d m = compose(
            translation(at),
            compose(rotation(u(rng), u(rng), u(rng), 1.0),
                    compose(scaling({r.mirrored ? -r.scale : r.scale, r.squash * r.scale, r.scale}),
                            r2)));
        const Scene scene = octahedron_instances({m});
        const Accel<R> accel(scene);
        const MeshInstance& inst = scene.instances[0];
        const std::uint32_t i = 0;
        int hits = 0, spawned = 0;
        for (int trial = 0; trial < 400; ++trial) {
            // A ray from 4 radii out in object space, aimed at an interior point of a face,
            // taken to world space.
            const Triangle& face = scene.triangles[static_cast<std::size_t>(trial % 8)];
            const float b1 = 0.05f + 0.45f * uf(rng), b2 = 0.05f + 0.45f * uf(rng);
            const Vec3f target_obj = (1.0f - b1 - b2) * face.v0 + b1 * face.v1 + b2 * face.v2;
            const Vec3f n_obj = normalize(cross(face.v1 - face.v0, face.v2 - face.v0));
            const Vec3f from_obj = target_obj + 4.0f * n_obj;
            const Vec3f o = transform_point(inst.world_from_object, from_obj);
            const Vec3f target = transform_point(inst.world_from_object, target_obj);
            TraceHit th;
            std::uint32_t tri = 0, hit_instance = kNoInstance;
            if (!accel.closest(Ray{o, 0.0f, target - o, INFINITY}, th, tri, hit_instance)) continue;
            ASSERT_EQ(hit_instance, i);
            ++hits;
            const SurfaceHit sh = make_surface_hit(scene, tri, hit_instance, th.beta, th.gamma);
            for (const float side : {1.0f, -1.0f}) {
                // A random direction on this side of the world geometric normal.
                Vec3f w{2.0f * uf(rng) - 1.0f, 2.0f * uf(rng) - 1.0f, 2.0f * uf(rng) - 1.0f};
                if (dot(w, sh.spawn_normal) * side < 0.0f) w = -w;
                if (!(std::abs(dot(normalize(w), sh.spawn_normal)) > 1e-3f)) continue;
                const Ray spawn{offset_ray_origin_normalized(sh.point, sh.spawn_normal, w), 0.0f, w,
                                INFINITY};
                TraceHit again;
                std::uint32_t tri2 = 0, inst2 = kNoInstance;
                const bool found = accel.closest(spawn, again, tri2, inst2);
                ++spawned;
                ASSERT_FALSE(found && tri2 == tri && inst2 == hit_instance)
                    << R::name() << " offset " << r.offset << " scale " << r.scale << " mirrored "
                    << r.mirrored << " squash " << r.squash << " trial " << trial << " side "
                    << side << " t " << again.t << " p " << sh.point.p.x << ' ' << sh.point.p.y
                    << ' ' << sh.point.p.z;
            }
        }
        // Every aimed ray hits, except on the sheared instances whose thin axis (0.01 of the
        // radius) is a few float spacings or less at the offset: there the rounded world
        // ray misses the sliver (measured 41 to 391 of 400 hits, all five records, with
        // GCC 12; 20 at offset 1e6 with clang 14, whose instance transforms round
        // differently in the last bits). The floor only makes sure the spawn check above ran.
        EXPECT_GE(hits, r.squash < 0.5 ? 10 : 400)
            << "offset " << r.offset << " scale " << r.scale << " mirrored " << r.mirrored
            << " squash " << r.squash;
        EXPECT_GE(spawned, hits);
    }
}

// Spawning from the hit point itself (no offset) fails here in every record; with
// instance_point_to_world reduced to the object-space error alone the test still passes:
// for these transforms the floor of spawn.h (16 u |P| in world space) exceeds the rounding
// of the ray transform, so the explicit terms are a margin, not yet a measured necessity.
TEST(InstanceSpawn, SpawnedRaysNeverReintersectTheirInstance) {
    ShippedRecords::for_each([]<class R>() { expect_no_reintersection<R>(); });
}

// The mirrored instance's geometric normal follows the world winding, as a flattened copy's
// (v1 - v0) x (v2 - v0) does, and its shading normal points out of the solid like the
// inverse transpose says.
TEST(InstanceSpawn, MirroredInstanceNormals) {
    const Mat4d m = compose(translation({1e5, 0, 0}), scaling({-2.0, 1.0, 1.0}));
    const Scene scene = octahedron_instances({m});
    const MeshInstance& inst = scene.instances[0];
    for (std::uint32_t t = 0; t < 8; ++t) {
        const SurfaceHit sh = make_surface_hit(scene, t, 0, 0.3f, 0.3f);
        const Triangle& o = scene.triangles[t];
        const Vec3f w0 = transform_point(inst.world_from_object, o.v0);
        const Vec3f w1 = transform_point(inst.world_from_object, o.v1);
        const Vec3f w2 = transform_point(inst.world_from_object, o.v2);
        const Vec3f winding = normalize(cross(w1 - w0, w2 - w0));
        EXPECT_GT(dot(sh.ng, winding), 0.9999f) << t;
        // The object-space outward normal, mapped by the inverse transpose, points away
        // from the instance's centre.
        const Vec3f out = sh.point.p - Vec3f{1e5f, 0, 0};
        EXPECT_GT(dot(sh.ns, out), 0.0f) << t;
        EXPECT_LT(dot(sh.ng, out), 0.0f) << t;  // the world winding of a mirror faces in
    }
}

}  // namespace
}  // namespace tripla
