// One glTF primitive -> the scene's triangles and vertices: the primitive's mode and
// material decide what is read, the memory estimate is charged before any value is read,
// the accessors are read and checked, positions are placed in the world in double and
// rounded once, and the triangles are appended with their vertices (shared when the file
// gives normals, one per corner with the face normal otherwise).
#include <cmath>
#include <cstdint>
#include <limits>
#include <optional>
#include <string>
#include <unordered_map>
#include <utility>
#include <vector>

#include "geom/triangle_geometry.h"
#include "scene/accessor_reader.h"
#include "scene/gltf_context.h"
#include "scene/gltf_vertex_extras.h"

namespace tripla::detail {

namespace {

// The vertex indices of a primitive's triangles, three per triangle, from its index list
// (or 0..n-1) and its mode. Strip and fan follow the glTF 2.0 spec, section 3.7.2.1:
// strip triangle i = (i, i + 1 + i%2, i + 2 - i%2), fan triangle i = (i + 1, i + 2, 0).
std::vector<std::uint32_t> triangle_corners(std::vector<std::uint32_t> idx, int mode,
                                            int accessor, const std::string& what) {
    const std::size_t n = idx.size();
    if (mode == TINYGLTF_MODE_TRIANGLES) {
        if (n % 3 != 0)
            fail(what + ": " + std::to_string(n) + " vertices" +
                 (accessor >= 0 ? " (accessor " + std::to_string(accessor) + ")" : "") +
                 " is not a multiple of 3 for TRIANGLES");
        return idx;
    }
    std::vector<std::uint32_t> out;
    if (n < 3) return out;
    out.reserve(3 * (n - 2));
    for (std::size_t i = 0; i + 2 < n; ++i) {
        if (mode == TINYGLTF_MODE_TRIANGLE_STRIP) {
            out.push_back(idx[i]);
            out.push_back(idx[i + 1 + i % 2]);
            out.push_back(idx[i + 2 - i % 2]);
        } else {
            out.push_back(idx[i + 1]);
            out.push_back(idx[i + 2]);
            out.push_back(idx[0]);
        }
    }
    return out;
}

Vec3d vec3_at(const std::vector<double>& v, std::size_t i) {
    return {v[3 * i], v[3 * i + 1], v[3 * i + 2]};
}

// The accessor of a primitive's attribute `name`, -1 when it has none.
int attribute_accessor(const tinygltf::Primitive& p, const char* name) {
    const auto it = p.attributes.find(name);
    return it == p.attributes.end() ? -1 : it->second;
}

// What a triangle primitive is and what its material needs, known before any value is read.
struct PrimitivePlan {
    const tinygltf::Primitive& p;
    std::string what;  // "mesh M primitive P", for messages
    int mode = TINYGLTF_MODE_TRIANGLES;
    int position_accessor = -1;
    std::uint32_t material = 0;
    bool needs_uv = false;
    // Tangents are stored for every vertex of a scene with a normal-mapped material (so the
    // array stays parallel to vertex_normal) and computed only for this material's own.
    bool stores_tangents = false;
    bool needs_tangents = false;
};

// The plan of primitive `prim_index` of mesh `mesh_index`, or nullopt when it is skipped
// with a warning (points and lines, no POSITION).
std::optional<PrimitivePlan> plan_primitive(GltfContext& cx, int mesh_index, int prim_index) {
    const tinygltf::Primitive& p =
        cx.model.meshes[static_cast<std::size_t>(mesh_index)].primitives[static_cast<std::size_t>(
            prim_index)];
    const std::string what =
        "mesh " + std::to_string(mesh_index) + " primitive " + std::to_string(prim_index);
    const int mode = p.mode == -1 ? TINYGLTF_MODE_TRIANGLES : p.mode;
    if (mode >= TINYGLTF_MODE_POINTS && mode <= TINYGLTF_MODE_LINE_STRIP) {
        ++cx.scene.skipped_primitives;
        cx.warn("points and lines are not rendered; primitives skipped");
        return std::nullopt;
    }
    if (mode < TINYGLTF_MODE_TRIANGLES || mode > TINYGLTF_MODE_TRIANGLE_FAN)
        fail(what + ": mode " + std::to_string(p.mode) + " is not a glTF mode");
    if (!p.targets.empty()) cx.warn("morph targets are not supported; base shapes used");

    const int pos_acc = attribute_accessor(p, "POSITION");
    if (pos_acc < 0) {
        cx.warn(what + " has no POSITION; skipped");
        return std::nullopt;
    }
    PrimitivePlan plan{p, what, mode, pos_acc};
    plan.material = cx.material_index(p.material, what);
    plan.needs_uv = cx.material_needs_uv(plan.material);
    plan.stores_tangents = cx.scene_needs_tangents;
    plan.needs_tangents = cx.material_needs_tangents(plan.material);
    return plan;
}

// The memory estimate before anything is read: the accessors' values in double and the
// index lists (freed when the primitive is done), then what the scene keeps per
// triangle and per vertex (scene/scene.h's arrays), for this instance of the mesh.
// Reserves both and returns the transient part, which the caller releases.
std::uint64_t reserve_primitive_memory(GltfContext& cx, const PrimitivePlan& plan, bool prototype) {
    const tinygltf::Primitive& p = plan.p;
    const std::uint64_t vertices = layout_of(cx, plan.position_accessor).count;
    const std::uint64_t index_count =
        p.indices >= 0 ? layout_of(cx, p.indices).count : vertices;
    const std::uint64_t triangles_est =
        plan.mode == TINYGLTF_MODE_TRIANGLES ? index_count / 3 : (index_count > 2 ? index_count - 2 : 0);
    const bool has_normals = attribute_accessor(p, "NORMAL") >= 0;
    const std::uint64_t per_vertex_read =
        3 * sizeof(double) + sizeof(Vec3f) + (has_normals ? 3 * sizeof(double) : 0) +
        (plan.needs_uv ? 2 * sizeof(double) : 0) + extras_read_bytes_per_vertex(cx, p, plan.material);
    // Tangents (gltf_tangents.cpp): per corner, MikkTSpace's copies of position, normal and
    // uv (8 doubles), its weld-table entry (8 words of key, an index and the hash node's
    // links: ~96 B), two corner arrays and its output, plus the world tangents.
    const std::uint64_t tangent_transient =
        plan.needs_tangents ? 3 * triangles_est *
                                  (8 * sizeof(double) + 96 + 2 * sizeof(std::uint32_t) +
                                   sizeof(std::uint8_t) + 2 * sizeof(VertexTangent) + sizeof(Vec3d))
                            : 0;
    const std::uint64_t transient =
        vertices * per_vertex_read + 2 * (index_count + 3 * triangles_est) * sizeof(std::uint32_t) +
        tangent_transient;
    // The scene's arrays grow by doubling and are shrunk only at the end, so up to twice
    // their final size is held during the load: counted twice. Measured: a 2M-triangle
    // scene holds 92 B per triangle after the load and peaks at 169 B per triangle above
    // the process's baseline (docs/reliability.md, memory estimate).
    const std::uint64_t kept_vertices = has_normals ? vertices : 3 * triangles_est;
    const std::uint64_t kept =
        2 * (triangles_est * (sizeof(Triangle) + 2 * sizeof(std::uint32_t) + sizeof(TriangleVertices)) +
             kept_vertices * (sizeof(Vec3f) + (plan.needs_uv ? sizeof(TexCoord) : 0) +
                              extras_kept_bytes_per_vertex(cx, p) +
                              (plan.stores_tangents ? sizeof(VertexTangent) : 0)));
    cx.budget->reserve(transient + kept,
                       plan.what + " (" + std::to_string(triangles_est) + " triangles, " +
                           (prototype ? std::string("stored once for its instances")
                                      : "instance " + std::to_string(cx.draw)) +
                           ")");
    return transient;
}

// A primitive's values as read and checked, in object space.
struct PrimitiveValues {
    std::vector<double> positions;  // 3 per vertex
    std::size_t vertex_count = 0;
    std::vector<std::uint32_t> corners;  // 3 per triangle, indices into the vertices
    std::vector<double> normals;         // 3 per vertex, or empty
    std::vector<double> uvs;             // TEXCOORD_0, 2 per vertex, or empty
    VertexExtras extras;
};

// The triangles' corners from the index list, each index checked against the vertex count,
// or from 0..n-1 when the primitive has no indices.
std::vector<std::uint32_t> read_corners(const GltfContext& cx, const PrimitivePlan& plan,
                                        std::size_t vertex_count) {
    const tinygltf::Primitive& p = plan.p;
    std::vector<std::uint32_t> idx;
    if (p.indices >= 0) {
        idx = read_indices(layout_of(cx, p.indices));
        for (const std::uint32_t i : idx)
            if (i >= vertex_count)
                fail("accessor " + std::to_string(p.indices) + ": index " + std::to_string(i) +
                     " out of range for " + std::to_string(vertex_count) + " vertices");
    } else if (p.indices < -1) {
        fail(plan.what + ": indices " + std::to_string(p.indices) + " is not an accessor");
    } else {
        idx.resize(vertex_count);
        for (std::size_t i = 0; i < vertex_count; ++i) idx[i] = static_cast<std::uint32_t>(i);
    }
    return triangle_corners(std::move(idx), plan.mode, p.indices, plan.what);
}

PrimitiveValues read_primitive(GltfContext& cx, const PrimitivePlan& plan) {
    const tinygltf::Primitive& p = plan.p;
    const std::string& what = plan.what;
    PrimitiveValues v;
    v.positions = read_attribute(cx, plan.position_accessor, 3, "POSITION", AllowNormalized::no);
    v.vertex_count = v.positions.size() / 3;
    v.corners = read_corners(cx, plan, v.vertex_count);
    if (const int a = attribute_accessor(p, "NORMAL"); a >= 0) {
        v.normals = read_attribute(cx, a, 3, "NORMAL", AllowNormalized::no);
        if (v.normals.size() != v.positions.size())
            fail(what + ": NORMAL has " + std::to_string(v.normals.size() / 3) +
                 " vertices, POSITION " + std::to_string(v.vertex_count));
    }
    if (plan.needs_uv) {
        if (const int a = attribute_accessor(p, "TEXCOORD_0"); a >= 0) {
            v.uvs = read_attribute(cx, a, 2, "TEXCOORD_0", AllowNormalized::yes);
            if (v.uvs.size() / 2 != v.vertex_count)
                fail(what + ": TEXCOORD_0 has " + std::to_string(v.uvs.size() / 2) +
                     " vertices, POSITION " + std::to_string(v.vertex_count));
        } else {
            cx.warn(what + ": its material has textures but there is no TEXCOORD_0; uv (0, 0) "
                           "used");
        }
    }
    v.extras = read_vertex_extras(cx, p, plan.material, v.vertex_count, what);
    return v;
}

// Positions in double, then rounded once to float (shared/RAYS.md).
std::vector<Vec3f> world_positions(const PrimitivePlan& plan, const PrimitiveValues& v,
                                   const Mat4d& world_from_object) {
    std::vector<Vec3f> world(v.vertex_count);
    for (std::size_t i = 0; i < v.vertex_count; ++i) {
        const Vec3d o = vec3_at(v.positions, i);
        const Vec3d w = transform_point(world_from_object, o);
        const auto wf = static_cast<Vec3f>(w);
        if (!is_finite(o) || !is_finite(wf))
            fail("accessor " + std::to_string(plan.position_accessor) + ": POSITION of vertex " +
                 std::to_string(i) + " is not finite" +
                 (is_finite(o) ? " after the node transform" : ""));
        world[i] = wf;
    }
    return world;
}

// The primitive placed by its node.
struct PlacedPrimitive {
    std::vector<Vec3f> world;  // per vertex
    // glTF 2.0 spec 3.7.2.1: a negative determinant of the world matrix flips the winding,
    // so the computed face normal is negated to stay on the front side.
    bool mirrored = false;
    std::optional<Mat4d> object_from_world;    // for the normals; nullopt when singular
    std::vector<VertexTangent> corner_tangent;  // per corner, normal-mapped primitives only
};

// Shared vertices: one scene vertex per file vertex (the file gives normals); else one per
// corner.
bool shares_vertices(const PrimitiveValues& v) { return !v.normals.empty(); }

std::size_t new_vertex_count(const PrimitiveValues& v) {
    return shares_vertices(v) ? v.vertex_count : v.corners.size();
}

// Vertex and triangle indices are 32-bit, and kNoRaysPrimId is reserved.
void check_scene_capacity(const GltfContext& cx, const PrimitivePlan& plan, const PrimitiveValues& v) {
    const Scene& s = cx.scene;
    const std::size_t first_vertex = s.vertex_normal.size();
    const std::size_t tri_count = v.corners.size() / 3;
    // Tangent seams can copy shared vertices, at most one per corner.
    const std::size_t seam_copies = shares_vertices(v) && plan.needs_tangents ? v.corners.size() : 0;
    if (first_vertex + new_vertex_count(v) + seam_copies > std::numeric_limits<std::uint32_t>::max() ||
        s.triangles.size() + tri_count >= kNoRaysPrimId)
        fail(plan.what + ": the scene exceeds 2^32 vertices or triangles");
}

// World-space tangent of each corner (normal-mapped primitives only). Corners of one
// shared vertex may differ (a MikkTSpace mirror seam): such a corner gets its own copy
// of the vertex (VertexWriter::with_tangent).
// MikkTSpace reads the normal texture's own uv set and transform.
std::vector<VertexTangent> corner_tangents(GltfContext& cx, const PrimitivePlan& plan,
                                           const PrimitiveValues& v, const Mat4d& world_from_object,
                                           bool mirrored) {
    if (!plan.needs_tangents) return {};
    const TextureMapping& nm = cx.scene.materials[plan.material].tangent_mapping();
    return primitive_tangents(cx, {v.positions, v.normals, nm.uv_set == 0 ? v.uvs : v.extras.uv[nm.uv_set], nm,
                                   v.corners, attribute_accessor(plan.p, "TANGENT"), world_from_object, mirrored,
                                   plan.what});
}

// Appends one primitive's vertices to the scene's per-vertex arrays.
class VertexWriter {
  public:
    VertexWriter(GltfContext& cx, const PrimitivePlan& plan, const PrimitiveValues& v, bool has_tangents)
        : cx_(cx), s_(cx.scene), plan_(plan), v_(v), first_vertex_(cx.scene.vertex_normal.size()),
          tangent_set_(has_tangents ? new_vertex_count(v) : 0, false) {}

