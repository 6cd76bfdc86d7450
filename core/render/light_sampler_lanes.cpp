// LightSampler::sample_lanes: next-event estimation's light samples of 8 paths at once.
//
// Each lane makes the IEEE operations of sample() for its light in sample()'s order, so its
// result has the same bits (tests/unit/render/light_lanes_test.cpp): the spherical
// rectangle's construction and map are the same templates (sampling/spherical_rectangle.h,
// with the same polynomial acos, sin and cos, math/poly_trig.h), and the few lines of
// sample(), quad_view(), quad_point() and finish_spherical_sample() are written again below
// on rows, a select for each branch. The area strategy is computed for every lane, the
// solid angle strategy for all 8 when any lane takes it (a rectangle seen from near it),
// and each lane keeps its own: on the Cornell box almost every receiver takes the area
// strategy (the distance ratio), where making the rectangle (2 acos and 4 atan2) for every
// group anyway cost more than the lanes saved. The results stay rows (LightSampleLanes),
// which next-event estimation reads as rows (render/light_contribution_lanes.h and the
// shadow rays' offsets, render/batched_integrator.h); a lane sampled by sample_picked() (sample()
// without its pick, which the lane made above) puts its
// LightSample's fields into its lane of the rows.
#include <immintrin.h>

#include <bit>
#include <cmath>

#include "geom/lane_rows.h"
#include "math/error_bounds.h"
#include "math/lanes8.h"
#include "render/light_sampler.h"
#include "sampling/spherical_rectangle.h"

