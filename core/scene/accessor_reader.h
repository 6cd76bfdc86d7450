#pragma once
/// The one reader of glTF accessor data. It knows nothing of tinygltf: the loader describes
/// an accessor as an `AccessorLayout` (the bytes of its buffer views, already cut to each
/// view's byteOffset/byteLength and checked against the buffer) and the reader checks every
/// remaining bound before it touches a byte:
/// - component type and element type are ones glTF allows (SCALAR, VEC2-4);
/// - count ≥ 1; byteOffset is a multiple of the component size; byteStride is 0 (tight) or
///   a multiple of the component size no smaller than one element;
/// - byteOffset + (count - 1)·stride + element size ≤ view size, in overflow-free arithmetic;
/// - `normalized` only on 8- and 16-bit integers, decoded as the spec's
///   max(c / (2^(b-1) - 1), -1) for signed and c / (2^b - 1) for unsigned types;
/// - sparse: 1 ≤ count ≤ accessor count, unsigned index type, indices strictly increasing
///   and < accessor count, index and value arrays inside their views.
/// An accessor without a buffer view reads as zeros (then sparse values apply), as the
/// spec says. Every failure throws SceneError("accessor N: ..."). Values are returned as
/// read: NaN and Inf pass through, the caller decides what they mean. Thread safe (pure).
#include <cstddef>
#include <cstdint>
#include <optional>
#include <span>
#include <vector>

namespace tripla {

/// glTF componentType codes.
enum class ComponentType : int {
    i8 = 5120,
    u8 = 5121,
    i16 = 5122,
    u16 = 5123,
    u32 = 5125,
    f32 = 5126,
};

struct SparseLayout {
    std::size_t count = 0;
    int index_component_type = 0;  // raw glTF code, validated by the reader
    std::span<const unsigned char> indices_view;
    std::size_t indices_offset = 0;
    std::span<const unsigned char> values_view;
    std::size_t values_offset = 0;
};

struct AccessorLayout {
    int index = -1;           // accessor index, for messages
    int component_type = 0;   // raw glTF code, validated by the reader
    int components = 0;       // 1 (SCALAR) .. 4 (VEC4)
    bool normalized = false;
    std::size_t count = 0;
    bool has_view = false;    // false: all zeros before sparse substitution
    std::span<const unsigned char> view;
    std::size_t byte_offset = 0;
    std::size_t byte_stride = 0;  // 0 = tightly packed
    std::optional<SparseLayout> sparse;
};

/// Size in bytes of one component, or 0 for a code glTF does not define.
std::size_t component_size(int component_type) noexcept;

/// count × components values, element-major, as double (exact for every glTF type).
/// Integer types that are not normalized read as their integer value.
std::vector<double> read_accessor(const AccessorLayout& a);

/// Vertex indices: SCALAR, u8/u16/u32, not normalized.
std::vector<std::uint32_t> read_indices(const AccessorLayout& a);

}  // namespace tripla
