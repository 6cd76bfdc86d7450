#pragma once
/// Internal to the glTF loader: the per-vertex attributes beyond POSITION, NORMAL and
/// TEXCOORD_0 that a scene may need, read only when it does ("model only what a scene
/// needs"): TEXCOORD_1..7 when some material's texture reads that set, and COLOR_0 when
/// a primitive has it (glTF 2.0 sec. 3.7.2.1: float, or normalized unsigned byte/short;
/// VEC3 or VEC4; it multiplies the base colour). Not a public header.
#include <array>
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "scene/gltf_context.h"

namespace tripla::detail {

/// One primitive's extra attributes, in double as read.
struct VertexExtras {
    std::array<std::vector<double>, kMaxUvSets> uv;  ///< [k]: TEXCOORD_k, k >= 1, 2 per vertex
    std::vector<double> color;                       ///< COLOR_0, `color_components` per vertex
    int color_components = 0;
};

/// Bytes per vertex the scene keeps for these attributes and the load reads transiently
/// (for the memory estimate, before anything is read).
std::uint64_t extras_kept_bytes_per_vertex(const GltfContext& cx, const tinygltf::Primitive& p);
std::uint64_t extras_read_bytes_per_vertex(const GltfContext& cx, const tinygltf::Primitive& p,
                                           std::uint32_t material);

/// Reads and checks them (counts equal to POSITION's, finite colours).
VertexExtras read_vertex_extras(GltfContext& cx, const tinygltf::Primitive& p, std::uint32_t material,
                                std::size_t vertex_count, const std::string& what);

/// Before the primitive's first vertex is pushed: starts Scene::vertex_color (white for
/// every earlier vertex) at the first primitive with COLOR_0.
void begin_vertex_extras(GltfContext& cx, const VertexExtras& extras);

/// Appends vertex `src`'s extra attributes to the scene (zero uvs and white where the
/// primitive lacks them), for every set the scene stores.
void push_vertex_extras(GltfContext& cx, const VertexExtras& extras, std::size_t src);

/// Appends a copy of scene vertex `scene_vertex`'s extra attributes, for a vertex the loader
/// stores twice (a shared vertex split at a tangent seam), so that every per-vertex array
/// stays as long as Scene::vertex_normal.
void copy_vertex_extras(GltfContext& cx, std::size_t scene_vertex);

}  // namespace tripla::detail
