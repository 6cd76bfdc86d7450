#pragma once
/// The geometric part of make_surface_hit (render/surface.h) and make_shading_frame
/// (math/frame.h) on 8 lanes of AVX, for the batched integrator's shading groups: the hit
/// point and its error bound, the geometric, spawn and shading normals, the shading frame and
/// wo in it, as rows of 8 floats (structure of arrays). Each lane makes the scalar
/// functions' IEEE operations in their order (a product, sum, compare and select for each
/// of theirs, std::sqrt and divisions as SQRTPS and DIVPS, which round as the scalar ones),
/// so each lane's values have the scalar functions' bits
/// (tests/unit/render/surface_lanes_test.cpp). Flattened triangles only: a hit through an
/// instance is made by the scalar function and put into the rows by the caller. The uv sets,
/// vertex colour and material stay per lane (textures are looked up per lane).
/// Thread safe (pure functions of an immutable scene).
#include <immintrin.h>

#include <cstdint>

#include "geom/lane_rows.h"
#include "math/error_bounds.h"
#include "render/surface.h"

namespace tripla {

/// What make_surface_hit computes from the triangle's vertices and normals, as rows.
struct SurfaceGeometryLanes {
    Vec3Lanes p, error, ng, spawn_n, ns;
};

/// make_shading_frame's result as rows: the frame's axes, the face-forwarded geometric
/// normal, and bit l of `fallback` for used_geometric_fallback.
struct ShadingFrameLanes {
    Vec3Lanes x, y, z, ng;
    unsigned fallback = 0;
};

namespace detail {

[[gnu::always_inline]] inline __m256 load_row(const float* row) noexcept { return _mm256_load_ps(row); }
[[gnu::always_inline]] inline void store_row(float* row, __m256 v) noexcept { _mm256_store_ps(row, v); }
[[gnu::always_inline]] inline __m256 abs_x8(__m256 v) noexcept {
    return _mm256_and_ps(v, _mm256_castsi256_ps(_mm256_set1_epi32(0x7fffffff)));
}
[[gnu::always_inline]] inline __m256 negate_x8(__m256 v) noexcept {
    return _mm256_xor_ps(v, _mm256_castsi256_ps(_mm256_set1_epi32(static_cast<int>(0x80000000u))));
}
/// a.x * b.x + a.y * b.y + a.z * b.z, in dot's order.
[[gnu::always_inline]] inline __m256 dot_x8(__m256 ax, __m256 ay, __m256 az, __m256 bx, __m256 by,
                                            __m256 bz) noexcept {
    return _mm256_add_ps(_mm256_add_ps(_mm256_mul_ps(ax, bx), _mm256_mul_ps(ay, by)), _mm256_mul_ps(az, bz));
}
/// alpha * a + beta * b + gamma * c, in the scalar expression's order.
[[gnu::always_inline]] inline __m256 lerp3_x8(__m256 alpha, __m256 a, __m256 beta, __m256 b, __m256 gamma,
                                              __m256 c) noexcept {
    return _mm256_add_ps(_mm256_add_ps(_mm256_mul_ps(alpha, a), _mm256_mul_ps(beta, b)), _mm256_mul_ps(gamma, c));
}
/// std::isfinite on each lane: |v| < infinity (false for NaN).
[[gnu::always_inline]] inline __m256 finite_x8(__m256 v) noexcept {
    return _mm256_cmp_ps(abs_x8(v), _mm256_set1_ps(INFINITY), _CMP_LT_OQ);
}

/// Rows x, y, z of the 8 vectors of 3 floats at from[0..7]: each lane's 3 floats by a masked
/// load (the float after them is not read: a vector may end there), then a 4 x 8 transpose
/// of the 8 quads (x, y, z, 0) in registers: lanes l and l + 4 share a register, unpacks pair
/// the floats of lanes (0, 1), (2, 3) in each half, shuffles join the pairs.
[[gnu::always_inline]] inline void rows_of_vec3s(const float* const (&from)[8], __m256& x, __m256& y,
                                                 __m256& z) noexcept {
    const __m128i xyz = _mm_setr_epi32(-1, -1, -1, 0);
    const auto pair = [&](int l) {
        return _mm256_insertf128_ps(_mm256_castps128_ps256(_mm_maskload_ps(from[l], xyz)),
                                    _mm_maskload_ps(from[l + 4], xyz), 1);
    };
    const __m256 r0 = pair(0), r1 = pair(1), r2 = pair(2), r3 = pair(3);
    const __m256 xy01 = _mm256_unpacklo_ps(r0, r1), z01 = _mm256_unpackhi_ps(r0, r1);  // x0 x1 y0 y1, z0 z1 0 0
    const __m256 xy23 = _mm256_unpacklo_ps(r2, r3), z23 = _mm256_unpackhi_ps(r2, r3);
    x = _mm256_shuffle_ps(xy01, xy23, 0x44);  // x0 x1 x2 x3 | x4 x5 x6 x7
    y = _mm256_shuffle_ps(xy01, xy23, 0xee);
    z = _mm256_shuffle_ps(z01, z23, 0x44);
}

}  // namespace detail

/// For each lane l in `mask`: make_surface_hit(scene, triangle[l], beta[l], gamma[l],
/// normals[triangle[l]])'s point, ng, spawn_normal and ns, into `out`'s lane l. Lanes not in
/// `mask` read triangle 0 (the scene has one when anything was hit) and their rows hold
/// values nothing should read.
inline void surface_geometry_x8(const Scene& scene, const TriangleNormals* normals, const std::uint32_t* triangle,
                                const float* beta, const float* gamma, unsigned mask,
                                SurfaceGeometryLanes& out) noexcept {
    using namespace detail;
    // Each lane's vectors loaded whole and made rows in registers (rows_of_vec3s): the
    // scalar copies into rows this replaces were each read back as a row right after, a load
    // that no store could forward to, which waited for the 8 stores.
    const float* v0[8];
    const float* v1[8];
    const float* v2[8];
    const float* n0[8];
    const float* n1[8];
    const float* n2[8];
    const float* ng[8];
    const float* spawn[8];
    for (int l = 0; l < 8; ++l) {
        const std::uint32_t t = (mask >> l & 1u) ? triangle[l] : 0u;
        const Triangle& tri = scene.triangles[t];
        const TriangleVertices& iv = scene.triangle_vertices[t];
        const TriangleNormals& tn = normals[t];
        v0[l] = &tri.v0.x, v1[l] = &tri.v1.x, v2[l] = &tri.v2.x;
        n0[l] = &scene.vertex_normal[iv[0]].x, n1[l] = &scene.vertex_normal[iv[1]].x,
        n2[l] = &scene.vertex_normal[iv[2]].x;
        ng[l] = &tn.ng.x, spawn[l] = &tn.spawn_normal.x;
    }
    __m256 v0x, v0y, v0z, v1x, v1y, v1z, v2x, v2y, v2z;
    rows_of_vec3s(v0, v0x, v0y, v0z);
    rows_of_vec3s(v1, v1x, v1y, v1z);
    rows_of_vec3s(v2, v2x, v2y, v2z);
    {
        __m256 x, y, z;
        rows_of_vec3s(ng, x, y, z);
        store_row(out.ng.x, x), store_row(out.ng.y, y), store_row(out.ng.z, z);
        rows_of_vec3s(spawn, x, y, z);
        store_row(out.spawn_n.x, x), store_row(out.spawn_n.y, y), store_row(out.spawn_n.z, z);
    }
    const __m256 b1 = _mm256_loadu_ps(beta), b2 = _mm256_loadu_ps(gamma);
    // surface_point: b0 = 1 - b1 - b2 (also make_surface_hit's alpha), p = b0 v0 + b1 v1 + b2 v2,
    // error = (2 gamma_7) (|b0 v0| + |b1 v1| + |b2 v2|).
    const __m256 b0 = _mm256_sub_ps(_mm256_sub_ps(_mm256_set1_ps(1.0f), b1), b2);
    const __m256 bound = _mm256_set1_ps(2.0f * higham_gamma(7));
    const auto point_axis = [&](__m256 a, __m256 b, __m256 c, float* p, float* e) {
        const __m256 ta = _mm256_mul_ps(b0, a), tb = _mm256_mul_ps(b1, b), tc = _mm256_mul_ps(b2, c);
        store_row(p, _mm256_add_ps(_mm256_add_ps(ta, tb), tc));
        store_row(e, _mm256_mul_ps(bound, _mm256_add_ps(_mm256_add_ps(abs_x8(ta), abs_x8(tb)), abs_x8(tc))));
    };
    point_axis(v0x, v1x, v2x, out.p.x, out.error.x);
    point_axis(v0y, v1y, v2y, out.p.y, out.error.y);
    point_axis(v0z, v1z, v2z, out.p.z, out.error.z);
    // The interpolated shading normal, normalised when its square length is > 0 and finite.
    __m256 n0x, n0y, n0z, n1x, n1y, n1z, n2x, n2y, n2z;
    rows_of_vec3s(n0, n0x, n0y, n0z);
    rows_of_vec3s(n1, n1x, n1y, n1z);
    rows_of_vec3s(n2, n2x, n2y, n2z);
    const __m256 nx = lerp3_x8(b0, n0x, b1, n1x, b2, n2x);
    const __m256 ny = lerp3_x8(b0, n0y, b1, n1y, b2, n2y);
    const __m256 nz = lerp3_x8(b0, n0z, b1, n1z, b2, n2z);
    const __m256 len2 = dot_x8(nx, ny, nz, nx, ny, nz);
    const __m256 usable = _mm256_and_ps(_mm256_cmp_ps(len2, _mm256_setzero_ps(), _CMP_GT_OQ), finite_x8(len2));
    const __m256 len = _mm256_sqrt_ps(len2);
    store_row(out.ns.x, _mm256_and_ps(usable, _mm256_div_ps(nx, len)));
    store_row(out.ns.y, _mm256_and_ps(usable, _mm256_div_ps(ny, len)));
    store_row(out.ns.z, _mm256_and_ps(usable, _mm256_div_ps(nz, len)));
}

/// wo = -normalize(d) on each lane: d / sqrt(dot(d, d)), negated.
inline void outgoing_x8(const Vec3Lanes& d, Vec3Lanes& wo) noexcept {
    using namespace detail;
    const __m256 x = load_row(d.x), y = load_row(d.y), z = load_row(d.z);
    const __m256 len = _mm256_sqrt_ps(dot_x8(x, y, z, x, y, z));
    store_row(wo.x, negate_x8(_mm256_div_ps(x, len)));
    store_row(wo.y, negate_x8(_mm256_div_ps(y, len)));
    store_row(wo.z, negate_x8(_mm256_div_ps(z, len)));
}

/// make_shading_frame(ns[l], ng[l], wo[l]) for each lane, and wo_local[l] =
/// frame.to_local(wo[l]).
inline void shading_frame_x8(const Vec3Lanes& ns, const Vec3Lanes& ng, const Vec3Lanes& wo, ShadingFrameLanes& out,
                             Vec3Lanes& wo_local) noexcept {
    using namespace detail;
    const __m256 zero = _mm256_setzero_ps();
    const __m256 wx = load_row(wo.x), wy = load_row(wo.y), wz = load_row(wo.z);
    // s.ng = face_forward(ng, wo): dot(ng, wo) < 0 ? -ng : ng.
    const __m256 gx0 = load_row(ng.x), gy0 = load_row(ng.y), gz0 = load_row(ng.z);
    const __m256 flip_g = _mm256_cmp_ps(dot_x8(gx0, gy0, gz0, wx, wy, wz), zero, _CMP_LT_OQ);
    const __m256 gx = _mm256_blendv_ps(gx0, negate_x8(gx0), flip_g);
    const __m256 gy = _mm256_blendv_ps(gy0, negate_x8(gy0), flip_g);
    const __m256 gz = _mm256_blendv_ps(gz0, negate_x8(gz0), flip_g);
    // usable = is_finite(ns) && dot(ns, ns) > 0.5; n = usable ? face_forward(ns, s.ng) : s.ng.
    const __m256 sx = load_row(ns.x), sy = load_row(ns.y), sz = load_row(ns.z);
    const __m256 usable =
        _mm256_and_ps(_mm256_and_ps(_mm256_and_ps(finite_x8(sx), finite_x8(sy)), finite_x8(sz)),
                      _mm256_cmp_ps(dot_x8(sx, sy, sz, sx, sy, sz), _mm256_set1_ps(0.5f), _CMP_GT_OQ));
    const __m256 flip_s = _mm256_cmp_ps(dot_x8(sx, sy, sz, gx, gy, gz), zero, _CMP_LT_OQ);
    __m256 nx = _mm256_blendv_ps(gx, _mm256_blendv_ps(sx, negate_x8(sx), flip_s), usable);
    __m256 ny = _mm256_blendv_ps(gy, _mm256_blendv_ps(sy, negate_x8(sy), flip_s), usable);
    __m256 nz = _mm256_blendv_ps(gz, _mm256_blendv_ps(sz, negate_x8(sz), flip_s), usable);
    // !(dot(n, wo) > 0): n = s.ng; the fallback flag also where ns was not usable.
    const __m256 below = _mm256_cmp_ps(dot_x8(nx, ny, nz, wx, wy, wz), zero, _CMP_NGT_UQ);
    nx = _mm256_blendv_ps(nx, gx, below);
    ny = _mm256_blendv_ps(ny, gy, below);
    nz = _mm256_blendv_ps(nz, gz, below);
    out.fallback = static_cast<unsigned>(_mm256_movemask_ps(below) | (~_mm256_movemask_ps(usable) & 0xff));
    // Frame::from_z (Duff et al. 2017, listing 3), its operations in its order.
    const __m256 one = _mm256_set1_ps(1.0f);
    const __m256 sign_bit = _mm256_castsi256_ps(_mm256_set1_epi32(static_cast<int>(0x80000000u)));
    const __m256 sign = _mm256_or_ps(one, _mm256_and_ps(nz, sign_bit));  // std::copysign(1, n.z)
    const __m256 a = _mm256_div_ps(_mm256_set1_ps(-1.0f), _mm256_add_ps(sign, nz));
    const __m256 b = _mm256_mul_ps(_mm256_mul_ps(nx, ny), a);
    const __m256 xx = _mm256_add_ps(one, _mm256_mul_ps(_mm256_mul_ps(_mm256_mul_ps(sign, nx), nx), a));
    const __m256 xy = _mm256_mul_ps(sign, b);
    const __m256 xz = _mm256_mul_ps(negate_x8(sign), nx);
    const __m256 yx = b;
    const __m256 yy = _mm256_add_ps(sign, _mm256_mul_ps(_mm256_mul_ps(ny, ny), a));
    const __m256 yz = negate_x8(ny);
    store_row(out.x.x, xx), store_row(out.x.y, xy), store_row(out.x.z, xz);
    store_row(out.y.x, yx), store_row(out.y.y, yy), store_row(out.y.z, yz);
    store_row(out.z.x, nx), store_row(out.z.y, ny), store_row(out.z.z, nz);
    store_row(out.ng.x, gx), store_row(out.ng.y, gy), store_row(out.ng.z, gz);
    // to_local(wo) = {dot(wo, x), dot(wo, y), dot(wo, z)}.
    store_row(wo_local.x, dot_x8(wx, wy, wz, xx, xy, xz));
    store_row(wo_local.y, dot_x8(wx, wy, wz, yx, yy, yz));
    store_row(wo_local.z, dot_x8(wx, wy, wz, nx, ny, nz));
}

/// Frame::to_world on each lane: w.x * x + w.y * y + w.z * z, per axis in that order.
inline void frame_to_world_x8(const ShadingFrameLanes& f, const Vec3Lanes& w, Vec3Lanes& out) noexcept {
    using namespace detail;
    const __m256 wx = load_row(w.x), wy = load_row(w.y), wz = load_row(w.z);
    store_row(out.x, lerp3_x8(wx, load_row(f.x.x), wy, load_row(f.y.x), wz, load_row(f.z.x)));
    store_row(out.y, lerp3_x8(wx, load_row(f.x.y), wy, load_row(f.y.y), wz, load_row(f.z.y)));
    store_row(out.z, lerp3_x8(wx, load_row(f.x.z), wy, load_row(f.y.z), wz, load_row(f.z.z)));
}

/// reflects_above_geometry on each lane: bit l set when dot(wi[l], ng[l]) > 0.
inline unsigned reflects_above_geometry_x8(const ShadingFrameLanes& f, const Vec3Lanes& wi) noexcept {
    using namespace detail;
    const __m256 d = dot_x8(load_row(wi.x), load_row(wi.y), load_row(wi.z), load_row(f.ng.x), load_row(f.ng.y),
                            load_row(f.ng.z));
    return static_cast<unsigned>(_mm256_movemask_ps(_mm256_cmp_ps(d, _mm256_setzero_ps(), _CMP_GT_OQ)));
}

}  // namespace tripla
