#pragma once
/// Chooses a light for next-event estimation and samples a point or direction on it.
/// Lights: emissive triangles (area lights) and KHR_lights_punctual point,
/// spot and directional lights. One CDF over all of them in their order (emissive triangles
/// in mesh order, then punctual lights, then the environment), inverted with one number
/// (sampling/discrete_cdf.h) so that stratified numbers map to runs of neighbouring lights,
/// proportional to an estimate of emitted power: luminance(emissive factor) x area x pi (x 2 double sided)
/// for triangles, 4 pi I luminance(color) for point and spot lights, and
/// pi r^2 E luminance(color) for directional lights, r = radius of the scene's bounds.
/// Any positive weights are unbiased; power-proportional ones put samples where the light
/// is (pbrt-v4 sec. 12.6.2).
///
/// With many lights a light BVH picks instead (render/light_bvh.h, LightPick::light_bvh):
/// triangles and point and spot lights are its leaves, picked by an importance that bounds
/// power x cosines / squared distance from the shading point, and directional lights and
/// the environment ("infinite" lights, without bounds) keep the share of the total power
/// estimate the power pick would give them. The pick's probability then depends on the
/// point and its normal; pdf_triangle() walks the tree to the triangle again to get it.
///
/// A picked triangle is sampled by solid angle (sampling/spherical_triangle.h: Arvo's map,
/// warped bilinearly toward the cosine at the receiver's normal) when it subtends between
/// kMinSphericalSolidAngle and kMaxSphericalSolidAngle from the reference point and its
/// farthest vertex is more than sqrt(kMinSphericalDistanceRatio2) times as far as the
/// nearest of its vertices and centroid, and uniformly in area otherwise: where the
/// distances are nearly equal, the area pdf's d^3 / h barely varies across the triangle, so
/// area sampling has almost the same noise at a fraction of the cost. The choice is a function of the triangle
/// and the reference point only, so pdf_triangle() makes it again and returns the pdf of
/// the strategy sample() used.
///
/// Two emissive triangles of one untextured material that share an edge and form a
/// rectangle are one light (a "quad"): picked once with the pair's power, sampled by area
/// over both, or by solid angle as one spherical rectangle (sampling/spherical_rectangle.h,
/// Urena et al. 2013, warped bilinearly toward the cosine at the receiver like a triangle),
/// by the same rule as a triangle (its four corners and centre for the distances).
/// pdf_triangle() for a point on either triangle returns the quad's pdf.
///
/// Units: PunctualLight::intensity is radiant intensity (W/sr, point and spot) or
/// irradiance (W/m², directional) in the renderer's RGB units, converted from the file's
/// candela or lux at load (scene/light_units.h). Spot cone and range attenuation follow the
/// extension's recommended formulas.
/// The environment (render/env_map_light.h), when it carries light, is one more entry,
/// weighted by its power estimate pi r^2 x the luminance integral over the sphere.
/// Thread safety: immutable after construction.
#include <cstdint>
#include <span>
#include <vector>

#include "color/spectrum.h"
#include "geom/lane_rows.h"
#include "math/vec2.h"
#include "render/env_map_light.h"
#include "render/light_bvh.h"
#include "render/light_pick.h"
#include "render/surface.h"
#include "sampling/discrete_cdf.h"
#include "sampling/spherical_rectangle.h"
#include "scene/scene.h"

