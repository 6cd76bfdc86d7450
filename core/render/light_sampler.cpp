#include "render/light_sampler.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <map>
#include <tuple>

#include "render/spot_falloff.h"
#include "render/surface_attributes.h"
#include "sampling/spherical_triangle.h"
#include "sampling/warp.h"

namespace tripla {
namespace {

float luminance_of(Vec3f c) noexcept { return luminance(Spectrum{c.x, c.y, c.z}); }

/// KHR_lights_punctual's recommended range window: (1 - (d / range)^4) clamped to [0, 1]
/// (the 1/d^2 is applied separately); range 0 means infinite.
float range_window(float distance, float range) noexcept {
    if (range <= 0.0f) return 1.0f;
    const float r = distance / range;
    return std::clamp(1.0f - r * r * r * r, 0.0f, 1.0f);
}

/// Two scene triangles that make one rectangle: corner + [0, 1] ex + [0, 1] ey, opposite =
/// corner + ex + ey (the vertex of `second`).
struct QuadPair {
    std::uint32_t first = 0, second = 0;
    Vec3f corner, ex, ey, opposite;
    Vec3f corner_x, corner_y;  ///< the shared edge's vertices, corner + ex and corner + ey as stored
};

/// Whether triangles a and b share an edge (the same vertex positions) and form a
/// rectangle facing the same way; fills q (corner: a's third vertex) if so. Rectangles to
/// 1e-4 relative: the spherical rectangle's frame assumes right angles, and a file's
/// rounding of its vertex positions is far below that.
bool rectangle_of(const Triangle& a, const Triangle& b, QuadPair& q) noexcept {
    const Vec3f va[3] = {a.v0, a.v1, a.v2}, vb[3] = {b.v0, b.v1, b.v2};
    // A triangle with two equal vertices (degenerate in the file, or collapsed by float
    // rounding far from the origin) is no half of a rectangle; rejecting it first also keeps
    // the shared indices below distinct, so 3 - i - j names the third vertex.
    const auto degenerate = [](const Vec3f (&v)[3]) { return v[0] == v[1] || v[1] == v[2] || v[0] == v[2]; };
    if (degenerate(va) || degenerate(vb)) return false;
    int shared_a[2], shared_b[2], n = 0;
    for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j)
            if (va[i] == vb[j] && n < 2) {
                shared_a[n] = i;
                shared_b[n] = j;
                ++n;
            }
    if (n != 2) return false;
    const Vec3f corner = va[3 - shared_a[0] - shared_a[1]], opposite = vb[3 - shared_b[0] - shared_b[1]];
    const Vec3f ex = va[shared_a[0]] - corner, ey = va[shared_a[1]] - corner;
    const float lx = length(ex), ly = length(ey);
    if (!(lx > 0.0f && ly > 0.0f)) return false;
    const float tolerance = 1e-4f * std::max(lx, ly);
    if (!(length(corner + ex + ey - opposite) <= tolerance)) return false;
    if (!(std::abs(dot(ex, ey)) <= 1e-4f * lx * ly)) return false;
    if (!(dot(cross(a.v1 - a.v0, a.v2 - a.v0), cross(b.v1 - b.v0, b.v2 - b.v0)) > 0.0f)) return false;
    q.corner = corner;
    q.ex = ex;
    q.ey = ey;
    q.opposite = opposite;
    q.corner_x = va[shared_a[0]];
    q.corner_y = va[shared_a[1]];
    return true;
}

/// Emissive rectangles of two triangles: pairs of emissive triangles of one material
/// without emission or clearcoat textures (a quad's emission must not depend on which
/// triangle a point lies on), found through their shared edges, each triangle in one pair
/// at most; in the order of Scene::emissive_triangles, so the result is deterministic.
std::vector<QuadPair> find_quads(const Scene& scene) {
    std::vector<QuadPair> quads;
    std::map<std::array<float, 6>, std::uint32_t> open_edges;
    std::vector<bool> paired(scene.triangles.size(), false);
    for (std::uint32_t t : scene.emissive_triangles) {
        const Material& m = scene.materials[scene.triangle_material[t]];
        if (m.emissive_texture >= 0 || (m.has_clearcoat() && m.clearcoat_texture >= 0)) continue;
        const Triangle& tri = scene.triangles[t];
        const Vec3f v[3] = {tri.v0, tri.v1, tri.v2};
        std::array<std::array<float, 6>, 3> keys;
        for (int i = 0; i < 3; ++i) {
            Vec3f p = v[i], q = v[(i + 1) % 3];
            if (std::tie(q.x, q.y, q.z) < std::tie(p.x, p.y, p.z)) std::swap(p, q);
            keys[static_cast<std::size_t>(i)] = {p.x, p.y, p.z, q.x, q.y, q.z};
        }
        for (const auto& key : keys) {
            const auto it = open_edges.find(key);
            if (it == open_edges.end()) continue;
            const std::uint32_t other = it->second;
            QuadPair q;
            if (paired[other] || scene.triangle_material[other] != scene.triangle_material[t] ||
                !rectangle_of(scene.triangles[other], tri, q))
                continue;
            q.first = other;
            q.second = t;
            quads.push_back(q);
            paired[other] = paired[t] = true;
            break;
        }
        if (!paired[t])
            for (const auto& key : keys) open_edges.emplace(key, t);
    }
    return quads;
}

}  // namespace

