#include "hit_agreement.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>

namespace tripla::bench {

/// agree = same hit/miss, and for two real hits |t_a - t_b| <= tol max(t_a, t_b, |O|_inf).
/// The origin's magnitude is in the scale because t is computed from O: a float intersector's
/// t carries an absolute error of a few ulps of |O| (pbrt-v4 sec. 6.8: the error bounds of t
/// grow with the coordinates' magnitudes), which dominates for the short hits of diffuse rays
/// leaving a concave crease (t ~ 1e-4 of the scene: a relative |dt|/t of 1e-3 on armadillo,
/// both tracers on the same triangle). A different triangle at the same distance (a shared
/// edge) agrees. The purely relative count is reported beside it (t_within_relative).
Agreement compare_hits(const std::vector<HitRecord>& a, const std::vector<HitRecord>& b,
                       const std::vector<Ray>& rays, double tol) {
    Agreement g;
    g.rays = std::min({a.size(), b.size(), rays.size()});
    for (std::size_t i = 0; i < g.rays; ++i) {
        if (a[i].hit() != b[i].hit()) continue;
        ++g.same_status;
        const bool real = a[i].hit() && a[i].prim != HitRecord::occluded_id &&
                          b[i].prim != HitRecord::occluded_id;
        if (!real) {
            ++g.agree;
            continue;
        }
        ++g.both_hit;
        const double ta = static_cast<double>(a[i].t), tb = static_cast<double>(b[i].t);
        const Vec3f& o = rays[i].o;
        const double o_inf =
            std::max({std::abs(static_cast<double>(o.x)), std::abs(static_cast<double>(o.y)),
                      std::abs(static_cast<double>(o.z))});
        const double dt = std::abs(ta - tb);
        const double rel = dt / std::max({ta, tb, 1e-30});
        const double scaled = dt / std::max({ta, tb, o_inf, 1e-30});
        if (a[i].prim == b[i].prim) {
            ++g.same_prim;
            g.max_rel_t = std::max(g.max_rel_t, rel);
            g.max_scaled_dt = std::max(g.max_scaled_dt, scaled);
        }
        g.t_within_relative += rel <= tol;
        if (scaled <= tol) {
            ++g.t_within;
            ++g.agree;
        } else {
            ++(ta < tb ? g.first_closer : g.second_closer);
        }
    }
    return g;
}

/// Rays where a wide layout and the binary BVH (same record) differ: hit/miss, or for
/// closest hits t bit for bit (traverse_wide.h: each lane computes the scalar record's t, and
/// both box tests accept the same boxes; ties between triangles may pick another primID).
/// Local-origin records (`exact` false: frames per pack vs per triangle) are compared up to
/// rounding (record_bench.h, same_up_to_rounding; an occluded record has no barycentrics, so
/// an any-hit hit/miss difference always counts).
std::size_t layout_mismatches(const std::vector<HitRecord>& wide,
                              const std::vector<HitRecord>& binary, const std::vector<Ray>& rays,
                              bool exact, const std::string& what) {
    std::size_t bad = 0;
    for (std::size_t i = 0; i < wide.size(); ++i) {
        if (wide[i].hit() == binary[i].hit() && std::memcmp(&wide[i].t, &binary[i].t, 4) == 0)
            continue;
        const HitRecord& existing = wide[i].hit() ? wide[i] : binary[i];
        if (!exact && existing.prim != HitRecord::occluded_id &&
            same_up_to_rounding(wide[i].hit(), wide[i].t, binary[i].hit(), binary[i].t, existing.u,
                                existing.v, rays[i]))
            continue;
        if (++bad <= 5)
            std::fprintf(stderr, "%s: ray %zu: wide t=%a prim %u, binary t=%a prim %u\n",
                         what.c_str(), i, static_cast<double>(wide[i].t), wide[i].prim,
                         static_cast<double>(binary[i].t), binary[i].prim);
    }
    return bad;
}

std::string percent(double f) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.4f %%", 100.0 * f);
    return buf;
}

}  // namespace tripla::bench
