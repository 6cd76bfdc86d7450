// EXT_mesh_gpu_instancing: a node that draws its mesh once per entry of its TRANSLATION,
// ROTATION and SCALE accessors. Each entry becomes one MeshDraw with the node's world
// matrix times the entry's T·R·S (the extension's "Transformation Order"), so the draws go
// through the same rule as meshes drawn by several nodes (scene/instances.h): instanced in
// the two-level BVH with --instancing auto, flattened with --instancing off. The matrix is
// composed exactly as a child node's translation, rotation and scale would be
// (gltf_nodes.cpp), so a file with one child node per entry loads into the same scene.
#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

#include "scene/gltf_context.h"

namespace tripla::detail {

namespace {

struct InstanceAttribute {
    const char* semantic;
    int components;
    int accessor = -1;
};

// The accessor of one instance attribute, or -1 when the node does not name it.
int instance_accessor(const tinygltf::Value& attributes, const char* semantic, const std::string& what) {
    if (!attributes.Has(semantic)) return -1;
    const tinygltf::Value& v = attributes.Get(semantic);
    if (!v.IsInt() || v.GetNumberAsInt() < 0 ||
        static_cast<std::size_t>(v.GetNumberAsInt()) >= static_cast<std::size_t>(-1) / 2)
        fail(what + ": " + semantic + " must be an accessor index");
    return v.GetNumberAsInt();
}

// The extension's table: TRANSLATION and SCALE are VEC3 float; ROTATION is VEC4 float or
// normalized BYTE or SHORT (gltfpack writes normalized shorts).
std::vector<double> read_instance_attribute(const GltfContext& cx, const InstanceAttribute& a,
                                            const std::string& what) {
    const AccessorLayout layout = layout_of(cx, a.accessor);
    const std::string awhat = what + ": " + a.semantic + " (accessor " + std::to_string(a.accessor) + ")";
    if (layout.components != a.components) fail(awhat + " must be VEC" + std::to_string(a.components));
    const auto t = static_cast<ComponentType>(layout.component_type);
    const bool rotation = a.components == 4;
    const bool normalized_ok = rotation && layout.normalized && (t == ComponentType::i8 || t == ComponentType::i16);
    if (t != ComponentType::f32 && !normalized_ok)
        fail(awhat + (rotation ? " must be FLOAT or normalized BYTE/SHORT" : " must be FLOAT"));
    std::vector<double> values = read_accessor(layout);
    for (std::size_t i = 0; i < values.size(); ++i)
        if (!std::isfinite(values[i]))
            fail(awhat + ": instance " + std::to_string(i / static_cast<std::size_t>(a.components)) +
                 " holds " + number_text(values[i]));
    return values;
}

}  // namespace

std::uint64_t gpu_instance_count(const GltfContext& cx, const tinygltf::Node& n, int node) {
    const auto ext = n.extensions.find("EXT_mesh_gpu_instancing");
    if (ext == n.extensions.end()) return 0;
    const std::string what = "node " + std::to_string(node) + " EXT_mesh_gpu_instancing";
    if (!ext->second.IsObject() || !ext->second.Has("attributes") || !ext->second.Get("attributes").IsObject())
        fail(what + ": 'attributes' must be an object");
    const tinygltf::Value& attributes = ext->second.Get("attributes");
    std::uint64_t count = 0;
    const char* first = nullptr;
    for (const char* semantic : {"TRANSLATION", "ROTATION", "SCALE"}) {
        const int accessor = instance_accessor(attributes, semantic, what);
        if (accessor < 0) continue;
        const std::uint64_t c = layout_of(cx, accessor).count;
        if (first != nullptr && c != count)
            fail(what + ": " + semantic + " (accessor " + std::to_string(accessor) + ") has " + std::to_string(c) +
                 " instances, but " + first + " has " + std::to_string(count) +
                 " (all instance attributes must have the same count)");
        first = semantic;
        count = c;
    }
    return first == nullptr ? 1 : count;
}

void add_gpu_instances(GltfContext& cx, const tinygltf::Node& n, int node, const Mat4d& world,
                       std::vector<MeshDraw>& draws) {
    const std::string what = "node " + std::to_string(node) + " EXT_mesh_gpu_instancing";
    const std::uint64_t count = gpu_instance_count(cx, n, node);
    const tinygltf::Value& attributes = n.extensions.at("EXT_mesh_gpu_instancing").Get("attributes");
    InstanceAttribute t{"TRANSLATION", 3}, r{"ROTATION", 4}, s{"SCALE", 3};
    for (InstanceAttribute* a : {&t, &r, &s}) a->accessor = instance_accessor(attributes, a->semantic, what);
    if (t.accessor < 0 && r.accessor < 0 && s.accessor < 0)
        cx.warn(what + " names no TRANSLATION, ROTATION or SCALE; the mesh is drawn once, at the node");
    for (const std::string& key : attributes.Keys())
        if (key != "TRANSLATION" && key != "ROTATION" && key != "SCALE")
            cx.warn(what + ": instance attribute '" + key + "' is not used (tripla reads TRANSLATION, ROTATION and SCALE)");
    // Before anything is read: the attributes' values in double, freed below (the draws were
    // reserved by walk_scene).
    std::uint64_t read_bytes = 0;
    for (const InstanceAttribute* a : {&t, &r, &s})
        if (a->accessor >= 0) read_bytes += count * static_cast<std::uint64_t>(a->components) * sizeof(double);
    cx.budget->reserve(read_bytes, what + " (the values of " + std::to_string(count) + " instances of mesh " +
                                       std::to_string(n.mesh) + ")");
    const std::vector<double> translations = t.accessor >= 0 ? read_instance_attribute(cx, t, what) : std::vector<double>{};
    const std::vector<double> rotations = r.accessor >= 0 ? read_instance_attribute(cx, r, what) : std::vector<double>{};
    const std::vector<double> scales = s.accessor >= 0 ? read_instance_attribute(cx, s, what) : std::vector<double>{};
    for (std::uint64_t i = 0; i < count; ++i) {
        Mat4d tm, rm, sm;
        if (!translations.empty())
            tm = translation({translations[3 * i], translations[3 * i + 1], translations[3 * i + 2]});
        if (!rotations.empty()) {
            const double* q = &rotations[4 * i];
            // As for a node's rotation: [0, 0, 0, 0] is a broken exporter's, not identity.
            if (q[0] == 0 && q[1] == 0 && q[2] == 0 && q[3] == 0)
                fail(what + ": ROTATION (accessor " + std::to_string(r.accessor) + "): instance " + std::to_string(i) +
                     " is [0, 0, 0, 0], not a unit quaternion");
            rm = rotation(q[0], q[1], q[2], q[3]);
        }
        if (!scales.empty()) sm = scaling({scales[3 * i], scales[3 * i + 1], scales[3 * i + 2]});
        draws.push_back({n.mesh, compose(world, compose(tm, compose(rm, sm)))});
    }
    cx.budget->release(read_bytes);
}

}  // namespace tripla::detail