LightSampler::LightSampler(const Scene& scene, const EnvironmentLight* environment, LightPick pick)
    : scene_(scene) {
    std::vector<double> weights;
    entry_of_triangle_.assign(scene.triangles.size(), ~0u);
    const std::vector<QuadPair> quads = kSampleQuads ? find_quads(scene) : std::vector<QuadPair>{};
    std::vector<std::uint32_t> quad_of_triangle(scene.triangles.size(), ~0u);
    for (std::uint32_t i = 0; i < quads.size(); ++i) quad_of_triangle[quads[i].first] = quad_of_triangle[quads[i].second] = i;
    for (std::uint32_t t : scene.emissive_triangles) {
        if (entry_of_triangle_[t] != ~0u) continue;  // the second triangle of a quad
        const Triangle& tri = scene.triangles[t];
        const Material& m = scene.materials[scene.triangle_material[t]];
        EmitterTriangle emitter;
        const Vec3f normal = normalize(cross(tri.v1 - tri.v0, tri.v2 - tri.v0));
        emitter.normal = normal;
        emitter.spawn_normal = normalize(normal);
        emitter.material = &m;
        if (quad_of_triangle[t] != ~0u) {
            const QuadPair& q = quads[quad_of_triangle[t]];
            emitter.quad = true;
            emitter.v0 = q.corner;
            emitter.v1 = q.corner_x;
            emitter.v2 = q.corner_y;
            emitter.v3 = q.opposite;
            emitter.ex = q.ex;
            emitter.ey = q.ey;
            emitter.area = length(cross(q.ex, q.ey));
        } else {
            emitter.v0 = tri.v0;
            emitter.v1 = tri.v1;
            emitter.v2 = tri.v2;
            emitter.area = 0.5f * length(cross(tri.v1 - tri.v0, tri.v2 - tri.v0));
        }
        const float area = emitter.area;
        const double power = static_cast<double>(luminance_of(m.emissive) * area * kPi * (m.double_sided ? 2.0f : 1.0f));
        if (!(power > 0.0) || !std::isfinite(power)) continue;
        entry_of_triangle_[t] = static_cast<std::uint32_t>(entries_.size());
        if (emitter.quad) {
            const QuadPair& q = quads[quad_of_triangle[t]];
            entry_of_triangle_[q.first == t ? q.second : q.first] = entry_of_triangle_[t];
            ++quad_count_;
        }
        entries_.push_back({Entry::Kind::triangle, t});
        area_.push_back(area);
        emitters_.push_back(emitter);
        weights.push_back(power);
    }
    const Vec3f diag = diagonal(scene.bounds);
    const double radius = 0.5 * static_cast<double>(length(diag));
    for (std::uint32_t i = 0; i < scene.lights.size(); ++i) {
        const PunctualLight& l = scene.lights[i];
        const double lum = static_cast<double>(luminance_of(l.color) * l.intensity);
        const double power = l.type == PunctualLight::Type::directional
                                 ? 3.141592653589793 * radius * radius * lum
                                 : 4.0 * 3.141592653589793 * lum;
        if (!(power > 0.0) || !std::isfinite(power)) continue;
        entries_.push_back({Entry::Kind::punctual, i});
        area_.push_back(0.0f);
        emitters_.push_back({});  // unused: keeps emitters_ indexed by entry
        weights.push_back(power);
    }
    bool environment_entry = false;
    if (environment && !environment->black()) {
        // Escaping rays see it even if it cannot be an entry (a scene without finite bounds).
        environment_ = environment;
        const double power = environment->power(radius);
        if (power > 0.0 && std::isfinite(power)) {
            environment_entry = true;
            entries_.push_back({Entry::Kind::environment, 0});
            area_.push_back(0.0f);
            emitters_.push_back({});  // unused: keeps emitters_ indexed by entry
            weights.push_back(power);
        }
    }
    if (!weights.empty()) power_cdf_ = DiscreteCdf(std::span<const double>(weights));
    if (environment_entry) environment_pmf_ = power_cdf_.pmf(static_cast<std::uint32_t>(entries_.size() - 1));
    for (std::uint32_t i = 0; i < entries_.size(); ++i)
        if (entries_[i].kind == Entry::Kind::triangle) {
            EmitterTriangle& t = emitters_[i];
            // omega <= area / dmin^2 with dmin >= |p - centroid| - R (R: the farthest vertex
            // from the centroid); 1 % wider so that rounding cannot cull a triangle whose
            // computed solid angle reaches the minimum.
            t.centroid = t.quad ? 0.5f * (t.v1 + t.v2) : (t.v0 + t.v1 + t.v2) / 3.0f;
            float r2 = std::max({dot(t.v0 - t.centroid, t.v0 - t.centroid), dot(t.v1 - t.centroid, t.v1 - t.centroid),
                                 dot(t.v2 - t.centroid, t.v2 - t.centroid)});
            if (t.quad) r2 = std::max(r2, dot(t.v3 - t.centroid, t.v3 - t.centroid));
            const float r = std::sqrt(r2);
            float d = 1.01f * (r + std::sqrt(area_[i] / kMinSphericalSolidAngle));
            // Every vertex and the centroid lie between |p - centroid| - R and + R from p,
            // so beyond R (k + 1) / (k - 1), k^2 = kMinSphericalDistanceRatio2, the farthest is within
            // k times the nearest: spherical_view's distance test would pick the area strategy.
            const float k = std::sqrt(kMinSphericalDistanceRatio2);
            d = std::min(d, 1.01f * r * (k + 1.0f) / (k - 1.0f));
            t.cull_distance2 = std::isfinite(d * d) ? d * d : INFINITY;
            t.one_sided = !t.material->double_sided;
            const Material& m = *t.material;
            t.plain = m.emissive_texture < 0 && !m.has_clearcoat();
            if (m.is_emissive()) t.emission = Spectrum{m.emissive.x, m.emissive.y, m.emissive.z};
        }
    lane_emitters_.assign(entries_.size(), {});
    for (std::uint32_t i = 0; i < entries_.size(); ++i) {
        if (entries_[i].kind != Entry::Kind::triangle) continue;
        const EmitterTriangle& t = emitters_[i];
        float* f = lane_emitters_[i].f;
        const auto put = [f](int at, Vec3f v) { f[at] = v.x, f[at + 1] = v.y, f[at + 2] = v.z; };
        put(LaneEmitter::v0, t.v0);
        put(LaneEmitter::v1, t.v1);
        put(LaneEmitter::v2, t.v2);
        put(LaneEmitter::v3, t.v3);
        put(LaneEmitter::ex, t.ex);
        put(LaneEmitter::ey, t.ey);
        put(LaneEmitter::normal, t.normal);
        put(LaneEmitter::centroid, t.centroid);
        f[LaneEmitter::cull_distance2] = t.cull_distance2;
        f[LaneEmitter::area] = t.area;
        f[LaneEmitter::quad] = t.quad ? 1.0f : 0.0f;
        f[LaneEmitter::one_sided] = t.one_sided ? 1.0f : 0.0f;
        f[LaneEmitter::plain] = t.plain ? 1.0f : 0.0f;
    }
    build_light_bvh(weights, pick);
}

