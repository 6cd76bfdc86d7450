// Leaf records equal records built directly from the triangles, in leaf order.
#include "bvh/leaf_records.h"

#include <gtest/gtest.h>

#include <cstring>

#include "bvh/build_sah.h"
#include "geom/records.h"
#include "test_meshes.h"
#include "support/record_types.h"

namespace tripla {
namespace {

template <class R>
class LeafRecordsTyped : public ::testing::Test {};
using Records = test::ScalarRecordTypes;
TYPED_TEST_SUITE(LeafRecordsTyped, Records);

TYPED_TEST(LeafRecordsTyped, EqualRecordsBuiltDirectly) {
    const auto tris = test::uv_sphere(24, 32, 2.0);
    const Bvh bvh = build_sah(tris);
    const LeafRecords<TypeParam> leaves = make_leaf_records<TypeParam>(bvh, tris);
    ASSERT_EQ(leaves.records.size(), bvh.tri_ids.size());
    EXPECT_EQ(leaves.tri_ids, bvh.tri_ids);
    EXPECT_EQ(leaves.degenerate, 0u) << "the builder already left the degenerate ones out";
    EXPECT_EQ(reinterpret_cast<std::uintptr_t>(leaves.records.data()) % 64, 0u);
    for (std::size_t i = 0; i < leaves.records.size(); ++i) {
        const Triangle& t = tris[leaves.tri_ids[i]];
        DegenerateCount degenerate;
        const TypeParam direct = TypeParam::from_vertices(t.v0, t.v1, t.v2, degenerate);
        EXPECT_EQ(std::memcmp(&direct, &leaves.records[i], sizeof(TypeParam)), 0) << "slot " << i;
    }
}

}  // namespace
}  // namespace tripla
