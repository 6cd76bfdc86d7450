// glTF 2.0 -> Scene. tinygltf parses the JSON and resolves buffers; everything it leaves
// unchecked (indices into arrays, byte ranges, value ranges, the node graph) is checked here
// before use, so a malformed file becomes one SceneError. Images are not decoded by
// tinygltf (its stb build): a loader callback keeps the encoded bytes and
// scene/gltf_materials.cpp decodes them with OpenImageIO.
#include "scene/gltf_load.h"

#include <tiny_gltf.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>
#include <fstream>
#include <iterator>
#include <limits>
#include <sstream>
#include <unordered_map>

#include <sys/stat.h>

#include "geom/triangle_geometry.h"
#include "math/float_bits.h"
#include "scene/scene_hash.h"
#include "scene/accessor_reader.h"
#include "scene/gltf_context.h"
#include "scene/gltf_json_check.h"
#include "scene/gltf_vertex_extras.h"
#include "io/message_text.h"
#include "io/regular_file.h"

namespace tripla {

namespace detail {

std::span<const unsigned char> view_bytes(const GltfContext& cx, int index,
                                          const std::string& user, std::size_t* stride) {
    const tinygltf::Model& m = cx.model;
    if (index < 0 || static_cast<std::size_t>(index) >= m.bufferViews.size())
        fail(user + " refers to bufferView " + std::to_string(index) + ", but the file has " +
             std::to_string(m.bufferViews.size()) + " buffer views");
    const tinygltf::BufferView& v = m.bufferViews[static_cast<std::size_t>(index)];
    const std::string what = "bufferView " + std::to_string(index);
    if (v.buffer < 0 || static_cast<std::size_t>(v.buffer) >= m.buffers.size())
        fail(what + " refers to buffer " + std::to_string(v.buffer) + ", but the file has " +
             std::to_string(m.buffers.size()) + " buffers");
    const std::vector<unsigned char>& data = m.buffers[static_cast<std::size_t>(v.buffer)].data;
    std::size_t end = 0;
    if (v.byteLength == 0) fail(what + ": byteLength is 0");
    if (__builtin_add_overflow(v.byteOffset, v.byteLength, &end) || end > data.size())
        fail(what + ": bytes [" + std::to_string(v.byteOffset) + ", " +
             std::to_string(v.byteOffset) + " + " + std::to_string(v.byteLength) +
             ") are outside buffer " + std::to_string(v.buffer) + " of " +
             std::to_string(data.size()) + " bytes");
    if (stride != nullptr) *stride = v.byteStride;
    return {data.data() + v.byteOffset, v.byteLength};
}

namespace {

int components_of(int type) noexcept {
    switch (type) {
        case TINYGLTF_TYPE_SCALAR:
            return 1;
        case TINYGLTF_TYPE_VEC2:
            return 2;
        case TINYGLTF_TYPE_VEC3:
            return 3;
        case TINYGLTF_TYPE_VEC4:
            return 4;
        default:
            return 0;  // matrices and invalid codes: the reader rejects them
    }
}

}  // namespace

AccessorLayout layout_of(const GltfContext& cx, int index) {
    const tinygltf::Model& m = cx.model;
    if (index < 0 || static_cast<std::size_t>(index) >= m.accessors.size())
        fail("accessor " + std::to_string(index) + " does not exist (the file has " +
             std::to_string(m.accessors.size()) + " accessors)");
    const tinygltf::Accessor& acc = m.accessors[static_cast<std::size_t>(index)];
    const std::string what = "accessor " + std::to_string(index);
    AccessorLayout a;
    a.index = index;
    a.component_type = acc.componentType;
    a.components = components_of(acc.type);
    a.normalized = acc.normalized;
    a.count = acc.count;
    a.byte_offset = acc.byteOffset;
    std::size_t values = 0;
    if (__builtin_mul_overflow(acc.count, static_cast<std::size_t>(std::max(a.components, 1)),
                               &values) ||
        values > cx.options.max_accessor_bytes / sizeof(double))
        fail(what + ": count " + std::to_string(acc.count) + " is too large");
    if (acc.bufferView >= 0) {
        a.has_view = true;
        a.view = view_bytes(cx, acc.bufferView, what, &a.byte_stride);
    } else if (acc.bufferView < -1) {
        fail(what + ": bufferView " + std::to_string(acc.bufferView) + " is negative");
    }
    if (acc.sparse.isSparse) {
        if (acc.sparse.count <= 0 || acc.sparse.indices.byteOffset < 0 ||
            acc.sparse.values.byteOffset < 0)
            fail(what + ": sparse count and byte offsets must be positive");
        SparseLayout s;
        s.count = static_cast<std::size_t>(acc.sparse.count);
        s.index_component_type = acc.sparse.indices.componentType;
        s.indices_view = view_bytes(cx, acc.sparse.indices.bufferView, what + " sparse indices",
                                    nullptr);
        s.indices_offset = static_cast<std::size_t>(acc.sparse.indices.byteOffset);
        s.values_view =
            view_bytes(cx, acc.sparse.values.bufferView, what + " sparse values", nullptr);
        s.values_offset = static_cast<std::size_t>(acc.sparse.values.byteOffset);
        a.sparse = s;
    }
    return a;
}

std::vector<double> read_attribute(const GltfContext& cx, int index, int components,
                                   const char* semantic, AllowNormalized allow) {
    const AccessorLayout a = layout_of(cx, index);
    const std::string what = "accessor " + std::to_string(index) + " (" + semantic + ")";
    if (a.components != components)
        fail(what + ": must be VEC" + std::to_string(components));
    const auto t = static_cast<ComponentType>(a.component_type);
    const bool normalized_ok = allow == AllowNormalized::yes && a.normalized &&
                               (t == ComponentType::u8 || t == ComponentType::u16);
    if (t != ComponentType::f32 && !normalized_ok)
        fail(what + (allow == AllowNormalized::yes
                         ? ": must be FLOAT or normalized UNSIGNED_BYTE/UNSIGNED_SHORT"
                         : ": must be FLOAT"));
    return read_accessor(a);
}

}  // namespace detail

namespace {

constexpr std::array<std::string_view, 7> kSupportedExtensions = {
    "KHR_lights_punctual",        "KHR_materials_emissive_strength", "KHR_materials_specular",
    "KHR_materials_transmission", "KHR_materials_ior",               "KHR_materials_volume",
    "KHR_texture_transform"};

bool keep_image_bytes(tinygltf::Image* image, int, std::string*, std::string*, int, int,
                      const unsigned char* bytes, int size, void*) {
    // Decoding is deferred to OpenImageIO (gltf_materials.cpp) and done only for images a
    // material uses, with the colour space that use implies. For an image in a bufferView,
    // tinygltf 2.7 passes bufferView.byteOffset/byteLength without checking them against the
    // buffer (found by tests/unit/scene/fuzz_gltf.cpp), so those bytes are not touched here;
    // gltf_materials.cpp reads them through the checked view_bytes instead.
    if (image->bufferView == -1) image->image.assign(bytes, bytes + size);
    image->width = image->height = image->component = 0;
    image->as_is = true;
    return true;
}

// The state tinygltf's file callbacks share with the load: every external file goes through
// read_external, so each is a regular file read up to the limits, charged to the budget and
// hashed (Scene::content_hash), and nothing outside the scene's directory is found.
struct FileReads {
    const LoadOptions* options = nullptr;
    MemoryBudget* budget = nullptr;
    std::string prefix;  // the base directory as tinygltf joins it, with its '/'
    std::uint64_t hash = fnv1a64_basis;
    std::string budget_error;  // set when a file would exceed the budget (not thrown
                               // through tinygltf's frames)
};

// tinygltf tries the base directory, then "." (the working directory); only the first is
// the glTF spec's resolution of a relative URI.
bool external_exists(const std::string& path, void* user) {
    const auto& r = *static_cast<const FileReads*>(user);
    if (!r.prefix.empty() && path.rfind(r.prefix, 0) != 0) return false;
    struct stat st {};
    return ::stat(path.c_str(), &st) == 0;  // any type: the read names what is wrong with it
}

// tinygltf's default runs wordexp(3) on the URI (shell expansion of `~` and `$VAR`): not
// for names that come from a file.
std::string external_path(const std::string& path, void*) { return path; }

bool read_external(std::vector<unsigned char>* out, std::string* err, const std::string& path,
                   void* user) {
    auto& r = *static_cast<FileReads*>(user);
    const std::string name = one_line(path.substr(std::min(r.prefix.size(), path.size())), 200);
    // The size is charged before the read, so a large file is refused without reading it.
    struct stat st {};
    const std::uint64_t size =
        ::stat(path.c_str(), &st) == 0 && S_ISREG(st.st_mode) ? static_cast<std::uint64_t>(st.st_size) : 0;
    try {
        r.budget->reserve(size, "file '" + name + "'");
    } catch (const MemoryBudgetError& e) {
        r.budget_error = e.what();
        if (err) *err = "over the memory limit";
        return false;
    }
    std::string why;
    if (!try_read_regular_file(path, r.options->max_file_bytes, *out, why)) {
        if (err) *err = why;
        return false;
    }
    r.hash = fnv1a64({reinterpret_cast<const unsigned char*>(name.c_str()), name.size() + 1}, r.hash);
    r.hash = fnv1a64(*out, r.hash);
    return true;
}

bool refuse_write(std::string* err, const std::string&, const std::vector<unsigned char>&,
                  void*) {
    if (err) *err = "tripla never writes through tinygltf";
    return false;
}

// tinygltf joins its messages with '\n'; one line each, without the trailing newline.
std::vector<std::string> split_lines(const std::string& s) {
    std::vector<std::string> out;
    std::istringstream in(s);
    for (std::string line; std::getline(in, line);)
        if (!line.empty()) out.push_back(line);
    return out;
}

void check_extensions(detail::GltfContext& cx) {
    const auto supported = [](const std::string& e) {
        return std::find(kSupportedExtensions.begin(), kSupportedExtensions.end(), e) !=
               kSupportedExtensions.end();
    };
    for (const std::string& e : cx.model.extensionsRequired)
        if (!supported(e))
            detail::fail("extensionsRequired names '" + e + "', which tripla does not support");
    for (const std::string& e : cx.model.extensionsUsed) {
        if (supported(e)) continue;
        // The layers Blender's Principled BSDF exports: say what the image loses.
        if (e == "KHR_materials_clearcoat")
            cx.warn("KHR_materials_clearcoat is not implemented: clearcoat layers are left out (each material "
                    "renders as its base layer)");
        else if (e == "KHR_materials_sheen")
            cx.warn("KHR_materials_sheen is not implemented: sheen layers are left out (each material renders "
                    "as its base layer)");
        else
            cx.warn("extension '" + e + "' is used but not supported; ignored");
    }
}

// Local transform of a node: `matrix` when present, else T·R·S.
Mat4d local_transform(const tinygltf::Node& n, int index) {
    const auto finite = [](const std::vector<double>& v) {
        return std::all_of(v.begin(), v.end(), [](double x) { return std::isfinite(x); });
    };
    const std::string what = "node " + std::to_string(index) + ": ";
    if (!n.matrix.empty()) {
        if (n.matrix.size() != 16 || !finite(n.matrix))
            detail::fail(what + "matrix must be 16 finite numbers");
        std::array<double, 16> m{};
        std::copy(n.matrix.begin(), n.matrix.end(), m.begin());
        return Mat4d::from_column_major(m);
    }
    Mat4d t, r, s;
    if (!n.translation.empty()) {
        if (n.translation.size() != 3 || !finite(n.translation))
            detail::fail(what + "translation must be 3 finite numbers");
        t = translation({n.translation[0], n.translation[1], n.translation[2]});
    }
    if (!n.rotation.empty()) {
        if (n.rotation.size() != 4 || !finite(n.rotation))
            detail::fail(what + "rotation must be 4 finite numbers");
        // rotation() treats a zero quaternion as no rotation; glTF requires a unit one, and
        // [0, 0, 0, 0] is what a broken exporter writes, so it is an error, not identity.
        if (n.rotation[0] == 0 && n.rotation[1] == 0 && n.rotation[2] == 0 && n.rotation[3] == 0)
            detail::fail(what + "rotation [0, 0, 0, 0] is not a unit quaternion; the node's "
                                "transform is degenerate");
        r = rotation(n.rotation[0], n.rotation[1], n.rotation[2], n.rotation[3]);
    }
    if (!n.scale.empty()) {
        if (n.scale.size() != 3 || !finite(n.scale))
            detail::fail(what + "scale must be 3 finite numbers");
        s = scaling({n.scale[0], n.scale[1], n.scale[2]});
    }
    return compose(t, compose(r, s));
}

// The vertex indices of a primitive's triangles, three per triangle, from its index list
// (or 0..n-1) and its mode. Strip and fan follow the glTF 2.0 spec, section 3.7.2.1:
// strip triangle i = (i, i + 1 + i%2, i + 2 - i%2), fan triangle i = (i + 1, i + 2, 0).
std::vector<std::uint32_t> triangle_corners(std::vector<std::uint32_t> idx, int mode,
                                            int accessor, const std::string& what) {
    const std::size_t n = idx.size();
    if (mode == TINYGLTF_MODE_TRIANGLES) {
        if (n % 3 != 0)
            detail::fail(what + ": " + std::to_string(n) + " vertices" +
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

// Appends the triangles of one primitive of one mesh instance, or (prototype = true) of a
// mesh stored once in object space for instancing (scene/instances.h): no RAYS.md primIDs,
// no world bounds, no area lights.
void add_primitive(detail::GltfContext& cx, const Mat4d& world_from_object, int mesh_index,
                   int prim_index, bool prototype = false) {
    const tinygltf::Primitive& p =
        cx.model.meshes[static_cast<std::size_t>(mesh_index)].primitives[static_cast<std::size_t>(
            prim_index)];
    const std::string what =
        "mesh " + std::to_string(mesh_index) + " primitive " + std::to_string(prim_index);
    const int mode = p.mode == -1 ? TINYGLTF_MODE_TRIANGLES : p.mode;
    if (mode >= TINYGLTF_MODE_POINTS && mode <= TINYGLTF_MODE_LINE_STRIP) {
        ++cx.scene.skipped_primitives;
        cx.warn("points and lines are not rendered; primitives skipped");
        return;
    }
    if (mode < TINYGLTF_MODE_TRIANGLES || mode > TINYGLTF_MODE_TRIANGLE_FAN)
        detail::fail(what + ": mode " + std::to_string(p.mode) + " is not a glTF mode");
    if (!p.targets.empty()) cx.warn("morph targets are not supported; base shapes used");

    const auto attribute = [&](const char* name) {
        const auto it = p.attributes.find(name);
        return it == p.attributes.end() ? -1 : it->second;
    };
    const int pos_acc = attribute("POSITION");
    if (pos_acc < 0) {
        cx.warn(what + " has no POSITION; skipped");
        return;
    }
    const std::uint32_t material = cx.material_index(p.material, what);
    const bool needs_uv = cx.material_needs_uv(material);
    // Tangents are stored for every vertex of a scene with a normal-mapped material (so the
    // array stays parallel to vertex_normal) and computed only for this material's own.
    const bool stores_tangents = cx.scene_needs_tangents;
    const bool needs_tangents = cx.material_needs_tangents(material);

    // The memory estimate before anything is read: the accessors' values in double and the
    // index lists (freed when the primitive is done), then what the scene keeps per
    // triangle and per vertex (scene/scene.h's arrays), for this instance of the mesh.
    const std::uint64_t vertices = detail::layout_of(cx, pos_acc).count;
    const std::uint64_t index_count =
        p.indices >= 0 ? detail::layout_of(cx, p.indices).count : vertices;
    const std::uint64_t triangles_est =
        mode == TINYGLTF_MODE_TRIANGLES ? index_count / 3 : (index_count > 2 ? index_count - 2 : 0);
    const bool has_normals = attribute("NORMAL") >= 0;
    const std::uint64_t per_vertex_read =
        3 * sizeof(double) + sizeof(Vec3f) + (has_normals ? 3 * sizeof(double) : 0) +
        (needs_uv ? 2 * sizeof(double) : 0) + detail::extras_read_bytes_per_vertex(cx, p, material);
    // Tangents (gltf_tangents.cpp): per corner, MikkTSpace's copies of position, normal and
    // uv (8 doubles), its weld-table entry (8 words of key, an index and the hash node's
    // links: ~96 B), two corner arrays and its output, plus the world tangents.
    const std::uint64_t tangent_transient =
        needs_tangents ? 3 * triangles_est *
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
             kept_vertices * (sizeof(Vec3f) + (needs_uv ? sizeof(TexCoord) : 0) +
                              detail::extras_kept_bytes_per_vertex(cx, p) +
                              (stores_tangents ? sizeof(VertexTangent) : 0)));
    cx.budget->reserve(transient + kept,
                       what + " (" + std::to_string(triangles_est) + " triangles, " +
                           (prototype ? std::string("stored once for its instances")
                                      : "instance " + std::to_string(cx.draw)) +
                           ")");

    const std::vector<double> pos =
        detail::read_attribute(cx, pos_acc, 3, "POSITION", detail::AllowNormalized::no);
    const std::size_t vertex_count = pos.size() / 3;

    std::vector<std::uint32_t> idx;
    if (p.indices >= 0) {
        idx = read_indices(detail::layout_of(cx, p.indices));
        for (const std::uint32_t i : idx)
            if (i >= vertex_count)
                detail::fail("accessor " + std::to_string(p.indices) + ": index " +
                             std::to_string(i) + " out of range for " +
                             std::to_string(vertex_count) + " vertices");
    } else if (p.indices < -1) {
        detail::fail(what + ": indices " + std::to_string(p.indices) + " is not an accessor");
    } else {
        idx.resize(vertex_count);
        for (std::size_t i = 0; i < vertex_count; ++i) idx[i] = static_cast<std::uint32_t>(i);
    }
    const std::vector<std::uint32_t> corners = triangle_corners(std::move(idx), mode, p.indices, what);
    const std::size_t tri_count = corners.size() / 3;

    std::vector<double> normals;
    if (const int a = attribute("NORMAL"); a >= 0) {
        normals = detail::read_attribute(cx, a, 3, "NORMAL", detail::AllowNormalized::no);
        if (normals.size() != pos.size())
            detail::fail(what + ": NORMAL has " + std::to_string(normals.size() / 3) +
                         " vertices, POSITION " + std::to_string(vertex_count));
    }
    std::vector<double> uvs;
    if (needs_uv) {
        if (const int a = attribute("TEXCOORD_0"); a >= 0) {
            uvs = detail::read_attribute(cx, a, 2, "TEXCOORD_0", detail::AllowNormalized::yes);
            if (uvs.size() / 2 != vertex_count)
                detail::fail(what + ": TEXCOORD_0 has " + std::to_string(uvs.size() / 2) +
                             " vertices, POSITION " + std::to_string(vertex_count));
        } else {
            cx.warn(what + ": its material has textures but there is no TEXCOORD_0; uv (0, 0) "
                           "used");
        }
    }

    const detail::VertexExtras extras = detail::read_vertex_extras(cx, p, material, vertex_count, what);

    // Positions in double, then rounded once to float (shared/RAYS.md).
    std::vector<Vec3f> world(vertex_count);
    for (std::size_t i = 0; i < vertex_count; ++i) {
        const Vec3d o = vec3_at(pos, i);
        const Vec3d w = transform_point(world_from_object, o);
        const auto wf = static_cast<Vec3f>(w);
        if (!is_finite(o) || !is_finite(wf))
            detail::fail("accessor " + std::to_string(pos_acc) + ": POSITION of vertex " +
                         std::to_string(i) + " is not finite" +
                         (is_finite(o) ? " after the node transform" : ""));
        world[i] = wf;
    }

    // glTF 2.0 spec 3.7.2.1: a negative determinant of the world matrix flips the winding,
    // so the computed face normal is negated to stay on the front side.
    const bool mirrored = determinant3(world_from_object) < 0;
    const std::optional<Mat4d> object_from_world = inverse(world_from_object);

    Scene& s = cx.scene;
    const std::size_t first_vertex = s.vertex_normal.size();
    const bool shared_vertices = !normals.empty();
    const std::size_t new_vertices = shared_vertices ? vertex_count : corners.size();
    // Tangent seams can copy shared vertices, at most one per corner.
    const std::size_t seam_copies = shared_vertices && needs_tangents ? corners.size() : 0;
    if (first_vertex + new_vertices + seam_copies > std::numeric_limits<std::uint32_t>::max() ||
        s.triangles.size() + tri_count >= kNoRaysPrimId)
        detail::fail(what + ": the scene exceeds 2^32 vertices or triangles");

    // World-space tangent of each corner (normal-mapped primitives only). Corners of one
    // shared vertex may differ (a MikkTSpace mirror seam): such a corner gets its own copy
    // of the vertex, made below (split_vertex).
    // MikkTSpace reads the normal texture's own uv set and transform.
    const std::vector<VertexTangent> corner_tangent = [&] {
        if (!needs_tangents) return std::vector<VertexTangent>{};
        const TextureMapping& nm = cx.scene.materials[material].normal_mapping;
        return detail::primitive_tangents(cx, {pos, normals, nm.uv_set == 0 ? uvs : extras.uv[nm.uv_set], nm, corners,
                                               attribute("TANGENT"), world_from_object, mirrored, what});
    }();
    const auto push_vertex = [&](Vec3d n, std::size_t src) {
        if (stores_tangents) s.vertex_tangent.push_back(VertexTangent{});
        const double len = length(n);
        s.vertex_normal.push_back(len > 0 && std::isfinite(len) ? static_cast<Vec3f>(n / len)
                                                                : Vec3f{0, 0, 0});
        TexCoord uv;
        if (!uvs.empty()) {
            uv.u = static_cast<float>(uvs[2 * src]);
            uv.v = static_cast<float>(uvs[2 * src + 1]);
        }
        s.vertex_uv.push_back(uv);
        detail::push_vertex_extras(cx, extras, src);
    };
    detail::begin_vertex_extras(cx, extras);
    if (shared_vertices) {
        for (std::size_t i = 0; i < vertex_count; ++i) {
            const Vec3d n = object_from_world ? transform_normal(*object_from_world,
                                                                 vec3_at(normals, i))
                                              : Vec3d{0, 0, 0};
            push_vertex(n, i);
        }
    }

    // The scene vertex of shared vertex v carrying tangent `tangent`: v itself when it has
    // no tangent yet or the same one, else a copy (one per distinct tangent).
    std::vector<bool> tangent_set(corner_tangent.empty() ? 0 : new_vertices, false);
    std::unordered_multimap<std::uint32_t, std::uint32_t> copies;  // vertex v -> its copies
    const auto split_vertex = [&](std::uint32_t v, const VertexTangent& tangent) -> std::uint32_t {
        const auto scene_v = static_cast<std::uint32_t>(first_vertex + v);
        if (!tangent_set[v]) {
            tangent_set[v] = true;
            s.vertex_tangent[scene_v] = tangent;
            return scene_v;
        }
        if (s.vertex_tangent[scene_v] == tangent) return scene_v;
        for (auto [it, end] = copies.equal_range(v); it != end; ++it)
            if (s.vertex_tangent[it->second] == tangent) return it->second;
        const auto copy = static_cast<std::uint32_t>(s.vertex_normal.size());
        s.vertex_normal.push_back(s.vertex_normal[scene_v]);
        s.vertex_uv.push_back(s.vertex_uv[scene_v]);
        s.vertex_tangent.push_back(tangent);
        copies.emplace(v, copy);
        return copy;
    };

    for (std::size_t t = 0; t < tri_count; ++t) {
        const std::uint32_t c0 = corners[3 * t], c1 = corners[3 * t + 1], c2 = corners[3 * t + 2];
        const Triangle tri{world[c0], world[c1], world[c2]};
        const auto tri_index = static_cast<std::uint32_t>(s.triangles.size());
        s.triangles.push_back(tri);
        s.triangle_material.push_back(material);
        s.raysmd_prim_id.push_back(mode == TINYGLTF_MODE_TRIANGLES && !prototype ? cx.rays_prim_id++
                                                                                 : kNoRaysPrimId);
        const std::optional<TriangleGeometry> g = triangle_geometry(tri.v0, tri.v1, tri.v2);
        if (!g) ++s.degenerate_triangles;
        if (shared_vertices && !corner_tangent.empty()) {
            s.triangle_vertices.push_back({split_vertex(c0, corner_tangent[3 * t]),
                                           split_vertex(c1, corner_tangent[3 * t + 1]),
                                           split_vertex(c2, corner_tangent[3 * t + 2])});
        } else if (shared_vertices) {
            const auto base = static_cast<std::uint32_t>(first_vertex);
            s.triangle_vertices.push_back({base + c0, base + c1, base + c2});
        } else {
            const Vec3d n = g ? (mirrored ? -g->n : g->n) : Vec3d{0, 0, 0};
            const auto base = static_cast<std::uint32_t>(s.vertex_normal.size());
            push_vertex(n, c0);
            push_vertex(n, c1);
            push_vertex(n, c2);
            if (!corner_tangent.empty())
                for (std::uint32_t k = 0; k < 3; ++k) s.vertex_tangent[base + k] = corner_tangent[3 * t + k];
            s.triangle_vertices.push_back({base, base + 1, base + 2});
        }
        if (prototype) continue;
        if (g && s.materials.size() > material && s.materials[material].is_emissive())
            s.emissive_triangles.push_back(tri_index);
        s.bounds = expand(expand(expand(s.bounds, tri.v0), tri.v1), tri.v2);
    }
    if (mode != TINYGLTF_MODE_TRIANGLES) s.strip_fan_triangles += tri_count;
    cx.budget->release(transient);
}

// Depth-first, pre-order walk of one scene (shared/RAYS.md, "primID order"), with an
// explicit stack so that a deep or cyclic hierarchy in a hostile file cannot overflow the
// call stack.
struct MeshDraw {
    int mesh;
    Mat4d world_from_object;
};

void walk_scene(detail::GltfContext& cx, int scene_index, std::vector<MeshDraw>& draws) {
    const tinygltf::Model& m = cx.model;
    const std::size_t node_count = m.nodes.size();
    std::vector<bool> visited(node_count, false);
    std::vector<bool> mesh_used(m.meshes.size(), false);
    struct Item {
        int node;
        Mat4d world_from_parent;
    };
    std::vector<Item> stack;
    const auto push_children = [&](const std::vector<int>& children, const Mat4d& world,
                                   const std::string& owner) {
        for (auto it = children.rbegin(); it != children.rend(); ++it) {
            if (*it < 0 || static_cast<std::size_t>(*it) >= node_count)
                detail::fail(owner + " refers to node " + std::to_string(*it) + ", but the file has " +
                             std::to_string(node_count) + " nodes");
            stack.push_back({*it, world});
        }
    };
    push_children(m.scenes[static_cast<std::size_t>(scene_index)].nodes, Mat4d::identity(),
                  "scene " + std::to_string(scene_index));
    while (!stack.empty()) {
        const Item item = stack.back();
        stack.pop_back();
        const auto ni = static_cast<std::size_t>(item.node);
        if (visited[ni])
            detail::fail("node " + std::to_string(item.node) +
                         " is reached twice (a cycle, or a node with two parents)");
        visited[ni] = true;
        const tinygltf::Node& n = m.nodes[ni];
        const Mat4d world = compose(item.world_from_parent, local_transform(n, item.node));
        const std::string what = "node " + std::to_string(item.node);

        if (n.camera >= 0 || n.camera < -1) cx.add_camera(n.camera, world, what);
        if (const auto ext = n.extensions.find("KHR_lights_punctual"); ext != n.extensions.end())
            cx.add_light(ext->second, world, what);
        if (n.skin >= 0) cx.warn("skins are not supported; meshes are drawn in bind pose");
        if (n.mesh >= 0 || n.mesh < -1) {
            if (n.mesh < 0 || static_cast<std::size_t>(n.mesh) >= m.meshes.size())
                detail::fail(what + " refers to mesh " + std::to_string(n.mesh) +
                             ", but the file has " + std::to_string(m.meshes.size()) + " meshes");
            const auto mi = static_cast<std::size_t>(n.mesh);
            if (!mesh_used[mi]) ++cx.scene.mesh_count;
            mesh_used[mi] = true;
            ++cx.scene.instance_count;
            draws.push_back({n.mesh, world});
        }
        push_children(n.children, world, what);
    }
}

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
std::uint32_t rays_triangle_count(const detail::GltfContext& cx, int mesh) {
    std::uint64_t n = 0;
    for (const tinygltf::Primitive& p : cx.model.meshes[static_cast<std::size_t>(mesh)].primitives) {
        const int mode = p.mode == -1 ? TINYGLTF_MODE_TRIANGLES : p.mode;
        const auto pos = p.attributes.find("POSITION");
        if (mode != TINYGLTF_MODE_TRIANGLES || pos == p.attributes.end()) continue;
        n += (p.indices >= 0 ? detail::layout_of(cx, p.indices).count : detail::layout_of(cx, pos->second).count) / 3;
    }
    if (n >= kNoRaysPrimId) detail::fail("mesh " + std::to_string(mesh) + ": too many triangles");
    return static_cast<std::uint32_t>(n);
}

// Whether a primitive of `mesh` has an emissive material: such meshes stay flattened
// (scene/instances.h), so every emitting triangle is an area light in world space.
bool mesh_emits(const detail::GltfContext& cx, int mesh) {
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

// Adds the walked nodes' meshes in walk order: flattened copies, or (Instancing::automatic,
// the rule of scene/instances.h) instances of prototypes stored once after the flattened
// triangles.
void add_mesh_draws(detail::GltfContext& cx, const std::vector<MeshDraw>& draws) {
    const tinygltf::Model& m = cx.model;
    Scene& s = cx.scene;
    std::vector<std::uint32_t> references(m.meshes.size(), 0);
    for (const MeshDraw& d : draws) ++references[static_cast<std::size_t>(d.mesh)];
    std::vector<bool> instanced(m.meshes.size(), false);
    if (cx.options.instancing == Instancing::automatic)
        for (std::size_t mi = 0; mi < m.meshes.size(); ++mi)
            instanced[mi] = references[mi] >= 2 && !mesh_emits(cx, static_cast<int>(mi));
    constexpr std::uint32_t no_prototype = 0xFFFFFFFFu;
    std::vector<std::uint32_t> prototype_of(m.meshes.size(), no_prototype);
    std::vector<Mat4d> instance_world;  // the double transforms, for the world bounds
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
        cx.budget->reserve(2 * sizeof(MeshInstance) + sizeof(Mat4d),
                           "node instance " + std::to_string(s.instances.size()) + " of mesh " +
                               std::to_string(mi));
        s.instances.push_back(*inst);
        s.instances.back().prototype = prototype_of[mi];
        instance_world.push_back(d.world_from_object);
        cx.rays_prim_id += rays_triangle_count(cx, d.mesh);
    }
    s.drawn_triangle_count = s.triangles.size();
    // The prototypes, once each, in object space.
    std::vector<Bounds3d> object_bounds;
    for (MeshPrototype& proto : s.prototypes) {
        proto.first_triangle = static_cast<std::uint32_t>(s.triangles.size());
        const auto& prims = m.meshes[proto.mesh].primitives;
        for (std::size_t p = 0; p < prims.size(); ++p)
            add_primitive(cx, Mat4d::identity(), static_cast<int>(proto.mesh), static_cast<int>(p), true);
        proto.triangle_count = static_cast<std::uint32_t>(s.triangles.size() - proto.first_triangle);
        Bounds3d b;
        for (std::size_t t = proto.first_triangle; t < s.triangles.size(); ++t)
            for (const Vec3f v : {s.triangles[t].v0, s.triangles[t].v1, s.triangles[t].v2})
                b = expand(b, static_cast<Vec3d>(v));
        object_bounds.push_back(b);
    }
    // World bounds: the transformed corners of each prototype's object box (a box around
    // the instance, not as tight as the flattened vertices' box).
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
    cx.budget->release(s.instances.size() * sizeof(Mat4d));
}

/// --shading (scene/shading_convention.h), stored where shading reads it: each material's
/// diffuse model, its volume, and each spot's falloff (the default material included).
void apply_shading_convention(Scene& scene, ShadingConvention c) {
    scene.shading = c;
    const bool cycles = c == ShadingConvention::cycles;
    for (Material& m : scene.materials) {
        m.diffuse_model = cycles ? DiffuseModel::burley : DiffuseModel::gltf_lambert;
        // Cycles refracts a transmitting mesh as a solid: the thickness only marks "not
        // thin-walled" (material.h), and without KHR_materials_volume nothing absorbs.
        if (cycles && m.has_transmission() && m.thin_walled()) m.thickness = 1.0f;
    }
    for (PunctualLight& l : scene.lights) l.spot_falloff = cycles ? SpotFalloff::cycles : SpotFalloff::gltf;
}

Scene build_scene(const tinygltf::Model& model, const LoadOptions& options, MemoryBudget& budget) {
    Scene scene;
    detail::GltfContext cx(model, options, scene);
    cx.budget = &budget;
    scene.light_units = options.light_units;
    check_extensions(cx);
    if (model.scenes.empty()) detail::fail("the file has no scene");
    int scene_index = model.defaultScene;
    if (scene_index < 0) scene_index = 0;
    if (static_cast<std::size_t>(scene_index) >= model.scenes.size())
        detail::fail("default scene " + std::to_string(model.defaultScene) +
                     " does not exist (the file has " + std::to_string(model.scenes.size()) +
                     " scenes)");
    cx.load_materials();
    // TEXCOORD_1.. are stored up to the highest set a material reads (scene.h).
    for (std::uint32_t k = kMaxUvSets - 1; k >= 1; --k)
        if (cx.scene_uv_sets & (1u << k)) {
            scene.extra_uv_sets.resize(k);
            break;
        }
    std::vector<MeshDraw> draws;
    walk_scene(cx, scene_index, draws);
    add_mesh_draws(cx, draws);
    if (scene.triangles.empty())
        detail::fail("scene " + std::to_string(scene_index) + " contains no triangles");
    cx.finish();
    apply_shading_convention(scene, options.shading);
    return scene;
}

}  // namespace

std::span<const std::string_view> supported_extensions() noexcept { return kSupportedExtensions; }

namespace {

Scene load_with_budget(std::span<const unsigned char> bytes, const std::string& name,
                       const std::filesystem::path& base_dir, const LoadOptions& options,
                       MemoryBudget& budget) {
    try {
        if (bytes.size() > std::numeric_limits<unsigned int>::max())
            detail::fail("larger than 4 GiB, which tinygltf cannot read");
        detail::check_gltf_json(bytes);
        FileReads reads;
        reads.options = &options;
        reads.budget = &budget;
        reads.hash = fnv1a64(bytes);
        const std::string base = base_dir.string();
        reads.prefix = base.empty() || base.back() == '/' ? base : base + "/";
        tinygltf::TinyGLTF loader;
        loader.SetImageLoader(&keep_image_bytes, nullptr);
        tinygltf::FsCallbacks files{};
        files.FileExists = &external_exists;
        files.ExpandFilePath = &external_path;
        files.ReadWholeFile = &read_external;
        files.WriteWholeFile = &refuse_write;
        files.user_data = &reads;
        loader.SetFsCallbacks(files);
        tinygltf::Model model;
        std::string err, warn;
        const bool glb = bytes.size() >= 4 && std::memcmp(bytes.data(), "glTF", 4) == 0;
        const auto size = static_cast<unsigned int>(bytes.size());
        const bool ok =
            glb ? loader.LoadBinaryFromMemory(&model, &err, &warn, bytes.data(), size, base)
                : loader.LoadASCIIFromString(&model, &err, &warn,
                                             reinterpret_cast<const char*>(bytes.data()), size,
                                             base);
        if (!reads.budget_error.empty()) throw MemoryBudgetError(reads.budget_error);
        const std::vector<std::string> errors = split_lines(err);
        if (!ok || !errors.empty()) {
            std::string msg;
            for (const std::string& e : errors) msg += (msg.empty() ? "" : "; ") + e;
            detail::fail(msg.empty() ? "tinygltf could not parse the file" : msg);
        }
        Scene scene = build_scene(model, options, budget);
        std::vector<std::string> parse_warnings = split_lines(warn);
        for (std::string& w : parse_warnings) w = one_line(w, 300);
        scene.warnings.insert(scene.warnings.begin(), parse_warnings.begin(),
                              parse_warnings.end());
        scene.source = name;
        scene.content_hash = reads.hash;
        scene.estimated_bytes = budget.peak();
        return scene;
    } catch (const MemoryBudgetError& e) {
        throw MemoryBudgetError(name + ": " + e.what());
    } catch (const SceneError& e) {
        // The detail may quote the file (a parser's "last read: '...'"): one short line.
        throw SceneError(name + ": " + one_line(e.what(), 400));
    } catch (const std::bad_alloc&) {
        throw SceneError(name + ": out of memory while loading (estimated " +
                         format_bytes(budget.used()) + " so far)");
    } catch (const std::length_error& e) {
        throw SceneError(name + ": too large to load (" + e.what() + ")");
    }
}

}  // namespace

Scene load_gltf_from_memory(std::span<const unsigned char> bytes, const std::string& name,
                            const std::filesystem::path& base_dir, const LoadOptions& options) {
    MemoryBudget budget(options.max_memory_bytes);
    return load_with_budget(bytes, name, base_dir, options, budget);
}

Scene load_gltf(const std::filesystem::path& file, const LoadOptions& options) {
    std::vector<unsigned char> bytes;
    std::string why;
    const std::uint64_t limit = std::min(options.max_file_bytes, options.max_memory_bytes);
    if (!try_read_regular_file(file, limit, bytes, why))
        throw SceneError(file.string() + ": " + why);
    MemoryBudget budget(options.max_memory_bytes);
    budget.reserve(bytes.size(), file.string());
    return load_with_budget(bytes, file.string(), file.parent_path(), options, budget);
}

}  // namespace tripla