void LightSampler::build_light_bvh(std::span<const double> weights, LightPick pick) {
    std::vector<LightBounds> bounded;
    double bounded_power = 0, infinite_power = 0;
    bvh_light_of_entry_.assign(entries_.size(), ~0u);
    for (std::uint32_t i = 0; i < entries_.size(); ++i) {
        const Entry& e = entries_[i];
        LightBounds b;
        b.power = static_cast<float>(weights[i]);
        if (e.kind == Entry::Kind::triangle) {
            const EmitterTriangle& t = emitters_[i];
            b.box = expand(expand(Bounds3f(t.v0), t.v1), t.v2);
            if (t.quad) b.box = expand(b.box, t.v3);
            b.axis = t.spawn_normal;
            b.cos_theta_o = 1.0f;  // one normal
            b.cos_theta_e = 0.0f;  // emits into the hemisphere around it
            b.two_sided = !t.one_sided;
        } else if (e.kind == Entry::Kind::punctual &&
                   scene_.lights[e.index].type != PunctualLight::Type::directional) {
            const PunctualLight& l = scene_.lights[e.index];
            b.box = Bounds3f(static_cast<Vec3f>(l.position));
            if (l.type == PunctualLight::Type::spot) {
                // Light leaves within the outer cone of the axis; 1e-3 rad wider, so that
                // rounding cannot cut off a direction spot_falloff() lights.
                b.axis = normalize(static_cast<Vec3f>(l.direction));
                b.cos_theta_o = 1.0f;
                b.cos_theta_e = std::cos(std::min(l.outer_cone_angle + 1e-3f, kPi));
            } else {
                b.cos_theta_o = -1.0f;  // every direction
                b.cos_theta_e = 0.0f;
            }
        } else {
            infinite_entries_.push_back(i);
            infinite_power += weights[i];
            continue;
        }
        bvh_light_of_entry_[i] = static_cast<std::uint32_t>(bounded.size());
        entry_of_bvh_light_.push_back(i);
        bounded.push_back(b);
        bounded_power += weights[i];
    }
    if (bounded.empty() || pick == LightPick::power) return;
    bvh_ = LightBvh(bounded);
    if (pick == LightPick::automatic) {
        if (bounded.size() > 1) {
            std::vector<double> bounded_weights;
            for (std::uint32_t e : entry_of_bvh_light_) bounded_weights.push_back(weights[e]);
            divergence_ = divergence_at_receivers(bounded_weights, bounded_power);
        }
        if (!(divergence_ > kLightBvhMinDivergence)) {
            bvh_ = LightBvh();
            return;
        }
    }
    use_bvh_ = true;
    // The infinite lights keep the share of the power estimate the power pick gives them.
    infinite_probability_ = infinite_power / (infinite_power + bounded_power);
    bvh_probability_ = static_cast<float>(1.0 - infinite_probability_);
    double cumulative = 0;
    for (std::uint32_t e : infinite_entries_) {
        cumulative += weights[e];
        infinite_cdf_.push_back(cumulative / infinite_power);
        infinite_pmf_.push_back(static_cast<float>(infinite_probability_ * weights[e] / infinite_power));
        if (entries_[e].kind == Entry::Kind::environment) environment_pmf_ = infinite_pmf_.back();
    }
    if (!infinite_cdf_.empty()) infinite_cdf_.back() = 1.0;
}

