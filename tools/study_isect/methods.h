#pragma once
// The intersectors the study compares, in report order: every record of the registry
// (geom/records.h), shipped first, then the yardsticks. A method is any TriangleRecord;
// adding a record to the registry adds it to every table and the plot.
#include <string>

#include "geom/records.h"

namespace tripla::study {

// Per-pack records (planes-local, planes-local-robust) run in their scalar form, OwnFrame
// (a frame per triangle, 64 bytes, the ray translated per test): the accuracy of a leaf
// frame (tests/hard/planes_local_test.cpp also measures leaves of 8) and the worst-case
// cost of the translation.
using Methods = AllRecords::map<ScalarForm>;

namespace detail {
template <class List>
struct PacksOf;
template <class... Rs>
struct PacksOf<RecordList<Rs...>> {
    using type = RecordList<PackOf<Rs, 4>..., PackOf<Rs, 8>...>;
};
}  // namespace detail

/// SoA packs (one ray against W records at once) of every record whose pack is tested on
/// world-space rays, timed only: every lane computes exactly what its scalar record computes
/// (tests/unit/geom/pack_simd_test.cpp), so their errors are those of their records.
using Packs = typename detail::PacksOf<GlobalPackedRecords>::type;

/// "<record>-sse4" or "<record>-avx8": the pack's name in the report.
template <class P>
std::string pack_name() {
    return std::string(P::Record::name()) + (P::width == 4 ? "-sse4" : "-avx8");
}

/// The scalar method whose answers a pack reproduces lane by lane.
template <class P>
constexpr const char* pack_scalar_name() {
    return P::Record::name().data();
}

}  // namespace tripla::study
