#include "render/light_sampler.h"

#include <algorithm>
#include <cmath>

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

}  // namespace

LightSampler::LightSampler(const Scene& scene, const EnvironmentLight* environment, LightPick pick)
    : scene_(scene) {
    std::vector<double> weights;
    entry_of_triangle_.assign(scene.triangles.size(), ~0u);
    for (std::uint32_t t : scene.emissive_triangles) {
        const Triangle& tri = scene.triangles[t];
        const float area = 0.5f * length(cross(tri.v1 - tri.v0, tri.v2 - tri.v0));
        const Material& m = scene.materials[scene.triangle_material[t]];
        const double power = static_cast<double>(luminance_of(m.emissive) * area * kPi * (m.double_sided ? 2.0f : 1.0f));
        if (!(power > 0.0) || !std::isfinite(power)) continue;
        entry_of_triangle_[t] = static_cast<std::uint32_t>(entries_.size());
        entries_.push_back({Entry::Kind::triangle, t});
        area_.push_back(area);
        const Vec3f normal = normalize(cross(tri.v1 - tri.v0, tri.v2 - tri.v0));
        emitters_.push_back({tri.v0, tri.v1, tri.v2, normal, normalize(normal), area, &m, {}, 0.0f, false});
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
    if (!weights.empty()) table_ = AliasTable(std::span<const double>(weights));
    if (environment_entry) environment_pmf_ = table_.pmf(static_cast<std::uint32_t>(entries_.size() - 1));
    for (std::uint32_t i = 0; i < entries_.size(); ++i)
        if (entries_[i].kind == Entry::Kind::triangle) {
            EmitterTriangle& t = emitters_[i];
            // omega <= area / dmin^2 with dmin >= |p - centroid| - R (R: the farthest vertex
            // from the centroid); 1 % wider so that rounding cannot cull a triangle whose
            // computed solid angle reaches the minimum.
            t.centroid = (t.v0 + t.v1 + t.v2) / 3.0f;
            const float r = std::sqrt(std::max({dot(t.v0 - t.centroid, t.v0 - t.centroid),
                                                dot(t.v1 - t.centroid, t.v1 - t.centroid),
                                                dot(t.v2 - t.centroid, t.v2 - t.centroid)}));
            float d = 1.01f * (r + std::sqrt(area_[i] / kMinSphericalSolidAngle));
            // Every vertex and the centroid lie between |p - centroid| - R and + R from p,
            // so beyond R (k + 1) / (k - 1), k^2 = kMinSphericalDistanceRatio2, the farthest is within
            // k times the nearest: spherical_view's distance test would pick the area strategy.
            const float k = std::sqrt(kMinSphericalDistanceRatio2);
            d = std::min(d, 1.01f * r * (k + 1.0f) / (k - 1.0f));
            t.cull_distance2 = std::isfinite(d * d) ? d * d : INFINITY;
            t.one_sided = !t.material->double_sided;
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
    use_bvh_ = pick == LightPick::light_bvh ||
               (pick == LightPick::automatic && bounded.size() > kLightBvhMinLights);
    if (!use_bvh_ || bounded.empty()) {
        use_bvh_ = false;
        return;
    }
    bvh_ = LightBvh(bounded);
    // The infinite lights keep the share of the power estimate the alias table gives them.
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

bool LightSampler::pick(Vec3f p, Vec3f n, Vec2f u_select, Pick& out) const noexcept {
    if (!use_bvh_) {
        const AliasTable::Sample s = table_.sample(u_select);
        out = {s.index, s.pmf};
        return true;
    }
    // Both dimensions in one number (the sampler's floats are multiples of 2^-24), so that
    // the walk down the tree, which rescales u at every level, has digits to the leaf.
    double u = static_cast<double>(u_select.x) + static_cast<double>(u_select.y) * 0x1p-24;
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
    if (!use_bvh_) return table_.pmf(e);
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

}  // namespace

float LightSampler::spherical_pdf(const SphericalView& view, Vec3f n, Vec3f wi) noexcept {
    if (!has_normal(n)) return 1.0f / view.solid_angle;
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
    out.light_point = surface_point(tri.v0, tri.v1, tri.v2, b1, b2);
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
    out.pdf = pmf * (u_pdf / view.solid_angle);
    out.delta = false;
    return std::isfinite(out.pdf) && out.pdf > 0.0f;
}

bool LightSampler::sample(Vec3f p, Vec3f n, Vec2f u_select, Vec2f u_point, LightSample& out) const noexcept {
    if (table_.empty()) return false;
    Pick picked;
    if (!pick(p, n, u_select, picked)) return false;
    const Entry& e = entries_[picked.entry];
    if (e.kind == Entry::Kind::triangle) {
        const EmitterTriangle& tri = emitters_[picked.entry];
        if (may_sample_by_solid_angle(tri, p)) {
            const SphericalView view = spherical_view(tri, p);
            if (view.spherical) return sample_spherical(picked.entry, picked.pmf, view, p, n, u_point, out);
        }
        const Vec2f b = sample_uniform_triangle(u_point);
        out.light_point = surface_point(tri.v0, tri.v1, tri.v2, b.x, b.y);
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
