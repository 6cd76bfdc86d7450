#include "ray_gen.h"

#include <cmath>
#include <limits>
#include <numbers>

#include "math/float_bits.h"

namespace tripla::bench {
namespace {

Vec3f round_vec(Vec3d v) { return {round_to_float(v.x), round_to_float(v.y), round_to_float(v.z)}; }

}  // namespace

std::vector<Ray> primary_rays(const CameraFrame& c) {
    const double tan_half = std::tan(c.yfov / 2.0);
    const double aspect = static_cast<double>(image_width) / image_height;
    std::vector<Ray> rays;
    rays.reserve(std::size_t{image_width} * image_height);
    const Vec3f eye = round_vec(c.eye);
    for (int y = 0; y < image_height; ++y)
        for (int x = 0; x < image_width; ++x) {
            const double sx = (2.0 * (x + 0.5) / image_width - 1.0) * tan_half * aspect;
            const double sy = (1.0 - 2.0 * (y + 0.5) / image_height) * tan_half;
            const Vec3d d = normalize(sx * c.right + sy * c.up - c.back);
            rays.push_back(Ray{eye, 0.0f, round_vec(d), std::numeric_limits<float>::infinity()});
        }
    return rays;
}

void secondary_rays(const std::vector<Triangle>& triangles, const Bounds3f& bounds,
                    const std::vector<Ray>& primary, const std::vector<HitRecord>& hits,
                    std::uint64_t seed, RaySets& out) {
    const Bounds3d b(bounds);
    const double diag = length(diagonal(b));
    const Vec3d c = 0.5 * (b.lo + b.hi);
    const Vec3d light{c.x + diag / 4, b.hi.y + diag / 2, c.z + diag / 4};
    out.light = light;
    const float inf = std::numeric_limits<float>::infinity();
    for (std::size_t i = 0; i < hits.size(); ++i) {
        const HitRecord& h = hits[i];
        if (!h.hit()) continue;
        const Triangle& t = triangles[h.prim];
        const Vec3d v0(t.v0), v1(t.v1), v2(t.v2);
        const double u = static_cast<double>(h.u), v = static_cast<double>(h.v);
        const Vec3d p = (1.0 - u - v) * v0 + u * v1 + v * v2;
        const Vec3d n = cross(v1 - v0, v2 - v0);
        if (dot(n, n) == 0.0) continue;  // zero-area triangles give no secondary rays
        Vec3d ng = normalize(n);
        if (dot(ng, Vec3d(primary[i].d)) > 0.0) ng = -ng;
        const double eps =
            1e-5 * std::max(diag, std::max(std::abs(p.x), std::max(std::abs(p.y), std::abs(p.z))));
        const Vec3d o = p + eps * ng;
        const Vec3f of = round_vec(o);

        // Diffuse: cosine-weighted around ng, Duff et al. 2017 ONB.
        Pcg32 rng(seed, i);
        const double u1 = (rng.next() >> 8) * 0x1p-24;
        const double u2 = (rng.next() >> 8) * 0x1p-24;
        const double r = std::sqrt(u1);
        const double phi = 2.0 * std::numbers::pi * u2;
        const Vec3d local{r * std::cos(phi), r * std::sin(phi), std::sqrt(1.0 - u1)};
        const double sign = std::copysign(1.0, ng.z);
        const double a = -1.0 / (sign + ng.z);
        const double bb = ng.x * ng.y * a;
        const Vec3d tangent{1.0 + sign * ng.x * ng.x * a, sign * bb, -sign * ng.x};
        const Vec3d bitangent{bb, sign + ng.y * ng.y * a, -ng.y};
        const Vec3d dir = normalize(local.x * tangent + local.y * bitangent + local.z * ng);
        out.diffuse.push_back(Ray{of, 0.0f, round_vec(dir), inf});

        // Shadow: only from surfaces that face the light.
        const Vec3d to_light = light - o;
        if (dot(to_light, ng) > 0.0) {
            const double dist = length(to_light);
            out.shadow.push_back(Ray{of, 0.0f, round_vec(to_light / dist), round_to_float(dist)});
        }
    }
}

}  // namespace tripla::bench
