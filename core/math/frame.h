#pragma once
/// An orthonormal frame (x, y, z) with z along a given unit normal, for moving directions
/// between world space and a shading frame (z = shading normal), where the BSDFs work.
/// Contract: `Frame::from_z(n)` needs a unit-length, finite n; the result is orthonormal to
/// about 1e-6 (tests/unit/shading/frame_test.cpp). A NaN normal gives a NaN frame. Values
/// only: thread safe.
#include <cmath>

#include "math/vec.h"

namespace tripla {

/// The frame's functions and make_shading_frame are inlined by force: the path integrator's
/// `radiance` is so large that GCC stops inlining into it and calls even to_local (three
/// dot products) out of line otherwise, and every call spills the caller's live vector
/// registers (all caller-saved). emitted_radiance (render/surface.h) is forced for the same
/// reason; the image is the same either way (measured in docs/performance.md).
struct Frame {
    Vec3f x{1, 0, 0}, y{0, 1, 0}, z{0, 0, 1};

    /// Duff et al. 2017, "Building an Orthonormal Basis, Revisited" (JCGT 6(1)), listing 3:
    /// branchless, and unlike Frisvad 2012 it stays accurate as n.z -> -1, because the sign
    /// is taken from n.z so the division 1 / (sign + n.z) never cancels —
    /// tests/unit/shading/frame_test.cpp, Frame.OrthonormalNearPoles.
    [[gnu::always_inline]] static Frame from_z(Vec3f n) noexcept {
        const float sign = std::copysign(1.0f, n.z);
        const float a = -1.0f / (sign + n.z);
        const float b = n.x * n.y * a;
        Frame f;
        f.x = {1.0f + sign * n.x * n.x * a, sign * b, -sign * n.x};
        f.y = {b, sign + n.y * n.y * a, -n.y};
        f.z = n;
        return f;
    }

    [[gnu::always_inline]] Vec3f to_local(Vec3f w) const noexcept {
        return {dot(w, x), dot(w, y), dot(w, z)};
    }
    [[gnu::always_inline]] Vec3f to_world(Vec3f w) const noexcept {
        return w.x * x + w.y * y + w.z * z;
    }
};

/// n flipped, if needed, to the side of v (dot(result, v) >= 0).
inline Vec3f face_forward(Vec3f n, Vec3f v) noexcept { return dot(n, v) < 0.0f ? -n : n; }

/// The frame and normals the BSDF needs at a hit, made consistent with the geometry.
/// `ng` is the geometric normal flipped to the side of wo; `frame.z` is the shading normal
/// flipped to ng's side, or ng itself (the fallback) when the shading normal is missing,
/// non-finite, or leaves wo at or below its horizon (interpolated normals on coarse meshes
/// do that near silhouettes, and the BSDF is zero for wo.z <= 0, which would make such
/// pixels black).
struct ShadingFrame {
    Frame frame;
    Vec3f ng;
    bool used_geometric_fallback = false;
};

/// Builds the ShadingFrame for outgoing direction wo (world space, pointing away from the
/// surface; any length > 0). ng must be unit length; ns unit length or zero (no normal).
[[gnu::always_inline]] inline ShadingFrame make_shading_frame(Vec3f ns, Vec3f ng, Vec3f wo) noexcept {
    ShadingFrame s;
    s.ng = face_forward(ng, wo);
    const bool usable = is_finite(ns) && dot(ns, ns) > 0.5f;  // unit or zero by contract
    Vec3f n = usable ? face_forward(ns, s.ng) : s.ng;
    if (!(dot(n, wo) > 0.0f)) {
        n = s.ng;
        s.used_geometric_fallback = true;
    } else if (!usable) {
        s.used_geometric_fallback = true;
    }
    s.frame = Frame::from_z(n);
    return s;
}

/// True when a reflected direction wi (world space) leaves on the same side of the
/// geometric surface as wo. A shading normal can put wi above its own horizon but below
/// the real surface; following it would leak light through the surface, so the
/// integrator ends the path (or drops the light sample) when this is false.
inline bool reflects_above_geometry(const ShadingFrame& s, Vec3f wi) noexcept {
    return dot(wi, s.ng) > 0.0f;
}

/// The same rule for BSDFs that also transmit (Veach 1997, sec. 5.3; pbrt-v3 sec. 9.1):
/// a direction with local z `wi_local_z` counts as reflection when it is above the shading
/// horizon and as transmission when below, and either one is followed only when the
/// geometric surface agrees (reflection leaves on wo's side, transmission on the other).
inline bool geometry_agrees_with_shading(const ShadingFrame& s, Vec3f wi, float wi_local_z) noexcept {
    const float g = dot(wi, s.ng);
    return wi_local_z > 0.0f ? g > 0.0f : (wi_local_z < 0.0f && g < 0.0f);
}

}  // namespace tripla
