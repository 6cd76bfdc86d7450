// Local-origin records in the wide BVH (core/bvh/collapse_wide.h, make_wide_leaves; the
// traversal translates the ray once per pack, core/bvh/traverse_wide.h), the form the
// renderer and the ray benchmark use:
// - each pack's frame is the centre of its triangles' vertex box;
// - the traversal equals brute force over the same records in the same frames, bit for bit
//   (closest hit: hit/miss and t; any hit: hit/miss), for both widths and both records;
// - planes-local-robust has no holes on the shared-edge and shared-vertex meshes (near the
//   origin, far from it, tiny), for closest-hit and for any-hit (shadow segment) queries,
//   where planes-local does leak (so the rays really are within rounding of the edges);
// - far from the origin, with the BVH's own frames, planes-local misclassifies within 2x of
//   Moller-Trumbore (+ 3 rays), where the global record does not.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <vector>

#include "../unit/bvh/test_meshes.h"
#include "bvh/build_sah.h"
#include "bvh/collapse_wide.h"
#include "bvh/leaf_records.h"
#include "bvh/traverse_wide.h"
#include "case_eval.h"
#include "geom/records.h"
#include "geom/tri_planes_local.h"
#include "local_origin_cases.h"
#include "support/record_types.h"

namespace tripla {
namespace {

/// The wide BVH over per-pack record Local (a frame per pack).
template <class Local, int W>
struct WideLocal {
    Bvh bvh;
    WideBvh<W> wide;
    WideLeaves<Local, W> packs;
    /// frame_of[i]: the frame of the pack that holds scene triangle i.
    std::vector<LocalFrame> frame_of;

    explicit WideLocal(const std::vector<Triangle>& tris) {
        bvh = build_sah(tris);
        wide = collapse_wide<W>(bvh);
        packs = make_wide_leaves<Local, W>(wide, bvh.tri_ids, tris);
        frame_of.assign(tris.size(), LocalFrame{{0, 0, 0}});
        for (std::size_t p = 0; p < wide.pack_count(); ++p)
            for (std::size_t i = 0; i < W; ++i) {
                const std::uint32_t slot = wide.lane_slots[p * W + i];
                if (slot != WideBvh<W>::no_slot) frame_of[bvh.tri_ids[slot]] = packs.frames[p];
            }
    }