namespace tripla {
namespace light_lanes_detail {

using V8 = Vec3<F8>;

V8 load_row(const Vec3Lanes& r) noexcept { return {F8::load(r.x), F8::load(r.y), F8::load(r.z)}; }

V8 select_row(M8 c, V8 a, V8 b) noexcept {
    return {lane_select(c, a.x, b.x), lane_select(c, a.y, b.y), lane_select(c, a.z, b.z)};
}

V8 abs_row(V8 a) noexcept { return {lane_abs(a.x), lane_abs(a.y), lane_abs(a.z)}; }

/// surface_point (geom/spawn.h) on rows.
void surface_point_rows(V8 v0, V8 v1, V8 v2, F8 b1, F8 b2, V8& p, V8& error) noexcept {
    const F8 b0 = F8(1.0f) - b1 - b2;
    p = b0 * v0 + b1 * v1 + b2 * v2;
    const V8 sum = abs_row(b0 * v0) + abs_row(b1 * v1) + abs_row(b2 * v2);
    error = F8(2.0f * higham_gamma(7)) * sum;
}

/// Lane l of the rows = s's fields (what sample() set; the rest of s is zeros).
void put_lane(LightSampleLanes& out, int l, const LightSample& s) noexcept {
    const auto put = [l](Vec3Lanes& rows, Vec3f v) { rows.x[l] = v.x, rows.y[l] = v.y, rows.z[l] = v.z; };
    put(out.wi, s.wi);
    put(out.point, s.point);
    put(out.error, s.light_point.error);
    put(out.spawn_n, s.point_spawn_normal);
    put(out.radiance, {s.radiance.r, s.radiance.g, s.radiance.b});
    out.distance[l] = s.distance;
    out.pdf[l] = s.pdf;
    if (s.delta) out.delta |= 1u << l;
}

}  // namespace light_lanes_detail

unsigned LightSampler::sample_lanes(const Vec3Lanes& p_rows, const Vec3Lanes& n_rows, const float (&u_select)[2][8],
                                    const float (&u_point)[2][8], unsigned active,
                                    LightSampleLanes& out) const noexcept {
    using namespace light_lanes_detail;
    if (power_cdf_.empty()) return 0;
    out.delta = 0;
    unsigned rows = 0;       // lanes sampled on the rows
    unsigned per_lane = 0;   // lanes sampled one by one (sample_picked)
    std::uint32_t entry_of[8] = {};
    float pmf_of[8] = {};
    Pick lane_picks[8];  // the per-lane lanes' picks, which sample_picked() takes from here
    // One light picked by power: pick() returns it and its pmf for every u_select
    // (DiscreteCdf::sample: its one step ends at 1, above the u < 1 it clamps to), so the
    // lanes skip the CDF's inversion.
    const bool one_light = !use_bvh_ && power_cdf_.size() == 1;
    // The power pick of all 8 lanes in one search (DiscreteCdf::sample_lanes), from pick()'s
    // number u_select.x + u_select.y 2^-24 made in double as pick() makes it; the lanes
    // outside `active` search for 0 (their numbers are masked out, not read as values).
    const bool power_lanes = !use_bvh_ && !one_light;
    std::uint32_t power_index[8];
    float power_pmf[8];
    if (power_lanes) {
        // In registers and stored as two vectors, which the search's two loads read back
        // (8 scalar stores could not be forwarded to them). Converting a float to double and
        // scaling by 2^-24 are exact; the add rounds as pick()'s.
        const __m256i lane_bit = _mm256_setr_epi32(1, 2, 4, 8, 16, 32, 64, 128);
        const __m256 on = _mm256_castsi256_ps(
            _mm256_cmpeq_epi32(_mm256_and_si256(_mm256_set1_epi32(static_cast<int>(active)), lane_bit), lane_bit));
        const __m256 x = _mm256_and_ps(_mm256_loadu_ps(u_select[0]), on);
        const __m256 y = _mm256_and_ps(_mm256_loadu_ps(u_select[1]), on);
        const __m256d scale = _mm256_set1_pd(0x1p-24);
        alignas(32) double u[8];
        _mm256_store_pd(u, _mm256_add_pd(_mm256_cvtps_pd(_mm256_castps256_ps128(x)),
                                         _mm256_mul_pd(_mm256_cvtps_pd(_mm256_castps256_ps128(y)), scale)));
        _mm256_store_pd(u + 4, _mm256_add_pd(_mm256_cvtps_pd(_mm256_extractf128_ps(x, 1)),
                                             _mm256_mul_pd(_mm256_cvtps_pd(_mm256_extractf128_ps(y, 1)), scale)));
        power_cdf_.sample_lanes(u, power_index, power_pmf);
        // The lanes' records (two cache lines each) requested before the loop below: its
        // branches on their values (may_sample_by_solid_angle) mispredict, and after each
        // flush the next lane's record would only then be fetched.
        for (int l = 0; l < 8; ++l)
            if (active >> l & 1u) {
                const char* record = reinterpret_cast<const char*>(lane_emitters_[power_index[l]].f);
                _mm_prefetch(record, _MM_HINT_T0);
                _mm_prefetch(record + 64, _MM_HINT_T0);
            }
    }
    for (int l = 0; l < 8; ++l) {
        if (!(active >> l & 1u)) continue;
        const Vec3f p{p_rows.x[l], p_rows.y[l], p_rows.z[l]};
        const Vec3f n{n_rows.x[l], n_rows.y[l], n_rows.z[l]};
        Pick picked{0, one_light ? power_cdf_.pmf(0) : 0.0f};
        if (power_lanes)
            picked = {power_index[l], power_pmf[l]};
        else if (!one_light && !pick(p, n, {u_select[0][l], u_select[1][l]}, picked))
            continue;
        // A triangle (not a quad) that sample() takes by solid angle: per lane. Decided from
        // the lane's LaneEmitter (which sample_rows() reads next) unless the solid angle
        // strategy is possible: only then the EmitterTriangle.
        const LaneEmitter& record = lane_emitters_[picked.entry];
        const bool rows_lane = record.f[LaneEmitter::plain] != 0.0f &&
                               (record.f[LaneEmitter::quad] != 0.0f || !record.may_sample_by_solid_angle(p) ||
                                !spherical_view(emitters_[picked.entry], p).spherical);
        if (!rows_lane) {
            per_lane |= 1u << l;
            lane_picks[l] = picked;
            continue;
        }
        rows |= 1u << l;
        entry_of[l] = picked.entry;
        pmf_of[l] = picked.pmf;
    }
    // The rows' stores write all 8 lanes: the lanes sampled one by one go after them.
    unsigned ok = rows ? sample_rows(p_rows, n_rows, u_point, rows, entry_of, pmf_of, out) : 0u;
    for (int l = 0; l < 8; ++l) {
        if (!(per_lane >> l & 1u)) continue;
        LightSample s{};
        if (sample_picked({p_rows.x[l], p_rows.y[l], p_rows.z[l]}, {n_rows.x[l], n_rows.y[l], n_rows.z[l]},
                          lane_picks[l], {u_point[0][l], u_point[1][l]}, s)) {
            ok |= 1u << l;
            put_lane(out, l, s);
        }
    }
    return ok;
}

unsigned LightSampler::sample_rows(const Vec3Lanes& p_rows, const Vec3Lanes& n_rows, const float (&u_point)[2][8],
                                   unsigned rows, std::uint32_t (&entry_of)[8], float (&pmf_of)[8],
                                   LightSampleLanes& out) const noexcept {
    using namespace light_lanes_detail;
    // The lights' values as rows: broadcast when every row lane picked the same light (a
    // scene with one emitter, or neighbouring paths' stratified picks), else transposed
    // from the lanes' LaneEmitter records; the lanes not on the rows take the first row
    // lane's light (values nobody reads).
    const std::uint32_t first = entry_of[std::countr_zero(rows)];
    bool uniform = true;
    for (int l = 0; l < 8; ++l)
        if (!(rows >> l & 1u)) {
            entry_of[l] = first;
            pmf_of[l] = pmf_of[std::countr_zero(rows)];
        } else if (entry_of[l] != first) {
            uniform = false;
        }
    alignas(32) float records[32][8];
    if (!uniform)
        for (int k = 0; k < 4; ++k) {
            const float* from[8];
            float* to[8];
            for (int l = 0; l < 8; ++l) from[l] = lane_emitters_[entry_of[l]].f + 8 * k;
            for (int r = 0; r < 8; ++r) to[r] = records[8 * k + r];
            transpose_lanes(from, to);
        }
    const float* const one = lane_emitters_[first].f;
    const auto float_row = [&](int at) -> F8 { return uniform ? F8(one[at]) : F8::load(records[at]); };
    const auto vec_row = [&](int at) -> V8 { return {float_row(at), float_row(at + 1), float_row(at + 2)}; };

    const V8 p = load_row(p_rows), n = load_row(n_rows);
    const V8 v0 = vec_row(LaneEmitter::v0), v1 = vec_row(LaneEmitter::v1), v2 = vec_row(LaneEmitter::v2);
    const V8 v3 = vec_row(LaneEmitter::v3), normal = vec_row(LaneEmitter::normal);
    const M8 quad = float_row(LaneEmitter::quad) != F8(0.0f);
    const M8 one_sided = float_row(LaneEmitter::one_sided) != F8(0.0f);
    const F8 cull_distance2 = float_row(LaneEmitter::cull_distance2);
    const F8 area = float_row(LaneEmitter::area);
    const F8 pmf = F8::load(pmf_of);

    // may_sample_by_solid_angle.
    const V8 from_centroid = p - vec_row(LaneEmitter::centroid);
    const F8 fc2 = dot(from_centroid, from_centroid);
    const M8 may = (fc2 <= cull_distance2) && (!one_sided || dot(normal, p - v0) > F8(0.0f));
    // quad_view: the distance ratio over the four corners and the centre, the solid angle.
    const V8 to_a = v0 - p, to_b = v1 - p, to_c = v2 - p, to_d = v3 - p;
    const F8 a2 = dot(to_a, to_a), b2 = dot(to_b, to_b), c2 = dot(to_c, to_c), d2 = dot(to_d, to_d);
    const F8 far2 = lane_max(lane_max(lane_max(a2, b2), c2), d2);
    const F8 near2 = lane_min(lane_min(lane_min(lane_min(a2, b2), c2), d2), fc2);
    const M8 spread = far2 > F8(kMinSphericalDistanceRatio2) * near2;
    // The solid angle strategy: its rectangle (quad_view) only when some lane may take it,
    // the map (sample_spherical_quad) only when some lane does; the others keep defaults,
    // which the selects below do not take.
    M8 spherical = quad && may && spread;
    const F8 ux{_mm256_loadu_ps(u_point[0])}, uy{_mm256_loadu_ps(u_point[1])};
    F8 su, sv, u_pdf, solid_angle(1.0f);
    if (lane_any(spherical)) {
        const SphericalRectangle<F8> rect =
            spherical_rectangle(p, v0, vec_row(LaneEmitter::ex), vec_row(LaneEmitter::ey));
        solid_angle = rect.solid_angle;
        spherical = spherical && rect.solid_angle >= F8(kMinSphericalSolidAngle) &&
                    rect.solid_angle <= F8(kMaxSphericalSolidAngle);
        if (lane_any(spherical)) {
            // The corners' cosine weights, the bilinear warp, the map.
            const V8 a = to_a * (F8(1.0f) / lane_sqrt(a2)), b = to_b * (F8(1.0f) / lane_sqrt(b2));
            const V8 c = to_c * (F8(1.0f) / lane_sqrt(c2)), d = to_d * (F8(1.0f) / lane_sqrt(d2));
            const BilinearWeights<F8> weights{
                lane_max(F8(0.01f), lane_abs(dot(n, a))), lane_max(F8(0.01f), lane_abs(dot(n, b))),
                lane_max(F8(0.01f), lane_abs(dot(n, c))), lane_max(F8(0.01f), lane_abs(dot(n, d)))};
            const M8 has_normal = n.x != F8(0.0f) || n.y != F8(0.0f) || n.z != F8(0.0f);
            const SphericalUv<F8> warped = sample_bilinear(weights, SphericalUv<F8>{ux, uy});
            const SphericalUv<F8> u{lane_select(has_normal, warped.x, ux), lane_select(has_normal, warped.y, uy)};
            u_pdf = lane_select(has_normal, bilinear_pdf(weights, u), F8(1.0f));
            const SphericalUv<F8> local = sample_spherical_rectangle(rect, u);
            su = (local.x - rect.x0) / (rect.x1 - rect.x0);
            sv = (local.y - rect.y0) / (rect.y1 - rect.y0);
        }
    }

    // The area strategy's (u, v): a quad's u_point, a triangle's sample_uniform_triangle.
    const M8 upper = uy > ux;
    const F8 t_b0 = lane_select(upper, F8(0.5f) * ux, ux - F8(0.5f) * uy);
    const F8 t_b1 = lane_select(upper, uy - F8(0.5f) * ux, F8(0.5f) * uy);
    const F8 tri_u = t_b1, tri_v = lane_max(F8(1.0f) - t_b0 - t_b1, F8(0.0f));

    // quad_point (clamped, on the scene triangle that holds (u, v)) or surface_point.
    const F8 qu = lane_clamp(lane_select(spherical, su, ux), F8(0.0f), F8(1.0f));
    const F8 qv = lane_clamp(lane_select(spherical, sv, uy), F8(0.0f), F8(1.0f));
    const M8 lower = qu + qv <= F8(1.0f);
    const M8 first_half = !quad || lower;
    const V8 pa = select_row(first_half, v0, v3), pb = select_row(first_half, v1, v2), pc = select_row(first_half, v2, v1);
    const F8 pu = lane_select(quad, lane_select(lower, qu, F8(1.0f) - qu), tri_u);
    const F8 pv = lane_select(quad, lane_select(lower, qv, F8(1.0f) - qv), tri_v);
    V8 point, error;
    surface_point_rows(pa, pb, pc, pu, pv, point, error);

    // finish_spherical_sample and the area strategy's end: direction, side, pdf.
    const V8 to = point - p;
    const F8 dist2 = dot(to, to);
    const F8 distance = lane_sqrt(dist2);
    const V8 wi = select_row(spherical, to * (F8(1.0f) / distance), to / distance);
    const F8 cos_light = dot(normal, -wi);
    const F8 abs_cos = lane_abs(cos_light);
    const F8 pdf = lane_select(spherical, pmf * (u_pdf / solid_angle), pmf / area * dist2 / abs_cos);
    const M8 lit = dist2 > F8(0.0f) && (!one_sided || cos_light > F8(0.0f)) && (spherical || abs_cos > F8(0.0f)) &&
                   lane_abs(pdf) < F8(INFINITY) && pdf > F8(0.0f);

    point.x.store(out.point.x);
    point.y.store(out.point.y);
    point.z.store(out.point.z);
    error.x.store(out.error.x);
    error.y.store(out.error.y);
    error.z.store(out.error.z);
    wi.x.store(out.wi.x);
    wi.y.store(out.wi.y);
    wi.z.store(out.wi.z);
    distance.store(out.distance);
    pdf.store(out.pdf);
    // The emitters' radiance (EmitterTriangle::plain: its emission) and spawn normal.
    if (uniform) {
        const EmitterTriangle& tri = emitters_[first];
        F8(tri.emission.r).store(out.radiance.x);
        F8(tri.emission.g).store(out.radiance.y);
        F8(tri.emission.b).store(out.radiance.z);
        F8(tri.spawn_normal.x).store(out.spawn_n.x);
        F8(tri.spawn_normal.y).store(out.spawn_n.y);
        F8(tri.spawn_normal.z).store(out.spawn_n.z);
    } else {
        for (int l = 0; l < 8; ++l) {
            const EmitterTriangle& tri = emitters_[entry_of[l]];
            out.radiance.x[l] = tri.emission.r, out.radiance.y[l] = tri.emission.g, out.radiance.z[l] = tri.emission.b;
            out.spawn_n.x[l] = tri.spawn_normal.x, out.spawn_n.y[l] = tri.spawn_normal.y,
            out.spawn_n.z[l] = tri.spawn_normal.z;
        }
    }
    return lit.bits() & rows;
}


}  // namespace tripla
