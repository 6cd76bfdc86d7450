#pragma once
/// What a light BVH node knows of the lights below it (Conty Estevez and Kulla 2018,
/// "Importance Sampling of Many Lights with Adaptive Tree Splitting", sec. 4): their total
/// power, a box around them, and a cone of normals: every light's emission leaves within
/// theta_o of `axis` (the normals' spread) and within theta_e of its own normal (pi/2 for a
/// surface, the cone angle for a spot). From these, `LightBoundsQuery::importance` bounds
/// from above how much light the node can send to a reference point: power x the largest
/// cosine at the emitter x 1 / the smallest squared distance x the largest cosine at the
/// receiver, each over every point of the box (pbrt-v4 sec. 12.6.3 derives the same
/// bound). A node that cannot light the point gets 0; one that can gets a positive
/// importance, which is what keeps sampling by it unbiased.
/// Plain aggregates, values only: thread safe.
#include <algorithm>
#include <cmath>
#include <limits>

#include "math/bounds.h"
#include "math/vec.h"

namespace tripla {

struct LightBounds {
    Bounds3f box;
    Vec3f axis{0, 0, 1};  ///< unit; the normals' cone is centred on it
    float cos_theta_o = 1;  ///< the normals lie within theta_o of axis
    float cos_theta_e = 0;  ///< emission leaves within theta_e of a normal
    float power = 0;        ///< luminance power estimate (any positive scale)
    bool two_sided = false; ///< emits on both sides of its normals

};

/// LightBounds in the form the walk reads: the box as its bounding sphere, and the sines
/// the importance needs, computed once at the build.
struct LightBoundsQuery {
    Vec3f centre;
    float radius2 = 0, radius = 0;
    Vec3f axis{0, 0, 1};
    float cos_theta_o = 1, sin_theta_o = 0, cos_theta_e = 0;
    float power = 0;
    bool two_sided = false;

    static LightBoundsQuery of(const LightBounds& b) noexcept {
        LightBoundsQuery q;
        q.centre = b.box.lo * 0.5f + b.box.hi * 0.5f;  // lo + hi could overflow
        const Vec3f half = (b.box.hi - b.box.lo) * 0.5f;
        // 1 ulp wider, so that the sphere holds the box's corners after rounding.
        q.radius2 = std::nextafter(dot(half, half), INFINITY);
        q.radius = std::sqrt(q.radius2);
        q.axis = b.axis;
        q.cos_theta_o = b.cos_theta_o;
        q.sin_theta_o = std::sqrt(std::max(0.0f, 1.0f - b.cos_theta_o * b.cos_theta_o));
        q.cos_theta_e = b.cos_theta_e;
        q.power = b.power;
        q.two_sided = b.two_sided;
        return q;
    }

    /// The bound on the light reaching p (unit receiver normal n, or zero: no cosine
    /// there). theta_b is the half angle of the cone from p around the bounding sphere:
    /// every direction from the lights to p lies within theta_b of the centre's, so the
    /// emitter's angle is at least theta_w - theta_o - theta_b and the receiver's at least
    /// theta_i - theta_b; cos(max(0, a - b)) = 1 when a < b, else cos a cos b + sin a sin b
    /// (pbrt-v4 eq. 12.21's construction). Inside the sphere every angle is possible and
    /// the distance is bounded by the radius instead. Square roots are taken only where an
    /// angle is not already clamped away. A point so far that d^2 overflows gets 0, as its
    /// light would in float.
    float importance(Vec3f p, Vec3f n) const noexcept {
        const Vec3f to = p - centre;
        const float d2 = dot(to, to);
        if (!(d2 > radius2)) return radius2 > 0.0f ? std::min(power / radius2, kMaxImportance) : 0.0f;
        if (!(d2 < INFINITY)) return 0.0f;
        const float inv_d = 1.0f / std::sqrt(d2);
        const Vec3f wi = to * inv_d;  // from the lights toward p
        const float sin_b = std::min(1.0f, radius * inv_d);
        const float cos_b = std::sqrt(std::max(0.0f, 1.0f - sin_b * sin_b));
        float cos_w = dot(axis, wi);
        if (two_sided) cos_w = std::abs(cos_w);
        float cos_emit = 1.0f;
        if (!(cos_w > cos_theta_o)) {
            const float sin_w = std::sqrt(std::max(0.0f, 1.0f - cos_w * cos_w));
            const float cos_x = cos_w * cos_theta_o + sin_w * sin_theta_o;
            const float sin_x = sin_w * cos_theta_o - cos_w * sin_theta_o;
            if (!(cos_x > cos_b)) cos_emit = cos_x * cos_b + sin_x * sin_b;
        }
        if (!(cos_emit > cos_theta_e)) return 0.0f;
        float value = power * cos_emit / d2;
        if (n.x != 0.0f || n.y != 0.0f || n.z != 0.0f) {
            // |cos|: a transmitting surface takes light from both sides.
            const float cos_i = std::abs(dot(wi, n));
            if (!(cos_i > cos_b)) value *= cos_i * cos_b + std::sqrt(std::max(0.0f, 1.0f - cos_i * cos_i)) * sin_b;
        }
        // Finite and never negative, so that two children's sum is a probability's base.
        return std::clamp(value, 0.0f, kMaxImportance);
    }
    static constexpr float kMaxImportance = 1e37f;
};

/// The bounds of two sets of lights together: summed power, the boxes' union, the smallest
/// cone around both normal cones (computed in double and widened by 1e-5 rad, so that
/// rounding cannot leave a light's normal outside), the wider emission angle.
LightBounds light_bounds_union(const LightBounds& a, const LightBounds& b) noexcept;

/// Conty Estevez and Kulla's orientation measure M_Omega (their eq. 1) of a bounds'
/// cones: the solid angle, cosine-weighted past theta_o, into which the lights can emit.
/// The light BVH's split cost (surface area x this x power) uses it.
double light_orientation_measure(const LightBounds& b) noexcept;

}  // namespace tripla