    bool trace(const Ray& ray, Query q, TraceHit& hit) const {
        TraversalCounters unused;
        return q == Query::Closest
                   ? trace_wide<Local, W, Query::Closest, Stats::Off>(wide, packs, ray, hit, unused)
                   : trace_wide<Local, W, Query::Any, Stats::Off>(wide, packs, ray, hit, unused);
    }
    std::uint32_t triangle(const TraceHit& hit) const { return hit.id; }
};

/// Brute force over every triangle, each as a Local record in the frame its pack uses.
template <class Local>
bool brute_force(const std::vector<Triangle>& tris, const std::vector<LocalFrame>& frame_of,
                 const Ray& ray, float& t) {
    DegenerateCount degenerate;
    bool found = false;
    float t_max = ray.t_max;
    for (std::size_t i = 0; i < tris.size(); ++i) {
        const Local r = Local::in_frame(tris[i].v0, tris[i].v1, tris[i].v2, frame_of[i], degenerate);
        TriHit h;
        if (r.intersect(Local::prepare(frame_of[i].enter(ray)), t_max, h)) {
            t_max = h.t;
            found = true;
        }
    }
    t = t_max;
    return found;
}

template <class Local, int W>
void expect_equals_brute_force(const std::vector<Triangle>& tris, const std::vector<Ray>& rays,
                               const char* what) {
    const WideLocal<Local, W> b(tris);
    // Frames: the centre of the pack's vertex box, so every vertex is within half the pack's
    // extent of it (the point of the local frame).
    for (std::size_t p = 0; p < b.wide.pack_count(); ++p) {
        std::vector<Triangle> pack;
        for (std::size_t i = 0; i < W; ++i)
            if (b.wide.lane_slots[p * W + i] != WideBvh<W>::no_slot)
                pack.push_back(tris[b.bvh.tri_ids[b.wide.lane_slots[p * W + i]]]);
        const Vec3f want = LocalFrame::around(pack).origin, got = b.packs.frames[p].origin;
        ASSERT_TRUE(got.x == want.x && got.y == want.y && got.z == want.z) << what << " pack " << p;
    }
    std::size_t hits = 0;
    for (std::size_t i = 0; i < rays.size(); ++i) {
        float want_t = 0;
        const bool want = brute_force<Local>(tris, b.frame_of, rays[i], want_t);
        TraceHit closest, any;
        const bool got = b.trace(rays[i], Query::Closest, closest);
        ASSERT_EQ(got, want) << what << " ray " << i << " " << test::hex(rays[i]);
        if (got) {
            ASSERT_EQ(closest.t, want_t) << what << " ray " << i << " " << test::hex(rays[i]);
        }
        ASSERT_EQ(b.trace(rays[i], Query::Any, any), want) << what << " any-hit ray " << i;
        hits += got;
    }
    EXPECT_GT(hits, rays.size() / 20) << what;
}

template <class C>
class LocalWideBvh : public ::testing::Test {};
using Configs = test::PerPackWideConfigTypes;
TYPED_TEST_SUITE(LocalWideBvh, Configs);

TYPED_TEST(LocalWideBvh, EqualsBruteForceInPackFrames) {
    using Local = typename TypeParam::Record;
    constexpr int W = TypeParam::width;
    const auto soup = test::random_soup(600, 0.3, 71);
    const auto rays = test::random_rays(1500, 72);
    expect_equals_brute_force<Local, W>(soup, rays, "soup at 0");
    // The same soup and rays 1e4 units away: the frames now matter.
    const Vec3d far{1e4, -2e4, 5e3};
    std::vector<Ray> far_rays;
    for (const Ray& r : rays) far_rays.push_back(Ray{test::to_float(Vec3d(r.o) + far), r.t_min, r.d, r.t_max});
    expect_equals_brute_force<Local, W>(hard::translated(soup, far), far_rays, "soup at 1e4");
    const hard::MeshCase mesh = hard::shared_mesh(false, 1.0, 1e3, 1500, 73);
    expect_equals_brute_force<Local, W>(mesh.tris, mesh.rays, "shared_edge at 1e3");
}

struct HoleCount {
    std::size_t rays = 0, closest_holes = 0, any_holes = 0;
};

/// Traces every ray of `c` (aimed at a shared edge or vertex from outside) through the wide
/// BVH: no closest hit, or one beyond the fan that is not a fan triangle, is a hole (a ray
/// that grazes a bump of the jittered mesh before its fan rightly hits that first); so is an
/// any-hit query on the segment up to just past the fan that finds nothing.
template <class Local, int W>
HoleCount count_holes(const hard::MeshCase& c, const std::vector<ExactResult>& truth) {
    const WideLocal<Local, W> b(c.tris);
    HoleCount out;
    for (std::size_t i = 0; i < c.rays.size(); ++i) {
        const auto fan_begin = c.fan_tris.begin() + c.fan_begin[i];
        const auto fan_end = c.fan_tris.begin() + c.fan_begin[i + 1];
        double fan_t = 0;
        for (std::uint32_t k = c.fan_begin[i]; k < c.fan_begin[i + 1]; ++k)
            if (truth[k].hit) fan_t = truth[k].t;
        ++out.rays;
        TraceHit hit;
        out.closest_holes += !b.trace(c.rays[i], Query::Closest, hit) ||
                             (std::find(fan_begin, fan_end, b.triangle(hit)) == fan_end && static_cast<double>(hit.t) > fan_t);
        Ray segment = c.rays[i];
        segment.t_max = static_cast<float>(fan_t * (1.0 + 1e-3));
        out.any_holes += !b.trace(segment, Query::Any, hit);
    }
    return out;
}

TEST(LocalWideBvh, RobustHasNoHolesAtSharedEdgesAndVertices) {
    struct Variant {
        bool vertices;
        double scale, offset;
    };
    const Variant variants[] = {{false, 1.0, 0.0}, {false, 1.0, 1e3}, {false, 1.0, 1e5},
                                {false, 1e-6, 0.0}, {false, 1e-3, 1.0}, {true, 1.0, 0.0},
                                {true, 1.0, 1e3},  {true, 1.0, 1e5},  {true, 1e-6, 0.0}};
    std::uint64_t seed = 700;
    for (const Variant& v : variants) {
        const hard::MeshCase c = hard::shared_mesh(v.vertices, v.scale, v.offset, 4000, seed++);
        const auto truth = hard::exact_truth(c);
        const HoleCount robust8 = count_holes<PlanesLocalRobustTri, 8>(c, truth);
        const HoleCount robust4 = count_holes<PlanesLocalRobustTri, 4>(c, truth);
        const HoleCount plain8 = count_holes<PlanesLocalTri, 8>(c, truth);
        std::printf("%-12s %-28s planes-local holes %zu/%zu (any-hit %zu), planes-local-robust %zu, %zu\n",
                    c.name.c_str(), c.param.c_str(), plain8.closest_holes, plain8.rays, plain8.any_holes,
                    robust8.closest_holes, robust8.any_holes);
        EXPECT_EQ(robust8.closest_holes, 0u) << c.name << " " << c.param;
        EXPECT_EQ(robust8.any_holes, 0u) << c.name << " " << c.param;
        EXPECT_EQ(robust4.closest_holes, 0u) << c.name << " " << c.param;
        EXPECT_EQ(robust4.any_holes, 0u) << c.name << " " << c.param;
        // The rays are within rounding of the edges: the plain local record leaks.
        EXPECT_GT(plain8.closest_holes, c.rays.size() / 100) << c.name << " " << c.param;
    }
}

TEST(LocalWideBvh, FarFromOriginWithinTwiceMollerInTheBvhFrames) {
    // A closed mesh of unit size translated 1e3 .. 1e6 times its size; the pair rays of
    // local_origin_cases.h (half near an edge), each record in its pack's frame.
    const hard::MeshCase base = hard::shared_mesh(false, 1.0, 0.0, 10, 800);
    std::uint64_t seed = 810;
    std::size_t global_worse = 0;
    for (double offset : {1e3, 1e4, 1e5, 1e6}) {
        const auto mesh = hard::translated(base.tris, Vec3d{offset, 0.5 * offset, -0.25 * offset});
        const WideLocal<PlanesLocalTri, 8> b(mesh);
        const hard::GroupedPairs g = hard::mesh_pairs(mesh, b.frame_of, 2.0, 20000, seed++);
        const auto truth = hard::exact_truth(g.c);
        const auto moller = hard::evaluate<MollerTri>(g.c, truth);
        const auto global = hard::evaluate<PlanesTri>(g.c, truth);
        const auto local = hard::evaluate_grouped<PlanesLocalTri>(g, truth);
        std::printf("offset %g: misclassified moller %zu, planes %zu, planes-local (BVH frames) %zu of %zu\n",
                    offset, moller.misclassified(), global.misclassified(), local.misclassified(),
                    local.rays);
        EXPECT_LE(local.misclassified(), 2 * moller.misclassified() + 3) << offset;
        global_worse += global.misclassified() > 2 * moller.misclassified() + 3;
    }
    EXPECT_GT(global_worse, 0u);
}

}  // namespace
}  // namespace tripla