namespace tripla {

struct LightSample {
    Vec3f wi;             ///< unit direction from the reference point to the light
    float distance = 0;   ///< to the sampled point; infinite for directional lights
    Vec3f point;          ///< the sampled point on an area light (for the shadow ray)
    Vec3f point_normal;   ///< its geometric normal
    Vec3f point_spawn_normal;  ///< normalize(point_normal), for offset_ray_origin_normalized
    SurfacePoint light_point;  ///< with error bound, to spawn the shadow ray's far end
    Spectrum radiance;    ///< area lights: emitted radiance; delta lights: irradiance at the
                          ///< reference point before the cosine (I / d^2 or E)
    float pdf = 0;        ///< solid angle pdf (area lights) or selection probability (delta)
    bool delta = false;   ///< punctual light: no MIS, not hit by BSDF sampling
};

/// The LightSample fields next-event estimation reads, of 8 lanes as rows
/// (LightSampler::sample_lanes): lane l of each row is that field of lane l's sample. An
/// area light's `point` is its light_point.p, and `error` light_point.error.
struct LightSampleLanes {
    Vec3Lanes wi, point, error, spawn_n, radiance;
    alignas(32) float distance[8] = {};
    alignas(32) float pdf[8] = {};
    unsigned delta = 0;  ///< bit l: lane l's light is a delta light
};

class LightSampler {
public:
    /// `environment`, if given and not black, is sampled too; it must outlive the sampler.
    /// `pick` chooses between the power pick and the light BVH (render/light_pick.h).
    explicit LightSampler(const Scene& scene, const EnvironmentLight* environment = nullptr,
                          LightPick pick = LightPick::automatic);

    bool empty() const noexcept { return power_cdf_.empty(); }

    /// LightPick::automatic uses the light BVH when, at probe points spread over the scene's
    /// receivers, the BVH's pick differs from the power pick by more than this chi-square
    /// divergence (light_bvh_divergence()). Why this measure: if the BVH's pmf were
    /// proportional to each light's contribution, the power pick's second moment would be
    /// 1 + D times the BVH's, so D is the noise the BVH can save; its walk costs 1.4-2x the
    /// power pick's render time, so it pays only where D is well above 1. Measured by relMSE
    /// x CPU time, docs/rendering.md ("Many lights"): the furnace (D = 0.33) loses 1.6-3.1x
    /// with the BVH, scenes/materials.gltf (D = 1.3) gains 1.2-1.6x, many-lights (D = 8.8) 1.5x.
    static constexpr double kLightBvhMinDivergence = 1.0;
    /// How many probe points, and how many BVH picks at each, estimate the divergence.
    static constexpr std::uint32_t kDivergenceProbes = 256;
    static constexpr std::uint32_t kDivergencePicksPerProbe = 8;
    /// Whether this sampler picks with the light BVH.
    bool uses_light_bvh() const noexcept { return use_bvh_; }
    /// The automatic rule's measure: the mean over the probes of sum_i p_bvh(i)^2 / p_power(i)
    /// - 1 over the lights with bounds, estimated from the BVH's own picks with fixed
    /// numbers (so the same for any thread count and in every part of a split render);
    /// 0 with fewer than two such lights, without receivers, or when `pick` was not automatic.
    double light_bvh_divergence() const noexcept { return divergence_; }
    /// The probability that sample(p, n, ...) picks emissive triangle `triangle` (0 for a
    /// triangle that is not a light); the pmf factor of pdf_triangle().
    float triangle_pick_pmf(std::uint32_t triangle, Vec3f p, Vec3f n) const noexcept;

    /// Solid angles (sr) between which an emissive triangle is sampled by solid angle rather
    /// than by area; measured, docs/rendering.md ("Area lights"). Below the minimum the area
    /// strategy's own variance is under 1 % (relative, per sample) and the images' noise
    /// did not change; above the maximum (pbrt-v4's bound, 2 pi - 0.06) the reference point
    /// is almost on the triangle's plane, inside it, where the map loses digits (its worst
    /// float error between 1 sr and 2 pi is 100 times that between 0.1 and 1 sr).
    static constexpr float kMinSphericalSolidAngle = 3e-3f;
    static constexpr float kMaxSphericalSolidAngle = 6.22f;
    /// tan(kMinSphericalSolidAngle / 2), for spherical_view's test without an atan2.
    static constexpr float kTanHalfMinSolidAngle = 1.5000011e-3f;
    /// The squared ratio of farthest to nearest distance above which the solid angle
    /// strategy is used: chosen by noise x instructions on the Cornell box and a large light
    /// near the receiver (docs/rendering.md, "Area lights"). Below it the solid angle
    /// strategy's lower noise did not pay for its cost (a spherical sample executes ~5x the
    /// area sample's instructions).
    static constexpr float kMinSphericalDistanceRatio2 = 3.0f;

