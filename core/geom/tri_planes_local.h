#pragma once
/// Local-origin three-plane records ("planes-local", "planes-local-robust"): the 48-byte
/// PlanesTri coefficients of a triangle translated by -C, where C is the origin of a local
/// frame shared by a group of records (a BVH leaf), and the ray translated once per group
/// visit, O' = O - C (LocalFrame::enter).
///
/// Why: the global record stores d = -n.A, d_beta = -n_beta.A, d_gamma = -n_gamma.A; rounded to
/// float, their absolute errors are ~u |A| / size, so beta, gamma lose accuracy linearly with
/// the distance from the origin (tools/study_isect, far_origin). Relative to C, |A - C| is of
/// the order of the group's size, so the offsets are as accurate as near the origin; and
/// O - C subtracts the ray origin and a float near the geometry once, with one rounding of
/// relative size u |O - C| (the same for every record of the group). The test itself is the
/// planes test of tri_planes.h (resp. tri_planes_robust.h, whose bound already counts the
/// rounding of O - C), so t, beta and gamma of the translated ray are what PlanesTri would
/// compute for a triangle and ray near the origin; t is translation invariant, so the hit's t
/// is the world t — tests/hard/planes_local_test.cpp.
///
/// C: the centre of the group's vertex box, computed in double and rounded once to float (any
/// float works for correctness; near the group it keeps |A - C| small). The coefficients are
/// computed in double from A - C (the difference of two floats, exact in double unless their
/// exponents differ by more than 29) and rounded once, as in tri_planes.cpp.
///
/// `OwnFrame<R>` is a record with its own frame (a leaf of one triangle): a TriangleRecord,
/// 64 bytes, so the study and the typed tests run the local records on pair cases. In a BVH
/// the frame is stored once per leaf, and the records stay 48 bytes.
/// NaN: as the underlying tests. Thread safety: immutable values.
#include <span>
#include <string_view>

#include "geom/hit.h"
#include "geom/local_frame.h"
#include "geom/ray.h"
#include "geom/record_concept.h"
#include "geom/tri_planes.h"
#include "geom/tri_planes_robust.h"
#include "geom/triangle.h"
#include "math/vec.h"

namespace tripla {

/// The coefficients of triangle (a, b, c) translated by -frame.origin, computed in double and
/// rounded once; the never-hit record (counted) for degenerate input.
PlanesCoefficients local_planes_coefficients(Vec3f a, Vec3f b, Vec3f c, const LocalFrame& frame,
                                             DegenerateCount& degenerate);

/// Three-plane record relative to a LocalFrame; intersects rays already in that frame.
struct PlanesLocalTri {
    PlanesTri planes;

    using RayPrep = Ray;
    /// The global record type whose operations (and SIMD pack) this one uses.
    using Base = PlanesTri;
    static constexpr std::string_view name() { return "planes-local"; }
    static constexpr std::string_view summary() { return "three-plane record stored relative to an origin per BVH pack: accurate far from the world origin"; }
    static constexpr RecordFrame frame = RecordFrame::per_pack;
    static constexpr bool widens_edges = false;
    template <int W>
    using Pack = PlanesPack<W>;
    static PlanesLocalTri in_frame(Vec3f a, Vec3f b, Vec3f c, const LocalFrame& group_frame,
                                   DegenerateCount& degenerate) {
        return PlanesLocalTri{
            PlanesTri{local_planes_coefficients(a, b, c, group_frame, degenerate)}};
    }
    static Ray prepare(const Ray& local_ray) noexcept { return local_ray; }
    bool intersect(const Ray& local_ray, float t_max, TriHit& hit) const noexcept {
        return planes.intersect(local_ray, t_max, hit);
    }
    const PlanesTri& base() const noexcept { return planes; }
};
static_assert(sizeof(PlanesLocalTri) == 48);

/// Hole-free planes test (tri_planes_robust.h) relative to a LocalFrame.
struct PlanesLocalRobustTri {
    PlanesRobustTri robust;

    using RayPrep = PlanesRobustRay;
    using Base = PlanesRobustTri;
    static constexpr std::string_view name() { return "planes-local-robust"; }
    static constexpr std::string_view summary() { return "planes-robust stored relative to an origin per BVH pack"; }
    static constexpr RecordFrame frame = RecordFrame::per_pack;
    static constexpr bool widens_edges = true;
    template <int W>
    using Pack = PlanesRobustPack<W>;
    static PlanesLocalRobustTri in_frame(Vec3f a, Vec3f b, Vec3f c, const LocalFrame& group_frame,
                                         DegenerateCount& degenerate) {
        return PlanesLocalRobustTri{
            PlanesRobustTri{local_planes_coefficients(a, b, c, group_frame, degenerate)}};
    }
    static PlanesRobustRay prepare(const Ray& local_ray) noexcept {
        return PlanesRobustRay::of(local_ray);
    }
    PlanesBounded bounded(const PlanesRobustRay& local_ray, float t_max) const noexcept {
        return robust.bounded(local_ray, t_max);
    }
    bool intersect(const PlanesRobustRay& local_ray, float t_max, TriHit& hit) const noexcept {
        return robust.intersect(local_ray, t_max, hit);
    }
    const PlanesRobustTri& base() const noexcept { return robust; }
};
static_assert(sizeof(PlanesLocalRobustTri) == 48);

/// A local record with its own frame (a group of one): satisfies TriangleRecord, translating
/// the ray per test. 48 + 12 bytes, and 4 of explicit padding to 64 (zero, so that equal
/// records are equal bytes).
template <class Local>
struct alignas(16) OwnFrame {
    Local record;
    LocalFrame own_frame;
    float padding = 0.0f;

    using RayPrep = Ray;
    static constexpr std::string_view name() { return Local::name(); }
    static constexpr std::string_view summary() { return Local::summary(); }
    /// Its own frame travels with it, so to a traversal it is a global record.
    static constexpr RecordFrame frame = RecordFrame::global;
    static constexpr bool widens_edges = Local::widens_edges;
    static OwnFrame from_vertices(Vec3f a, Vec3f b, Vec3f c, DegenerateCount& degenerate) {
        const LocalFrame f = LocalFrame::around(a, b, c);
        return OwnFrame{Local::in_frame(a, b, c, f, degenerate), f};
    }
    static Ray prepare(const Ray& ray) noexcept { return ray; }
    bool intersect(const Ray& ray, float t_max, TriHit& hit) const noexcept {
        return record.intersect(Local::prepare(own_frame.enter(ray)), t_max, hit);
    }
};

using PlanesLocalOwnTri = OwnFrame<PlanesLocalTri>;
using PlanesLocalRobustOwnTri = OwnFrame<PlanesLocalRobustTri>;
static_assert(sizeof(PlanesLocalOwnTri) == 64);
static_assert(TriangleRecord<PlanesLocalOwnTri> && TriangleRecord<PlanesLocalRobustOwnTri>);

}  // namespace tripla
