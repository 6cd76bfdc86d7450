#include "scene/gltf_vertex_extras.h"

#include <algorithm>
#include <cmath>

namespace tripla::detail {

namespace {

int attribute_of(const tinygltf::Primitive& p, const std::string& name) {
    const auto it = p.attributes.find(name);
    return it == p.attributes.end() ? -1 : it->second;
}

std::string texcoord_name(std::uint32_t k) { return "TEXCOORD_" + std::to_string(k); }

}  // namespace

std::uint64_t extras_kept_bytes_per_vertex(const GltfContext& cx, const tinygltf::Primitive& p) {
    std::uint64_t bytes = 0;
    for (std::uint32_t k = 1; k < kMaxUvSets; ++k)
        if (cx.scene_uv_sets & (1u << k)) bytes += sizeof(TexCoord);
    if (cx.vertex_colors || attribute_of(p, "COLOR_0") >= 0) bytes += sizeof(Rgba);
    return bytes;
}

std::uint64_t extras_read_bytes_per_vertex(const GltfContext& cx, const tinygltf::Primitive& p,
                                           std::uint32_t material) {
    const std::uint32_t sets = cx.material_uv_sets(material);
    std::uint64_t bytes = 0;
    for (std::uint32_t k = 1; k < kMaxUvSets; ++k)
        if (sets & (1u << k)) bytes += 2 * sizeof(double);
    if (attribute_of(p, "COLOR_0") >= 0) bytes += 4 * sizeof(double);
    return bytes;
}

VertexExtras read_vertex_extras(GltfContext& cx, const tinygltf::Primitive& p, std::uint32_t material,
                                std::size_t vertex_count, const std::string& what) {
    VertexExtras e;
    const std::uint32_t sets = cx.material_uv_sets(material);
    for (std::uint32_t k = 1; k < kMaxUvSets; ++k) {
        if (!(sets & (1u << k))) continue;
        const std::string name = texcoord_name(k);
        const int a = attribute_of(p, name);
        if (a < 0) {
            cx.warn(what + ": its material has a texture on " + name + " but the primitive has no " + name +
                    "; uv (0, 0) used");
            continue;
        }
        e.uv[k] = read_attribute(cx, a, 2, name.c_str(), AllowNormalized::yes);
        if (e.uv[k].size() / 2 != vertex_count)
            fail(what + ": " + name + " has " + std::to_string(e.uv[k].size() / 2) + " vertices, POSITION " +
                 std::to_string(vertex_count));
    }
    if (const int a = attribute_of(p, "COLOR_0"); a >= 0) {
        const AccessorLayout layout = layout_of(cx, a);
        if (layout.components != 3 && layout.components != 4)
            fail("accessor " + std::to_string(a) + " (COLOR_0): must be VEC3 or VEC4");
        e.color_components = layout.components;
        e.color = read_attribute(cx, a, layout.components, "COLOR_0", AllowNormalized::yes);
        if (e.color.size() / static_cast<std::size_t>(layout.components) != vertex_count)
            fail(what + ": COLOR_0 has " + std::to_string(e.color.size() / static_cast<std::size_t>(layout.components)) +
                 " vertices, POSITION " + std::to_string(vertex_count));
        bool clamped = false;
        for (std::size_t i = 0; i < e.color.size(); ++i) {
            double& c = e.color[i];
            if (!std::isfinite(c))
                fail("accessor " + std::to_string(a) + " (COLOR_0): vertex " +
                     std::to_string(i / static_cast<std::size_t>(layout.components)) + " is not finite");
            if (c < 0 || c > 1) {
                clamped = true;
                c = std::clamp(c, 0.0, 1.0);
            }
        }
        if (clamped) cx.warn("accessor " + std::to_string(a) + " (COLOR_0): values outside [0, 1] clamped");
    }
    return e;
}

void begin_vertex_extras(GltfContext& cx, const VertexExtras& extras) {
    if (cx.vertex_colors || extras.color.empty()) return;
    cx.vertex_colors = true;
    cx.scene.vertex_color.assign(cx.scene.vertex_normal.size(), Rgba{1, 1, 1, 1});
}

void push_vertex_extras(GltfContext& cx, const VertexExtras& extras, std::size_t src) {
    Scene& s = cx.scene;
    for (std::uint32_t k = 1; k < kMaxUvSets; ++k) {
        if (!(cx.scene_uv_sets & (1u << k))) continue;
        const std::vector<double>& uv = extras.uv[k];
        s.extra_uv_sets[k - 1].push_back(
            uv.empty() ? TexCoord{} : TexCoord{static_cast<float>(uv[2 * src]), static_cast<float>(uv[2 * src + 1])});
    }
    if (!cx.vertex_colors) return;
    if (extras.color.empty()) {
        s.vertex_color.push_back({1, 1, 1, 1});
        return;
    }
    const auto n = static_cast<std::size_t>(extras.color_components);
    const double* c = &extras.color[n * src];
    s.vertex_color.push_back({static_cast<float>(c[0]), static_cast<float>(c[1]), static_cast<float>(c[2]),
                              n == 4 ? static_cast<float>(c[3]) : 1.0f});
}

void copy_vertex_extras(GltfContext& cx, std::size_t scene_vertex) {
    Scene& s = cx.scene;
    for (std::uint32_t k = 1; k < kMaxUvSets; ++k) {
        if (!(cx.scene_uv_sets & (1u << k))) continue;
        std::vector<TexCoord>& set = s.extra_uv_sets[k - 1];
        const TexCoord uv = set[scene_vertex];
        set.push_back(uv);
    }
    if (!cx.vertex_colors) return;
    const Rgba color = s.vertex_color[scene_vertex];
    s.vertex_color.push_back(color);
}

}  // namespace tripla::detail
