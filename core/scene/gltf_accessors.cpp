// The checked reads of tinygltf's model: buffer views inside their buffers, accessor
// layouts inside the size guard, and attributes of the type their semantic requires. The
// values themselves are read by scene/accessor_reader.cpp.
#include <algorithm>
#include <string>
#include <string_view>
#include <vector>

#include "scene/accessor_reader.h"
#include "scene/gltf_context.h"

namespace tripla::detail {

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

namespace {

// KHR_mesh_quantization's table of the accessor types each attribute may have beyond the
// core's: positions and texture coordinates any 8- or 16-bit integer, normalized or not (the
// node transform or KHR_texture_transform carries the scale back); normals and tangents
// only normalized signed bytes and shorts (unit vectors, whose sign matters).
bool quantized_type_allowed(const char* semantic, ComponentType t, bool normalized) {
    const std::string_view s(semantic);
    const bool small_int = t == ComponentType::i8 || t == ComponentType::u8 || t == ComponentType::i16 ||
                           t == ComponentType::u16;
    if (s == "POSITION" || s.starts_with("TEXCOORD_")) return small_int;
    if (s == "NORMAL" || s == "TANGENT") return normalized && (t == ComponentType::i8 || t == ComponentType::i16);
    return false;
}

}  // namespace

std::vector<double> read_attribute(const GltfContext& cx, int index, int components,
                                   const char* semantic, AllowNormalized allow) {
    const AccessorLayout a = layout_of(cx, index);
    const std::string what = "accessor " + std::to_string(index) + " (" + semantic + ")";
    if (a.components != components)
        fail(what + ": must be VEC" + std::to_string(components));
    const auto t = static_cast<ComponentType>(a.component_type);
    const bool normalized_ok = allow == AllowNormalized::yes && a.normalized &&
                               (t == ComponentType::u8 || t == ComponentType::u16);
    const bool quantized_ok = cx.mesh_quantization && quantized_type_allowed(semantic, t, a.normalized);
    if (t != ComponentType::f32 && !normalized_ok && !quantized_ok) {
        // Without the extension the core's rule stands; say which extension the type needs.
        const bool needs_extension = !cx.mesh_quantization && quantized_type_allowed(semantic, t, a.normalized);
        fail(what +
             (allow == AllowNormalized::yes ? ": must be FLOAT or normalized UNSIGNED_BYTE/UNSIGNED_SHORT"
                                            : ": must be FLOAT") +
             (needs_extension ? " (integer types need KHR_mesh_quantization, which the file does not use)"
              : cx.mesh_quantization ? " or one of KHR_mesh_quantization's types for " + std::string(semantic)
                                     : std::string()));
    }
    return read_accessor(a);
}

}  // namespace tripla::detail