    // The scene index of the primitive's first vertex.
    std::size_t first_vertex() const { return first_vertex_; }

    // Appends file vertex `src` with normal `n`, normalized (zero when n is zero or not finite).
    void push(Vec3d n, std::size_t src) {
        if (plan_.stores_tangents) s_.vertex_tangent.push_back(VertexTangent{});
        const double len = length(n);
        s_.vertex_normal.push_back(len > 0 && std::isfinite(len) ? static_cast<Vec3f>(n / len)
                                                                 : Vec3f{0, 0, 0});
        TexCoord uv;
        if (!v_.uvs.empty()) {
            uv.u = static_cast<float>(v_.uvs[2 * src]);
            uv.v = static_cast<float>(v_.uvs[2 * src + 1]);
        }
        s_.vertex_uv.push_back(uv);
        push_vertex_extras(cx_, v_.extras, src);
    }

    // Every file vertex, with its normal in world space.
    void push_shared(const std::optional<Mat4d>& object_from_world) {
        for (std::size_t i = 0; i < v_.vertex_count; ++i) {
            const Vec3d n = object_from_world ? transform_normal(*object_from_world,
                                                                 vec3_at(v_.normals, i))
                                              : Vec3d{0, 0, 0};
            push(n, i);
        }
    }

    // The scene vertex of shared vertex v carrying tangent `tangent`: v itself when it has
    // no tangent yet or the same one, else a copy (one per distinct tangent).
    std::uint32_t with_tangent(std::uint32_t v, const VertexTangent& tangent) {
        const auto scene_v = static_cast<std::uint32_t>(first_vertex_ + v);
        if (!tangent_set_[v]) {
            tangent_set_[v] = true;
            s_.vertex_tangent[scene_v] = tangent;
            return scene_v;
        }
        if (s_.vertex_tangent[scene_v] == tangent) return scene_v;
        for (auto [it, end] = copies_.equal_range(v); it != end; ++it)
            if (s_.vertex_tangent[it->second] == tangent) return it->second;
        const auto copy = static_cast<std::uint32_t>(s_.vertex_normal.size());
        s_.vertex_normal.push_back(s_.vertex_normal[scene_v]);
        s_.vertex_uv.push_back(s_.vertex_uv[scene_v]);
        copy_vertex_extras(cx_, scene_v);
        s_.vertex_tangent.push_back(tangent);
        copies_.emplace(v, copy);
        return copy;
    }