    /// Whether emissive rectangles made of two triangles are sampled as one light; measured,
    /// docs/rendering.md ("Area lights").
    static constexpr bool kSampleQuads = true;
    /// How many lights are quads (two scene triangles each).
    std::uint32_t quad_count() const noexcept { return quad_count_; }

    /// Whether sample() and pdf_triangle() use the solid angle strategy for this scene
    /// triangle seen from p (false for a triangle that is not a light).
    bool samples_by_solid_angle(std::uint32_t triangle, Vec3f p) const noexcept;

    /// Picks a light with u_select and samples it as seen from p, whose unit normal n (or
    /// zero: no cosine warp) shapes a triangle's samples; false when the sample carries no
    /// light (back side of a one-sided emitter, outside a spot cone, ...).
    bool sample(Vec3f p, Vec3f n, Vec2f u_select, Vec2f u_point, LightSample& out) const noexcept;

    /// sample() of 8 lanes at once (render/light_sampler_lanes.cpp): for each lane l in
    /// `active`, what sample(p_l, n_l, (u_select[0][l], u_select[1][l]), (u_point[0][l],
    /// u_point[1][l]), s) does, bit for bit, with s's fields in lane l of out's rows; returns
    /// the lanes where it returned true. Lanes outside `active` are not read; their rows, and
    /// those of lanes without light, hold values nothing should read. The power pick (the CDF's
    /// inversion) is made for the 8 lanes at once (DiscreteCdf::sample_lanes), the light BVH's
    /// per lane; the samples of quads (by solid angle or by area) and of
    /// triangles by area, for emitters whose emission is their material's factor
    /// (EmitterTriangle::plain), on rows of 8 floats (math/lanes8.h), stored as rows; every
    /// other lane calls sample() and puts its result into the rows.
    unsigned sample_lanes(const Vec3Lanes& p, const Vec3Lanes& n, const float (&u_select)[2][8],
                          const float (&u_point)[2][8], unsigned active, LightSampleLanes& out) const noexcept;

    /// Solid angle pdf with which sample(p, n, ...) would produce the point `q` on emissive
    /// triangle `triangle`: pmf x the pdf of the strategy sample() picks for this triangle
    /// and p, by area (1 / area x d^2 / |cos at q|) or by solid angle (bilinear pdf of the
    /// inverted sample / solid angle).
    float pdf_triangle(std::uint32_t triangle, Vec3f p, Vec3f n, Vec3f q, Vec3f q_normal) const noexcept;

