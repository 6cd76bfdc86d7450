#pragma once
/// Watertight ray-triangle test (Woop, Benthin & Wald, JCGT 2(1), 2013, sec. 3 and
/// Appendix A): the robustness yardstick. Vertices are translated to the ray origin,
/// permuted so that the dominant direction axis is z and sheared so the ray is the +z axis;
/// the 2D edge functions U, V, W then decide hit or miss by their signs alone, and an edge
/// shared by two triangles is evaluated with the same operands in both, so no ray passes
/// between them. U, V, W that round to exactly 0 are recomputed in double (sec. 3.3), where
/// the float products are exact and the difference rounds once, so the sign is right.
///
/// Per ray (prepare): kz = argmax |D|, kx, ky the next axes (swapped when D_kz < 0 to keep
/// the winding), S = (D_kx / D_kz, D_ky / D_kz, 1 / D_kz) (eq. (2)).
/// Hits closer than the error bound of t are rejected (pbrt-v4 sec. 6.8.4), so t_min <= 0 does
/// not let a ray re-hit the surface it starts on.
/// NaN rejects: the t-range test is ordered so a NaN fails. Requires -ffp-contract=off
/// (docs/numerics.md, fact 1) — tests/hard/shared_edge_test.cpp.
#include <algorithm>
#include <cmath>
#include <limits>
#include <string_view>

#include "geom/hit.h"
#include "geom/ray.h"
#include "geom/record_concept.h"
#include "geom/triangle.h"
#include "math/error_bounds.h"
#include "math/vec.h"

namespace tripla {

struct WatertightRay {
    Vec3f o;
    int kx, ky, kz;
    float sx, sy, sz;
    float t_min;
};

struct WatertightTri {
    Triangle tri;

    using RayPrep = WatertightRay;
    static constexpr std::string_view name() { return "watertight"; }
    static constexpr std::string_view summary() { return "watertight test (Woop, Benthin & Wald 2013)"; }
    static constexpr RecordFrame frame = RecordFrame::global;
    static constexpr bool widens_edges = false;
    static WatertightTri from_vertices(Vec3f a, Vec3f b, Vec3f c, DegenerateCount& degenerate);

    static WatertightRay prepare(const Ray& ray) noexcept {
        const int kz = max_dimension(abs(ray.d));
        int kx = (kz + 1) % 3;
        int ky = (kx + 1) % 3;
        if (ray.d[kz] < 0.0f) {
            const int swap = kx;
            kx = ky;
            ky = swap;
        }
        // An infinite direction component would shear to S = 0 and "hit" at t = 0; a NaN
        // t_min makes every range test of such a ray fail instead.
        const bool finite = is_finite(ray.d) && is_finite(ray.o);
        return WatertightRay{ray.o,
                             kx,
                             ky,
                             kz,
                             ray.d[kx] / ray.d[kz],
                             ray.d[ky] / ray.d[kz],
                             1.0f / ray.d[kz],
                             finite ? ray.t_min : std::numeric_limits<float>::quiet_NaN()};
    }

    bool intersect(const WatertightRay& ray, float t_max, TriHit& hit) const noexcept {
        const Vec3f a = tri.v0 - ray.o;
        const Vec3f b = tri.v1 - ray.o;
        const Vec3f c = tri.v2 - ray.o;
        const float ax = a[ray.kx] - ray.sx * a[ray.kz];
        const float ay = a[ray.ky] - ray.sy * a[ray.kz];
        const float bx = b[ray.kx] - ray.sx * b[ray.kz];
        const float by = b[ray.ky] - ray.sy * b[ray.kz];
        const float cx = c[ray.kx] - ray.sx * c[ray.kz];
        const float cy = c[ray.ky] - ray.sy * c[ray.kz];
        float u = cx * by - cy * bx;
        float v = ax * cy - ay * cx;
        float w = bx * ay - by * ax;
        if (u == 0.0f || v == 0.0f || w == 0.0f) {
            // Products of two floats are exact in double; the difference rounds once.
            const auto exact_dop = [](float p, float q, float r, float s) {
                return static_cast<float>(static_cast<double>(p) * static_cast<double>(q) -
                                          static_cast<double>(r) * static_cast<double>(s));
            };
            u = exact_dop(cx, by, cy, bx);
            v = exact_dop(ax, cy, ay, cx);
            w = exact_dop(bx, ay, by, ax);
        }
        if ((u < 0.0f || v < 0.0f || w < 0.0f) && (u > 0.0f || v > 0.0f || w > 0.0f))
            return false;
        const float det = u + v + w;
        if (det == 0.0f) return false;
        const float az = ray.sz * a[ray.kz];
        const float bz = ray.sz * b[ray.kz];
        const float cz = ray.sz * c[ray.kz];
        const float t_scaled = u * az + v * bz + w * cz;
        const float sign = std::copysign(1.0f, det);
        const float abs_det = std::abs(det);
        const float tt = t_scaled * sign;
        if (!(tt >= ray.t_min * abs_det && tt <= t_max * abs_det)) return false;
        const float inv_det = 1.0f / det;
        const float t = t_scaled * inv_det;
        // pbrt-v4 sec. 6.8.4 (conservative ray-triangle t): the computed t of a ray starting
        // on or next to the plane may have the wrong sign. Bound its error from the sheared
        // coordinates with higham_gamma and reject t below the bound, so a ray spawned from
        // the surface never re-hits it — tests/unit/geom/spawn_test.cpp.
        const float max_zt = std::max({std::abs(az), std::abs(bz), std::abs(cz)});
        const float max_xt = std::max({std::abs(ax), std::abs(bx), std::abs(cx)});
        const float max_yt = std::max({std::abs(ay), std::abs(by), std::abs(cy)});
        const float delta_z = higham_gamma(3) * max_zt;
        const float delta_x = higham_gamma(5) * (max_xt + max_zt);
        const float delta_y = higham_gamma(5) * (max_yt + max_zt);
        const float delta_e = 2.0f * (higham_gamma(2) * max_xt * max_yt + delta_y * max_xt + delta_x * max_yt);
        const float max_e = std::max({std::abs(u), std::abs(v), std::abs(w)});
        const float delta_t =
            3.0f * (higham_gamma(3) * max_e * max_zt + delta_e * max_zt + delta_z * max_e) * std::abs(inv_det);
        if (!(t > delta_t)) return false;
        hit = TriHit{t, v * inv_det, w * inv_det};
        return true;
    }
};
static_assert(sizeof(WatertightTri) == 36);

}  // namespace tripla