double LightSampler::divergence_at_receivers(std::span<const double> bounded_weights, double bounded_power) const {
    // Receivers: the scene's triangles that do not emit, picked in proportion to their area
    // by evenly spaced numbers (a monotone pick: spread over the mesh in its order), each at
    // the barycentrics of a Halton point (bases 2 and 3). All numbers are fixed, and the
    // loop runs in one order: the result is a function of the scene alone.
    std::vector<double> areas(scene_.triangles.size(), 0.0);
    for (std::uint32_t t = 0; t < scene_.triangles.size(); ++t) {
        if (entry_of_triangle_[t] != ~0u) continue;
        const Triangle& tri = scene_.triangles[t];
        const double a = static_cast<double>(length(cross(tri.v1 - tri.v0, tri.v2 - tri.v0)));
        if (std::isfinite(a)) areas[t] = a;
    }
    double total_area = 0;
    for (double a : areas) total_area += a;
    if (!(total_area > 0.0) || !std::isfinite(total_area)) return 0.0;
    const DiscreteCdf receivers{std::span<const double>(areas)};
    const auto radical_inverse = [](std::uint32_t i, std::uint32_t base) {
        double inv = 1.0 / base, f = inv, r = 0;
        for (; i > 0; i /= base, f *= inv) r += f * (i % base);
        return r;
    };
    double sum = 0;
    std::uint32_t probes = 0;
    for (std::uint32_t k = 0; k < kDivergenceProbes; ++k) {
        const Triangle& tri = scene_.triangles[receivers.sample((k + 0.5) / kDivergenceProbes).index];
        const Vec2f b = sample_uniform_triangle(
            {static_cast<float>(radical_inverse(k + 1, 2)), static_cast<float>(radical_inverse(k + 1, 3))});
        const Vec3f p = tri.v0 + b.x * (tri.v1 - tri.v0) + b.y * (tri.v2 - tri.v0);
        Vec3f n = normalize(cross(tri.v1 - tri.v0, tri.v2 - tri.v0));
        // A receiver may be lit from its back (two-sided, or seen through): the side the
        // BVH finds light on.
        if (!(bvh_.sample(p, n, 0.5).pmf > 0.0f)) n = -n;
        double ratio = 0;
        std::uint32_t picks = 0;
        for (std::uint32_t j = 0; j < kDivergencePicksPerProbe; ++j) {
            // E over the BVH's picks of p_bvh / p_power = sum_i p_bvh^2 / p_power.
            const LightBvh::Pick pick = bvh_.sample(p, n, (j + 0.5) / kDivergencePicksPerProbe);
            if (!(pick.pmf > 0.0f)) continue;
            ratio += static_cast<double>(pick.pmf) * bounded_power / bounded_weights[pick.light];
            ++picks;
        }
        if (picks == 0) continue;  // no light reaches this point: neither pick matters there
        sum += ratio / picks - 1.0;
        ++probes;
    }
    return probes > 0 ? sum / probes : 0.0;
}