    /// The environment escaping rays see, or null when there is none that carries light.
    const EnvironmentLight* environment() const noexcept { return environment_; }
    /// Solid angle pdf with which sample() produces world direction w on the environment:
    /// pmf x the environment's own pdf (0 without an environment entry).
    float pdf_environment(Vec3f w) const noexcept {
        return environment_pmf_ > 0.0f ? environment_pmf_ * environment_->pdf(w) : 0.0f;
    }

private:
    struct Entry {
        enum class Kind : std::uint8_t { triangle, punctual, environment } kind;
        std::uint32_t index;  ///< scene triangle or Scene::lights index
    };
    /// What sampling an emissive triangle reads, gathered once per entry: its vertices, unit
    /// normal (computed as sample() did per call, so the values are the same bits), and
    /// material. A quad is the rectangle v0 + [0, 1] ex + [0, 1] ey, ex = v1 - v0,
    /// ey = v2 - v0, v3 = its fourth corner; its two scene triangles are (v0, v1, v2) and
    /// (v3, v2, v1).
    struct EmitterTriangle {
        Vec3f v0, v1, v2;
        Vec3f v3, ex, ey;
        bool quad = false;
        Vec3f normal;
        Vec3f spawn_normal;  ///< normalize(normal)
        float area = 0;
        const Material* material = nullptr;
        /// Beyond this squared distance from the centroid the triangle subtends less than
        /// the minimum solid angle for certain (spherical_view's test without a square root).
        Vec3f centroid;
        float cull_distance2 = 0;
        bool one_sided = false;
        /// No emission or clearcoat texture and no clearcoat: the emitted radiance is
        /// `emission` (triangle_radiance's first case), so sample_lanes() needs no material.
        bool plain = false;
        Spectrum emission;
    };
    /// The triangle as seen from a reference point: unit directions to its vertices, its
    /// solid angle, and whether sample() samples it by solid angle there.
    struct SphericalView {
        Vec3f a, b, c;
        Vec3f d;  ///< a quad: a, b, c, d toward v0, v1, v2, v3
        SphericalRectangle<float> rect;  ///< a quad's
        float solid_angle = 0;
        bool spherical = false;
        bool quad = false;
    };
    /// False when spherical_view would surely pick the area strategy: far away (the bound in
    /// the constructor) or behind a one-sided emitter, which then carries no light. One dot
    /// product each, no square root; the same bits in sample() and pdf_triangle() (the
    /// build contracts no a * b + c).
    static bool may_sample_by_solid_angle(const EmitterTriangle& tri, Vec3f p) noexcept {
        return may_sample_by_solid_angle(p, tri.centroid, tri.cull_distance2, tri.one_sided, tri.normal, tri.v0);
    }
    /// The test on the emitter's values, for EmitterTriangle and for LaneEmitter's copies of
    /// them (one rule, so sample_lanes() and sample() send a lane the same way).
    static bool may_sample_by_solid_angle(Vec3f p, Vec3f centroid, float cull_distance2, bool one_sided,
                                          Vec3f normal, Vec3f v0) noexcept {
        const Vec3f from_centroid = p - centroid;
        if (!(dot(from_centroid, from_centroid) <= cull_distance2)) return false;
        return !one_sided || dot(normal, p - v0) > 0.0f;
    }
    SphericalView spherical_view(const EmitterTriangle& tri, Vec3f p) const noexcept;
    /// Solid angle pdf (without the pmf) of direction wi under the spherical strategy.
    static float spherical_pdf(const SphericalView& view, Vec3f n, Vec3f wi) noexcept;
    /// Emitted radiance of emitter `entry` (material m) at barycentrics (b1, b2) toward wo.
    Spectrum triangle_radiance(std::uint32_t entry, const Material& m, float b1, float b2, Vec3f normal,
                               Vec3f wo) const noexcept;
    bool sample_spherical(std::uint32_t entry, float pmf, const SphericalView& view, Vec3f p, Vec3f n,
                          Vec2f u_point, LightSample& out) const noexcept;
    /// The entry sample() takes for u_select at (p, n), and its probability; false when no
    /// light can reach p (only the light BVH knows that).
    struct Pick {
        std::uint32_t entry = 0;
        float pmf = 0;
    };
    bool pick(Vec3f p, Vec3f n, Vec2f u_select, Pick& out) const noexcept;
    /// sample()'s work after its pick: the picked light's sample toward p. sample_lanes()
    /// passes the pick it made, so a lane's light BVH is walked once, as sample() walks it.
    bool sample_picked(Vec3f p, Vec3f n, const Pick& picked, Vec2f u_point, LightSample& out) const noexcept;
    /// Fills the light BVH and the infinite lights' table from the entries' power weights,
    /// when `pick` asks for the BVH (or is automatic and the divergence says it pays).
    void build_light_bvh(std::span<const double> weights, LightPick pick);
    /// light_bvh_divergence() of the built bvh_ for the bounded lights' power weights.
    double divergence_at_receivers(std::span<const double> bounded_weights, double bounded_power) const;
    /// pick()'s probability of entry `e` at (p, n).
    float pick_pmf(std::uint32_t e, Vec3f p, Vec3f n) const noexcept;

