#pragma once
/// Internal to the glTF loader (gltf_load.cpp and the gltf_*.cpp files it calls): the state
/// of one load, the checked accessors into tinygltf's model, and the steps of the load that
/// live in their own files. Not a public header.
#include <tiny_gltf.h>

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <map>
#include <set>
#include <tuple>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include "io/memory_budget.h"
#include "io/message_text.h"
#include "io/scene_error.h"
#include "scene/accessor_reader.h"
#include "scene/load_options.h"
#include "scene/scene.h"
#include "scene/tangents.h"

namespace tripla::detail {

// Not io/scene_error.h's fail_file: messages below the loader name no file, because
// load_gltf prefixes the file name to every SceneError once (gltf_load.cpp).
[[noreturn]] inline void fail(const std::string& msg) { throw SceneError(msg); }

/// obj[key] as a finite number, `fallback` when obj is not an object or lacks the key.
inline double number_or(const tinygltf::Value& obj, const char* key, double fallback,
                        const std::string& what) {
    if (!obj.IsObject() || !obj.Has(key)) return fallback;
    const tinygltf::Value& v = obj.Get(key);
    if (!v.IsNumber() || !std::isfinite(v.GetNumberAsDouble()))
        fail(what + ": " + key + " must be a finite number");
    return v.GetNumberAsDouble();
}

/// A number for messages, short: "1e+300", "0.01".
inline std::string number_text(double x) {
    char text[32];
    std::snprintf(text, sizeof text, "%.6g", x);
    return text;
}

/// x rounded to float, which must stay finite (a finite double such as 1e300 becomes inf).
/// Throws SceneError naming `what` and the value.
inline float finite_float(double x, const std::string& what) {
    const auto f = static_cast<float>(x);
    if (!std::isfinite(f)) fail(what + " " + number_text(x) + " does not fit in a float (max 3.4e38)");
    return f;
}

class GltfContext {
  public:
    GltfContext(const tinygltf::Model& m, const LoadOptions& o, Scene& s)
        : model(m), options(o), scene(s) {}

    const tinygltf::Model& model;
    const LoadOptions& options;
    Scene& scene;
    MemoryBudget* budget = nullptr;  // the load's (io/memory_budget.h); set before use
    std::uint32_t rays_prim_id = 0;  // running RAYS.md primID over mode-4 triangles
    std::size_t draw = 0;            // 1-based walk index of the node whose mesh is being added
    /// The file uses KHR_mesh_quantization: attributes may have its integer types
    /// (read_attribute); set by check_extensions.
    bool mesh_quantization = false;

    /// Records a warning once (repeats of the same text are dropped), as one printable line
    /// whatever names from the file it quotes (io/message_text.h).
    void warn(const std::string& w) {
        std::string line = one_line(w, 400, 200);
        if (warned_.insert(line).second) scene.warnings.push_back(std::move(line));
    }

    /// Converts every material of the file (gltf_materials.cpp).
    void load_materials();
    /// Scene material index for a primitive's `material` (-1 = the default material).
    std::uint32_t material_index(int gltf_material, const std::string& what);
    bool material_needs_uv(std::uint32_t material) const;
    /// Bit k set: a texture of the material reads TEXCOORD_k (gltf_materials.cpp).
    std::uint32_t material_uv_sets(std::uint32_t material) const;
    /// Bit k set: some material reads TEXCOORD_k, so every vertex stores set k.
    std::uint32_t scene_uv_sets = 0;
    /// A primitive with COLOR_0 has been read: every vertex from then on stores a colour.
    bool vertex_colors = false;
    /// True when the material reads a normal texture, so its vertices need tangents.
    bool material_needs_tangents(std::uint32_t material) const;
    /// True once load_materials found a normal-mapped material: from then on every vertex
    /// of the scene gets a tangent (zero-cost default for the others), so
    /// Scene::vertex_tangent stays parallel to vertex_normal.
    bool scene_needs_tangents = false;
    void add_camera(int camera, const Mat4d& world_from_camera, const std::string& what);
    void add_light(const tinygltf::Value& node_extension, const Mat4d& world_from_light,
                   const std::string& what);
    /// Appends the default material if used and drops uvs when no material reads them.
    void finish();

    /// The uv set and KHR_texture_transform of a textureInfo (texCoord, extensions), checked.
    TextureMapping texture_mapping(int tex_coord, const tinygltf::ExtensionMap& extensions,
                                   const std::string& what);

  private:
    /// normalTexture and its scale (gltf_material_extensions.cpp).
    /// A texture with its uv set and KHR_texture_transform (stored in `mapping`); -1 and the
    /// identity mapping for a set beyond kMaxUvSets, with a warning (gltf_materials.cpp).
    std::int32_t mapped_texture_index(const tinygltf::TextureInfo& info, bool srgb, const std::string& what,
                                      TextureMapping& mapping);
    void load_normal_texture(const tinygltf::Material& gm, Material& m, const std::string& what);
    /// KHR_materials_transmission, KHR_materials_ior and KHR_materials_volume
    /// (gltf_material_extensions.cpp).
    void load_transmission_extensions(const tinygltf::Material& gm, Material& m,
                                      const std::string& what);
    /// KHR_materials_clearcoat and KHR_materials_sheen (gltf_material_extensions.cpp).
    void load_layer_extensions(const tinygltf::Material& gm, Material& m, const std::string& what);
    std::int32_t texture_index(const tinygltf::TextureInfo& info, bool srgb,
                               const std::string& what);

