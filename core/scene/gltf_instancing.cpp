// Instancing (scene/instances.h): which walked meshes are stored once and drawn through
// instance transforms, the prototypes' triangles in object space, and the instances' world
// bounds.
#include <cmath>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "math/float_bits.h"
#include "scene/gltf_context.h"

namespace tripla::detail {

namespace {

// x rounded to the float at or below (above) it: box corners that stay outside the exact box.
float round_down_to_float(double x) {
    const float f = round_to_float(x);
    return static_cast<double>(f) > x ? next_float_down(f) : f;
}
float round_up_to_float(double x) {
    const float f = round_to_float(x);
    return static_cast<double>(f) < x ? next_float_up(f) : f;
}

// The RAYS.md primIDs the primitives of `mesh` take when flattened (mode-4 triangles only,
// as add_primitive counts them), so an instanced node advances the running primID exactly
// as its flattened copy would and the flattened triangles keep their RAYS.md primIDs.
std::uint32_t rays_triangle_count(const GltfContext& cx, int mesh) {
    std::uint64_t n = 0;
    for (const tinygltf::Primitive& p : cx.model.meshes[static_cast<std::size_t>(mesh)].primitives) {
        const int mode = p.mode == -1 ? TINYGLTF_MODE_TRIANGLES : p.mode;
        const auto pos = p.attributes.find("POSITION");
        if (mode != TINYGLTF_MODE_TRIANGLES || pos == p.attributes.end()) continue;
        n += (p.indices >= 0 ? layout_of(cx, p.indices).count : layout_of(cx, pos->second).count) / 3;
    }
    if (n >= kNoRaysPrimId) fail("mesh " + std::to_string(mesh) + ": too many triangles");
    return static_cast<std::uint32_t>(n);
}

// Whether a primitive of `mesh` has an emissive material: such meshes stay flattened
// (scene/instances.h), so every emitting triangle is an area light in world space.
bool mesh_emits(const GltfContext& cx, int mesh) {
    for (const tinygltf::Primitive& p : cx.model.meshes[static_cast<std::size_t>(mesh)].primitives)
        if (p.material >= 0 && static_cast<std::size_t>(p.material) < cx.scene.materials.size() &&
            cx.scene.materials[static_cast<std::size_t>(p.material)].is_emissive())
            return true;
    return false;
}

// The instance transforms, or nullopt when this node's mesh must be flattened: the map and
// its inverse must be finite in float and invertible (a zero scale gives degenerate
// triangles in the flattened path, which the BVH leaves out).
std::optional<MeshInstance> instance_of(const Mat4d& world_from_object) {
    const std::optional<Mat4d> object_from_world = inverse(world_from_object);
    if (!object_from_world || world_from_object(3, 0) != 0 || world_from_object(3, 1) != 0 ||
        world_from_object(3, 2) != 0 || world_from_object(3, 3) != 1)
        return std::nullopt;
    MeshInstance inst;
    inst.world_from_object = Affine3f::from(world_from_object);
    inst.object_from_world = Affine3f::from(*object_from_world);
    for (const Affine3f* a : {&inst.world_from_object, &inst.object_from_world})
        for (const auto& row : a->m)
            for (const float x : row)
                if (!std::isfinite(x)) return std::nullopt;
    if (!(determinant3(inst.world_from_object) != 0)) return std::nullopt;
    return inst;
}

// Whether each mesh is instanced: with Instancing::automatic, the rule of
// scene/instances.h (referenced by two or more nodes and not emitting).
std::vector<bool> instanced_meshes(const GltfContext& cx, const std::vector<MeshDraw>& draws) {
    const tinygltf::Model& m = cx.model;
    std::vector<std::uint32_t> references(m.meshes.size(), 0);
    for (const MeshDraw& d : draws) ++references[static_cast<std::size_t>(d.mesh)];
    std::vector<bool> instanced(m.meshes.size(), false);
    if (cx.options.instancing == Instancing::automatic)
        for (std::size_t mi = 0; mi < m.meshes.size(); ++mi)
            instanced[mi] = references[mi] >= 2 && !mesh_emits(cx, static_cast<int>(mi));
    return instanced;
}

// The prototypes, once each, in object space; returns each one's object box.
std::vector<Bounds3d> add_prototypes(GltfContext& cx) {
    Scene& s = cx.scene;
    std::vector<Bounds3d> object_bounds;
    for (MeshPrototype& proto : s.prototypes) {
        proto.first_triangle = static_cast<std::uint32_t>(s.triangles.size());
        const auto& prims = cx.model.meshes[proto.mesh].primitives;
        for (std::size_t p = 0; p < prims.size(); ++p)
            add_primitive(cx, Mat4d::identity(), static_cast<int>(proto.mesh), static_cast<int>(p), true);
        proto.triangle_count = static_cast<std::uint32_t>(s.triangles.size() - proto.first_triangle);
        Bounds3d b;
        for (std::size_t t = proto.first_triangle; t < s.triangles.size(); ++t)
            for (const Vec3f v : {s.triangles[t].v0, s.triangles[t].v1, s.triangles[t].v2})
                b = expand(b, static_cast<Vec3d>(v));
        object_bounds.push_back(b);
    }
    return object_bounds;
}

// Each instance's triangles counted as drawn, and its box added to the world bounds: the
// transformed corners of its prototype's object box (a box around the instance, not as
// tight as the flattened vertices' box).
void add_instance_bounds(Scene& s, const std::vector<Bounds3d>& object_bounds,
                         const std::vector<Mat4d>& instance_world) {
    for (std::size_t i = 0; i < s.instances.size(); ++i) {
        const MeshPrototype& proto = s.prototypes[s.instances[i].prototype];
        s.drawn_triangle_count += proto.triangle_count;
        const Bounds3d& b = object_bounds[s.instances[i].prototype];
        if (proto.triangle_count == 0) continue;
        for (int corner = 0; corner < 8; ++corner) {
            const Vec3d c{(corner & 1) ? b.hi.x : b.lo.x, (corner & 2) ? b.hi.y : b.lo.y,
                          (corner & 4) ? b.hi.z : b.lo.z};
            const Vec3d w = transform_point(instance_world[i], c);
            s.bounds = expand(expand(s.bounds, Vec3f{round_down_to_float(w.x), round_down_to_float(w.y),
                                                      round_down_to_float(w.z)}),
                              Vec3f{round_up_to_float(w.x), round_up_to_float(w.y), round_up_to_float(w.z)});
        }
    }
}

}  // namespace

// Adds the walked nodes' meshes in walk order: flattened copies, or (Instancing::automatic,
// the rule of scene/instances.h) instances of prototypes stored once after the flattened
// triangles.
void add_mesh_draws(GltfContext& cx, const std::vector<MeshDraw>& draws) {
    const tinygltf::Model& m = cx.model;
    Scene& s = cx.scene;
    const std::vector<bool> instanced = instanced_meshes(cx, draws);
    constexpr std::uint32_t no_prototype = 0xFFFFFFFFu;
    std::vector<std::uint32_t> prototype_of(m.meshes.size(), no_prototype);
    std::vector<Mat4d> instance_world;  // the double transforms, for the world bounds
    // Every instance before any is built: its record (counted twice, a margin) and, until
    // the bounds are taken, its double matrix; the vectors are reserved at once, so that
    // they do not grow by doubling.
    std::uint64_t instanced_draws = 0;
    for (const MeshDraw& d : draws) instanced_draws += instanced[static_cast<std::size_t>(d.mesh)];
    cx.budget->reserve(instanced_draws * (2 * sizeof(MeshInstance) + sizeof(Mat4d)),
                       std::to_string(instanced_draws) + " node instances");
    s.instances.reserve(instanced_draws);
    instance_world.reserve(instanced_draws);
    for (const MeshDraw& d : draws) {
        ++cx.draw;
        const auto mi = static_cast<std::size_t>(d.mesh);
        const std::optional<MeshInstance> inst = instanced[mi] ? instance_of(d.world_from_object) : std::nullopt;
        if (!inst) {
            for (std::size_t p = 0; p < m.meshes[mi].primitives.size(); ++p)
                add_primitive(cx, d.world_from_object, d.mesh, static_cast<int>(p));
            continue;
        }
        if (prototype_of[mi] == no_prototype) {
            prototype_of[mi] = static_cast<std::uint32_t>(s.prototypes.size());
            s.prototypes.push_back({0, 0, static_cast<std::uint32_t>(mi)});
        }
        s.instances.push_back(*inst);
        s.instances.back().prototype = prototype_of[mi];
        instance_world.push_back(d.world_from_object);
        cx.rays_prim_id += rays_triangle_count(cx, d.mesh);
    }
    s.drawn_triangle_count = s.triangles.size();
    add_instance_bounds(s, add_prototypes(cx), instance_world);
    cx.budget->release(instanced_draws * sizeof(Mat4d));
}

}  // namespace tripla::detail
