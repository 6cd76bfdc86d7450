#pragma once
/// Hard cases for local-origin records (core/geom/tri_planes_local.h) on a real mesh: the mesh
/// translated far from the origin, its triangles grouped as a BVH would group them (Morton
/// order of the centroids, leaves of 8), one LocalFrame per group, and rays aimed at its
/// triangles, half near an edge. Header-only, used by tests/hard/planes_local_test.cpp.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <numeric>
#include <vector>

#include "case_eval.h"
#include "geom/tri_planes_local.h"
#include "support/random_geometry.h"

namespace tripla::hard {

/// A pair case whose triangles come from one mesh, with the frame of each triangle's group.
struct GroupedPairs {
    PairCase c;
    std::vector<LocalFrame> frame;  ///< frame[i] is the frame of c.tris[i]'s group
};

inline std::uint32_t spread_bits(std::uint32_t x) {
    x &= 0x3ff;
    x = (x | (x << 16)) & 0x030000ff;
    x = (x | (x << 8)) & 0x0300f00f;
    x = (x | (x << 4)) & 0x030c30c3;
    x = (x | (x << 2)) & 0x09249249;
    return x;
}

/// `mesh` translated by `offset` (in double, each vertex rounded once to float).
inline std::vector<Triangle> translated(const std::vector<Triangle>& mesh, Vec3d offset) {
    std::vector<Triangle> out;
    out.reserve(mesh.size());
    for (const Triangle& t : mesh)
        out.push_back({test::to_float(Vec3d(t.v0) + offset), test::to_float(Vec3d(t.v1) + offset),
                       test::to_float(Vec3d(t.v2) + offset)});
    return out;
}

/// Groups of `leaf_size` consecutive triangles in Morton order of their centroids (10 bits
/// per axis in the mesh's box), a stand-in for BVH leaves; returns each triangle's frame.
inline std::vector<LocalFrame> leaf_frames(const std::vector<Triangle>& mesh, std::size_t leaf_size) {
    constexpr double inf = std::numeric_limits<double>::infinity();
    Vec3d lo{inf, inf, inf}, hi{-inf, -inf, -inf};
    std::vector<Vec3d> centroid(mesh.size());
    for (std::size_t i = 0; i < mesh.size(); ++i) {
        centroid[i] = (Vec3d(mesh[i].v0) + Vec3d(mesh[i].v1) + Vec3d(mesh[i].v2)) / 3.0;
        lo = min(lo, centroid[i]);
        hi = max(hi, centroid[i]);
    }
    std::vector<std::uint32_t> code(mesh.size());
    for (std::size_t i = 0; i < mesh.size(); ++i) {
        std::uint32_t c = 0;
        for (int k = 0; k < 3; ++k) {
            const double ext = hi[k] - lo[k];
            const double f = ext > 0 ? (centroid[i][k] - lo[k]) / ext : 0.0;
            c |= spread_bits(static_cast<std::uint32_t>(std::clamp(f, 0.0, 1.0) * 1023.0)) << k;
        }
        code[i] = c;
    }
    std::vector<std::uint32_t> order(mesh.size());
    std::iota(order.begin(), order.end(), 0u);
    std::stable_sort(order.begin(), order.end(), [&](auto a, auto b) { return code[a] < code[b]; });
    std::vector<LocalFrame> frame(mesh.size());
    for (std::size_t g = 0; g < order.size(); g += leaf_size) {
        std::vector<Triangle> group;
        for (std::size_t j = g; j < std::min(order.size(), g + leaf_size); ++j) group.push_back(mesh[order[j]]);
        const LocalFrame f = LocalFrame::around(group);
        for (std::size_t j = g; j < std::min(order.size(), g + leaf_size); ++j) frame[order[j]] = f;
    }
    return frame;
}

/// `count` rays at triangles of `mesh` picked uniformly (seeded), from origins at distance
/// `ray_length` in a random direction. Half aim at a uniform point of the barycentric box
/// [-0.25, 1.25]^2, half at a point at barycentric distance 10^-U(1, 8) on either side of a
/// random edge (the regime where rounding decides).
inline GroupedPairs mesh_pairs(const std::vector<Triangle>& mesh, const std::vector<LocalFrame>& frames,
                               double ray_length, int count, std::uint64_t seed) {
    GroupedPairs out;
    out.c.name = "mesh_pairs";
    test::Rng rng(seed);
    for (int i = 0; i < count; ++i) {
        const auto k = static_cast<std::size_t>(rng.bits() % mesh.size());
        const Triangle& t = mesh[k];
        const Vec3d a(t.v0), e1 = Vec3d(t.v1) - a, e2 = Vec3d(t.v2) - a;
        double beta = 0, gamma = 0;
        if (i % 2 == 0) {
            beta = rng.uniform(-0.25, 1.25);
            gamma = rng.uniform(-0.25, 1.25);
        } else {
            // Separate statements: the order of two draws in one expression is unspecified
            // (tests/hard/case_determinism_test.cpp).
            const double along = rng.uniform();
            const double magnitude = std::pow(10.0, -rng.uniform(1.0, 8.0));
            const double off = magnitude * (rng.uniform() < 0.5 ? -1.0 : 1.0);
            switch (rng.bits() % 3) {
                case 0: beta = along; gamma = off; break;                         // edge AB
                case 1: beta = off; gamma = along; break;                         // edge AC
                default: beta = along - off / 2; gamma = 1.0 - along - off / 2;   // edge BC
            }
        }
        const Vec3d target = a + beta * e1 + gamma * e2;
        const Vec3f o = test::to_float(target + ray_length * rng.unit_vector());
        const Vec3f d = test::to_float(target - Vec3d(o));
        out.c.tris.push_back(t);
        out.c.rays.push_back(Ray{o, 0.0f, d, INFINITY});
        out.frame.push_back(frames[k]);
    }
    return out;
}

/// evaluate() (case_eval.h) for a local record: ray i enters frame[i], then meets record i.
template <class Local>
PairStats evaluate_grouped(const GroupedPairs& g, const std::vector<ExactResult>& truth) {
    PairStats s;
    DegenerateCount degenerate;
    for (std::size_t i = 0; i < g.c.rays.size(); ++i) {
        const Triangle& tri = g.c.tris[i];
        const Local record = Local::in_frame(tri.v0, tri.v1, tri.v2, g.frame[i], degenerate);
        const Ray& ray = g.c.rays[i];
        TriHit hit;
        const bool got = record.intersect(Local::prepare(g.frame[i].enter(ray)), ray.t_max, hit);
        const ExactResult& e = truth[i];
        ++s.rays;
        s.exact_hits += e.hit;
        s.hits += got;
        if (got != e.hit) (e.hit ? s.false_misses : s.false_hits) += 1;
        if (got && e.hit) {
            s.beta_err.push_back(std::abs(static_cast<double>(hit.beta) - e.beta));
            s.gamma_err.push_back(std::abs(static_cast<double>(hit.gamma) - e.gamma));
            s.t_rel_err.push_back(std::abs(static_cast<double>(hit.t) - e.t) / std::abs(e.t));
        }
    }
    return s;
}

}  // namespace tripla::hard
