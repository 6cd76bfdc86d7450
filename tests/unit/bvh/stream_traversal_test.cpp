// Stream traversal (bvh/traverse_stream.h: the packet, group and single kernels, given and
// reordered) against the one-ray wide traversal (bvh/traverse_wide.h), ray by ray, on random,
// camera (coherent), shadow (shortened t_max), zero-direction-component and non-finite
// rays, in streams of N = 1, 7, 8, 9, 64 and 300 rays, for the planes and projection records;
// packets of one ray through box corners for the packet_interval kernel's whole-packet cull.
//
// Closest hit: the same hit/miss, bit-identical t and the same triangle with bit-identical
// beta, gamma, also where other triangles have exactly the same t (a tie: every kernel takes
// the lowest leaf slot, bvh/trace_query.h, whatever order it visits the leaves in). Any hit:
// the same hit/miss. ExactTiesGoToTheLowestLeafSlot makes every hit such a tie.

#include <gtest/gtest.h>

#include <cstdint>
#include <limits>
#include <span>
#include <vector>

#include "test_meshes.h"
#include "bvh/build_sah.h"
#include "bvh/collapse_wide.h"
#include "bvh/traverse_stream.h"
#include "bvh/traverse_wide.h"
#include "geom/records.h"
#include "support/random_geometry.h"

