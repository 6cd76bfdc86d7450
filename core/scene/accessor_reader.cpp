#include "scene/accessor_reader.h"

#include <algorithm>
#include <cstring>
#include <limits>
#include <string>

#include "io/scene_error.h"

namespace tripla {

namespace {

// Not io/scene_error.h's fail_file: the reader knows the accessor, not the file, and names
// the accessor; load_gltf prefixes the file name.
[[noreturn]] void fail(const AccessorLayout& a, const std::string& what) {
    throw SceneError("accessor " + std::to_string(a.index) + ": " + what);
}

bool is_valid_component_type(int t) noexcept { return component_size(t) != 0; }

// a·b + c without wrap-around; false on overflow.
bool mul_add(std::size_t a, std::size_t b, std::size_t c, std::size_t& out) noexcept {
    std::size_t p = 0;
    if (__builtin_mul_overflow(a, b, &p)) return false;
    return !__builtin_add_overflow(p, c, &out);
}

// Checks that `count` records of `elem` bytes spaced `stride` apart from `offset` fit in a
// view of `size` bytes.
bool fits(std::size_t size, std::size_t offset, std::size_t count, std::size_t stride,
          std::size_t elem) noexcept {
    if (count == 0) return offset <= size;
    std::size_t end = 0;
    if (!mul_add(count - 1, stride, offset, end)) return false;
    if (__builtin_add_overflow(end, elem, &end)) return false;
    return end <= size;
}

double decode(const unsigned char* p, int type, bool normalized) noexcept {
    switch (static_cast<ComponentType>(type)) {
        case ComponentType::i8: {
            std::int8_t v;
            std::memcpy(&v, p, 1);
            return normalized ? std::max(v / 127.0, -1.0) : v;
        }
        case ComponentType::u8:
            return normalized ? *p / 255.0 : *p;
        case ComponentType::i16: {
            std::int16_t v;
            std::memcpy(&v, p, 2);
            return normalized ? std::max(v / 32767.0, -1.0) : v;
        }
        case ComponentType::u16: {
            std::uint16_t v;
            std::memcpy(&v, p, 2);
            return normalized ? v / 65535.0 : v;
        }
        case ComponentType::u32: {
            std::uint32_t v;
            std::memcpy(&v, p, 4);
            return v;
        }
        case ComponentType::f32: {
            float v;
            std::memcpy(&v, p, 4);
            return static_cast<double>(v);
        }
    }
    return 0;  // unreachable: the type was validated
}

void check_layout(const AccessorLayout& a) {
    if (!is_valid_component_type(a.component_type))
        fail(a, "componentType " + std::to_string(a.component_type) + " is not a glTF type");
    if (a.components < 1 || a.components > 4)
        fail(a, "type must be SCALAR or VEC2..VEC4 here");
    if (a.count == 0) fail(a, "count is 0 (glTF requires at least 1)");
    const std::size_t comp = component_size(a.component_type);
    if (a.normalized && comp > 2)
        fail(a, "normalized is only allowed for 8- and 16-bit integer components");
    const std::size_t elem = comp * static_cast<std::size_t>(a.components);
    if (a.has_view) {
        if (a.byte_offset % comp != 0)
            fail(a, "byteOffset " + std::to_string(a.byte_offset) +
                        " is not a multiple of the component size " + std::to_string(comp));
        if (a.byte_stride != 0 && (a.byte_stride < elem || a.byte_stride % comp != 0))
            fail(a, "byteStride " + std::to_string(a.byte_stride) + " is invalid for " +
                        std::to_string(elem) + "-byte elements");
        const std::size_t stride = a.byte_stride != 0 ? a.byte_stride : elem;
        if (!fits(a.view.size(), a.byte_offset, a.count, stride, elem))
            fail(a, "reads past the end of its bufferView (" + std::to_string(a.count) +
                        " elements of " + std::to_string(elem) + " bytes, stride " +
                        std::to_string(stride) + ", offset " + std::to_string(a.byte_offset) +
                        ", view " + std::to_string(a.view.size()) + " bytes)");
    }
    if (a.sparse) {
        const SparseLayout& s = *a.sparse;
        if (s.count == 0 || s.count > a.count)
            fail(a, "sparse count " + std::to_string(s.count) + " is not in [1, " +
                        std::to_string(a.count) + "]");
        const auto it = static_cast<ComponentType>(s.index_component_type);
        if (it != ComponentType::u8 && it != ComponentType::u16 && it != ComponentType::u32)
            fail(a, "sparse indices must be UNSIGNED_BYTE, UNSIGNED_SHORT or UNSIGNED_INT");
        const std::size_t isz = component_size(s.index_component_type);
        if (s.indices_offset % isz != 0 || !fits(s.indices_view.size(), s.indices_offset,
                                                 s.count, isz, isz))
            fail(a, "sparse indices read past the end of their bufferView");
        if (s.values_offset % comp != 0 ||
            !fits(s.values_view.size(), s.values_offset, s.count, elem, elem))
            fail(a, "sparse values read past the end of their bufferView");
    }
}

}  // namespace

std::size_t component_size(int component_type) noexcept {
    switch (component_type) {
        case static_cast<int>(ComponentType::i8):
        case static_cast<int>(ComponentType::u8):
            return 1;
        case static_cast<int>(ComponentType::i16):
        case static_cast<int>(ComponentType::u16):
            return 2;
        case static_cast<int>(ComponentType::u32):
        case static_cast<int>(ComponentType::f32):
            return 4;
        default:
            return 0;
    }
}

std::vector<double> read_accessor(const AccessorLayout& a) {
    check_layout(a);
    const std::size_t comp = component_size(a.component_type);
    const auto n = static_cast<std::size_t>(a.components);
    const std::size_t elem = comp * n;
    const std::size_t stride = a.byte_stride != 0 ? a.byte_stride : elem;
    std::vector<double> out(a.count * n, 0.0);
    if (a.has_view) {
        for (std::size_t i = 0; i < a.count; ++i) {
            const unsigned char* p = a.view.data() + a.byte_offset + i * stride;
            for (std::size_t c = 0; c < n; ++c)
                out[i * n + c] = decode(p + c * comp, a.component_type, a.normalized);
        }
    }
    if (a.sparse) {
        const SparseLayout& s = *a.sparse;
        const std::size_t isz = component_size(s.index_component_type);
        std::size_t previous = 0;
        for (std::size_t k = 0; k < s.count; ++k) {
            const auto idx = static_cast<std::size_t>(
                decode(s.indices_view.data() + s.indices_offset + k * isz,
                       s.index_component_type, false));
            if (idx >= a.count)
                fail(a, "sparse index " + std::to_string(idx) + " out of range for " +
                            std::to_string(a.count) + " elements");
            if (k > 0 && idx <= previous)
                fail(a, "sparse indices are not strictly increasing at position " +
                            std::to_string(k));
            previous = idx;
            const unsigned char* p = s.values_view.data() + s.values_offset + k * elem;
            for (std::size_t c = 0; c < n; ++c)
                out[idx * n + c] = decode(p + c * comp, a.component_type, a.normalized);
        }
    }
    return out;
}

std::vector<std::uint32_t> read_indices(const AccessorLayout& a) {
    const auto t = static_cast<ComponentType>(a.component_type);
    if (t != ComponentType::u8 && t != ComponentType::u16 && t != ComponentType::u32)
        fail(a, "indices must be UNSIGNED_BYTE, UNSIGNED_SHORT or UNSIGNED_INT");
    if (a.components != 1) fail(a, "indices must be SCALAR");
    if (a.normalized) fail(a, "indices must not be normalized");
    const std::vector<double> v = read_accessor(a);
    std::vector<std::uint32_t> out(v.size());
    // Every value is an integer in [0, 2^32) (u8/u16/u32 decoded exactly), so the cast is
    // exact.
    std::transform(v.begin(), v.end(), out.begin(),
                   [](double x) { return static_cast<std::uint32_t>(x); });
    return out;
}

}  // namespace tripla