bool LightSampler::pick(Vec3f p, Vec3f n, Vec2f u_select, Pick& out) const noexcept {
    // Both dimensions in one number (the sampler's floats are multiples of 2^-24): u.x
    // decides, and u.y's digits below it keep the choice exact where u.x alone has too few
    // (a CDF of many small steps; the BVH's walk, which rescales u at every level).
    double u = static_cast<double>(u_select.x) + static_cast<double>(u_select.y) * 0x1p-24;
    if (!use_bvh_) {
        const DiscreteCdf::Sample s = power_cdf_.sample(u);
        out = {s.index, s.pmf};
        return true;
    }
    if (u < infinite_probability_) {
        u /= infinite_probability_;
        std::size_t k = 0;
        while (k + 1 < infinite_cdf_.size() && !(u < infinite_cdf_[k])) ++k;
        out = {infinite_entries_[k], infinite_pmf_[k]};
        return true;
    }
    u = std::min((u - infinite_probability_) / (1.0 - infinite_probability_), 0x1.fffffffffffffp-1);
    const LightBvh::Pick b = bvh_.sample(p, n, u);
    if (!(b.pmf > 0.0f)) return false;
    out = {entry_of_bvh_light_[b.light], bvh_probability_ * b.pmf};
    return true;
}

float LightSampler::pick_pmf(std::uint32_t e, Vec3f p, Vec3f n) const noexcept {
    if (!use_bvh_) return power_cdf_.pmf(e);
    const std::uint32_t light = bvh_light_of_entry_[e];
    return light == ~0u ? 0.0f : bvh_probability_ * bvh_.pmf(p, n, light);
}

float LightSampler::triangle_pick_pmf(std::uint32_t triangle, Vec3f p, Vec3f n) const noexcept {
    const std::uint32_t e = entry_of_triangle_[triangle];
    return e == ~0u ? 0.0f : pick_pmf(e, p, n);
}

// Out of line (and called by both sample() and pdf_triangle()), so the solid angle that
// decides the strategy is the same bits in both: no caller's inlining can round it apart.
[[gnu::noinline]] LightSampler::SphericalView LightSampler::spherical_view(const EmitterTriangle& tri,
                                                                         Vec3f p) const noexcept {
    if (tri.quad) return quad_view(tri, p);
    SphericalView v;
    const Vec3f from_centroid = p - tri.centroid;
    const Vec3f to_a = tri.v0 - p, to_b = tri.v1 - p, to_c = tri.v2 - p;
    const float a2 = dot(to_a, to_a), b2 = dot(to_b, to_b), c2 = dot(to_c, to_c);
    const float far2 = std::max({a2, b2, c2});
    const float near2 = std::min({a2, b2, c2, dot(from_centroid, from_centroid)});
    if (!(far2 > kMinSphericalDistanceRatio2 * near2)) return v;
    v.a = to_a * (1.0f / std::sqrt(a2));
    v.b = to_b * (1.0f / std::sqrt(b2));
    v.c = to_c * (1.0f / std::sqrt(c2));
    // spherical_triangle_solid_angle's two terms: tan(omega / 2) = triple / den. A triangle
    // clearly below the threshold (den > 0, tangent under tan(min / 2)) needs no atan2: the
    // area strategy never reads the angle. Either way the choice depends on tri and p only.
    const SolidAngleTerms<float> t = spherical_triangle_solid_angle_terms(v.a, v.b, v.c);
    if (t.den > 0.0f && !(t.triple >= kTanHalfMinSolidAngle * t.den)) return v;
    v.solid_angle = 2.0f * std::atan2(t.triple, t.den);
    v.spherical = v.solid_angle >= kMinSphericalSolidAngle && v.solid_angle <= kMaxSphericalSolidAngle;
    return v;
}

namespace {

/// The bilinear warp's corner weights: the cosine at the receiver toward the directions the
/// unit square's corners map to (b, b, a, c; sampling/spherical_triangle.h), floored at
/// 0.01 so that no direction the light covers gets pdf 0.
BilinearWeights<float> cosine_weights(Vec3f a, Vec3f b, Vec3f c, Vec3f n) noexcept {
    const float wa = std::max(0.01f, std::abs(dot(n, a)));
    const float wb = std::max(0.01f, std::abs(dot(n, b)));
    const float wc = std::max(0.01f, std::abs(dot(n, c)));
    return {wb, wb, wa, wc};
}

bool has_normal(Vec3f n) noexcept { return n.x != 0.0f || n.y != 0.0f || n.z != 0.0f; }

/// A quad's corner weights, in the order of the rectangle's (u, v) corners: v0 (0, 0),
/// v1 (1, 0), v2 (0, 1), v3 (1, 1); floored as the triangle's.
BilinearWeights<float> quad_cosine_weights(Vec3f a, Vec3f b, Vec3f c, Vec3f d, Vec3f n) noexcept {
    return {std::max(0.01f, std::abs(dot(n, a))), std::max(0.01f, std::abs(dot(n, b))),
            std::max(0.01f, std::abs(dot(n, c))), std::max(0.01f, std::abs(dot(n, d)))};
}

}  // namespace