  private:
    GltfContext& cx_;
    Scene& s_;
    const PrimitivePlan& plan_;
    const PrimitiveValues& v_;
    std::size_t first_vertex_;
    std::vector<bool> tangent_set_;
    std::unordered_multimap<std::uint32_t, std::uint32_t> copies_;  // vertex v -> its copies
};

// Appends the triangles with their materials, RAYS.md primIDs and corner vertices; a drawn
// (not prototype) primitive also adds its emitting triangles and grows the world bounds.
void append_triangles(GltfContext& cx, const PrimitivePlan& plan, const PrimitiveValues& v,
                      const PlacedPrimitive& placed, VertexWriter& vertices, bool prototype) {
    Scene& s = cx.scene;
    const std::vector<std::uint32_t>& corners = v.corners;
    const std::vector<VertexTangent>& corner_tangent = placed.corner_tangent;
    const std::uint32_t material = plan.material;
    const bool shared_vertices = shares_vertices(v);
    const std::size_t tri_count = corners.size() / 3;
    for (std::size_t t = 0; t < tri_count; ++t) {
        const std::uint32_t c0 = corners[3 * t], c1 = corners[3 * t + 1], c2 = corners[3 * t + 2];
        const Triangle tri{placed.world[c0], placed.world[c1], placed.world[c2]};
        const auto tri_index = static_cast<std::uint32_t>(s.triangles.size());
        s.triangles.push_back(tri);
        s.triangle_material.push_back(material);
        s.raysmd_prim_id.push_back(plan.mode == TINYGLTF_MODE_TRIANGLES && !prototype ? cx.rays_prim_id++
                                                                                      : kNoRaysPrimId);
        const std::optional<TriangleGeometry> g = triangle_geometry(tri.v0, tri.v1, tri.v2);
        if (!g) ++s.degenerate_triangles;
        if (shared_vertices && !corner_tangent.empty()) {
            s.triangle_vertices.push_back({vertices.with_tangent(c0, corner_tangent[3 * t]),
                                           vertices.with_tangent(c1, corner_tangent[3 * t + 1]),
                                           vertices.with_tangent(c2, corner_tangent[3 * t + 2])});
        } else if (shared_vertices) {
            const auto base = static_cast<std::uint32_t>(vertices.first_vertex());
            s.triangle_vertices.push_back({base + c0, base + c1, base + c2});
        } else {
            const Vec3d n = g ? (placed.mirrored ? -g->n : g->n) : Vec3d{0, 0, 0};
            const auto base = static_cast<std::uint32_t>(s.vertex_normal.size());
            vertices.push(n, c0);
            vertices.push(n, c1);
            vertices.push(n, c2);
            if (!corner_tangent.empty())
                for (std::uint32_t k = 0; k < 3; ++k) s.vertex_tangent[base + k] = corner_tangent[3 * t + k];
            s.triangle_vertices.push_back({base, base + 1, base + 2});
        }
        if (prototype) continue;
        if (g && s.materials.size() > material && s.materials[material].is_emissive())
            s.emissive_triangles.push_back(tri_index);
        s.bounds = expand(expand(expand(s.bounds, tri.v0), tri.v1), tri.v2);
    }
    if (plan.mode != TINYGLTF_MODE_TRIANGLES) s.strip_fan_triangles += tri_count;
}

}  // namespace

void add_primitive(GltfContext& cx, const Mat4d& world_from_object, int mesh_index, int prim_index,
                   bool prototype) {
    const std::optional<PrimitivePlan> plan = plan_primitive(cx, mesh_index, prim_index);
    if (!plan) return;
    const std::uint64_t transient = reserve_primitive_memory(cx, *plan, prototype);
    const PrimitiveValues values = read_primitive(cx, *plan);
    PlacedPrimitive placed;
    placed.world = world_positions(*plan, values, world_from_object);
    placed.mirrored = determinant3(world_from_object) < 0;
    placed.object_from_world = inverse(world_from_object);
    check_scene_capacity(cx, *plan, values);
    placed.corner_tangent = corner_tangents(cx, *plan, values, world_from_object, placed.mirrored);
    VertexWriter vertices(cx, *plan, values, !placed.corner_tangent.empty());
    begin_vertex_extras(cx, values.extras);
    if (shares_vertices(values)) vertices.push_shared(placed.object_from_world);
    append_triangles(cx, *plan, values, placed, vertices, prototype);
    cx.budget->release(transient);
}

}  // namespace tripla::detail
