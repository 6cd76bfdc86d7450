#pragma once
/// The SAH builder's primitive references (build_sah.cpp): a triangle's box and id in 32 bytes,
/// the test that keeps it, and the two-register SSE box the builder unions them with.

#include <immintrin.h>

#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>

#include "bvh/build_sah.h"
#include "geom/triangle_geometry.h"
#include "math/bounds.h"
#include "math/vec.h"

namespace tripla::detail::sah {

/// A primitive's box and id, 32 bytes so that a partition moves half a cache line.
struct PrimRef {
    Vec3f lo;
    std::uint32_t id;
    Vec3f hi;
    std::uint32_t pad;
};
static_assert(sizeof(PrimRef) == 32);

/// A sufficient condition for triangle_geometry(v0, v1, v2) to return a value, made of the
/// same double arithmetic as its own first test, so it never gives another verdict: finite
/// vertices, a cross product component beyond its rounding bound (triangle_geometry.cpp
/// derives the 5u), and a finite nonzero squared length. Building and returning the 96-byte
/// optional<TriangleGeometry> for every triangle cost about as much again (elephant,
/// callgrind); the others go through triangle_geometry — tests/unit/bvh/build_sah_test.cpp
/// checks the kept set against it (expect_valid).
inline bool surely_non_degenerate(Vec3f v0, Vec3f v1, Vec3f v2) noexcept {
    if (!is_finite(v0) || !is_finite(v1) || !is_finite(v2)) return false;
    const Vec3d a(v0);
    const Vec3d e1 = Vec3d(v1) - a;
    const Vec3d e2 = Vec3d(v2) - a;
    const Vec3d n = cross(e1, e2);
    constexpr double bound_scale = 5.0 * std::numeric_limits<double>::epsilon() * 0.5;
    const double bx = bound_scale * (std::abs(e1.y * e2.z) + std::abs(e1.z * e2.y));
    const double by = bound_scale * (std::abs(e1.z * e2.x) + std::abs(e1.x * e2.z));
    const double bz = bound_scale * (std::abs(e1.x * e2.y) + std::abs(e1.y * e2.x));
    const bool surely_nonzero = std::abs(n.x) > bx || std::abs(n.y) > by || std::abs(n.z) > bz;
    const double length2 = dot(n, n);
    return surely_nonzero && is_finite(n) && length2 != 0.0 && std::isfinite(length2);
}

inline Vec3f ref_centroid(const PrimRef& r) noexcept { return centroid(Bounds3f{r.lo, r.hi}); }

/// A box in two SSE registers (x, y, z, unused), so that a union is two instructions instead
/// of six. Lane for lane the operations of bounds.h: union = MINPS/MAXPS with the candidate
/// first, which is `candidate < current ? candidate : current` (min_ignore_nan), and the
/// centroid lo * 0.5 + hi * 0.5, so every box and every split is bit for bit what the
/// scalar Bounds3f code computes (the tree is unchanged: bvh_hash in tools/bench_rays).
/// Lane 3 holds whatever follows the coordinates (a PrimRef's id) and is never read.
struct Box4 {
    __m128 lo = _mm_set1_ps(std::numeric_limits<float>::infinity());
    __m128 hi = _mm_set1_ps(-std::numeric_limits<float>::infinity());
};

inline Box4 load_box(const PrimRef& r) noexcept {
    return {_mm_loadu_ps(&r.lo.x), _mm_loadu_ps(&r.hi.x)};
}
inline Box4 grow(const Box4& acc, const Box4& candidate) noexcept {
    return {_mm_min_ps(candidate.lo, acc.lo), _mm_max_ps(candidate.hi, acc.hi)};
}
inline Box4 grow(const Box4& acc, __m128 point) noexcept {
    return {_mm_min_ps(point, acc.lo), _mm_max_ps(point, acc.hi)};
}
inline __m128 centroid4(const Box4& b) noexcept {
    const __m128 half = _mm_set1_ps(0.5f);
    return _mm_add_ps(_mm_mul_ps(b.lo, half), _mm_mul_ps(b.hi, half));
}
inline Vec3f lanes3(__m128 v) noexcept {
    alignas(16) float f[4];
    _mm_store_ps(f, v);
    return {f[0], f[1], f[2]};
}
inline Bounds3f to_bounds(const Box4& b) noexcept { return {lanes3(b.lo), lanes3(b.hi)}; }

}  // namespace tripla::detail::sah