// The same rule as a triangle's: the distance ratio over the four corners and the centre,
// then the solid angle between the bounds.
LightSampler::SphericalView LightSampler::quad_view(const EmitterTriangle& tri, Vec3f p) const noexcept {
    SphericalView v;
    v.quad = true;
    const Vec3f from_centroid = p - tri.centroid;
    const Vec3f to_a = tri.v0 - p, to_b = tri.v1 - p, to_c = tri.v2 - p, to_d = tri.v3 - p;
    const float a2 = dot(to_a, to_a), b2 = dot(to_b, to_b), c2 = dot(to_c, to_c), d2 = dot(to_d, to_d);
    const float far2 = std::max({a2, b2, c2, d2});
    const float near2 = std::min({a2, b2, c2, d2, dot(from_centroid, from_centroid)});
    if (!(far2 > kMinSphericalDistanceRatio2 * near2)) return v;
    v.rect = spherical_rectangle(p, tri.v0, tri.ex, tri.ey);
    v.solid_angle = v.rect.solid_angle;
    v.spherical = v.solid_angle >= kMinSphericalSolidAngle && v.solid_angle <= kMaxSphericalSolidAngle;
    if (!v.spherical) return v;
    v.a = to_a * (1.0f / std::sqrt(a2));
    v.b = to_b * (1.0f / std::sqrt(b2));
    v.c = to_c * (1.0f / std::sqrt(c2));
    v.d = to_d * (1.0f / std::sqrt(d2));
    return v;
}

SurfacePoint LightSampler::quad_point(const EmitterTriangle& tri, float u, float v) noexcept {
    u = std::clamp(u, 0.0f, 1.0f);
    v = std::clamp(v, 0.0f, 1.0f);
    if (u + v <= 1.0f) return surface_point(tri.v0, tri.v1, tri.v2, u, v);
    return surface_point(tri.v3, tri.v2, tri.v1, 1.0f - u, 1.0f - v);
}

bool LightSampler::sample_spherical_quad(std::uint32_t entry, float pmf, const SphericalView& view, Vec3f p,
                                         Vec3f n, Vec2f u_point, LightSample& out) const noexcept {
    const EmitterTriangle& tri = emitters_[entry];
    SphericalUv<float> u{u_point.x, u_point.y};
    float u_pdf = 1.0f;
    if (has_normal(n)) {
        const BilinearWeights<float> weights = quad_cosine_weights(view.a, view.b, view.c, view.d, n);
        u = sample_bilinear(weights, u);
        u_pdf = bilinear_pdf(weights, u);
    }
    const SphericalUv<float> local = sample_spherical_rectangle(view.rect, u);
    const SphericalRectangle<float>& r = view.rect;
    // A quad's material has no emission texture: the barycentrics are not read.
    return finish_spherical_sample(
        entry, quad_point(tri, (local.x - r.x0) / (r.x1 - r.x0), (local.y - r.y0) / (r.y1 - r.y0)), 0.0f, 0.0f,
        pmf, u_pdf, view.solid_angle, p, out);
}

bool LightSampler::finish_spherical_sample(std::uint32_t entry, const SurfacePoint& point, float b1, float b2,
                                           float pmf, float u_pdf, float solid_angle, Vec3f p,
                                           LightSample& out) const noexcept {
    const EmitterTriangle& tri = emitters_[entry];
    out.light_point = point;
    out.point = out.light_point.p;
    out.point_normal = tri.normal;
    out.point_spawn_normal = tri.spawn_normal;
    const Vec3f to = out.point - p;
    const float d2 = dot(to, to);
    if (!(d2 > 0.0f)) return false;
    out.distance = std::sqrt(d2);
    out.wi = to * (1.0f / out.distance);
    const Material& m = *tri.material;
    const float cos_light = dot(out.point_normal, -out.wi);
    if (!m.double_sided && !(cos_light > 0.0f)) return false;
    out.radiance = triangle_radiance(entry, m, b1, b2, out.point_normal, -out.wi);
    out.pdf = pmf * (u_pdf / solid_angle);
    out.delta = false;
    return std::isfinite(out.pdf) && out.pdf > 0.0f;
}

