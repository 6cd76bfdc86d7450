#include "render/env_map_light.h"

#include <oneapi/tbb/blocked_range.h>
#include <oneapi/tbb/parallel_for.h>

#include <algorithm>
#include <bit>
#include <chrono>
#include <cmath>
#include <limits>
#include <numbers>

namespace tripla {
namespace {

constexpr double kPiD = std::numbers::pi;

/// floor(t * n) clamped into [0, n); NaN and negatives give 0.
std::uint32_t cell_of(float t, std::uint32_t n) noexcept {
    const float x = t * static_cast<float>(n);
    if (!(x >= 1.0f)) return 0;
    return std::min(static_cast<std::uint32_t>(x), n - 1);
}

bool all_texels_equal(const EnvironmentMap& map) noexcept {
    const Spectrum& first = map.texels.front();
    // Bit equality (== would merge +0 and -0, and the map's checks exclude NaN anyway).
    return std::all_of(map.texels.begin(), map.texels.end(), [&](const Spectrum& t) {
        return std::bit_cast<std::array<float, 3>>(t) == std::bit_cast<std::array<float, 3>>(first);
    });
}

}  // namespace

Vec2f latlong_uv(Vec3f d) noexcept {
    // atan2 of the horizontal length, not acos(d.y): accurate near the poles, where acos's
    // argument has lost the bits (a float 1 - 1e-7 is a whole row of an 8K map).
    const float theta = std::atan2(std::sqrt(d.x * d.x + d.z * d.z), d.y);
    float phi = std::atan2(d.x, -d.z);
    if (phi < 0.0f) phi += 2.0f * std::numbers::pi_v<float>;
    float u = phi * (0.5f * std::numbers::inv_pi_v<float>);
    if (!(u < 1.0f)) u = 0.0f;  // phi rounded up to 2 pi: the seam's other side; NaN
    return {u, theta * std::numbers::inv_pi_v<float>};
}

Vec3f latlong_direction(double phi, double cos_theta) noexcept {
    const double sin_theta = std::sqrt(std::max(0.0, (1.0 - cos_theta) * (1.0 + cos_theta)));
    return {static_cast<float>(sin_theta * std::sin(phi)), static_cast<float>(cos_theta),
            static_cast<float>(-sin_theta * std::cos(phi))};
}

EnvironmentLight::EnvironmentLight(std::shared_ptr<const EnvironmentMap> map, float scale,
                                   float rotate_deg, bool collapse_uniform)
    : map_(std::move(map)), scale_(scale) {
    if (!map_ || map_->texels.empty()) return;
    if (collapse_uniform && map_->texels.size() > 1 && all_texels_equal(*map_)) {
        auto one = std::make_shared<EnvironmentMap>();
        one->width = one->height = 1;
        one->texels = {map_->texels.front()};
        one->source = map_->source;
        one->content_hash = map_->content_hash;
        map_ = std::move(one);
        collapsed_ = true;
    }
    build(rotate_deg);
}

EnvironmentLight EnvironmentLight::constant(Spectrum radiance, float scale) {
    auto one = std::make_shared<EnvironmentMap>();
    one->width = one->height = 1;
    one->texels = {radiance};
    return EnvironmentLight(std::move(one), scale, 0.0f, false);
}

void EnvironmentLight::build(float rotate_deg) {
    const auto start = std::chrono::steady_clock::now();
    texels_ = map_->texels.data();
    width_ = map_->width;
    height_ = map_->height;
    const double angle = static_cast<double>(rotate_deg) * (kPiD / 180.0);
    cos_rotate_ = static_cast<float>(std::cos(angle));
    sin_rotate_ = static_cast<float>(std::sin(angle));
    // Row j spans theta in [pi j / H, pi (j + 1) / H]. cos(pi j / H) is computed as
    // sin(pi (H - 2 j) / (2 H)), so the equator is exactly 0 for even H and the two halves
    // are exact mirror images (sin is odd).
    cos_top_.resize(std::size_t{height_} + 1);
    for (std::uint32_t j = 0; j <= height_; ++j)
        cos_top_[j] = std::sin(kPiD * (static_cast<double>(height_) - 2.0 * j) / (2.0 * height_));
    texel_solid_angle_.resize(height_);
    const double dphi = 2.0 * kPiD / width_;
    for (std::uint32_t j = 0; j < height_; ++j)
        texel_solid_angle_[j] = static_cast<float>(dphi * (cos_top_[j] - cos_top_[j + 1]));
    // Weights: luminance x solid angle, in double, rounded once; rows in parallel.
    std::vector<float> weights(std::size_t{width_} * height_);
    const double scale = static_cast<double>(scale_);
    tbb::parallel_for(
        tbb::blocked_range<std::uint32_t>(0, height_),
        [&](const tbb::blocked_range<std::uint32_t>& rows) {
            for (std::uint32_t y = rows.begin(); y < rows.end(); ++y) {
                const double omega = dphi * (cos_top_[y] - cos_top_[y + 1]);
                for (std::uint32_t x = 0; x < width_; ++x) {
                    const Spectrum& t = texel(x, y);
                    // Rec.709 luminance (color/spectrum.h), in double: texels up to 3.4e38.
                    const double lum = 0.2126 * static_cast<double>(t.r) +
                                       0.7152 * static_cast<double>(t.g) +
                                       0.0722 * static_cast<double>(t.b);
                    const double w = lum * omega * scale;
                    weights[std::size_t{y} * width_ + x] = static_cast<float>(
                        std::min(w, static_cast<double>(std::numeric_limits<float>::max())));
                }
            }
        });
    distribution_ = Distribution2D(width_, height_, std::move(weights));
    build_ms_ =
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
}

Vec3f EnvironmentLight::to_map(Vec3f w) const noexcept {
    // R_y(-A) w: the inverse of to_world.
    return {cos_rotate_ * w.x - sin_rotate_ * w.z, w.y, sin_rotate_ * w.x + cos_rotate_ * w.z};
}

Vec3f EnvironmentLight::to_world(Vec3f d) const noexcept {
    // R_y(A) d = (x cos A + z sin A, y, -x sin A + z cos A).
    return {cos_rotate_ * d.x + sin_rotate_ * d.z, d.y, cos_rotate_ * d.z - sin_rotate_ * d.x};
}

std::array<std::uint32_t, 2> EnvironmentLight::texel_of(Vec3f w) const noexcept {
    if (width_ == 1 && height_ == 1) return {0, 0};
    const Vec2f uv = latlong_uv(to_map(w));
    return {cell_of(uv.x, width_), cell_of(uv.y, height_)};
}

Spectrum EnvironmentLight::eval(Vec3f w) const noexcept {
    if (black()) return {};
    const auto [x, y] = texel_of(w);
    return texel(x, y) * scale_;
}

bool EnvironmentLight::sample(Vec2f u, EnvironmentSample& out) const noexcept {
    if (black()) return false;
    const Distribution2D::Sample s = distribution_.sample(u);
    const double phi =
        2.0 * kPiD * (static_cast<double>(s.x) + static_cast<double>(s.offset.x)) / width_;
    const double cos_theta =
        cos_top_[s.y] - static_cast<double>(s.offset.y) * (cos_top_[s.y] - cos_top_[s.y + 1]);
    out.wi = to_world(latlong_direction(phi, cos_theta));
    out.radiance = texel(s.x, s.y) * scale_;
    out.pdf = s.pmf / texel_solid_angle_[s.y];
    return out.pdf > 0.0f && std::isfinite(out.pdf);
}

float EnvironmentLight::pdf(Vec3f w) const noexcept {
    if (black()) return 0.0f;
    const auto [x, y] = texel_of(w);
    return distribution_.pmf(x, y) / texel_solid_angle_[y];
}

double EnvironmentLight::power(double scene_radius) const noexcept {
    // distribution_.total() is the luminance integral over the sphere (scale included).
    return kPiD * scene_radius * scene_radius * distribution_.total();
}

std::uint64_t EnvironmentLight::table_bytes() const noexcept {
    return distribution_.bytes() + cos_top_.size() * sizeof(double) +
           texel_solid_angle_.size() * sizeof(float);
}

EnvironmentLight make_environment_light(const RenderOptions& options) {
    if (options.environment_map)
        return EnvironmentLight(options.environment_map, options.environment_scale,
                                options.environment_rotate_deg);
    return EnvironmentLight::constant(options.environment, options.environment_scale);
}

}  // namespace tripla
