#include "scene/accessor_reader.h"

#include <gtest/gtest.h>

#include <cstring>
#include <limits>
#include <vector>

#include "io/scene_error.h"

namespace tripla {
namespace {

template <class T>
void put(std::vector<unsigned char>& bytes, std::size_t offset, T value) {
    if (bytes.size() < offset + sizeof(T)) bytes.resize(offset + sizeof(T));
    std::memcpy(bytes.data() + offset, &value, sizeof(T));
}

AccessorLayout layout(const std::vector<unsigned char>& view, ComponentType type, int components,
                      std::size_t count) {
    AccessorLayout a;
    a.index = 7;
    a.component_type = static_cast<int>(type);
    a.components = components;
    a.count = count;
    a.has_view = true;
    a.view = view;
    return a;
}

std::string error_of(const AccessorLayout& a) {
    try {
        read_accessor(a);
    } catch (const SceneError& e) {
        return e.what();
    }
    return "";
}

TEST(AccessorReader, ReadsTightFloatVec3) {
    std::vector<unsigned char> v;
    for (int i = 0; i < 6; ++i) put(v, 4 * static_cast<std::size_t>(i), 0.5f * static_cast<float>(i));
    const std::vector<double> r = read_accessor(layout(v, ComponentType::f32, 3, 2));
    EXPECT_EQ(r, (std::vector<double>{0, 0.5, 1, 1.5, 2, 2.5}));
}

TEST(AccessorReader, HonoursByteStrideAndOffset) {
    // Interleaved records of 20 bytes: a float VEC2 at +8 after 8 bytes of something else.
    std::vector<unsigned char> v(60, 0xAB);
    for (std::size_t i = 0; i < 3; ++i) {
        put(v, 8 + 20 * i, static_cast<float>(i));
        put(v, 12 + 20 * i, -static_cast<float>(i));
    }
    AccessorLayout a = layout(v, ComponentType::f32, 2, 3);
    a.byte_offset = 8;
    a.byte_stride = 20;
    EXPECT_EQ(read_accessor(a), (std::vector<double>{0, -0.0, 1, -1, 2, -2}));
}

TEST(AccessorReader, NormalizedIntegersFollowTheSpec) {
    std::vector<unsigned char> v;
    put<std::int8_t>(v, 0, -128);
    put<std::int8_t>(v, 1, 127);
    put<std::int8_t>(v, 2, -127);
    put<std::int8_t>(v, 3, 0);
    AccessorLayout a = layout(v, ComponentType::i8, 1, 4);
    a.normalized = true;
    // glTF 2.0 3.11: f = max(c / 127, -1), so both -128 and -127 give -1.
    EXPECT_EQ(read_accessor(a), (std::vector<double>{-1, 1, -1, 0}));

    std::vector<unsigned char> w;
    put<std::uint16_t>(w, 0, 65535);
    put<std::uint16_t>(w, 2, 0);
    AccessorLayout b = layout(w, ComponentType::u16, 2, 1);
    b.normalized = true;
    EXPECT_EQ(read_accessor(b), (std::vector<double>{1, 0}));

    std::vector<unsigned char> s;
    put<std::int16_t>(s, 0, -32768);
    put<std::int16_t>(s, 2, 16384);
    AccessorLayout c = layout(s, ComponentType::i16, 2, 1);
    c.normalized = true;
    const std::vector<double> r = read_accessor(c);
    EXPECT_EQ(r[0], -1.0);
    EXPECT_EQ(r[1], 16384.0 / 32767.0);

    c.normalized = false;
    EXPECT_EQ(read_accessor(c), (std::vector<double>{-32768, 16384}));
}

TEST(AccessorReader, LastElementMayEndExactlyAtTheViewEnd) {
    // 3 VEC3 floats with stride 16 need 2·16 + 12 = 44 bytes, not 48.
    std::vector<unsigned char> v(44, 0);
    AccessorLayout a = layout(v, ComponentType::f32, 3, 3);
    a.byte_stride = 16;
    EXPECT_NO_THROW(read_accessor(a));
    v.resize(43);
    a.view = v;
    EXPECT_NE(error_of(a).find("reads past the end of its bufferView"), std::string::npos)
        << error_of(a);
}

TEST(AccessorReader, RejectsBadLayouts) {
    std::vector<unsigned char> v(64, 0);
    struct Case {
        const char* name;
        AccessorLayout a;
        const char* message;
    };
    std::vector<Case> cases;
    AccessorLayout a = layout(v, ComponentType::f32, 3, 2);
    a.byte_stride = 8;
    cases.push_back({"stride < element", a, "byteStride 8 is invalid"});
    a = layout(v, ComponentType::f32, 3, 2);
    a.byte_stride = 14;
    cases.push_back({"stride not a multiple of the component", a, "byteStride 14 is invalid"});
    a = layout(v, ComponentType::f32, 1, 2);
    a.byte_offset = 2;
    cases.push_back({"misaligned offset", a, "byteOffset 2 is not a multiple"});
    a = layout(v, ComponentType::f32, 1, 2);
    a.component_type = 5124;  // INT: not a glTF 2.0 component type
    cases.push_back({"bad component type", a, "componentType 5124"});
    a = layout(v, ComponentType::f32, 1, 0);
    cases.push_back({"count 0", a, "count is 0"});
    a = layout(v, ComponentType::f32, 9, 1);
    cases.push_back({"matrix type", a, "SCALAR or VEC2..VEC4"});
    a = layout(v, ComponentType::f32, 1, 1);
    a.normalized = true;
    cases.push_back({"normalized float", a, "normalized is only allowed"});
    a = layout(v, ComponentType::u32, 1, 1);
    a.normalized = true;
    cases.push_back({"normalized u32", a, "normalized is only allowed"});
    a = layout(v, ComponentType::u8, 4, std::numeric_limits<std::size_t>::max() / 2);
    a.byte_stride = 8;
    cases.push_back({"count whose byte size overflows", a, "reads past the end"});
    a = layout(v, ComponentType::f32, 1, 1);
    a.byte_offset = std::numeric_limits<std::size_t>::max() - 3;
    cases.push_back({"offset that overflows", a, "reads past the end"});
    for (const Case& c : cases) {
        const std::string e = error_of(c.a);
        EXPECT_EQ(e.rfind("accessor 7: ", 0), 0u) << c.name << ": " << e;
        EXPECT_NE(e.find(c.message), std::string::npos) << c.name << ": " << e;
    }
}

TEST(AccessorReader, SparseValuesReplaceBaseValues) {
    std::vector<unsigned char> base;
    for (int i = 0; i < 4; ++i) put(base, 4 * static_cast<std::size_t>(i), static_cast<float>(i));
    std::vector<unsigned char> idx, val;
    put<std::uint16_t>(idx, 0, 1);
    put<std::uint16_t>(idx, 2, 3);
    put(val, 0, 10.0f);
    put(val, 4, 30.0f);
    AccessorLayout a = layout(base, ComponentType::f32, 1, 4);
    a.sparse = SparseLayout{2, static_cast<int>(ComponentType::u16), idx, 0, val, 0};
    EXPECT_EQ(read_accessor(a), (std::vector<double>{0, 10, 2, 30}));

    // Without a bufferView the base is all zeros (glTF 2.0 3.6.2.3).
    a.has_view = false;
    a.view = {};
    EXPECT_EQ(read_accessor(a), (std::vector<double>{0, 10, 0, 30}));
}

TEST(AccessorReader, RejectsBadSparse) {
    std::vector<unsigned char> base(16, 0), idx, val(8, 0);
    put<std::uint8_t>(idx, 0, 2);
    put<std::uint8_t>(idx, 1, 2);  // not strictly increasing
    AccessorLayout a = layout(base, ComponentType::f32, 1, 4);
    a.sparse = SparseLayout{2, static_cast<int>(ComponentType::u8), idx, 0, val, 0};
    EXPECT_NE(error_of(a).find("not strictly increasing"), std::string::npos) << error_of(a);

    idx[1] = 4;  // out of range for 4 elements
    EXPECT_NE(error_of(a).find("sparse index 4 out of range for 4"), std::string::npos)
        << error_of(a);

    idx[1] = 3;
    a.sparse->count = 3;  // three values need 12 bytes of values and 3 of indices
    EXPECT_NE(error_of(a).find("sparse indices read past"), std::string::npos) << error_of(a);

    a.sparse->count = 5;
    EXPECT_NE(error_of(a).find("sparse count 5"), std::string::npos) << error_of(a);

    a.sparse->count = 2;
    a.sparse->index_component_type = static_cast<int>(ComponentType::f32);
    EXPECT_NE(error_of(a).find("sparse indices must be"), std::string::npos) << error_of(a);
}

TEST(AccessorReader, ReadsIndicesOfEveryUnsignedType) {
    std::vector<unsigned char> v;
    put<std::uint32_t>(v, 0, 0xFFFFFFFEu);
    put<std::uint32_t>(v, 4, 3);
    EXPECT_EQ(read_indices(layout(v, ComponentType::u32, 1, 2)),
              (std::vector<std::uint32_t>{0xFFFFFFFEu, 3}));
    EXPECT_EQ(read_indices(layout(v, ComponentType::u16, 1, 2)),
              (std::vector<std::uint32_t>{0xFFFE, 0xFFFF}));
    EXPECT_EQ(read_indices(layout(v, ComponentType::u8, 1, 3)),
              (std::vector<std::uint32_t>{0xFE, 0xFF, 0xFF}));
    EXPECT_THROW(read_indices(layout(v, ComponentType::f32, 1, 2)), SceneError);
    EXPECT_THROW(read_indices(layout(v, ComponentType::u16, 2, 1)), SceneError);
    EXPECT_THROW(read_indices(layout(v, ComponentType::i16, 1, 1)), SceneError);
}

}  // namespace
}  // namespace tripla
