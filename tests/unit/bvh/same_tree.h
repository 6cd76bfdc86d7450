#pragma once
// The builder's determinism check shared by the BVH tests: the same triangles and options
// built on 1 and on 2 TBB threads give the same tree bit for bit.
#include <gtest/gtest.h>
#include <tbb/task_arena.h>

#include <cstring>
#include <vector>

#include "bvh/build_sah.h"

namespace tripla::test {

/// Builds `tris` on 1 and 2 threads, checks that the trees are identical and hands back the
/// 1-thread one (callers stop on ASSERT failures with `if (HasFatalFailure()) return;`).
inline void expect_same_tree_on_one_and_two_threads(const std::vector<Triangle>& tris, const SahBuildOptions& options,
                                                    Bvh& out) {
    tbb::task_arena one(1), two(2);
    out = one.execute([&] { return build_sah(tris, options); });
    const Bvh b = two.execute([&] { return build_sah(tris, options); });
    ASSERT_EQ(out.tri_ids, b.tri_ids);
    ASSERT_EQ(out.nodes.size(), b.nodes.size());
    EXPECT_EQ(std::memcmp(out.nodes.data(), b.nodes.data(), out.nodes.size() * sizeof(BvhNode)), 0);
}

}  // namespace tripla::test
