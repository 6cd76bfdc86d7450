#pragma once
/// Meshes drawn by several glTF nodes without copies: a prototype is one glTF mesh's
/// triangles (all of its primitives) stored once in object space; an instance places it
/// with its node's world transform. render/accel.h builds one bottom-level BVH per
/// prototype and a top-level BVH over the instances; the ray enters an instance through
/// object_from_world (pbrt-v4 and Embree's two-level scheme), and shading takes the hit out
/// through world_from_object (render/surface.cpp).
///
/// The rule (LoadOptions::instancing = automatic, scene/gltf_instancing.cpp): a mesh becomes a
/// prototype when two or more of the walked nodes reference it and none of its primitives
/// has an emissive material. Everything else is flattened into world-space triangles, so a
/// scene with one node per mesh loads exactly as with Instancing::flatten
/// (same arrays, same BVH, same image bit for bit). Emissive meshes stay flattened so that
/// each emitting world triangle keeps its own entry in the area-light sampler
/// (render/light_sampler.h): instanced geometry never emits.
///
/// Layout in Scene: the flattened (world-space) triangles come first,
/// [0, world_triangle_count(scene)); the prototypes' triangles follow, each prototype a
/// contiguous range in first-reference order. Their per-vertex data (normals, uvs, colours,
/// tangents) is in object space, and their raysmd_prim_id is kNoRaysPrimId (a prototype
/// triangle has one RAYS.md primID per instance; tools that need RAYS.md files load with
/// Instancing::flatten).
/// Thread safety: plain values.
#include <cstdint>
#include <vector>

#include "math/affine3f.h"

namespace tripla {

/// How the loader treats meshes referenced by several nodes.
enum class Instancing {
    flatten,    ///< every node's mesh copied into world-space triangles (RAYS.md order)
    automatic,  ///< the rule above
};

/// Triangles [first_triangle, first_triangle + triangle_count) of the scene, object space.
struct MeshPrototype {
    std::uint32_t first_triangle = 0;
    std::uint32_t triangle_count = 0;
    std::uint32_t mesh = 0;  ///< the glTF mesh index, for messages and --info
};

/// One node drawing a prototype: 100 bytes, the scene-data budget per instance.
struct MeshInstance {
    Affine3f world_from_object;
    Affine3f object_from_world;
    std::uint32_t prototype = 0;
};
static_assert(sizeof(MeshInstance) == 100);

/// Marks a hit on a flattened (world-space) triangle.
inline constexpr std::uint32_t kNoInstance = 0xFFFFFFFFu;

}  // namespace tripla