    std::set<std::string> warned_;
    bool default_material_used_ = false;
    std::map<std::pair<int, bool>, std::int32_t> textures_;  // (glTF texture, sRGB) -> index
    // (image, sRGB, wrap S, wrap T, filter) -> index: glTF textures that share an image and
    // sampling share one decoded Texture, so an image is decoded once however many
    // textures name it.
    std::map<std::tuple<int, bool, int, int, int>, std::int32_t> decoded_;
};

enum class AllowNormalized { no, yes };

/// The bytes of buffer view `index`, checked to lie inside their buffer; its byteStride goes
/// to *stride when stride is not null. `user` names the referrer in the error message.
std::span<const unsigned char> view_bytes(const GltfContext& cx, int index,
                                          const std::string& user, std::size_t* stride);

/// Components of a glTF accessor type code: 1 to 4 for SCALAR to VEC4, 0 for matrices and
/// invalid codes (which the readers reject).
int components_of(int type) noexcept;

/// Checked AccessorLayout of accessor `index` (array indices, buffer view inside its
/// buffer, the size guard of LoadOptions); the reader checks the rest.
AccessorLayout layout_of(const GltfContext& cx, int index);

/// Reads an attribute accessor that must be a VEC<components> of float, or (with
/// AllowNormalized::yes) normalized u8/u16, or, when the file uses KHR_mesh_quantization,
/// one of the integer types that extension allows for `semantic`.
std::vector<double> read_attribute(const GltfContext& cx, int index, int components,
                                   const char* semantic, AllowNormalized allow);

/// One primitive's data for primitive_tangents (gltf_tangents.cpp): object-space values as
/// read (normals and uvs may be empty), the triangle corner list, and the node transform.
/// `uvs` is the normal texture's set and `uv_mapping` its KHR_texture_transform: MikkTSpace
/// runs on the transformed uvs, so the tangent frame follows the texture's own axes (a
/// rotated normal map is lit as the rotated map, not as the unrotated one).
struct PrimitiveTangentInput {
    const std::vector<double>& positions;
    const std::vector<double>& normals;
    const std::vector<double>& uvs;
    const TextureMapping& uv_mapping;
    const std::vector<std::uint32_t>& corners;
    int tangent_accessor = -1;
    const Mat4d& world_from_object;
    bool mirrored = false;
    std::string what;
};

/// The world-space tangent of each corner: TANGENT when given with NORMAL, else
/// MikkTSpace. Throws SceneError for a bad TANGENT accessor.
std::vector<VertexTangent> primitive_tangents(GltfContext& cx, const PrimitiveTangentInput& in);

/// extensionsRequired must name only supported_extensions() (gltf_load.h); an unsupported
/// entry of extensionsUsed is a warning (gltf_extension_check.cpp).
void check_extensions(GltfContext& cx);

/// A node's mesh to draw, with the node's world matrix.
struct MeshDraw {
    int mesh;
    Mat4d world_from_object;
};

/// The nodes of scene `scene_index` in depth-first pre-order (shared/RAYS.md, "primID
/// order"): adds their cameras and lights and appends their meshes to `draws`
/// (gltf_nodes.cpp).
void walk_scene(GltfContext& cx, int scene_index, std::vector<MeshDraw>& draws);

/// A node's EXT_mesh_gpu_instancing: the number of instances its attributes give (0 without
/// the extension, 1 when it names none of TRANSLATION, ROTATION and SCALE), checked to
/// agree across the attributes (gltf_gpu_instancing.cpp).
std::uint64_t gpu_instance_count(const GltfContext& cx, const tinygltf::Node& n, int node);

/// Appends one draw of the node's mesh per EXT_mesh_gpu_instancing instance, with
/// `world_from_node` x T x R x S, reserving the attributes' values in the budget before they
/// are read; walk_scene has reserved the draws (gltf_gpu_instancing.cpp).
void add_gpu_instances(GltfContext& cx, const tinygltf::Node& n, int node, const Mat4d& world_from_node,
                       std::vector<MeshDraw>& draws);

/// Adds the walked nodes' meshes in walk order, flattened or instanced by
/// LoadOptions::instancing (gltf_instancing.cpp).
void add_mesh_draws(GltfContext& cx, const std::vector<MeshDraw>& draws);

/// Appends the triangles of one primitive of one mesh instance, or (prototype = true) of a
/// mesh stored once in object space for instancing (scene/instances.h): no RAYS.md primIDs,
/// no world bounds, no area lights (gltf_primitives.cpp).
void add_primitive(GltfContext& cx, const Mat4d& world_from_object, int mesh_index, int prim_index,
                   bool prototype = false);

}  // namespace tripla::detail
