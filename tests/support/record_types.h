#pragma once
// The typed tests' record lists, derived from the registry (geom/records.h), so that every
// record added there is under every typed test that applies to it.
#include <gtest/gtest.h>

#include "geom/records.h"

namespace tripla::test {

/// Every record of the registry as listed (a per-pack record is not a TriangleRecord: take
/// ScalarForm<TypeParam> for its stand-alone form).
using RegisteredRecordTypes = AllRecords::into<::testing::Types>;
/// Every record of the registry in its stand-alone TriangleRecord form (ScalarForm: a
/// per-pack record with a frame of its own): the scalar record contract.
using ScalarRecordTypes = AllRecords::map<ScalarForm>::into<::testing::Types>;

/// A (record, width) pair for the wide-BVH typed tests.
template <class R, int W>
struct WideConfig {
    using Record = R;
    static constexpr int width = W;
};

namespace detail {
template <class List>
struct WideConfigs;
template <class... Rs>
struct WideConfigs<RecordList<Rs...>> {
    using type = ::testing::Types<WideConfig<Rs, 8>..., WideConfig<Rs, 4>...>;
};
template <class List>
struct PackTypes;
template <class... Rs>
struct PackTypes<RecordList<Rs...>> {
    using type = ::testing::Types<PackOf<Rs, 4>..., PackOf<Rs, 8>...>;
};
}  // namespace detail

template <class R>
struct IsPerPack : std::bool_constant<PackedRecord<R> && R::frame == RecordFrame::per_pack> {};

/// The global packed records at widths 8 and 4: the wide BVH bit for bit against the binary
/// BVH and brute force.
using GlobalWideConfigTypes = typename detail::WideConfigs<GlobalPackedRecords>::type;
/// The per-pack records at widths 8 and 4: the wide BVH against brute force in the packs'
/// frames (tests/hard/local_bvh_test.cpp).
using PerPackWideConfigTypes =
    typename detail::WideConfigs<FilterRecords<IsPerPack, PackedRecords>>::type;
/// The pack types tested on world-space rays (a per-pack record reuses one of them).
using PackTypeList = typename detail::PackTypes<GlobalPackedRecords>::type;

/// The records the BVH traversal's typed tests walk (tests/unit/bvh). In the sanitized suite
/// (TRIPLA_TESTS_SANITIZED_SUBSET, tests/CMakeLists.txt) only the default record and Wald's
/// projection: every record shares the traversal templates and differs only in its leaf
/// arithmetic, which the sanitized record and pack tests (tests/unit/geom, tests/hard) run
/// for every record, and the `ci` workflow walks every record. Compiling the other
/// traversals under ASan took about a third of that suite's costliest compile
/// (tests/unit/bvh: traverse_test.cpp 27 s and wide_bvh_simd_test.cpp 36 s of clang CPU
/// with 9 and 14 instantiations) for tests the sanitized run filtered out or repeated.
#if TRIPLA_TESTS_SANITIZED_SUBSET
using TraversedRecordTypes = ::testing::Types<PlanesTri, ProjectionTri>;
using TraversedWideConfigTypes = ::testing::Types<WideConfig<PlanesTri, 8>, WideConfig<ProjectionTri, 8>,
                                                  WideConfig<PlanesTri, 4>, WideConfig<ProjectionTri, 4>>;
#else
using TraversedRecordTypes = ScalarRecordTypes;
using TraversedWideConfigTypes = GlobalWideConfigTypes;
#endif

}  // namespace tripla::test