namespace tripla {
namespace {
// (A namespace of its own: the unity build puts this file beside the other BVH tests.)
namespace stream_traversal {

template <class R>
class StreamTraversal : public ::testing::Test {};
// Sanitized (TRIPLA_TESTS_SANITIZED_SUBSET, support/record_types.h) the default record alone:
// the kernels are one template for every record, and this file's 64 traversals per record
// were the costliest compile of the sanitized suite (66 s of clang CPU for both records).
#if TRIPLA_TESTS_SANITIZED_SUBSET
using Records = ::testing::Types<PlanesTri>;
#else
using Records = ::testing::Types<PlanesTri, ProjectionTri>;
#endif
TYPED_TEST_SUITE(StreamTraversal, Records);

template <class R>
struct Built {
    Bvh bvh;
    WideBvh<8> wide;
    WideLeaves<R, 8> leaves;
};

template <class R>
Built<R> build(const std::vector<Triangle>& tris) {
    Built<R> b;
    b.bvh = build_sah(tris);
    b.wide = collapse_wide<8>(b.bvh);
    b.leaves = make_wide_leaves<R, 8>(b.wide, b.bvh.tri_ids, tris);
    return b;
}

struct Tally {
    std::size_t rays = 0, hits = 0;
};

/// The one-ray answers: closest hit (found, hit) and any hit.
struct Reference {
    std::vector<TraceHit> hits;
    std::vector<std::uint8_t> found, occluded;
};

template <class R>
Reference reference(const Built<R>& b, const std::vector<Ray>& rays) {
    Reference ref;
    for (const Ray& ray : rays) {
        TraversalCounters counters;
        TraceHit h, unused;
        ref.found.push_back(trace_wide<R, 8, Query::Closest, Stats::Off>(b.wide, b.leaves, ray, h, counters));
        ref.hits.push_back(h);
        ref.occluded.push_back(trace_wide<R, 8, Query::Any, Stats::Off>(b.wide, b.leaves, ray, unused, counters));
    }
    return ref;
}

/// Every ray of `rays` through kernel K and order O in streams of n rays, against trace_wide.
template <class R, StreamKernel K, StreamOrder O>
void check_kernel(const Built<R>& b, const std::vector<Ray>& rays, const Reference& ref, std::size_t n,
                  const char* what, Tally& tally) {
    std::vector<TraceHit> hits(rays.size());
    std::vector<std::uint8_t> found(rays.size()), occluded(rays.size());
    const std::span<const Ray> all(rays);
    for (std::size_t s = 0; s < rays.size(); s += n) {
        const std::size_t m = std::min(n, rays.size() - s);
        trace_stream<R, K, O>(b.wide, b.leaves, all.subspan(s, m), std::span(hits).subspan(s, m),
                              std::span(found).subspan(s, m));
        occluded_stream<R, K, O>(b.wide, b.leaves, all.subspan(s, m), std::span(occluded).subspan(s, m));
    }
    const int kernel = static_cast<int>(K), order = static_cast<int>(O);
    for (std::size_t i = 0; i < rays.size(); ++i) {
        const Ray& ray = rays[i];
        const TraceHit& want = ref.hits[i];
        ++tally.rays;
        ASSERT_EQ(found[i], ref.found[i]) << what << " kernel " << kernel << " order " << order << " N=" << n
                                          << " ray " << i << ": " << test::hex(ray);
        ASSERT_EQ(occluded[i], ref.occluded[i]) << what << " any hit, kernel " << kernel << " order " << order
                                                << " N=" << n << " ray " << i << ": " << test::hex(ray);
        if (!ref.found[i]) {
            ASSERT_EQ(hits[i].id, TraceHit::no_id);
            continue;
        }
        ++tally.hits;
        ASSERT_EQ(hits[i].t, want.t) << what << " kernel " << kernel << " N=" << n << " ray " << i << ": "
                                     << test::hex(ray);
        ASSERT_EQ(hits[i].id, want.id) << what << " kernel " << kernel << " order " << order << " N=" << n
                                       << " ray " << i << ": " << test::hex(ray);
        ASSERT_EQ(hits[i].beta, want.beta) << what << " kernel " << kernel << " ray " << i;
        ASSERT_EQ(hits[i].gamma, want.gamma) << what << " kernel " << kernel << " ray " << i;
    }
}

/// Every kernel, each in the given order and some reordered, every stream size.
template <class R>
Tally check_all(const std::vector<Triangle>& tris, const std::vector<Ray>& rays, const char* what) {
    const Built<R> b = build<R>(tris);
    const Reference ref = reference(b, rays);
    Tally tally;
    for (const std::size_t n : {1u, 7u, 8u, 9u, 64u, 300u}) {
        check_kernel<R, StreamKernel::packet, StreamOrder::given>(b, rays, ref, n, what, tally);
        check_kernel<R, StreamKernel::packet_broadcast, StreamOrder::given>(b, rays, ref, n, what, tally);
        check_kernel<R, StreamKernel::packet_broadcast, StreamOrder::morton>(b, rays, ref, n, what, tally);
        check_kernel<R, StreamKernel::packet_interval, StreamOrder::given>(b, rays, ref, n, what, tally);
        check_kernel<R, StreamKernel::packet_interval, StreamOrder::octant>(b, rays, ref, n, what, tally);
        check_kernel<R, StreamKernel::packet_interval_rays, StreamOrder::given>(b, rays, ref, n, what, tally);
        check_kernel<R, StreamKernel::packet_hybrid2, StreamOrder::given>(b, rays, ref, n, what, tally);
        check_kernel<R, StreamKernel::packet_hybrid4, StreamOrder::octant>(b, rays, ref, n, what, tally);
        check_kernel<R, StreamKernel::group8, StreamOrder::given>(b, rays, ref, n, what, tally);
        check_kernel<R, StreamKernel::group16, StreamOrder::octant>(b, rays, ref, n, what, tally);
        check_kernel<R, StreamKernel::group32, StreamOrder::given>(b, rays, ref, n, what, tally);
        check_kernel<R, StreamKernel::group64, StreamOrder::morton>(b, rays, ref, n, what, tally);
        check_kernel<R, StreamKernel::single, StreamOrder::octant>(b, rays, ref, n, what, tally);
        check_kernel<R, StreamKernel::interleave4, StreamOrder::given>(b, rays, ref, n, what, tally);
        check_kernel<R, StreamKernel::interleave8, StreamOrder::octant>(b, rays, ref, n, what, tally);
        check_kernel<R, StreamKernel::interleave16, StreamOrder::morton>(b, rays, ref, n, what, tally);
    }
    return tally;
}

TYPED_TEST(StreamTraversal, MatchesSingleRayOnRandomRays) {
    const Tally t = check_all<TypeParam>(test::random_soup(2000, 0.2, 41), test::random_rays(600, 42), "random");
    EXPECT_GT(t.hits, t.rays / 5);
}

TYPED_TEST(StreamTraversal, MatchesSingleRayOnCoherentCameraRays) {
    // A closed sphere seen by a camera: packets of neighbouring pixels, many shared edges.
    const auto rays = test::camera_rays({0.3, 0.2, 3.0}, {0, 0, 0}, 0.9, 24, 20);
    const Tally t = check_all<TypeParam>(test::uv_sphere(24, 32, 1.0), rays, "camera");
    EXPECT_GT(t.hits, t.rays / 3);
}

TYPED_TEST(StreamTraversal, MatchesSingleRayOnShadowRaysWithShortTMax) {
    auto rays = test::random_rays(600, 43);
    test::Rng rng(44);
    for (auto& r : rays) r.t_max = static_cast<float>(rng.uniform(0.0, 3.0));
    // Shadow rays toward one point: coherent directions.
    const Vec3f light{0.2f, 3.0f, 0.1f};
    for (int i = 0; i < 300; ++i) {
        const Vec3d o = rng.uniform_in_cube(1.0);
        const Vec3d to = Vec3d(light) - o;
        const double dist = length(to);
        rays.push_back(Ray{test::to_float(o), 0.0f, test::to_float(to / dist), static_cast<float>(dist)});
    }
    const Tally t = check_all<TypeParam>(test::random_soup(2000, 0.15, 45), rays, "shadow");
    EXPECT_GT(t.hits, t.rays / 10);
    EXPECT_LT(t.hits, t.rays * 9 / 10);
}

TYPED_TEST(StreamTraversal, MatchesSingleRayWithZeroDirectionComponents) {
    // Origins on slab planes with zero direction components (0 * inf in the slab test), and
    // rays in the grid's own plane, mixed with random rays in the same packets.
    const int n = 8;
    auto rays = test::grid_zero_direction_rays(n);
    const auto random = test::random_rays(200, 46);
    rays.insert(rays.begin() + 100, random.begin(), random.end());
    const Tally t = check_all<TypeParam>(test::flat_grid(n), rays, "flat grid");
    EXPECT_GT(t.hits, t.rays / 4);
    check_all<TypeParam>(test::grid_as_wall(test::flat_grid(n)), test::wall_crossing_rays(n), "wall");
}

/// The oracle of the tie rule: every leaf slot in order, a hit taken only with a smaller t
/// than the one held, so of the hits at the smallest t the lowest slot's. `ties` counts the
/// rays whose smallest t is hit in more than one slot.
template <class R>
bool lowest_slot_hit(const Built<R>& b, const Ray& ray, TraceHit& best, std::size_t& ties) {
    static_assert(R::frame == RecordFrame::global);  // the lanes' records are the scalar ones
    bool found = false;
    std::size_t at_best = 0;
    for (std::size_t p = 0; p < b.leaves.packs.size(); ++p)
        for (int i = 0; i < 8; ++i) {
            if (b.leaves.lane_ids[p * 8 + static_cast<std::size_t>(i)] == TraceHit::no_id) continue;
            TriHit h;
            if (!b.leaves.packs[p].lane(i).intersect(R::prepare(ray), found ? best.t : ray.t_max, h)) continue;
            if (found && h.t == best.t) {
                ++at_best;
                continue;
            }
            best = TraceHit{h.t, h.beta, h.gamma, b.leaves.lane_ids[p * 8 + static_cast<std::size_t>(i)]};
            found = true;
            at_best = 1;
        }
    if (at_best > 1) ++ties;
    return found;
}

TYPED_TEST(StreamTraversal, ExactTiesGoToTheLowestLeafSlot) {
    // Three layers of coincident triangles in the plane z = 0: a grid, the same grid with
    // each triangle's vertices rotated (other records, the same plane), and a grid shifted
    // by half a cell (other boxes). Both records compute t = -o_z / d_z there bit for bit
    // in every triangle (unit normal (0, 0, +-1), d = 0), so every hit is a tie of two or
    // more triangles in different leaves, and shared edges and corners hit at quarter steps
    // add more. The kernels visit the leaves in different orders.
    const int n = 10;
    std::vector<Triangle> tris = test::flat_grid(n);
    for (const Triangle& t : test::flat_grid(n)) tris.push_back({t.v1, t.v2, t.v0});
    for (const Triangle& t : test::flat_grid(n))
        tris.push_back({t.v0 + Vec3f{0.5f, 0.5f, 0}, t.v1 + Vec3f{0.5f, 0.5f, 0}, t.v2 + Vec3f{0.5f, 0.5f, 0}});
    // Camera rays from above (packets of neighbouring pixels), rays straight down on the
    // quarter-step lattice (edges and corners), and tilted rays from scattered origins.
    std::vector<Ray> rays = test::camera_rays({4.0, 3.0, 7.0}, {5.0, 5.5, 0.0}, 1.0, 16, 12);
    for (int i = 0; i <= 4 * n; i += 3)
        for (int j = 0; j <= 4 * n; j += 2)
            rays.push_back(Ray{{0.25f * static_cast<float>(i), 0.25f * static_cast<float>(j), 3.0f}, 0.0f,
                               {0.0f, 0.0f, -1.0f}, std::numeric_limits<float>::infinity()});
    test::Rng rng(50);
    for (int k = 0; k < 200; ++k) {
        const Vec3d o{rng.uniform(-2.0, n + 2.0), rng.uniform(-2.0, n + 2.0), rng.uniform(0.5, 4.0)};
        const Vec3d to = Vec3d{rng.uniform(0.5, n), rng.uniform(0.5, n), 0.0} - o;
        rays.push_back(Ray{test::to_float(o), 0.0f, test::to_float(normalize(to)), std::numeric_limits<float>::infinity()});
    }
    const Built<TypeParam> b = build<TypeParam>(tris);
    std::size_t ties = 0, hits = 0;
    for (std::size_t i = 0; i < rays.size(); ++i) {
        TraceHit want, got;
        TraversalCounters counters;
        const bool found = lowest_slot_hit(b, rays[i], want, ties);
        const bool traced =
            trace_wide<TypeParam, 8, Query::Closest, Stats::Off>(b.wide, b.leaves, rays[i], got, counters);
        ASSERT_EQ(traced, found) << "ray " << i;
        if (!found) continue;
        ++hits;
        ASSERT_EQ(got.t, want.t) << "ray " << i;
        ASSERT_EQ(got.id, want.id) << "one-ray wide traversal, ray " << i << ": " << test::hex(rays[i]);
        ASSERT_EQ(got.beta, want.beta) << "ray " << i;
    }
    EXPECT_GT(ties, rays.size() / 2);
    EXPECT_GT(ties * 10, hits * 9);  // all but the hits on the shifted grid's own strip
    check_all<TypeParam>(tris, rays, "coincident layers");
}

TYPED_TEST(StreamTraversal, PacketsOfOneRayThroughBoxCornersKeepTheirHits) {
    // Rays aimed at the vertices of a flat grid, each repeated eight times, so that a packet
    // holds one ray and the packet_interval kernel's whole-packet cull is that ray's own slab
    // test in interval form: the rays pass through the corners and edges of the flat leaf
    // boxes, where the per-ray test keeps a box only thanks to its widening of the far end
    // (slab_test.h), so a cull without that widening drops boxes whose triangles they hit.
    const int n = 10;
    std::vector<Ray> rays;
    test::Rng rng(51);
    for (int k = 0; k < 3; ++k) {
        const Vec3d o{rng.uniform(-3.0, n + 3.0), rng.uniform(-3.0, n + 3.0), rng.uniform(0.5, 6.0)};
        for (int i = 0; i <= n; ++i)
            for (int j = 0; j <= n; ++j) {
                const Vec3d to = Vec3d{static_cast<double>(i), static_cast<double>(j), 0.0} - o;
                const Ray ray{test::to_float(o), 0.0f, test::to_float(normalize(to)),
                              std::numeric_limits<float>::infinity()};
                rays.insert(rays.end(), 8, ray);
            }
    }
    const Tally t = check_all<TypeParam>(test::flat_grid(n), rays, "grid corners");
    EXPECT_GT(t.hits, t.rays / 2);
}

TYPED_TEST(StreamTraversal, NonFiniteRaysMissAmongFiniteOnes) {
    const float nan = std::numeric_limits<float>::quiet_NaN();
    const float inf = std::numeric_limits<float>::infinity();
    const std::vector<Ray> bad = {Ray{{nan, 0, 0}, 0, {1, 0, 0}, inf}, Ray{{0, 0, 0}, 0, {0, nan, 1}, inf},
                                  Ray{{inf, 0, 0}, 0, {-1, 0, 0}, inf}, Ray{{0, 0, 0}, nan, {1, 0, 0}, inf},
                                  Ray{{0, 0, 0}, 0, {1, 0, 0}, nan},   Ray{{-3, 0, 0}, 0, {inf, 0, 0}, inf},
                                  Ray{{-3, 0, 0}, 0, {1, 0, 0}, -inf}, Ray{{-3, 0, 0}, inf, {1, 0, 0}, inf}};
    // Each bad ray between finite ones, so that it shares packets with rays that hit.
    std::vector<Ray> rays;
    const auto good = test::random_rays(8 * bad.size() * 3, 47);
    for (std::size_t i = 0; i < good.size(); ++i) {
        rays.push_back(good[i]);
        if (i % 3 == 1) rays.push_back(bad[(i / 3) % bad.size()]);
    }
    const Tally t = check_all<TypeParam>(test::random_soup(800, 0.3, 48), rays, "non-finite");
    EXPECT_GT(t.hits, 0u);
}

TYPED_TEST(StreamTraversal, NanRangeRaysAmongCoherentOnesMissAlone) {
    // Camera rays (packets in one octant, finite nonzero direction components: the cases the
    // packet_interval kernel culls for) with a NaN t_min or t_max in one ray of each packet:
    // that ray misses, as in trace_wide, and must not take its packet's other rays with it.
    const float nan = std::numeric_limits<float>::quiet_NaN();
    auto rays = test::camera_rays({0.3, 0.2, 3.0}, {0, 0, 0}, 0.5, 24, 20);
    for (std::size_t i = 3; i < rays.size(); i += 8) {
        if ((i / 8) % 2 == 0) rays[i].t_min = nan;
        else rays[i].t_max = nan;
    }
    const Tally t = check_all<TypeParam>(test::uv_sphere(24, 32, 1.0), rays, "NaN range");
    EXPECT_GT(t.hits, t.rays / 3);
}

TYPED_TEST(StreamTraversal, EmptyBvhAndEmptyStream) {
    const Vec3f a{0, 0, 0};
    const Built<TypeParam> none = build<TypeParam>({{a, a, a}});
    ASSERT_TRUE(none.wide.empty());
    const std::vector<Ray> rays = test::random_rays(10, 49);
    std::vector<TraceHit> hits(rays.size());
    std::vector<std::uint8_t> found(rays.size(), 7), occluded(rays.size(), 7);
    trace_stream<TypeParam>(none.wide, none.leaves, rays, hits, found);
    occluded_stream<TypeParam>(none.wide, none.leaves, rays, occluded);
    for (std::size_t i = 0; i < rays.size(); ++i) {
        EXPECT_EQ(found[i], 0);
        EXPECT_EQ(occluded[i], 0);
        EXPECT_EQ(hits[i].id, TraceHit::no_id);
    }
    trace_stream<TypeParam>(none.wide, none.leaves, std::span<const Ray>(), hits, found);
}

}  // namespace stream_traversal
}  // namespace
}  // namespace tripla
