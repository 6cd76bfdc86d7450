#pragma once
/// EnvironmentLight: radiance arriving from infinitely far away, from a latitude-longitude
/// map (`--env FILE`) or a constant (`--env R,G,B`, which is a 1 x 1 map), times
/// `--env-scale`, turned about +Y by `--env-rotate`. Escaping rays read it (eval), and
/// next-event estimation samples it (sample, pdf) with MIS against the BSDF, like the
/// other lights (render/light_sampler.h, render/integrator.h).
///
/// Convention: OpenEXR's latitude-longitude map (ImfEnvmap.h), which Mitsuba 3's `envmap`
/// emitter (with an identity to_world) and USD's DomeLight also use. +Y is up (glTF's up);
/// row 0 is the top. For a unit direction d in the map's frame
///     u = atan2(d.x, -d.z) / (2 pi), wrapped into [0, 1),   v = acos(d.y) / pi,
/// and texel (floor(u W), floor(v H)). So the image's centre column looks toward +Z, the
/// column at u = 1/4 toward +X, u = 3/4 toward -X, and the left and right edges toward -Z.
/// `--env-rotate A` turns the map A degrees about +Y, right-handed: world = R_y(A) map, so
/// with A = 90 what the map shows at +X appears at -Z (tests/unit/render/env_map_light_test.cpp,
/// EnvironmentLight.SingleBrightTexelPinsTheConvention).
///
/// Each texel's radiance is constant over it (nearest lookup), so the sampling below matches
/// the radiance exactly. Importance sampling: a Distribution2D over the texels weighted by
/// luminance x the texel's solid angle (2 pi / W) (cos theta_top - cos theta_bottom), which is
/// exactly proportional to luminance x sin theta at the row's centre (cos(c - h) - cos(c + h) =
/// 2 sin c sin h), the weighting of pbrt's ImageInfiniteLight (pbrt-v3 sec. 14.2.4); within a
/// texel, phi and cos theta are uniform, so the density is piecewise constant in solid angle,
/// pmf(texel) / solid angle(texel), with no 1 / sin theta singularity at the poles.
///
/// A map whose texels all hold the same bits is the constant environment: with
/// `collapse_uniform` (the default) it becomes the 1 x 1 map, sampled uniformly over the
/// sphere with no per-texel table, and renders the same bits as `--env R,G,B` of that value.
///
/// The tables are built on construction, rows in parallel (TBB), the same bits for any
/// thread count. Immutable afterwards: eval, sample and pdf are thread safe. NaN or zero
/// directions read texel (0, 0); they never index out of bounds.
#include <array>
#include <cstdint>
#include <memory>
#include <vector>

#include "color/spectrum.h"
#include "math/vec.h"
#include "math/vec2.h"
#include "render/render_options.h"
#include "sampling/distribution_2d.h"
#include "scene/environment_map.h"

namespace tripla {

/// (u, v) in [0, 1)^2 of unit direction d in the map's frame (the convention above).
Vec2f latlong_uv(Vec3f d) noexcept;

/// The unit direction in the map's frame at longitude phi = 2 pi u and cos theta = cos(pi v).
Vec3f latlong_direction(double phi, double cos_theta) noexcept;

struct EnvironmentSample {
    Vec3f wi;           ///< unit direction toward the environment (world space)
    Spectrum radiance;  ///< arriving from wi
    float pdf = 0;      ///< solid angle density of wi
};

class EnvironmentLight {
  public:
    /// No environment: black everywhere.
    EnvironmentLight() = default;
    EnvironmentLight(std::shared_ptr<const EnvironmentMap> map, float scale, float rotate_deg,
                     bool collapse_uniform = true);
    /// The constant environment `radiance` x `scale` (a 1 x 1 map).
    static EnvironmentLight constant(Spectrum radiance, float scale);

    /// True when no direction carries light (no map, or every texel or the scale is 0).
    bool black() const noexcept { return distribution_.empty(); }

    /// Radiance arriving from world direction w (any length > 0).
    Spectrum eval(Vec3f w) const noexcept;
    /// A direction drawn with the density pdf(); false when black().
    bool sample(Vec2f u, EnvironmentSample& out) const noexcept;
    /// The solid angle density with which sample() draws world direction w.
    float pdf(Vec3f w) const noexcept;

    /// An estimate of the emitted power for choosing among lights: pi r^2 x the integral of
    /// luminance over the sphere, r the scene's bounding radius (pbrt-v4's
    /// ImageInfiniteLight::Phi).
    double power(double scene_radius) const noexcept;

    /// The texel that world direction w falls in, (x, y).
    std::array<std::uint32_t, 2> texel_of(Vec3f w) const noexcept;

    /// Size of the map the light samples (1 x 1 for a constant or collapsed map).
    std::uint32_t width() const noexcept { return width_; }
    std::uint32_t height() const noexcept { return height_; }
    bool collapsed_uniform() const noexcept { return collapsed_; }
    /// Bytes of the sampling tables (the distribution and the per-row tables; not the texels).
    std::uint64_t table_bytes() const noexcept;
    /// Wall time of building the tables.
    double build_ms() const noexcept { return build_ms_; }

  private:
    void build(float rotate_deg);
    Vec3f to_map(Vec3f w) const noexcept;
    Vec3f to_world(Vec3f d) const noexcept;
    const Spectrum& texel(std::uint32_t x, std::uint32_t y) const noexcept {
        return texels_[std::size_t{y} * width_ + x];
    }

    std::shared_ptr<const EnvironmentMap> map_;  ///< owns texels_ (or holds the 1 x 1 map)
    const Spectrum* texels_ = nullptr;
    std::uint32_t width_ = 0, height_ = 0;
    float scale_ = 1;
    float cos_rotate_ = 1, sin_rotate_ = 0;
    bool collapsed_ = false;
    /// cos theta at the top of each row and at the bottom of the last, in double: sample()
    /// interpolates between them there, where 1 - cos^2 near the poles would lose float's bits.
    std::vector<double> cos_top_;
    std::vector<float> texel_solid_angle_;  ///< per row
    Distribution2D distribution_;
    double build_ms_ = 0;
};

/// The environment the options ask for: the map (environment_map) if set, else the
/// constant `environment`; times environment_scale, turned by environment_rotate_deg.
EnvironmentLight make_environment_light(const RenderOptions& options);

}  // namespace tripla