float LightSampler::spherical_pdf(const SphericalView& view, Vec3f n, Vec3f wi) noexcept {
    if (!has_normal(n)) return 1.0f / view.solid_angle;
    if (view.quad) {
        // The point of the plane z = z0 along wi, in the rectangle's frame.
        const SphericalRectangle<float>& r = view.rect;
        const float t = r.z0 / dot(wi, r.z);
        const SphericalUv<float> u = invert_spherical_rectangle_sample(r, t * dot(wi, r.x), t * dot(wi, r.y));
        return bilinear_pdf(quad_cosine_weights(view.a, view.b, view.c, view.d, n), u) / view.solid_angle;
    }
    const SphericalUv<float> u = invert_spherical_triangle_sample(view.a, view.b, view.c, view.solid_angle, wi);
    return bilinear_pdf(cosine_weights(view.a, view.b, view.c, n), u) / view.solid_angle;
}

// The uvs matter only to an emissive or clearcoat texture (emitted_radiance_of_emitter).
// Without them, the emission is the factor itself (times the coat's share): the caller has
// checked the side (cos_light), and no 64-byte SurfaceUvs is zeroed per light sample.
Spectrum LightSampler::triangle_radiance(std::uint32_t entry, const Material& m, float b1, float b2,
                                         Vec3f normal, Vec3f wo) const noexcept {
    if (m.emissive_texture < 0 && (!m.has_clearcoat() || m.clearcoat_texture < 0)) {
        if (!m.is_emissive()) return {};
        const Spectrum e{m.emissive.x, m.emissive.y, m.emissive.z};
        return m.has_clearcoat() ? e * coat_emission_share(scene_, m, SurfaceUvs{}, normal, wo) : e;
    }
    const SurfaceUvs uvs = interpolate_uvs(scene_, scene_.triangle_vertices[entries_[entry].index], b1, b2);
    return emitted_radiance(scene_, m, uvs, normal, wo);
}

bool LightSampler::sample_spherical(std::uint32_t entry, float pmf, const SphericalView& view, Vec3f p, Vec3f n,
                                    Vec2f u_point, LightSample& out) const noexcept {
    const EmitterTriangle& tri = emitters_[entry];
    SphericalUv<float> u{u_point.x, u_point.y};
    // The pdf of this u: the bilinear density of the warp that made it (1 without one)
    // over the solid angle. pdf_triangle() gets the same value back by inverting the map at
    // the point (to rounding: tests/unit/render/spherical_light_test.cpp).
    float u_pdf = 1.0f;
    if (has_normal(n)) {
        const BilinearWeights<float> weights = cosine_weights(view.a, view.b, view.c, n);
        u = sample_bilinear(weights, u);
        u_pdf = bilinear_pdf(weights, u);
    }
    const Vec3f dir = sample_spherical_triangle(view.a, view.b, view.c, view.solid_angle, u);
    // The point where p + t dir meets the triangle (Moeller and Trumbore 1997), its
    // barycentrics clamped into the triangle against rounding at the edges; the direction
    // is then that of the point itself, as the shadow ray and pdf_triangle() see it.
    const Vec3f e1 = tri.v1 - tri.v0, e2 = tri.v2 - tri.v0, s = p - tri.v0;
    const Vec3f pv = cross(dir, e2);
    const float det = dot(e1, pv);
    if (!(det != 0.0f)) return false;
    const float inv_det = 1.0f / det;
    const Vec3f qv = cross(s, e1);
    float b1 = std::max(0.0f, dot(s, pv) * inv_det);
    float b2 = std::max(0.0f, dot(dir, qv) * inv_det);
    if (!(b1 + b2 <= 1.0f)) {
        const float sum = b1 + b2;
        if (!(sum > 0.0f) || !std::isfinite(sum)) return false;
        b1 /= sum;
        b2 = 1.0f - b1;
    }
    return finish_spherical_sample(entry, surface_point(tri.v0, tri.v1, tri.v2, b1, b2), b1, b2, pmf, u_pdf,
                                   view.solid_angle, p, out);
}

bool LightSampler::sample(Vec3f p, Vec3f n, Vec2f u_select, Vec2f u_point, LightSample& out) const noexcept {
    if (power_cdf_.empty()) return false;
    Pick picked;
    if (!pick(p, n, u_select, picked)) return false;
    return sample_picked(p, n, picked, u_point, out);
}

