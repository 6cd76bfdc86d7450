#pragma once
/// The flattened scene tripla renders: world-space float triangles in the primID order of
/// shared/RAYS.md (TRIANGLE_STRIP and TRIANGLE_FAN primitives converted and placed in the
/// same walk), plus what shading needs after a hit, materials, textures, lights and cameras.
/// Built once by `load_gltf`, immutable afterwards: concurrent reads are thread safe.
///
/// Invariants (checked by tests/unit/scene/gltf_load_test.cpp):
/// - triangles, triangle_material, triangle_vertices and raysmd_prim_id have one entry per
///   triangle; every vertex is finite (the loader rejects NaN/Inf positions).
/// - Degenerate triangles (zero area, repeated vertices) are kept in place, never dropped
///   or reordered, and counted in `degenerate_triangles`; the BVH leaves them out.
/// - vertex_normal is unit length, or zero where the triangle that owns it is degenerate;
///   vertex_uv is either empty (no material reads a texture) or as long as vertex_normal;
///   so is each of extra_uv_sets, and vertex_color.
/// - triangle_material indexes `materials`; texture fields of a material index `textures`.
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "geom/triangle.h"
#include "math/bounds.h"
#include "scene/camera.h"
#include "scene/instances.h"
#include "scene/light.h"
#include "scene/light_units.h"
#include "scene/shading_convention.h"
#include "scene/material.h"
#include "scene/mesh.h"
#include "scene/tangents.h"
#include "scene/texture.h"

namespace tripla {

/// raysmd_prim_id of a triangle that has no RAYS.md primID (it came from a strip or fan).
inline constexpr std::uint32_t kNoRaysPrimId = 0xFFFFFFFFu;

/// A file the load read or tried to read: the scene file itself, an external buffer or an
/// image (data URIs and GLB chunks are not files). Kept so that no output of the run can be
/// one of them (app/input_files.h): the device and inode name the file however it is reached.
struct SceneInputFile {
    enum class Role { scene, buffer, image, other };
    Role role = Role::other;
    std::string name;  ///< the scene's path, or the URI (decoded) relative to the scene's folder
    std::uint64_t device = 0;
    std::uint64_t inode = 0;
};

struct Scene {
    std::vector<Triangle> triangles;
    std::vector<std::uint32_t> triangle_material;
    /// RAYS.md primID of each triangle (RAYS.md counts only mode-4 primitives), or
    /// kNoRaysPrimId. Equal to the triangle index when the file has no strips or fans.
    std::vector<std::uint32_t> raysmd_prim_id;
    std::vector<TriangleVertices> triangle_vertices;
    std::vector<Vec3f> vertex_normal;  // world space
    std::vector<TexCoord> vertex_uv;   // TEXCOORD_0
    /// TEXCOORD_1 .. TEXCOORD_7: extra_uv_sets[k - 1] holds set k per vertex, or is empty
    /// when no material's texture reads set k (then no vertex stores it).
    std::vector<std::vector<TexCoord>> extra_uv_sets;
    /// COLOR_0 as linear RGBA per vertex ((1, 1, 1, 1) where a primitive has none), or
    /// empty when no primitive has COLOR_0. Multiplies the base colour and alpha.
    std::vector<Rgba> vertex_color;
    /// World-space tangents for normal mapping (scene/tangents.h): empty unless a triangle
    /// uses a normal-mapped material, else as long as vertex_normal.
    std::vector<VertexTangent> vertex_tangent;

    std::vector<Material> materials;  // the file's materials, then the default one if used
    std::vector<Texture> textures;
    std::vector<PunctualLight> lights;
    LightUnits light_units = LightUnits::photometric;  // how the load read their intensities
    ShadingConvention shading = ShadingConvention::gltf;  // --shading, applied by the load
    /// Area lights: non-degenerate triangles whose material is emissive, ascending.
    std::vector<std::uint32_t> emissive_triangles;
    std::vector<Camera> cameras;  // in walk order (node order), one per camera node
    Bounds3f bounds;              // world bounds of the (finite) vertices
    /// Meshes drawn by several nodes without copies (scene/instances.h): empty unless the
    /// load used Instancing::automatic and some mesh qualified. Prototype triangles follow
    /// the world-space ones in the arrays above, in object space.
    std::vector<MeshPrototype> prototypes;
    std::vector<MeshInstance> instances;

    // What the load found, for `tripla --info` and the tests.
    std::size_t mesh_count = 0;            // meshes referenced by the walked nodes
    std::size_t instance_count = 0;        // nodes with a mesh visited by the walk
    /// Triangles the render traces, counting each instance's prototype once per instance
    /// (= triangles.size() when nothing is instanced).
    std::uint64_t drawn_triangle_count = 0;
    std::size_t degenerate_triangles = 0;  // zero-area triangles (geom/triangle_geometry.h)
    std::size_t strip_fan_triangles = 0;   // triangles converted from strips and fans
    std::size_t skipped_primitives = 0;    // points and lines
    std::vector<std::string> warnings;     // one line each, without the file name
    std::filesystem::path source;
    /// Every file the load opened (scene/gltf_load.h), the scene file first.
    std::vector<SceneInputFile> input_files;
    /// 64-bit FNV-1a of the bytes the load read: the scene file, then each external file
    /// (its URI relative to the scene, NUL, its bytes) in the order tinygltf read them.
    /// scene/scene_hash.h records it in every render's provenance.
    std::uint64_t content_hash = 0;
    /// The peak of the loader's memory estimate (io/memory_budget.h), in bytes.
    std::uint64_t estimated_bytes = 0;
};

/// The flattened (world-space) triangles are [0, world_triangle_count(s)) (scene/instances.h).
inline std::uint32_t world_triangle_count(const Scene& s) noexcept {
    return s.prototypes.empty() ? static_cast<std::uint32_t>(s.triangles.size()) : s.prototypes.front().first_triangle;
}

}  // namespace tripla