    /// sample_lanes()'s lanes in `rows`, each with its picked entry and pmf, on rows of 8
    /// floats into out (all 8 lanes stored); returns those of them that carry light. The
    /// other lanes' entries become the first row lane's.
    unsigned sample_rows(const Vec3Lanes& p, const Vec3Lanes& n, const float (&u_point)[2][8], unsigned rows,
                         std::uint32_t (&entry_of)[8], float (&pmf_of)[8], LightSampleLanes& out) const noexcept;
    /// A quad's point at (u, v) of its rectangle, on the scene triangle that holds it.
    static SurfacePoint quad_point(const EmitterTriangle& tri, float u, float v) noexcept;
    SphericalView quad_view(const EmitterTriangle& tri, Vec3f p) const noexcept;
    bool sample_spherical_quad(std::uint32_t entry, float pmf, const SphericalView& view, Vec3f p, Vec3f n,
                               Vec2f u_point, LightSample& out) const noexcept;
    /// The rest of a solid-angle sample once its point on the emitter is chosen: direction,
    /// distance, the emitter's side, radiance, and pdf = pmf x (u_pdf / solid_angle).
    bool finish_spherical_sample(std::uint32_t entry, const SurfacePoint& point, float b1, float b2, float pmf,
                                 float u_pdf, float solid_angle, Vec3f p, LightSample& out) const noexcept;

    const Scene& scene_;
    std::uint32_t quad_count_ = 0;
    std::vector<Entry> entries_;
    std::vector<float> area_;                  ///< per entry (triangles only)
    std::vector<EmitterTriangle> emitters_;    ///< per entry (triangles only)
    /// An emitter's values as sample_lanes() reads them: 32 floats, so that 8 lanes' records
    /// become rows by four 8 x 8 transposes (geom/lane_rows.h) instead of 27 gathers of 8.
    struct alignas(32) LaneEmitter {
        /// v0, v1, v2, v3, ex, ey, normal, centroid (3 floats each), cull_distance2, area,
        /// quad, one_sided and plain (1 or 0; plain: a triangle entry, EmitterTriangle::plain),
        /// 3 unused. All 0 for an entry that is not a triangle.
        float f[32] = {};
        static constexpr int v0 = 0, v1 = 3, v2 = 6, v3 = 9, ex = 12, ey = 15, normal = 18, centroid = 21,
                             cull_distance2 = 24, area = 25, quad = 26, one_sided = 27, plain = 28;
        /// may_sample_by_solid_angle on the record's copies of the emitter's values, so the same
        /// answer; sample_lanes() decides which
        /// lanes go on the rows from the record alone, the two cache lines sample_rows() reads.
        bool may_sample_by_solid_angle(Vec3f p) const noexcept {
            return LightSampler::may_sample_by_solid_angle(p, vec3(centroid), f[cull_distance2], f[one_sided] != 0.0f,
                                                           vec3(normal), vec3(v0));
        }
        Vec3f vec3(int at) const noexcept { return {f[at], f[at + 1], f[at + 2]}; }
    };
    std::vector<LaneEmitter> lane_emitters_;  ///< per entry (triangles only)
    std::vector<std::uint32_t> entry_of_triangle_;  ///< scene triangle -> entry, or ~0
    DiscreteCdf power_cdf_;
    double divergence_ = 0;
    // The light BVH and the infinite lights beside it (used when use_bvh_).
    bool use_bvh_ = false;
    LightBvh bvh_;
    std::vector<std::uint32_t> entry_of_bvh_light_;  ///< BVH light -> entry
    std::vector<std::uint32_t> bvh_light_of_entry_;  ///< entry -> BVH light, or ~0
    double infinite_probability_ = 0;  ///< of picking an infinite light rather than the BVH
    float bvh_probability_ = 1;        ///< 1 - infinite_probability_, rounded once
    std::vector<std::uint32_t> infinite_entries_;
    std::vector<double> infinite_cdf_;  ///< their cumulative share of infinite_probability_, ending at 1
    std::vector<float> infinite_pmf_;   ///< infinite_probability_ x their share
    const EnvironmentLight* environment_ = nullptr;  ///< null when absent or black
    float environment_pmf_ = 0;  ///< its entry's pmf; 0 when it has none
};

}  // namespace tripla