bool LightSampler::sample_picked(Vec3f p, Vec3f n, const Pick& picked, Vec2f u_point,
                                 LightSample& out) const noexcept {
    const Entry& e = entries_[picked.entry];
    if (e.kind == Entry::Kind::triangle) {
        const EmitterTriangle& tri = emitters_[picked.entry];
        if (may_sample_by_solid_angle(tri, p)) {
            const SphericalView view = spherical_view(tri, p);
            if (view.spherical)
                return view.quad ? sample_spherical_quad(picked.entry, picked.pmf, view, p, n, u_point, out)
                                 : sample_spherical(picked.entry, picked.pmf, view, p, n, u_point, out);
        }
        const Vec2f b = tri.quad ? u_point : sample_uniform_triangle(u_point);
        out.light_point = tri.quad ? quad_point(tri, b.x, b.y) : surface_point(tri.v0, tri.v1, tri.v2, b.x, b.y);
        out.point = out.light_point.p;
        out.point_normal = tri.normal;
        out.point_spawn_normal = tri.spawn_normal;
        const Vec3f to = out.point - p;
        const float d2 = dot(to, to);
        if (!(d2 > 0.0f)) return false;
        out.distance = std::sqrt(d2);
        out.wi = to / out.distance;
        const Material& m = *tri.material;
        const float cos_light = dot(out.point_normal, -out.wi);
        if (!m.double_sided && !(cos_light > 0.0f)) return false;
        const float abs_cos = std::abs(cos_light);
        if (!(abs_cos > 0.0f)) return false;
        // A quad's material has no emission texture: the barycentrics are not read.
        out.radiance = triangle_radiance(picked.entry, m, b.x, b.y, out.point_normal, -out.wi);
        // (pmf / area) * d2 / |cos|, in this order: pdf_triangle() repeats it.
        out.pdf = picked.pmf / tri.area * d2 / abs_cos;
        out.delta = false;
        return std::isfinite(out.pdf) && out.pdf > 0.0f;
    }
    if (e.kind == Entry::Kind::environment) {
        EnvironmentSample es;
        if (!environment_->sample(u_point, es)) return false;
        out.wi = es.wi;
        out.distance = INFINITY;
        out.radiance = es.radiance;
        out.pdf = picked.pmf * es.pdf;
        out.delta = false;
        return out.pdf > 0.0f && std::isfinite(out.pdf);
    }
    const PunctualLight& l = scene_.lights[e.index];
    const Spectrum color = Spectrum{l.color.x, l.color.y, l.color.z} * l.intensity;
    out.delta = true;
    out.pdf = picked.pmf;
    if (l.type == PunctualLight::Type::directional) {
        out.wi = -Vec3f{static_cast<float>(l.direction.x), static_cast<float>(l.direction.y),
                        static_cast<float>(l.direction.z)};
        out.distance = INFINITY;
        out.radiance = color;
        return true;
    }
    const Vec3f lp{static_cast<float>(l.position.x), static_cast<float>(l.position.y),
                   static_cast<float>(l.position.z)};
    const Vec3f to = lp - p;
    const float d2 = dot(to, to);
    if (!(d2 > 0.0f)) return false;
    out.distance = std::sqrt(d2);
    out.wi = to / out.distance;
    out.point = lp;
    out.light_point = {lp, {0, 0, 0}};
    float falloff = range_window(out.distance, l.range) / d2;
    if (l.type == PunctualLight::Type::spot) {
        const Vec3f axis{static_cast<float>(l.direction.x), static_cast<float>(l.direction.y),
                         static_cast<float>(l.direction.z)};
        falloff *= spot_falloff(l, dot(axis, -out.wi));
    }
    out.radiance = color * falloff;
    return falloff > 0.0f;
}

bool LightSampler::samples_by_solid_angle(std::uint32_t triangle, Vec3f p) const noexcept {
    const std::uint32_t e = entry_of_triangle_[triangle];
    return e != ~0u && may_sample_by_solid_angle(emitters_[e], p) && spherical_view(emitters_[e], p).spherical;
}

float LightSampler::pdf_triangle(std::uint32_t triangle, Vec3f p, Vec3f n, Vec3f q,
                                 Vec3f q_normal) const noexcept {
    const std::uint32_t e = entry_of_triangle_[triangle];
    if (e == ~0u) return 0.0f;
    const Vec3f to = q - p;
    const float pmf = pick_pmf(e, p, n);
    if (!(pmf > 0.0f)) return 0.0f;
    if (may_sample_by_solid_angle(emitters_[e], p)) {
        const SphericalView view = spherical_view(emitters_[e], p);
        if (view.spherical) return pmf * spherical_pdf(view, n, unit_direction(to));
    }
    // As sample() computes it, operation for operation, so that a sampled point gets the
    // same bits back.
    const float d2 = dot(to, to);
    const Vec3f wi = to / std::sqrt(d2);
    const float abs_cos = std::abs(dot(q_normal, -wi));
    return pmf / emitters_[e].area * d2 / abs_cos;
}

}  // namespace tripla
