#pragma once
#include <type_traits>
// The list of intersectors the study compares, in report order. A method is any
// TriangleRecord; adding one here adds it to every table and the plot.
#include "geom/all_records.h"
#include "geom/tri_planes_local.h"
#include "geom/tri_planes_robust.h"
#include "geom/tri_planes_robust_simd.h"
#include "geom/tri_planes_simd.h"
#include "geom/tri_projection_simd.h"

namespace tripla::study {

template <class... Rs>
struct MethodList {
    template <class F>
    static void for_each(F&& f) {
        (f.template operator()<Rs>(), ...);
    }
    /// Calls f.template operator()<Rs...>() once with the whole list.
    template <class F>
    static decltype(auto) apply(F&& f) {
        return f.template operator()<Rs...>();
    }
};

// planes-local(-robust) run as OwnFrame records (a frame per triangle, 64 bytes, the ray
// translated per test): the accuracy of a leaf frame (tests/hard/planes_local_test.cpp also
// measures leaves of 8) and the worst-case cost of the translation.
using Methods = MethodList<PlanesTri, PlanesDeferredTri, PlanesDppsTri, ProjectionTri, MollerTri,
                           WatertightTri, PlanesRobustTri, PlanesLocalOwnTri, PlanesLocalRobustOwnTri>;

/// SoA packs (one ray against W records at once), timed only: every lane computes exactly what
/// its scalar record computes (tests/unit/simd), so their errors are those of planes and
/// projection.
template <class... Ps>
struct PackList {
    template <class F>
    static decltype(auto) apply(F&& f) {
        return f.template operator()<Ps...>();
    }
};
using Packs = PackList<PlanesPack4, PlanesPack8, ProjectionPack4, ProjectionPack8, PlanesRobustPack4,
                       PlanesRobustPack8>;

template <class P>
constexpr const char* pack_name() {
    if constexpr (std::is_same_v<P, PlanesPack4>) return "planes-sse4";
    else if constexpr (std::is_same_v<P, PlanesPack8>) return "planes-avx8";
    else if constexpr (std::is_same_v<P, ProjectionPack4>) return "projection-sse4";
    else if constexpr (std::is_same_v<P, PlanesRobustPack4>) return "planes-robust-sse4";
    else if constexpr (std::is_same_v<P, PlanesRobustPack8>) return "planes-robust-avx8";
    else return "projection-avx8";
}

/// The scalar method whose answers a pack reproduces lane by lane.
template <class P>
constexpr const char* pack_scalar_name() {
    return P::Record::name().data();
}

}  // namespace tripla::study
